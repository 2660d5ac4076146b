#include "agmap/pipeline/batch.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "agmap/error.h"
#include "agmap/io/file.h"
#include "agmap/pipeline/bake.h"
#include "agmap/pipeline/cache.h"
#include "agmap/pipeline/fingerprint.h"
#include "agmap/pipeline/options.h"
#include "agmap/version.h"

namespace agmap {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Live progress of every running job, drawn on one terminal or printed as lines.
class BatchProgress {
 public:
  BatchProgress(size_t total, const BatchOptions& o)
      : total_(total), options_(o), start_(Clock::now()) {
    running_.resize(total);
  }
  void job_stage(size_t i, const std::string& name, const std::string& stage, double f) {
    if (options_.quiet) return;
    std::lock_guard<std::mutex> lock(mutex_);
    running_[i] = {name, stage, f, true};
    draw();
  }
  void job_done(size_t i, const std::string& name, const std::string& status,
                const std::string& error, const std::string& cache_warning) {
    std::lock_guard<std::mutex> lock(mutex_);
    running_[i].active = false;
    ++done_;
    if (!cache_warning.empty()) {
      clear();
      std::cerr << "agmap: warning: " << name << ": not added to the cache: " << cache_warning
                << "\n";
    }
    if (status == "failed") {
      clear();
      std::cerr << "agmap: " << error << "\n";
    } else if (!options_.quiet) {
      clear();
      if (!options_.terminal || status != "baked")
        std::cout << "agmap: [" << done_ << "/" << total_ << "] " << status << " " << name << "\n";
    }
    if (!options_.quiet) draw();
  }
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    clear();
  }

 private:
  using Clock = std::chrono::steady_clock;
  struct Running {
    std::string name, stage;
    double fraction = 0;
    bool active = false;
  };
  void clear() {
    if (!options_.terminal) return;
    for (int i = 0; i < drawn_; ++i) std::cout << "\033[1A\033[2K";
    std::cout << "\r" << std::flush;
    drawn_ = 0;
  }
  static std::string bar(double f) {
    const int width = 24, filled = static_cast<int>(f * width + 0.5);
    return "[" + std::string(filled, '#') + std::string(width - filled, ' ') + "]";
  }
  void draw() {
    if (!options_.terminal) return;
    clear();
    double progress = done_;
    for (const auto& r : running_)
      if (r.active) {
        std::cout << bar(r.fraction) << " " << r.stage << " " << r.name << "\n";
        ++drawn_;
        progress += r.fraction;
      }
    const double f = total_ ? progress / total_ : 1.0;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    char eta[48] = "";
    if (f > 0.02 && f < 1)
      std::snprintf(eta, sizeof eta, ", about %.0f s left", elapsed * (1 - f) / f);
    std::cout << bar(f) << " " << done_ << "/" << total_ << " jobs" << eta << "\n" << std::flush;
    ++drawn_;
  }
  size_t total_;
  BatchOptions options_;
  Clock::time_point start_;
  std::mutex mutex_;
  std::vector<Running> running_;
  size_t done_ = 0;
  int drawn_ = 0;
};

std::string read_bytes(const std::string& path) {
  std::string bytes;
  read_whole_file(path, bytes);
  return bytes;
}

// A whole non-negative decimal number, or -1.
long long parse_count(const std::string& text) {
  if (text.empty() || text.size() > 12) return -1;
  for (char c : text)
    if (c < '0' || c > '9') return -1;
  return std::stoll(text);
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  const long long index = slash == std::string::npos ? -1 : parse_count(text.substr(0, slash));
  const long long count = slash == std::string::npos ? -1 : parse_count(text.substr(slash + 1));
  if (index < 0 || count < 1 || count > 1000000)
    throw Error("--shard " + text + ": expected I/N (shard I of N, I from 0 to N-1) or auto");
  if (index >= count)
    throw Error("--shard " + text + ": the index must be 0.." + std::to_string(count - 1) +
                " (shards are numbered from 0)");
  return {static_cast<int>(index), static_cast<int>(count)};
}

std::vector<std::string> shard_environment_names() {
  return {"SLURM_ARRAY_TASK_ID",   "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN",
          "SLURM_ARRAY_TASK_STEP", "JOB_COMPLETION_INDEX",   "AGMAP_SHARD_COUNT"};
}

Shard shard_from_environment(const std::map<std::string, std::string>& env, int shard_count) {
  auto get = [&](const char* name) {
    const auto it = env.find(name);
    return it == env.end() ? std::string() : it->second;
  };
  auto number = [&](const char* name) {
    const std::string v = get(name);
    const long long n = parse_count(v);
    if (n < 0)
      throw Error(std::string("--shard auto: ") + name + "=" + v + " is not a whole number");
    return n;
  };
  if (!get("SLURM_ARRAY_TASK_ID").empty()) {
    // A Slurm job array: --array=MIN-MAX[:STEP] runs COUNT tasks numbered MIN, MIN+STEP, ...
    for (const char* name : {"SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN"})
      if (get(name).empty())
        throw Error(std::string("--shard auto: SLURM_ARRAY_TASK_ID is set but ") + name +
                    " is not (Slurm 19.05 or later sets both)");
    const long long id = number("SLURM_ARRAY_TASK_ID"), count = number("SLURM_ARRAY_TASK_COUNT"),
                    min = number("SLURM_ARRAY_TASK_MIN");
    const long long step =
        get("SLURM_ARRAY_TASK_STEP").empty() ? 1 : number("SLURM_ARRAY_TASK_STEP");
    if (count < 1 || step < 1 || id < min || (id - min) % step != 0 || (id - min) / step >= count)
      throw Error("--shard auto: Slurm array task " + std::to_string(id) + " is not one of " +
                  std::to_string(count) + " tasks from " + std::to_string(min) + " in steps of " +
                  std::to_string(step) + " (use a range such as --array=0-" +
                  std::to_string(count - 1) + ")");
    if (shard_count > 0 && shard_count != count)
      throw Error("--shard auto: --shard-count " + std::to_string(shard_count) +
                  " but the Slurm array has " + std::to_string(count) + " tasks");
    return {static_cast<int>((id - min) / step), static_cast<int>(count)};
  }
  if (!get("JOB_COMPLETION_INDEX").empty()) {
    const long long index = number("JOB_COMPLETION_INDEX");
    long long count = shard_count;
    if (count <= 0) {
      if (get("AGMAP_SHARD_COUNT").empty())
        throw Error("--shard auto: JOB_COMPLETION_INDEX=" + get("JOB_COMPLETION_INDEX") +
                    " (a Kubernetes Indexed Job) needs the shard count: --shard-count N or "
                    "AGMAP_SHARD_COUNT=N, "
                    "N the Job's completions");
      count = number("AGMAP_SHARD_COUNT");
    }
    if (count < 1 || index >= count)
      throw Error("--shard auto: JOB_COMPLETION_INDEX=" + std::to_string(index) +
                  " is not below the shard count " + std::to_string(count));
    return {static_cast<int>(index), static_cast<int>(count)};
  }
  throw Error(
      "--shard auto: no shard in the environment: neither SLURM_ARRAY_TASK_ID (a Slurm job array) "
      "nor "
      "JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) is set; use --shard I/N elsewhere");
}

uint64_t shard_hash(const std::string& key) {
  // FNV-1a 64 (its published constants, so that other tools can compute the partition), then
  // MurmurHash3's fmix64: FNV's low bits depend only on the low bits of each byte, so modulo a
  // power of two alone it would put "a.glb" and "e.glb" in one shard always.
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : key) h = (h ^ c) * 0x100000001b3ull;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

int shard_of(const BatchJob& job, int count) {
  return static_cast<int>(shard_hash(job.shard_key) % static_cast<uint64_t>(count));
}

std::vector<BatchJob> jobs_of_shard(const std::vector<BatchJob>& jobs, const Shard& shard) {
  std::vector<BatchJob> out;
  for (const BatchJob& j : jobs)
    if (shard_of(j, shard.count) == shard.index) out.push_back(j);
  return out;
}

std::string manifest_hash(const std::string& manifest_path) {
  const std::string bytes = read_bytes(manifest_path);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(shard_hash(bytes)));
  return buf;
}

bool BatchOutcome::all_succeeded() const {
  for (const auto& j : jobs)
    if (j.status == "failed") return false;
  return true;
}

namespace {

void count_statuses(json& out) {
  int baked = 0, skipped = 0, cached = 0, failed = 0;
  for (const json& j : out["jobs"]) {
    const std::string st = j.value("status", "");
    (st == "baked" ? baked : st == "skipped" ? skipped : st == "cached" ? cached : failed)++;
  }
  out["baked"] = baked;
  out["skipped"] = skipped;
  out["cached"] = cached;
  out["failed"] = failed;
}

}  // namespace

json BatchOutcome::report() const {
  json out;
  out["agmap_version"] = AGMAP_VERSION;
  if (!manifest.empty()) out["manifest"] = manifest;
  if (!manifest_hash.empty()) out["manifest_hash"] = manifest_hash;
  out["manifest_jobs"] = manifest_jobs > 0 ? manifest_jobs : static_cast<int>(jobs.size());
  out["shard"] = {{"index", shard.index}, {"count", shard.count}};
  out["jobs"] = json::array();
  for (const auto& j : jobs) {
    json r;
    r["job"] = j.number;
    r["name"] = j.name;
    r["input"] = j.input;
    r["output"] = j.output;
    r["status"] = j.status;
    if (!j.error.empty()) r["error"] = j.error;
    if (!j.fingerprint.empty()) r["fingerprint"] = j.fingerprint;
    if (!j.cache_warning.empty()) r["cache_warning"] = j.cache_warning;
    r["seconds"] = j.seconds;
    if (!j.report.is_null()) r["bake"] = j.report;
    r["outputs"] = j.outputs;
    out["jobs"].push_back(r);
  }
  count_statuses(out);
  return out;
}

BatchOutcome run_batch(const std::vector<BatchJob>& jobs, const BatchOptions& options) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers = std::max(
      1, std::min<int>(options.jobs > 0 ? options.jobs : cores, static_cast<int>(jobs.size())));
  // The threads of each job's own parallel loops come out of the same budget.
  tbb::global_control limit(
      tbb::global_control::max_allowed_parallelism,
      static_cast<size_t>(std::max(workers, options.jobs > 0 ? options.jobs : cores)));
  BatchOutcome outcome;
  outcome.jobs.resize(jobs.size());
  BatchProgress progress(jobs.size(), options);
  std::atomic<size_t> next{0};
  auto work = [&]() {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      const BatchJob& job = jobs[i];
      JobOutcome& out = outcome.jobs[i];
      out.name = job.name;
      out.number = job.number > 0 ? job.number : static_cast<int>(i + 1);
      out.input = job.settings.input;
      out.output = job.settings.output;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const std::string fp = bake_fingerprint(job.settings);
        out.fingerprint = fp;
        std::optional<CacheRestore> restored;
        if (!options.force && stored_fingerprint(job.settings.output) == fp &&
            missing_output_file(job.settings).empty()) {
          out.status = "skipped";
        } else if (!options.force && !options.cache.empty() &&
                   (restored = restore_from_cache(options.cache, fp, job.settings))) {
          out.status = "cached";
          out.report = std::move(restored->report);
          out.outputs = std::move(restored->written);
        } else {
          BakeResult r = bake(job.settings, [&](const std::string& stage, double f) {
            progress.job_stage(i, job.name, stage, f);
          });
          out.status = "baked";
          if (!options.cache.empty()) {
            try {
              add_to_cache(options.cache, fp, job.settings, r.written, r.report);
            } catch (const std::exception& e) {
              // The bake itself succeeded: the job does too, and the report says what the cache
              // lacks.
              out.cache_warning = e.what();
            }
          }
          out.report = std::move(r.report);
          out.outputs = std::move(r.written);
        }
      } catch (const std::exception& e) {
        out.status = "failed";
        out.error = job.name + ": " + e.what();
      }
      out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      progress.job_done(i, job.name, out.status, out.error, out.cache_warning);
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  progress.finish();
  return outcome;
}

MergedReport merge_batch_reports(const std::vector<std::string>& report_paths) {
  if (report_paths.empty()) throw Error("batch-report: no shard reports given");
  MergedReport merged;
  json& out = merged.report;
  out["jobs"] = json::array();
  std::map<int, std::string> shard_file;  // shard index -> the report that ran it
  std::map<int, std::string> job_file;    // job number -> the report that names it
  std::string first;
  int manifest_jobs = -1, shard_count = -1;
  std::string hash;
  for (const std::string& path : report_paths) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw Error(path + ": no such report file");
    const json r = json::parse(read_bytes(path), nullptr, false);
    if (r.is_discarded()) throw Error(path + ": not valid JSON");
    if (!r.is_object() || !r.contains("jobs") || !r["jobs"].is_array() ||
        !r.contains("manifest_jobs") || !r["manifest_jobs"].is_number_integer())
      throw Error(path + ": not an agmap batch report (no jobs and manifest_jobs)");
    int index = 0, count = 1;  // a report without "shard" is of a whole manifest
    if (r.contains("shard")) {
      const json& sh = r["shard"];
      if (!sh.is_object() || !sh.contains("index") || !sh["index"].is_number_integer() ||
          !sh.contains("count") || !sh["count"].is_number_integer() || sh["count"].get<int>() < 1 ||
          sh["index"].get<int>() < 0 || sh["index"].get<int>() >= sh["count"].get<int>())
        throw Error(path + ": not an agmap batch report (shard is not {index, count})");
      index = sh["index"].get<int>();
      count = sh["count"].get<int>();
    }
    for (const char* key : {"manifest", "manifest_hash"})
      if (r.contains(key) && !r[key].is_string())
        throw Error(path + ": not an agmap batch report (" + key + " is not text)");
    const std::string h = r.value("manifest_hash", "");
    if (first.empty()) {
      first = path;
      manifest_jobs = r["manifest_jobs"].get<int>();
      shard_count = count;
      hash = h;
      out["manifest"] = r.value("manifest", "");
      out["manifest_hash"] = h;
    } else if (h != hash || r["manifest_jobs"].get<int>() != manifest_jobs) {
      throw Error(path + ": a report of another manifest than " + first +
                  " (or of the manifest after an edit)");
    } else if (count != shard_count) {
      throw Error(path + ": shard " + std::to_string(index) + "/" + std::to_string(count) +
                  " but " + first + " is of " + std::to_string(shard_count) + " shards");
    }
    const auto [seen, fresh] = shard_file.emplace(index, path);
    if (!fresh)
      throw Error(path + ": shard " + std::to_string(index) + "/" + std::to_string(count) +
                  " is also in " + seen->second);
    for (const json& j : r["jobs"]) {
      if (!j.is_object() || !j.contains("job") || !j["job"].is_number_integer() ||
          !j.contains("status") || !j["status"].is_string() ||
          (j.contains("error") && !j["error"].is_string()) ||
          (j.contains("name") && !j["name"].is_string()))
        throw Error(path + ": not an agmap batch report (a job without its number or status)");
      const int n = j["job"].get<int>();
      if (n < 1 || n > manifest_jobs)
        throw Error(path + ": job " + std::to_string(n) + " is not in a manifest of " +
                    std::to_string(manifest_jobs) + " jobs");
      const auto [owner, first_time] = job_file.emplace(n, path);
      if (!first_time)
        throw Error(path + ": job " + std::to_string(n) + " is also in " + owner->second);
      out["jobs"].push_back(j);
    }
  }
  std::sort(out["jobs"].begin(), out["jobs"].end(),
            [](const json& a, const json& b) { return a["job"].get<int>() < b["job"].get<int>(); });
  for (int n = 1; n <= manifest_jobs; ++n)
    if (!job_file.count(n)) merged.missing.push_back(n);
  out["manifest_jobs"] = manifest_jobs;
  out["shard_count"] = shard_count;
  json shards = json::array();
  for (const auto& [index, path] : shard_file)
    shards.push_back({{"index", index}, {"report", path}});
  out["shards"] = shards;
  json missing_shards = json::array();
  for (int i = 0; i < shard_count; ++i)
    if (!shard_file.count(i)) missing_shards.push_back(i);
  out["missing_shards"] = missing_shards;
  out["missing"] = merged.missing;
  count_statuses(out);
  out["all_succeeded"] = merged.all_succeeded =
      merged.missing.empty() && out["failed"].get<int>() == 0;
  return merged;
}

}  // namespace agmap
