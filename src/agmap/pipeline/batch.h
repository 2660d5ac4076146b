// `agmap batch JOBS.json`: many bakes from one manifest, in parallel, incremental, each job
// isolated from the others' failures.
//   {"defaults": {...}, "jobs": [{"input": "a.glb", "output": "out/a.glb", ...}, ...]}
// Every field is a `bake` flag without its dashes (pipeline/options.h); relative paths are
// relative to the manifest's folder. The JSON Schema is docs/batch-manifest.schema.json.
#pragma once
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agmap/pipeline/settings.h"

namespace agmap {

struct BatchJob {
  std::string name;  // "job 3 (assets/a.glb)" in messages
  int number = 0;    // its place in the manifest, from 1
  std::string
      shard_key;  // the output as the manifest writes it, lexically normal: what --shard hashes
  BakeSettings settings;
};

// Throws agmap::Error("<manifest>: job N (<input>): <field>: <problem>") on the first manifest
// error: unknown field, wrong type or range, missing input or output, two jobs with one output,
// bad JSON.
std::vector<BatchJob> read_manifest(const std::string& manifest_path);

// Shard `index` of `count` (index from 0, as Slurm arrays from 0 and Kubernetes completion
// indexes are numbered).
struct Shard {
  int index = 0;
  int count = 1;
};

// "I/N" with 0 <= I < N. Throws agmap::Error naming --shard and the problem.
Shard parse_shard(const std::string& text);

// `--shard auto`: the shard from a scheduler's variables, looked up in `env` (the CLI passes
// the process environment). A Slurm job array: SLURM_ARRAY_TASK_ID, _COUNT, _MIN (and _STEP for
// --array=0-30:3); a Kubernetes Indexed Job: JOB_COMPLETION_INDEX with the count from
// `shard_count` (--shard-count; 0 when not given) or AGMAP_SHARD_COUNT. Throws agmap::Error when
// none is set or the values do not make a shard.
Shard shard_from_environment(const std::map<std::string, std::string>& env, int shard_count);
// The names shard_from_environment reads.
std::vector<std::string> shard_environment_names();

// The partition: FNV-1a (64-bit) of the job's shard_key, mixed by MurmurHash3's fmix64, modulo
// the shard count. It depends on
// the job alone, not on its place in the manifest, so appending jobs moves none between shards.
uint64_t shard_hash(const std::string& key);
int shard_of(const BatchJob& job, int count);
// The jobs of one shard, in manifest order.
std::vector<BatchJob> jobs_of_shard(const std::vector<BatchJob>& jobs, const Shard& shard);

struct BatchOptions {
  int jobs = 0;        // parallel jobs; 0: the number of cores
  bool force = false;  // rebake even when the output's fingerprint matches
  bool quiet = false;
  bool terminal = false;  // draw bars (stdout is a terminal) instead of plain lines
  // A content-addressed store of finished outputs keyed by the bake fingerprint (pipeline/cache.h);
  // "" for none.
  std::string cache;
};

struct JobOutcome {
  std::string name;
  int number = 0;  // place in the manifest, from 1
  std::string input, output;
  std::string status;  // "baked", "skipped" (up to date), "cached" (copied from --cache), "failed"
  std::string error;   // the one-line error of a failed job
  std::string fingerprint;
  std::string cache_warning;  // a finished bake that could not be added to the cache
  double seconds = 0;
  nlohmann::json report;  // the bake's report (settings, counts, timings)
  std::vector<std::string> outputs;
};

struct BatchOutcome {
  std::vector<JobOutcome> jobs;  // in manifest order
  // What the report says about the run as a whole; batch-report checks them across shards.
  std::string manifest;  // its path and a hash of its bytes
  std::string manifest_hash;
  int manifest_jobs = 0;  // jobs in the whole manifest (this shard runs some of them)
  Shard shard;
  bool all_succeeded() const;
  nlohmann::json report() const;
};

// Runs every job; a failing job never stops the others. Progress goes to stdout, each failed
// job's error to stderr as one line. The caller fills the outcome's manifest fields.
BatchOutcome run_batch(const std::vector<BatchJob>& jobs, const BatchOptions& options);

// 32 hex digits of the manifest file's bytes (reports of shards of one manifest agree on it).
std::string manifest_hash(const std::string& manifest_path);

// `agmap batch-report`: the reports of the shards of one batch merged into one, jobs in manifest
// order. Throws agmap::Error naming the file for a report that cannot be read or is not a batch
// report, or reports of different manifests or shard counts. Shards whose report is missing
// leave their jobs in "missing".
struct MergedReport {
  nlohmann::json report;
  std::vector<int> missing;    // job numbers no report names
  bool all_succeeded = false;  // every job of the manifest ran and none failed
};
MergedReport merge_batch_reports(const std::vector<std::string>& report_paths);

}  // namespace agmap
