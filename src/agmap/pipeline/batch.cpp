#include "agmap/pipeline/batch.h"

#include <tbb/global_control.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <mutex>
#include <thread>

#include "agmap/error.h"
#include "agmap/pipeline/bake.h"
#include "agmap/pipeline/fingerprint.h"
#include "agmap/pipeline/options.h"

namespace agmap {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Applies one object of fields (the defaults or a job) to settings.
void apply_fields(BakeSettings& s, const json& fields, const std::string& base, const std::string& where) {
  for (auto it = fields.begin(); it != fields.end(); ++it) {
    const std::string& key = it.key();
    if (key == "input" || key == "output") {
      if (!it->is_string() || it->get<std::string>().empty())
        throw Error(where + ": " + key + ": must be a path, got " + it->dump());
      fs::path p(it->get<std::string>());
      if (p.is_relative()) p = fs::path(base) / p;
      (key == "input" ? s.input : s.output) = p.lexically_normal().string();
      continue;
    }
    const OptionSpec* spec = find_bake_option(key);
    if (spec == nullptr) throw Error(where + ": unknown field '" + key + "'");
    try {
      apply_option(s, *spec, *it, base);
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
  }
}

// Live progress of every running job, drawn on one terminal or printed as lines.
class BatchProgress {
 public:
  BatchProgress(size_t total, const BatchOptions& o) : total_(total), options_(o), start_(Clock::now()) {
    running_.resize(total);
  }
  void job_stage(size_t i, const std::string& name, const std::string& stage, double f) {
    if (options_.quiet) return;
    std::lock_guard<std::mutex> lock(mutex_);
    running_[i] = {name, stage, f, true};
    draw();
  }
  void job_done(size_t i, const std::string& name, const std::string& status, const std::string& error) {
    std::lock_guard<std::mutex> lock(mutex_);
    running_[i].active = false;
    ++done_;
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
    if (f > 0.02 && f < 1) std::snprintf(eta, sizeof eta, ", about %.0f s left", elapsed * (1 - f) / f);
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

bool side_outputs_exist(const BakeSettings& s) {
  for (const std::string* p : {&s.dump_values, &s.report})
    if (!p->empty() && !fs::exists(*p)) return false;
  return true;
}

}  // namespace

std::vector<BatchJob> read_manifest(const std::string& manifest_path) {
  std::error_code ec;
  if (!fs::is_regular_file(manifest_path, ec)) throw Error(manifest_path + ": no such manifest file");
  std::ifstream in(manifest_path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded()) throw Error(manifest_path + ": not valid JSON");
  if (!doc.is_object()) throw Error(manifest_path + ": the manifest must be a JSON object with \"jobs\"");
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (it.key() != "defaults" && it.key() != "jobs")
      throw Error(manifest_path + ": unknown top-level field '" + it.key() + "' (expected defaults and jobs)");
  if (!doc.contains("jobs") || !doc["jobs"].is_array())
    throw Error(manifest_path + ": \"jobs\" must be an array of job objects");
  const std::string base = fs::absolute(manifest_path).parent_path().string();
  BakeSettings defaults;
  if (doc.contains("defaults")) {
    if (!doc["defaults"].is_object()) throw Error(manifest_path + ": \"defaults\" must be an object");
    if (doc["defaults"].contains("input") || doc["defaults"].contains("output"))
      throw Error(manifest_path + ": defaults: input and output belong to each job");
    apply_fields(defaults, doc["defaults"], base, manifest_path + ": defaults");
  }
  std::vector<BatchJob> jobs;
  for (size_t i = 0; i < doc["jobs"].size(); ++i) {
    const json& j = doc["jobs"][i];
    std::string where = manifest_path + ": job " + std::to_string(i + 1);
    if (!j.is_object()) throw Error(where + ": must be an object");
    if (j.contains("input") && j["input"].is_string()) where += " (" + j["input"].get<std::string>() + ")";
    for (const char* required : {"input", "output"})
      if (!j.contains(required)) throw Error(where + ": missing field '" + std::string(required) + "'");
    BatchJob job;
    job.settings = defaults;
    // Lists in a job replace those of the defaults rather than adding to them.
    for (const char* list : {"source-vertex", "source-point"})
      if (j.contains(list)) {
        if (std::string(list) == "source-vertex") job.settings.source_vertex.clear();
        else job.settings.source_point.clear();
      }
    apply_fields(job.settings, j, base, where);
    job.name = "job " + std::to_string(i + 1) + " (" + j["input"].get<std::string>() + ")";
    jobs.push_back(std::move(job));
  }
  return jobs;
}

bool BatchOutcome::all_succeeded() const {
  for (const auto& j : jobs)
    if (j.status == "failed") return false;
  return true;
}

json BatchOutcome::report() const {
  json out;
  int baked = 0, skipped = 0, failed = 0;
  out["jobs"] = json::array();
  for (const auto& j : jobs) {
    json r;
    r["name"] = j.name;
    r["input"] = j.input;
    r["output"] = j.output;
    r["status"] = j.status;
    if (!j.error.empty()) r["error"] = j.error;
    r["seconds"] = j.seconds;
    if (!j.report.is_null()) r["bake"] = j.report;
    r["outputs"] = j.outputs;
    out["jobs"].push_back(r);
    (j.status == "baked" ? baked : j.status == "skipped" ? skipped : failed)++;
  }
  out["baked"] = baked;
  out["skipped"] = skipped;
  out["failed"] = failed;
  return out;
}

BatchOutcome run_batch(const std::vector<BatchJob>& jobs, const BatchOptions& options) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers = std::max(1, std::min<int>(options.jobs > 0 ? options.jobs : cores, static_cast<int>(jobs.size())));
  // The threads of each job's own parallel loops come out of the same budget.
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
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
      out.input = job.settings.input;
      out.output = job.settings.output;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const std::string fp = bake_fingerprint(job.settings);
        if (!options.force && stored_fingerprint(job.settings.output) == fp && side_outputs_exist(job.settings)) {
          out.status = "skipped";
        } else {
          BakeResult r = bake(job.settings, [&](const std::string& stage, double f) {
            progress.job_stage(i, job.name, stage, f);
          });
          out.status = "baked";
          out.report = std::move(r.report);
          out.outputs = std::move(r.written);
        }
      } catch (const std::exception& e) {
        out.status = "failed";
        out.error = job.name + ": " + e.what();
      }
      out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      progress.job_done(i, job.name, out.status, out.error);
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  progress.finish();
  return outcome;
}

}  // namespace agmap
