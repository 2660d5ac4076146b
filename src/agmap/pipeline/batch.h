// `agmap batch JOBS.json`: many bakes from one manifest, in parallel, incremental, each job
// isolated from the others' failures.
//   {"defaults": {...}, "jobs": [{"input": "a.glb", "output": "out/a.glb", ...}, ...]}
// Every field is a `bake` flag without its dashes (pipeline/options.h); relative paths are
// relative to the manifest's folder. The JSON Schema is docs/batch-manifest.schema.json.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "agmap/pipeline/settings.h"

namespace agmap {

struct BatchJob {
  std::string name;        // "job 3 (assets/a.glb)" in messages
  BakeSettings settings;
};

// Throws agmap::Error("<manifest>: job N (<input>): <field>: <problem>") on the first manifest
// error: unknown field, wrong type or range, missing input or output, bad JSON.
std::vector<BatchJob> read_manifest(const std::string& manifest_path);

struct BatchOptions {
  int jobs = 0;            // parallel jobs; 0: the number of cores
  bool force = false;      // rebake even when the output's fingerprint matches
  bool quiet = false;
  bool terminal = false;   // draw bars (stdout is a terminal) instead of plain lines
};

struct JobOutcome {
  std::string name;
  std::string input, output;
  std::string status;      // "baked", "skipped" (up to date), "failed"
  std::string error;       // the one-line error of a failed job
  double seconds = 0;
  nlohmann::json report;   // the bake's report (settings, counts, timings)
  std::vector<std::string> outputs;
};

struct BatchOutcome {
  std::vector<JobOutcome> jobs;  // in manifest order
  bool all_succeeded() const;
  nlohmann::json report() const;
};

// Runs every job; a failing job never stops the others. Progress goes to stdout, each failed
// job's error to stderr as one line.
BatchOutcome run_batch(const std::vector<BatchJob>& jobs, const BatchOptions& options);

}  // namespace agmap
