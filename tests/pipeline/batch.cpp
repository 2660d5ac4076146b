#include "agmap/pipeline/batch.h"

#include <catch2/catch.hpp>

#include <filesystem>

#include "agmap/error.h"
#include "support/paths.h"
#include "support/run.h"
#include "support/validator.h"

using namespace agmap;
using namespace agmap::test;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string write_manifest(const std::string& dir, const json& doc) {
  const std::string path = dir + "/jobs.json";
  write_text(path, doc.dump(2));
  return path;
}

}  // namespace

TEST_CASE("read_manifest: defaults, overrides and paths relative to the manifest") {
  const std::string dir = scratch_dir("batch_read");
  const json doc = {{"defaults", {{"metric", "euclidean"}, {"source-vertex", {0}}, {"sigma", 3}}},
                    {"jobs", json::array({{{"input", "a.glb"}, {"output", "out/a.glb"}},
                                          {{"input", "/abs/b.obj"}, {"output", "b.glb"}, {"sigma", 5},
                                           {"source-vertex", {2, 3}}, {"report", "b.json"}}})}};
  const auto jobs = read_manifest(write_manifest(dir, doc));
  REQUIRE(jobs.size() == 2);
  CHECK(jobs[0].settings.input == (fs::path(dir) / "a.glb").lexically_normal().string());
  CHECK(jobs[0].settings.output == (fs::path(dir) / "out/a.glb").lexically_normal().string());
  CHECK(jobs[0].settings.sigma == 3);
  CHECK(jobs[0].settings.metric == Metric::euclidean);
  CHECK(jobs[0].settings.source_vertex == std::vector<long long>{0});
  CHECK(jobs[1].settings.input == "/abs/b.obj");
  CHECK(jobs[1].settings.sigma == 5);
  CHECK(jobs[1].settings.source_vertex == std::vector<long long>{2, 3});  // replaces, not appends
  CHECK(jobs[1].settings.report == (fs::path(dir) / "b.json").lexically_normal().string());
}

TEST_CASE("read_manifest: errors name the job and the field") {
  const std::string dir = scratch_dir("batch_errors");
  struct Case {
    json doc;
    std::vector<std::string> words;
  };
  const json ok_job = {{"input", "a.glb"}, {"output", "a_out.glb"}};
  const std::vector<Case> cases = {
      {{{"jobs", json::array({ok_job, {{"input", "b.glb"}, {"output", "b_out.glb"}, {"sigmaa", 2}}})}},
       {"job 2", "b.glb", "unknown field", "sigmaa"}},
      {{{"jobs", json::array({{{"input", "c.glb"}, {"output", "c_out.glb"}, {"sigma", "big"}}})}},
       {"job 1", "c.glb", "sigma", "number"}},
      {{{"jobs", json::array({ok_job, ok_job, {{"output", "d_out.glb"}}})}}, {"job 3", "missing field 'input'"}},
      {{{"jobs", json::array({{{"input", "e.glb"}}})}}, {"job 1", "missing field 'output'"}},
      {{{"defaults", {{"metric", "round"}}}, {"jobs", json::array({ok_job})}}, {"defaults", "metric", "not one of"}},
      {{{"job", json::array({ok_job})}}, {"unknown top-level field", "job"}},
      {{{"jobs", json::array({{{"input", "f.glb"}, {"output", "f_out.glb"}, {"source-vertex", {-1}}}})}},
       {"job 1", "source-vertex", "range"}},
  };
  for (const Case& c : cases) {
    const std::string path = write_manifest(dir, c.doc);
    INFO(c.doc.dump());
    try {
      read_manifest(path);
      FAIL("no error");
    } catch (const Error& e) {
      const std::string msg = e.what();
      CHECK(msg.find("jobs.json") != std::string::npos);
      for (const auto& w : c.words) CHECK_THAT(msg, Catch::Contains(w));
      CHECK(msg.find('\n') == std::string::npos);
    }
  }
  write_text(dir + "/bad.json", "{\"jobs\": [");
  CHECK_THROWS_WITH(read_manifest(dir + "/bad.json"), Catch::Contains("not valid JSON"));
  CHECK_THROWS_WITH(read_manifest(dir + "/none.json"), Catch::Contains("no such manifest"));
}

TEST_CASE("run_batch: shared assets with one broken job, then incremental and deterministic reruns") {
  const std::string dir = scratch_dir("batch_run");
  const json doc = {
      {"defaults", {{"metric", "euclidean"}, {"source-vertex", {0}}}},
      {"jobs", json::array({
                   {{"input", shared_data("gltf/Box/glTF-Binary/Box.glb")}, {"output", "out/box.glb"}},
                   {{"input", shared_data("gltf/Duck/glTF/Duck.gltf")}, {"output", "out/duck.gltf"}},
                   {{"input", shared_data("gltf/Fox/glTF-Binary/Fox.glb")}, {"output", "out/fox.glb"}},
                   {{"input", shared_data("meshes/woody.obj")}, {"output", "out/woody.glb"}, {"metric", "l1"}},
                   {{"input", "missing/nothing.glb"}, {"output", "out/broken.glb"}},
                   {{"input", shared_data("gltf/BoxTextured/glTF-Embedded/BoxTextured.gltf")},
                    {"output", "out/box_textured.glb"}, {"dump-values", "out/box_textured.txt"}},
               })}};
  fs::create_directories(dir + "/out");
  const auto jobs = read_manifest(write_manifest(dir, doc));
  BatchOptions options;
  options.jobs = 2;
  options.quiet = true;
  const BatchOutcome first = run_batch(jobs, options);
  REQUIRE(first.jobs.size() == 6);
  CHECK_FALSE(first.all_succeeded());
  for (size_t i = 0; i < first.jobs.size(); ++i) {
    INFO(first.jobs[i].name << ": " << first.jobs[i].error);
    if (i == 4) {
      CHECK(first.jobs[i].status == "failed");
      CHECK_THAT(first.jobs[i].error, Catch::Contains("job 5") && Catch::Contains("nothing.glb"));
      CHECK(!fs::exists(dir + "/out/broken.glb"));
    } else {
      CHECK(first.jobs[i].status == "baked");
      CHECK(fs::exists(first.jobs[i].output));
      const ValidatorReport v = validate_gltf(first.jobs[i].output);
      CHECK(v.errors == 0);
    }
  }
  const json report = first.report();
  CHECK(report["failed"] == 1);
  CHECK(report["baked"] == 5);
  CHECK(report["jobs"][4]["error"].get<std::string>().find("nothing.glb") != std::string::npos);

  // Again: every good job is up to date.
  const BatchOutcome second = run_batch(jobs, options);
  for (size_t i = 0; i < second.jobs.size(); ++i) CHECK(second.jobs[i].status == (i == 4 ? "failed" : "skipped"));

  // --force rebakes to the same bytes, with one thread and with two.
  std::vector<std::string> before;
  for (size_t i = 0; i < jobs.size(); ++i) before.push_back(i == 4 ? "" : read_text(jobs[i].settings.output));
  for (int threads : {1, 2}) {
    BatchOptions forced = options;
    forced.force = true;
    forced.jobs = threads;
    const BatchOutcome again = run_batch(jobs, forced);
    for (size_t i = 0; i < jobs.size(); ++i) {
      if (i == 4) continue;
      INFO(jobs[i].name << " with " << threads << " threads");
      CHECK(again.jobs[i].status == "baked");
      CHECK(read_text(jobs[i].settings.output) == before[i]);
    }
  }
}
