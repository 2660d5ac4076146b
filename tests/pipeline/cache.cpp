#include "agmap/pipeline/cache.h"

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <thread>

#include "agmap/error.h"
#include "support/paths.h"
#include "support/run.h"

using namespace agmap;
using namespace agmap::test;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string fp = "0123456789abcdef0123456789abcdef";

// A finished "bake" of three files: an output, a texture in a subfolder, a values file; and its
// report.
BakeSettings fake_bake(const std::string& dir, const std::string& tag) {
  fs::create_directories(dir + "/tex");
  BakeSettings s;
  s.output = dir + "/a.glb";
  s.texture = dir + "/tex/a.png";
  s.dump_values = dir + "/a.txt";
  s.report = dir + "/a.json";
  write_text(s.output, "glb " + tag);
  write_text(s.texture, std::string(100000, 'p') + tag);
  write_text(s.dump_values, "1\n2\n" + tag);
  write_text(s.report, "{}");
  return s;
}

std::vector<std::string> written(const BakeSettings& s) {
  return {s.texture, s.dump_values, s.output, s.report};
}

size_t count_entries(const std::string& cache) {
  size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(cache))
    if (e.path().filename() == "entry.json") ++n;
  return n;
}

}  // namespace

TEST_CASE(
    "add_to_cache, restore_from_cache: the files by their place beside the output, the report "
    "kept") {
  const std::string dir = scratch_dir("cache_roundtrip");
  const std::string cache = dir + "/cache";
  const BakeSettings a = fake_bake(dir + "/a", "x");
  CHECK_FALSE(restore_from_cache(cache, fp, a));  // no cache folder yet: no entry
  add_to_cache(cache, fp, a, written(a), {{"seconds", {{"total", 1.5}}}});
  CHECK(count_entries(cache) == 1);

  BakeSettings b = a;
  b.output = dir + "/b/deep/a.glb";  // folders that do not exist yet
  b.texture = dir + "/b/deep/tex/a.png";
  b.dump_values = dir + "/b/deep/a.txt";
  b.report = dir + "/b/elsewhere.json";
  const auto r = restore_from_cache(cache, fp, b);
  REQUIRE(r);
  CHECK(r->written.size() == 4);  // texture, values, output, report
  CHECK(r->written[2] == b.output);
  CHECK(read_text(b.output) == "glb x");
  CHECK(read_text(b.texture) == read_text(a.texture));
  CHECK(read_text(b.dump_values) == "1\n2\nx");
  const json report = json::parse(read_text(b.report));
  CHECK(report["seconds"]["total"] == 1.5);
  CHECK(report["cache"]["fingerprint"] == fp);
  CHECK(report["settings"]["output"] == b.output);
  for (const auto& e : fs::recursive_directory_iterator(dir + "/b"))
    CHECK(e.path().string().find(".agmap-tmp") == std::string::npos);
}

TEST_CASE(
    "add_to_cache: eight adders of one fingerprint at once leave one whole entry and no staging") {
  const std::string dir = scratch_dir("cache_concurrent");
  const std::string cache = dir + "/cache";
  std::vector<BakeSettings> bakes;
  for (int i = 0; i < 8; ++i) bakes.push_back(fake_bake(dir + "/" + std::to_string(i), "same"));
  std::vector<std::thread> threads;
  for (int round = 0; round < 5; ++round) {
    fs::remove_all(cache);
    for (const BakeSettings& s : bakes)
      threads.emplace_back([&, s] { add_to_cache(cache, fp, s, written(s), json::object()); });
    for (auto& t : threads) t.join();
    threads.clear();
    CHECK(count_entries(cache) == 1);
    CHECK(fs::is_empty(cache + "/.staging"));
    BakeSettings target = bakes[0];
    target.output = dir + "/restored/a.glb";
    target.texture = dir + "/restored/tex/a.png";
    target.dump_values = dir + "/restored/a.txt";
    target.report.clear();
    REQUIRE(restore_from_cache(cache, fp, target));
    CHECK(read_text(target.texture) == read_text(bakes[0].texture));
  }
}

TEST_CASE("add_to_cache: staging folders of adders that died are removed, live ones kept") {
  const std::string dir = scratch_dir("cache_abandoned");
  const std::string cache = dir + "/cache";
  const BakeSettings a = fake_bake(dir + "/a", "x");
  char host[64] = {};
  ::gethostname(host, sizeof host - 1);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // a process id that no process has now
  const fs::path staging = fs::path(cache) / ".staging";
  const fs::path dead = staging / (fp + "-add-" + host + "-" + std::to_string(child) + "-0-7");
  const fs::path alive =
      staging / (fp + "-add-" + host + "-" + std::to_string(::getpid()) + "-0-7");
  const fs::path other_host =
      staging / (fp + "-add-some-other-host-" + std::to_string(child) + "-0-7");
  for (const fs::path& p : {dead, alive, other_host}) {
    fs::create_directories(p);
    write_text((p / "0").string(), "half");
  }
  add_to_cache(cache, "fedcba9876543210fedcba9876543210", a, written(a), json::object());
  CHECK_FALSE(fs::exists(dead));
  CHECK(fs::exists(alive));
  CHECK(fs::exists(other_host));  // another machine's: only after a day
  fs::last_write_time(other_host, fs::file_time_type::clock::now() - std::chrono::hours(25));
  add_to_cache(cache, fp, a, written(a), json::object());
  CHECK_FALSE(fs::exists(other_host));
  CHECK(fs::exists(alive));
}

TEST_CASE("restore_from_cache: an output that cannot be written leaves none of the job's files") {
  const std::string dir = scratch_dir("cache_restore_fails");
  const std::string cache = dir + "/cache";
  const BakeSettings a = fake_bake(dir + "/a", "x");
  add_to_cache(cache, fp, a, written(a), json::object());
  BakeSettings b = a;
  b.output = dir + "/b/a.glb";
  b.texture = dir + "/b/tex/a.png";
  b.dump_values = dir + "/b/a.txt";
  b.report.clear();
  // The entry restores the texture, the values, then the output: a folder where the output goes
  // fails the last copy, after two files were written.
  fs::create_directories(dir + "/b/a.glb/blocked");
  CHECK_THROWS_AS(restore_from_cache(cache, fp, b), Error);
  CHECK_FALSE(fs::exists(b.texture));
  CHECK_FALSE(fs::exists(b.dump_values));
  for (const auto& e : fs::recursive_directory_iterator(dir + "/b"))
    CHECK(e.path().string().find(".agmap-tmp") == std::string::npos);
}

TEST_CASE("restore_from_cache: an entry with a file cut short or lost is no entry") {
  const std::string dir = scratch_dir("cache_damaged");
  const std::string cache = dir + "/cache";
  const BakeSettings a = fake_bake(dir + "/a", "x");
  add_to_cache(cache, fp, a, written(a), json::object());
  const fs::path entry = fs::path(cache) / fp.substr(0, 2) / fp;
  BakeSettings b = a;
  b.output = dir + "/b/a.glb";
  b.texture = dir + "/b/tex/a.png";
  b.dump_values = dir + "/b/a.txt";
  b.report.clear();
  REQUIRE(restore_from_cache(cache, fp, b));
  write_text((entry / "1").string(), "1\n");
  CHECK_FALSE(restore_from_cache(cache, fp, b));
  fs::remove(entry / "1");
  CHECK_FALSE(restore_from_cache(cache, fp, b));
  write_text((entry / "entry.json").string(), "{\"files\": ");
  CHECK_FALSE(restore_from_cache(cache, fp, b));
  // The next add replaces it.
  add_to_cache(cache, fp, a, written(a), json::object());
  CHECK(restore_from_cache(cache, fp, b));
}
