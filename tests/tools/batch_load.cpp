// End to end (issue 20): a manifest of 1,000 small jobs runs, its report names every job in
// manifest order with its status and outputs, and peak memory does not grow with the number of
// jobs (the figures are in tools/bench/README.md; tools/bench/batch_load.sh measures them).
#include <sys/resource.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/paths.h"
#include "support/run.h"

using namespace agmap::test;
namespace fs = std::filesystem;

namespace {

// A 6 x 6 grid of 50 triangles as OBJ.
std::string grid_obj() {
  std::string s;
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x)
      s += "v " + std::to_string(x) + " " + std::to_string(y) + " " +
           std::to_string((x * y) % 3 * 0.1) + "\n";
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) {
      const int a = 6 * y + x + 1, b = a + 1, c = a + 7, d = a + 6;
      s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
      s += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
    }
  return s;
}

// Runs a batch of n jobs over one small grid; returns the report and the child's peak RSS in KB.
nlohmann::json run_jobs(const std::string& dir, int n, long* peak_kb) {
  fs::create_directories(dir + "/in");
  fs::create_directories(dir + "/out");
  write_text(dir + "/in/grid.obj", grid_obj());
  nlohmann::json m;
  m["defaults"] = {{"metric", "euclidean"}, {"isocontours", 2}};
  for (int i = 0; i < n; ++i)
    m["jobs"].push_back({{"input", "in/grid.obj"},
                         {"output", "out/grid_" + std::to_string(i) + ".glb"},
                         {"source-vertex", {i % 36}}});
  write_text(dir + "/jobs.json", m.dump());
  rusage before{}, after{};
  getrusage(RUSAGE_CHILDREN, &before);
  const RunResult r = run_agmap(
      {"batch", dir + "/jobs.json", "--jobs", "2", "--quiet", "--report", dir + "/report.json"});
  getrusage(RUSAGE_CHILDREN, &after);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // ru_maxrss of the children is the largest of any child so far: meaningful when this run's is
  // the largest, which the 1,000-job run after the 100-job one is unless memory stayed flat.
  *peak_kb = after.ru_maxrss;
  return nlohmann::json::parse(read_text(dir + "/report.json"));
}

}  // namespace

TEST_CASE("agmap batch: 1,000 small jobs, a report naming every job, memory flat") {
  const std::string root = scratch_dir("batch_load");
  long small_kb = 0, large_kb = 0;
  run_jobs(root + "/100", 100, &small_kb);
  const nlohmann::json report = run_jobs(root + "/1000", 1000, &large_kb);
  REQUIRE(report["jobs"].size() == 1000);
  CHECK(report["baked"] == 1000);
  CHECK(report["failed"] == 0);
  for (int i = 0; i < 1000; ++i) {
    const auto& j = report["jobs"][i];
    INFO("job " << i + 1 << ": " << j.dump());
    CHECK(j["name"] == "job " + std::to_string(i + 1) + " (in/grid.obj)");
    CHECK(j["status"] == "baked");
    CHECK(fs::path(j["output"].get<std::string>()).filename() ==
          "grid_" + std::to_string(i) + ".glb");
    CHECK(fs::exists(j["output"].get<std::string>()));
  }
#if !defined(__SANITIZE_ADDRESS__)
  // Measured: 100 and 1,000 jobs within a few MB of each other (see tools/bench/README.md); a
  // leak of even 100 KB per job would add 90 MB here. (ASan's quarantine grows with every free,
  // so the sanitizer build does not check this.)
  INFO("peak RSS: 100 jobs " << small_kb << " KB, 1000 jobs " << large_kb << " KB");
  CHECK(large_kb < small_kb + 40 * 1024);
#endif
}
