#include "agmap/pipeline/batch.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <map>

#include "agmap/error.h"
#include "agmap/pipeline/fingerprint.h"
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
                                          {{"input", "/abs/b.obj"},
                                           {"output", "b.glb"},
                                           {"sigma", 5},
                                           {"source-vertex", {2, 3}},
                                           {"report", "b.json"}}})}};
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
      {{{"jobs",
         json::array({ok_job, {{"input", "b.glb"}, {"output", "b_out.glb"}, {"sigmaa", 2}}})}},
       {"job 2", "b.glb", "unknown field", "sigmaa"}},
      {{{"jobs", json::array({{{"input", "c.glb"}, {"output", "c_out.glb"}, {"sigma", "big"}}})}},
       {"job 1", "c.glb", "sigma", "number"}},
      {{{"jobs",
         json::array(
             {ok_job, {{"input", "a.glb"}, {"output", "a_out2.glb"}}, {{"output", "d_out.glb"}}})}},
       {"job 3", "missing field 'input'"}},
      {{{"jobs", json::array({{{"input", "e.glb"}}})}}, {"job 1", "missing field 'output'"}},
      {{{"defaults", {{"metric", "round"}}}, {"jobs", json::array({ok_job})}},
       {"defaults", "metric", "not one of"}},
      {{{"job", json::array({ok_job})}}, {"unknown top-level field", "job"}},
      {{{"jobs",
         json::array({{{"input", "f.glb"}, {"output", "f_out.glb"}, {"source-vertex", {-1}}}})}},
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

TEST_CASE(
    "run_batch: shared assets with one broken job, then incremental and deterministic reruns") {
  const std::string dir = scratch_dir("batch_run");
  const json doc = {
      {"defaults", {{"metric", "euclidean"}, {"source-vertex", {0}}}},
      {"jobs",
       json::array({
           {{"input", shared_data("gltf/Box/glTF-Binary/Box.glb")}, {"output", "out/box.glb"}},
           {{"input", shared_data("gltf/Duck/glTF/Duck.gltf")}, {"output", "out/duck.gltf"}},
           {{"input", shared_data("gltf/Fox/glTF-Binary/Fox.glb")}, {"output", "out/fox.glb"}},
           {{"input", shared_data("meshes/woody.obj")},
            {"output", "out/woody.glb"},
            {"metric", "l1"}},
           {{"input", "missing/nothing.glb"}, {"output", "out/broken.glb"}},
           {{"input", shared_data("gltf/BoxTextured/glTF-Embedded/BoxTextured.gltf")},
            {"output", "out/box_textured.glb"},
            {"dump-values", "out/box_textured.txt"}},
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
  for (size_t i = 0; i < second.jobs.size(); ++i)
    CHECK(second.jobs[i].status == (i == 4 ? "failed" : "skipped"));

  // --force rebakes to the same bytes, with one thread and with two.
  std::vector<std::string> before;
  for (size_t i = 0; i < jobs.size(); ++i)
    before.push_back(i == 4 ? "" : read_text(jobs[i].settings.output));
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

TEST_CASE("run_batch: a job whose output lost or cut short one of its files is baked again") {
  // The fingerprint is in the .gltf or .glb alone: a .gltf's .bin, a GLB cut short, or the
  // texture and preview of a second mesh could go while it stays.
  const std::string dir = scratch_dir("batch_incomplete");
  const json doc = {
      {"defaults", {{"metric", "euclidean"}, {"source-vertex", {0}}}},
      {"jobs",
       json::array({
           {{"input", shared_data("gltf/Duck/glTF-Binary/Duck.glb")}, {"output", "out/duck.gltf"}},
           {{"input", shared_data("gltf/Box/glTF-Binary/Box.glb")}, {"output", "out/box.glb"}},
           {{"input", shared_data("gltf/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf")},
            {"output", "out/truck.glb"},
            {"source-per-part", true},
            {"texture", "out/truck.png"},
            {"preview", "out/truck_preview.png"},
            {"texture-size", 256}},
       })}};
  const auto jobs = read_manifest(write_manifest(dir, doc));
  BatchOptions options;
  options.quiet = true;
  options.jobs = 1;
  const auto statuses = [&]() {
    std::vector<std::string> out;
    for (const JobOutcome& j : run_batch(jobs, options).jobs) out.push_back(j.status);
    return out;
  };
  REQUIRE(statuses() == std::vector<std::string>{"baked", "baked", "baked"});
  for (const char* f : {"duck.bin", "truck_1.png", "truck_preview_1.png"})
    REQUIRE(fs::exists(dir + "/out/" + f));
  CHECK(missing_output_file(jobs[0].settings).empty());
  CHECK(missing_output_file(jobs[2].settings).empty());
  CHECK(statuses() == std::vector<std::string>{"skipped", "skipped", "skipped"});

  fs::remove(dir + "/out/duck.bin");
  CHECK(missing_output_file(jobs[0].settings) == dir + "/out/duck.bin");
  CHECK(statuses() == std::vector<std::string>{"baked", "skipped", "skipped"});
  fs::resize_file(dir + "/out/duck.bin", 100);  // shorter than the buffer's byteLength
  CHECK(statuses() == std::vector<std::string>{"baked", "skipped", "skipped"});
  const auto box_size = fs::file_size(dir + "/out/box.glb");
  fs::resize_file(dir + "/out/box.glb", box_size - 8);  // the BIN chunk's end gone
  CHECK(statuses() == std::vector<std::string>{"skipped", "baked", "skipped"});
  CHECK(fs::file_size(dir + "/out/box.glb") == box_size);
  for (const char* f : {"truck_1.png", "truck_preview_1.png"}) {
    INFO(f);
    fs::remove(dir + "/out/" + f);
    CHECK(statuses() == std::vector<std::string>{"skipped", "skipped", "baked"});
    CHECK(fs::exists(dir + "/out/" + std::string(f)));
  }
  CHECK(statuses() == std::vector<std::string>{"skipped", "skipped", "skipped"});
  CHECK(validate_gltf(dir + "/out/duck.gltf").errors == 0);
}

namespace {

std::vector<BatchJob> numbered_jobs(const std::string& dir, int n) {
  json jobs = json::array();
  for (int i = 0; i < n; ++i)
    jobs.push_back({{"input", "in/a" + std::to_string(i) + ".glb"},
                    {"output", "out/a" + std::to_string(i) + ".glb"}});
  return read_manifest(
      write_manifest(dir, {{"defaults", {{"source-vertex", {0}}}}, {"jobs", jobs}}));
}

// Every regular file under dir, by relative path, with its bytes.
std::map<std::string, std::string> tree_bytes(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      out[fs::relative(e.path(), dir).generic_string()] = read_text(e.path().string());
  return out;
}

}  // namespace

TEST_CASE("shard_hash: FNV-1a 64 then fmix64, values computed by an independent implementation") {
  // The partition of every farm depends on these values: changing the hash moves jobs between
  // shards. Computed with a few lines of Python (FNV-1a 64 over the UTF-8 bytes, then
  // MurmurHash3's fmix64).
  CHECK(shard_hash("") == 0xefd01f60ba992926ull);
  CHECK(shard_hash("a") == 0x82a2a958a9bece5bull);
  CHECK(shard_hash("foobar") == 0x2c22194922d1672bull);
  CHECK(shard_hash("out/box.glb") == 0xce4d69f7b3fe3554ull);
}

TEST_CASE("parse_shard: I/N from 0, and bad values") {
  CHECK(parse_shard("0/1").index == 0);
  CHECK(parse_shard("3/4").index == 3);
  CHECK(parse_shard("3/4").count == 4);
  CHECK_THROWS_WITH(parse_shard("4/4"), Catch::Contains("0..3") && Catch::Contains("from 0"));
  for (const char* bad : {"", "1", "1/0", "-1/4", "a/4", "1/4/2", "1/ 4", "/4", "1/"})
    CHECK_THROWS_WITH(parse_shard(bad), Catch::Contains("--shard") && Catch::Contains("I/N"));
}

TEST_CASE("shard_from_environment: Slurm arrays, Kubernetes Indexed Jobs, and what is missing") {
  using Env = std::map<std::string, std::string>;
  // --array=0-3
  Shard s = shard_from_environment({{"SLURM_ARRAY_TASK_ID", "2"},
                                    {"SLURM_ARRAY_TASK_COUNT", "4"},
                                    {"SLURM_ARRAY_TASK_MIN", "0"}},
                                   0);
  CHECK((s.index == 2 && s.count == 4));
  // --array=1-4 (numbered from 1)
  s = shard_from_environment({{"SLURM_ARRAY_TASK_ID", "1"},
                              {"SLURM_ARRAY_TASK_COUNT", "4"},
                              {"SLURM_ARRAY_TASK_MIN", "1"}},
                             0);
  CHECK((s.index == 0 && s.count == 4));
  // --array=10-40:10
  s = shard_from_environment({{"SLURM_ARRAY_TASK_ID", "30"},
                              {"SLURM_ARRAY_TASK_COUNT", "4"},
                              {"SLURM_ARRAY_TASK_MIN", "10"},
                              {"SLURM_ARRAY_TASK_STEP", "10"}},
                             0);
  CHECK((s.index == 2 && s.count == 4));
  // --array=1,3,7: not contiguous
  CHECK_THROWS_WITH(shard_from_environment({{"SLURM_ARRAY_TASK_ID", "7"},
                                            {"SLURM_ARRAY_TASK_COUNT", "3"},
                                            {"SLURM_ARRAY_TASK_MIN", "1"}},
                                           0),
                    Catch::Contains("task 7") && Catch::Contains("--array=0-2"));
  CHECK_THROWS_WITH(shard_from_environment({{"SLURM_ARRAY_TASK_ID", "1"}}, 0),
                    Catch::Contains("SLURM_ARRAY_TASK_COUNT"));
  CHECK_THROWS_WITH(shard_from_environment({{"SLURM_ARRAY_TASK_ID", "1"},
                                            {"SLURM_ARRAY_TASK_COUNT", "4"},
                                            {"SLURM_ARRAY_TASK_MIN", "0"}},
                                           3),
                    Catch::Contains("--shard-count 3") && Catch::Contains("4 tasks"));
  // Kubernetes: the index, the count from the flag or the variable (the flag wins).
  s = shard_from_environment({{"JOB_COMPLETION_INDEX", "5"}, {"AGMAP_SHARD_COUNT", "8"}}, 0);
  CHECK((s.index == 5 && s.count == 8));
  s = shard_from_environment({{"JOB_COMPLETION_INDEX", "5"}, {"AGMAP_SHARD_COUNT", "8"}}, 6);
  CHECK((s.index == 5 && s.count == 6));
  CHECK_THROWS_WITH(shard_from_environment({{"JOB_COMPLETION_INDEX", "0"}}, 0),
                    Catch::Contains("--shard-count") && Catch::Contains("AGMAP_SHARD_COUNT"));
  CHECK_THROWS_WITH(
      shard_from_environment({{"JOB_COMPLETION_INDEX", "8"}, {"AGMAP_SHARD_COUNT", "8"}}, 0),
      Catch::Contains("not below the shard count 8"));
  CHECK_THROWS_WITH(
      shard_from_environment({{"JOB_COMPLETION_INDEX", "x"}, {"AGMAP_SHARD_COUNT", "8"}}, 0),
      Catch::Contains("JOB_COMPLETION_INDEX=x") && Catch::Contains("whole number"));
  // Neither.
  CHECK_THROWS_WITH(
      shard_from_environment(Env{{"AGMAP_SHARD_COUNT", "4"}}, 0),
      Catch::Contains("SLURM_ARRAY_TASK_ID") && Catch::Contains("JOB_COMPLETION_INDEX"));
}

TEST_CASE("jobs_of_shard: every job in exactly one shard, none moved by appended jobs") {
  const std::string dir = scratch_dir("batch_shards");
  const auto jobs = numbered_jobs(dir, 200);
  const auto longer = numbered_jobs(dir, 260);  // the same manifest with 60 jobs appended
  for (int n : {1, 2, 3, 4, 7}) {
    INFO(n << " shards");
    std::vector<int> owner(jobs.size(), -1);
    for (int i = 0; i < n; ++i) {
      const auto part = jobs_of_shard(jobs, {i, n});
      // Measured: 200 jobs in 3 shards 54, 81, 65; in 4 shards 59, 37, 58, 46 (binomial sd 6.7 and
      // 6.1). The bound is 4 sd of 200/N either side: a hash that ignores most of the key fails it.
      CHECK(static_cast<double>(part.size()) > 200.0 / n - 4 * std::sqrt(200.0 / n));
      CHECK(static_cast<double>(part.size()) < 200.0 / n + 4 * std::sqrt(200.0 / n) + 1);
      for (size_t k = 1; k < part.size(); ++k)
        CHECK(part[k - 1].number < part[k].number);  // manifest order
      for (const BatchJob& j : part) {
        CHECK(owner[static_cast<size_t>(j.number - 1)] == -1);
        owner[static_cast<size_t>(j.number - 1)] = i;
      }
      for (const BatchJob& j : jobs_of_shard(longer, {i, n}))
        if (j.number <= 200) CHECK(owner[static_cast<size_t>(j.number - 1)] == i);
    }
    CHECK(std::count(owner.begin(), owner.end(), -1) == 0);
  }
  // The key is the output as the manifest writes it, not the absolute path: a farm node that
  // mounts the manifest elsewhere makes the same shards.
  CHECK(jobs[0].shard_key == "out/a0.glb");
  CHECK(shard_of(jobs[0], 4) == static_cast<int>(shard_hash("out/a0.glb") % 4));
}

TEST_CASE("read_manifest: two jobs with one output") {
  const std::string dir = scratch_dir("batch_same_output");
  const json doc = {{"jobs", json::array({{{"input", "a.glb"}, {"output", "out/a.glb"}},
                                          {{"input", "b.glb"}, {"output", "out/./a.glb"}}})}};
  CHECK_THROWS_WITH(read_manifest(write_manifest(dir, doc)),
                    Catch::Contains("job 2") && Catch::Contains("also the output of job 1"));
}

TEST_CASE(
    "bake_fingerprint: the same wherever the job's folder is, different when what it makes "
    "differs") {
  const std::string dir = scratch_dir("batch_fingerprint");
  const std::string box = shared_data("gltf/Box/glTF-Binary/Box.glb");
  auto job = [&](const std::string& folder, const json& extra) {
    json j = {{"input", box},
              {"output", folder + "/box.glb"},
              {"source-vertex", {0}},
              {"texture", folder + "/tex/box.png"},
              {"report", folder + "/r.json"}};
    j.update(extra);
    return read_manifest(write_manifest(dir, {{"jobs", json::array({j})}}))[0].settings;
  };
  const std::string a = bake_fingerprint(job("x", json::object()));
  CHECK(a.size() == 32);
  CHECK(bake_fingerprint(job("/elsewhere/y", json::object())) == a);
  CHECK(bake_fingerprint(job("x", {{"report", "z/other.json"}})) ==
        a);  // the report changes no output
  CHECK(bake_fingerprint(job("x", {{"sigma", 3}})) != a);
  CHECK(bake_fingerprint(job("x", {{"texture", "x/box.png"}})) !=
        a);  // the texture beside the output
  CHECK(bake_fingerprint(job("x", {{"output", "x/box2.glb"}})) != a);  // its name is in the .glb
  // The input's bytes and name (outputs record it), not its folder.
  fs::create_directories(dir + "/elsewhere");
  const std::string copy = dir + "/elsewhere/Box.glb";
  fs::copy_file(box, copy);
  CHECK(bake_fingerprint(job("x", {{"input", copy}})) == a);
  fs::copy_file(box, dir + "/elsewhere/Box2.glb");
  CHECK(bake_fingerprint(job("x", {{"input", dir + "/elsewhere/Box2.glb"}})) != a);
  std::string bytes = read_text(box);
  bytes[bytes.size() - 1] ^= 1;
  write_text(copy, bytes);
  CHECK(bake_fingerprint(job("x", {{"input", copy}})) != a);
}

TEST_CASE("run_batch --cache: a second batch into another folder copies every job, byte for byte") {
  const std::string dir = scratch_dir("batch_cache");
  const std::string cache = dir + "/cache";
  // A .glb with a texture and its preview, a .gltf (its .bin beside it) with curves and values,
  // an OBJ with a report.
  auto manifest = [&](const std::string& out) {
    fs::create_directories(dir + "/" + out + "/tex");
    const json doc = {
        {"defaults", {{"metric", "euclidean"}, {"source-vertex", {0}}}},
        {"jobs", json::array({
                     {{"input", shared_data("gltf/BoxTextured/glTF/BoxTextured.gltf")},
                      {"output", out + "/box.glb"},
                      {"texture", out + "/tex/box.png"},
                      {"preview", out + "/tex/box_preview.png"},
                      {"texture-size", 256}},
                     {{"input", shared_data("gltf/Duck/glTF/Duck.gltf")},
                      {"output", out + "/duck.gltf"},
                      {"isocontours", 4},
                      {"curves-json", out + "/duck_curves.json"},
                      {"dump-values", out + "/duck.txt"}},
                     {{"input", shared_data("meshes/woody.obj")},
                      {"output", out + "/woody.glb"},
                      {"report", out + "/woody_report.json"}},
                 })}};
    write_text(dir + "/" + out + ".json", doc.dump());
    return read_manifest(dir + "/" + out + ".json");
  };
  BatchOptions options;
  options.jobs = 2;
  options.quiet = true;
  options.cache = cache;
  const BatchOutcome first = run_batch(manifest("a"), options);
  for (const JobOutcome& j : first.jobs) {
    INFO(j.name << ": " << j.error << j.cache_warning);
    CHECK(j.status == "baked");
    CHECK(j.cache_warning.empty());
  }
  const auto second_jobs = manifest("b");
  const BatchOutcome second = run_batch(second_jobs, options);
  for (const JobOutcome& j : second.jobs) {
    INFO(j.name << ": " << j.error);
    CHECK(j.status == "cached");
    CHECK(j.report.contains("cache"));
  }
  CHECK(second.report()["cached"] == 3);
  CHECK(second.report()["baked"] == 0);
  auto a = tree_bytes(dir + "/a"), b = tree_bytes(dir + "/b");
  // The report is this job's (its paths, the cache it came from), not a copy of the first.
  const json report_b = json::parse(b.at("woody_report.json"));
  CHECK(report_b["settings"]["output"] ==
        (fs::path(dir) / "b/woody.glb").lexically_normal().string());
  CHECK(report_b["cache"]["fingerprint"] == second.jobs[2].fingerprint);
  a.erase("woody_report.json");
  b.erase("woody_report.json");
  std::vector<std::string> names;
  for (const auto& [name, bytes] : a) names.push_back(name);
  CHECK(names == std::vector<std::string>{"box.glb", "duck.bin", "duck.gltf", "duck.txt",
                                          "duck_curves.json", "tex/box.png", "tex/box_preview.png",
                                          "woody.glb"});
  CHECK(a == b);
  // The copies carry their fingerprint: a rerun finds them up to date.
  for (const JobOutcome& j : run_batch(second_jobs, options).jobs) CHECK(j.status == "skipped");
  // No staging folders left, one entry per job.
  CHECK(fs::is_empty(cache + "/.staging"));
  int entries = 0;
  for (const auto& e : fs::recursive_directory_iterator(cache))
    if (e.path().filename() == "entry.json") ++entries;
  CHECK(entries == 3);

  // A damaged entry (a stored file cut short) is no entry: the job bakes again and replaces it.
  const std::string fp = first.jobs[0].fingerprint;
  const fs::path entry = fs::path(cache) / fp.substr(0, 2) / fp;
  const std::string stored = read_text((entry / "0").string());
  write_text((entry / "0").string(), stored.substr(0, stored.size() / 2));
  fs::remove_all(dir + "/b");
  const BatchOutcome third = run_batch(manifest("b"), options);
  CHECK(third.jobs[0].status == "baked");
  CHECK(third.jobs[1].status == "cached");
  CHECK(read_text((entry / "0").string()) == stored);
  CHECK(tree_bytes(dir + "/b").at("box.glb") == a.at("box.glb"));
  // --force bakes, whatever the cache holds.
  BatchOptions forced = options;
  forced.force = true;
  for (const JobOutcome& j : run_batch(second_jobs, forced).jobs) CHECK(j.status == "baked");
}

TEST_CASE(
    "run_batch --cache: a cache that cannot be written leaves the jobs baked, with a warning") {
  const std::string dir = scratch_dir("batch_cache_unwritable");
  write_text(dir + "/cache", "a file, not a folder");
  const json doc = {{"jobs", json::array({{{"input", shared_data("gltf/Box/glTF-Binary/Box.glb")},
                                           {"output", "box.glb"},
                                           {"source-vertex", {0}},
                                           {"metric", "euclidean"}}})}};
  BatchOptions options;
  options.quiet = true;
  options.cache = dir + "/cache";
  const BatchOutcome out = run_batch(read_manifest(write_manifest(dir, doc)), options);
  CHECK(out.jobs[0].status == "baked");
  CHECK_THAT(out.jobs[0].cache_warning, Catch::Contains("cache"));
  CHECK(out.all_succeeded());
  CHECK(out.report()["jobs"][0].contains("cache_warning"));
}

TEST_CASE(
    "merge_batch_reports: shards in manifest order, missing shards, failures, mixed manifests") {
  const std::string dir = scratch_dir("batch_merge");
  auto shard_report = [&](const std::string& name, int index, int count,
                          std::vector<std::pair<int, std::string>> jobs,
                          const std::string& hash = "h1") {
    BatchOutcome o;
    o.manifest = "jobs.json";
    o.manifest_hash = hash;
    o.manifest_jobs = 5;
    o.shard = {index, count};
    for (const auto& [n, status] : jobs) {
      JobOutcome j;
      j.number = n;
      j.name = "job " + std::to_string(n);
      j.status = status;
      if (status == "failed") j.error = j.name + ": broken";
      o.jobs.push_back(j);
    }
    write_text(dir + "/" + name, o.report().dump());
    return dir + "/" + name;
  };
  const std::string s0 = shard_report("s0.json", 0, 3, {{2, "baked"}, {5, "cached"}});
  const std::string s1 = shard_report("s1.json", 1, 3, {{1, "skipped"}, {4, "baked"}});
  const std::string s2 = shard_report("s2.json", 2, 3, {{3, "baked"}});
  MergedReport m = merge_batch_reports({s2, s0, s1});
  CHECK(m.all_succeeded);
  CHECK(m.missing.empty());
  std::vector<int> order;
  for (const json& j : m.report["jobs"]) order.push_back(j["job"]);
  CHECK(order == std::vector<int>{1, 2, 3, 4, 5});
  CHECK(m.report["baked"] == 3);
  CHECK(m.report["cached"] == 1);
  CHECK(m.report["skipped"] == 1);

  m = merge_batch_reports({s0, s2});
  CHECK_FALSE(m.all_succeeded);
  CHECK(m.missing == std::vector<int>{1, 4});
  CHECK(m.report["missing_shards"] == json::array({1}));

  const std::string f1 = shard_report("f1.json", 1, 3, {{1, "skipped"}, {4, "failed"}});
  m = merge_batch_reports({s0, f1, s2});
  CHECK_FALSE(m.all_succeeded);
  CHECK(m.report["failed"] == 1);

  CHECK_THROWS_WITH(merge_batch_reports({s0, s1, f1}),
                    Catch::Contains("f1.json") && Catch::Contains("also in"));
  const std::string other = shard_report("other.json", 1, 3, {{1, "baked"}}, "h2");
  CHECK_THROWS_WITH(merge_batch_reports({s0, other}),
                    Catch::Contains("other.json") && Catch::Contains("another manifest"));
  const std::string four = shard_report("four.json", 1, 4, {{1, "baked"}});
  CHECK_THROWS_WITH(merge_batch_reports({s0, four}),
                    Catch::Contains("four.json") && Catch::Contains("3 shards"));
  write_text(dir + "/bad.json", "{");
  CHECK_THROWS_WITH(merge_batch_reports({dir + "/bad.json"}),
                    Catch::Contains("bad.json: not valid JSON"));
  write_text(dir + "/plain.json", "{\"jobs\": []}");
  CHECK_THROWS_WITH(merge_batch_reports({dir + "/plain.json"}),
                    Catch::Contains("not an agmap batch report"));
  CHECK_THROWS_WITH(merge_batch_reports({dir + "/none.json"}),
                    Catch::Contains("none.json: no such report"));
  // Reports of the right shape with wrong types are refused by name, not with an internal error.
  for (const char* text :
       {R"({"manifest_jobs": 1, "jobs": [], "shard": 3})",
        R"({"manifest_jobs": 1, "jobs": [], "shard": {"index": 2, "count": 2}})",
        R"({"manifest_jobs": 1, "jobs": [], "manifest_hash": 5})",
        R"({"manifest_jobs": 1, "jobs": [{"job": 1, "status": 7}]})",
        R"({"manifest_jobs": 1, "jobs": [{"job": 1, "status": "failed", "error": []}]})"}) {
    write_text(dir + "/odd.json", text);
    INFO(text);
    CHECK_THROWS_WITH(merge_batch_reports({dir + "/odd.json"}),
                      Catch::Contains("odd.json: not an agmap batch report"));
  }
}
