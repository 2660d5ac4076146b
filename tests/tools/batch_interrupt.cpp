// End to end (issue 20): a batch killed with SIGKILL at several moments and run again finishes
// with outputs byte-identical to an uninterrupted run's, and no stray temporary file (glTF,
// texture and preview side files, dumps) is left in the output folder.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "support/paths.h"
#include "support/run.h"

using namespace agmap::test;
namespace fs = std::filesystem;

namespace {

// Five jobs with side files of every kind, outputs relative to the manifest's folder.
std::string write_manifest(const std::string& dir) {
  nlohmann::json m;
  m["defaults"] = {{"isocontours", 4}};
  m["jobs"] = nlohmann::json::array({
      {{"input", shared_data("gltf/Duck/glTF-Binary/Duck.glb")},
       {"output", "out/duck.glb"},
       {"source-vertex", {0}},
       {"texture", "out/duck.png"},
       {"preview", "out/duck_preview.png"},
       {"texture-size", 256}},
      {{"input", shared_data("meshes/woody.obj")},
       {"output", "out/woody.glb"},
       {"source-vertex", {0}},
       {"dump-values", "out/woody.csv"},
       {"curves-json", "out/woody_curves.json"},
       {"paths", 4}},
      {{"input", shared_data("gltf/BoxTextured/glTF-Binary/BoxTextured.glb")},
       {"output", "out/box.glb"},
       {"source-vertex", {0}},
       {"metric", "euclidean"},
       {"embed-texture", true},
       {"texture-size", 128}},
      {{"input", shared_data("meshes/spot/spot.obj")},
       {"output", "out/spot.glb"},
       {"source-vertex", {0, 100}},
       {"texture", "out/spot.exr"},
       {"texture-size", 256}},
      {{"input", shared_data("meshes/fandisk.obj")},
       {"output", "out/fandisk.glb"},
       {"source-vertex", {0}},
       {"metric", "euclidean"}},
  });
  fs::create_directories(dir + "/out");
  const std::string path = dir + "/jobs.json";
  write_text(path, m.dump(2));
  return path;
}

// Every file under `dir` (hidden ones too: temporary files are dot files) with its bytes.
std::map<std::string, std::string> files_under(const std::string& dir) {
  std::map<std::string, std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      out[fs::relative(e.path(), dir).string()] = read_text(e.path().string());
  return out;
}

// Runs the batch of `dir` uninterrupted (into an empty out/), then for each kill point: empties
// out/, starts the batch, kills it with SIGKILL after that fraction of the uninterrupted time,
// reruns it to the end, and checks out/ holds exactly the uninterrupted files, byte for byte.
// Every run is in the same folder: outputs record a fingerprint of their settings.
void check_kills(const std::string& dir, const std::vector<std::string>& extra) {
  const std::string manifest = write_manifest(dir);
  auto batch = [&](std::vector<std::string> args) {
    args.insert(args.end(), {"--jobs", "2", "--quiet"});
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  auto fresh_out = [&] {
    fs::remove_all(dir + "/out");
    fs::create_directories(dir + "/out");
  };
  fresh_out();
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult full = run_agmap(batch({"batch", manifest, "--force"}));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(full.err);
  REQUIRE(full.exit_code == 0);
  const auto expected = files_under(dir + "/out");
  // 5 outputs + duck texture and preview + woody dump and curves + spot texture.
  REQUIRE(expected.size() == 10);
  std::vector<std::string> expected_names;
  for (const auto& [name, bytes] : expected) expected_names.push_back(name);

  // Kill points spread over the uninterrupted run's time, from just after the start to near the
  // end; each rerun must repair whatever the kill left.
  for (const double fraction : {0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95}) {
    fresh_out();
    char delay[32];
    std::snprintf(delay, sizeof delay, "%.3f", fraction * seconds);
    std::vector<std::string> killed_args{"sh", "-c",
                                         "\"$0\" \"$@\" & p=$!; sleep " + std::string(delay) +
                                             "; kill -9 $p 2>/dev/null; wait $p; echo $? >&2",
                                         agmap_binary()};
    const auto args = batch({"batch", manifest, "--force"});
    killed_args.insert(killed_args.end(), args.begin(), args.end());
    const RunResult killed = run(killed_args);
    INFO("killed after " << delay << " s of " << seconds << " s; exit status " << killed.err);
    const RunResult rerun = run_agmap(batch({"batch", manifest}));
    INFO(rerun.err);
    REQUIRE(rerun.exit_code == 0);
    const auto got = files_under(dir + "/out");
    std::vector<std::string> names;
    for (const auto& [name, bytes] : got) names.push_back(name);
    CHECK(names == expected_names);  // nothing missing, no temporary file left
    for (const auto& [name, bytes] : expected) {
      INFO(name);
      CHECK((got.count(name) && got.at(name) == bytes));
    }
  }
}

}  // namespace

TEST_CASE(
    "agmap batch: killed with SIGKILL at any moment, a rerun gives the uninterrupted outputs") {
  check_kills(scratch_dir("batch_interrupt"), {});
}

TEST_CASE(
    "agmap batch --cache: killed at any moment, a rerun gives the uninterrupted outputs, the cache "
    "only whole entries") {
  const std::string dir = scratch_dir("batch_interrupt_cache");
  const std::string cache = dir + "/cache";
  check_kills(dir, {"--cache", cache});
  // What the kills left in the cache is whole entries only: a batch into an empty folder that
  // takes every job from it gives the same bytes as a bake.
  const auto baked = files_under(dir + "/out");
  fs::remove_all(dir + "/out");
  fs::create_directories(dir + "/out");
  const RunResult restored = run_agmap({"batch", dir + "/jobs.json", "--jobs", "2", "--quiet",
                                        "--cache", cache, "--report", dir + "/report.json"});
  INFO(restored.err);
  REQUIRE(restored.exit_code == 0);
  CHECK(read_text(dir + "/report.json").find("\"cached\": 5") != std::string::npos);
  CHECK(files_under(dir + "/out") == baked);
}
