// End to end: the agmap binary on broken input and bad usage. Each broken input must give exit
// code 1, exactly one line on stderr naming the file, no output file, and an unchanged input.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "support/gltf_builder.h"
#include "support/paths.h"
#include "support/run.h"

using namespace agmap::test;
namespace fs = std::filesystem;

namespace {

struct BrokenInput {
  std::string name;
  std::string path;  // the input given to agmap
};

// A quad of two triangles, valid, as the base the broken variants start from.
std::vector<float> quad_positions() { return {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}; }
std::vector<unsigned> quad_indices() { return {0, 1, 2, 0, 2, 3}; }

std::vector<BrokenInput> broken_inputs(const std::string& dir) {
  std::vector<BrokenInput> cases;
  auto add = [&](const std::string& name, const std::string& file, const std::string& text) {
    const std::string p = dir + "/" + file;
    write_text(p, text);
    cases.push_back({name, p});
  };
  {
    const std::string glb = read_text(shared_data("gltf/Box/glTF-Binary/Box.glb"));
    add("truncated .glb", "truncated.glb", glb.substr(0, glb.size() / 2));
  }
  add("bad JSON", "bad_json.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [");
  {
    fs::copy_file(shared_data("gltf/Box/glTF/Box.gltf"), dir + "/missing_bin.gltf");
    cases.push_back({"a missing .bin", dir + "/missing_bin.gltf"});
  }
  {
    auto doc = nlohmann::json::parse(gltf_with_triangles(quad_positions(), quad_indices()));
    doc["accessors"][0]["count"] = 1000;
    add("an accessor past its buffer", "past_buffer.gltf", doc.dump());
  }
  add("out-of-range indices", "bad_index.gltf",
      gltf_with_triangles(quad_positions(), {0, 1, 2, 0, 2, 99}));
  {
    auto p = quad_positions();
    p[4] = std::numeric_limits<float>::quiet_NaN();
    add("NaN positions", "nan.gltf", gltf_with_triangles(p, quad_indices()));
  }
  add("only degenerate faces", "degenerate.gltf",
      gltf_with_triangles(quad_positions(), {0, 0, 1, 2, 2, 3}));
  add("no meshes", "no_meshes.gltf", R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": []}]})");
  add("an OBJ with no faces", "no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  add("an OBJ with bad numbers", "bad_numbers.obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n");
  fs::create_directories(dir + "/a_directory.glb");
  cases.push_back({"a directory", dir + "/a_directory.glb"});
  cases.push_back({"a path that does not exist", dir + "/does_not_exist.glb"});
  return cases;
}

}  // namespace

TEST_CASE("agmap bake: every broken input fails with one line naming the file and no output") {
  const std::string dir = scratch_dir("cli_errors");
  for (const BrokenInput& c : broken_inputs(dir)) {
    for (const char* command : {"bake", "inspect"}) {
      INFO(c.name << " (" << command << ")");
      const std::string out = dir + "/out.glb";
      const bool existed = fs::exists(c.path);
      const std::string before = existed && fs::is_regular_file(c.path) ? read_text(c.path) : "";
      std::vector<std::string> args{command, c.path};
      if (std::string(command) == "bake")
        args.insert(args.end(), {"-o", out, "--source-vertex", "0", "--metric", "euclidean"});
      const RunResult r = run_agmap(args);
      CHECK(r.exit_code == 1);
      const auto lines = r.err_lines();
      REQUIRE(lines.size() == 1);
      CHECK(lines[0].find(fs::path(c.path).filename().string()) != std::string::npos);
      CHECK(!fs::exists(out));
      for (const auto& e : fs::directory_iterator(dir))
        CHECK(e.path().filename().string().find("tmp") == std::string::npos);
      if (existed && fs::is_regular_file(c.path)) CHECK(read_text(c.path) == before);
    }
  }
}

TEST_CASE("agmap: bad usage exits with 2") {
  const std::string dir = scratch_dir("cli_usage");
  const std::string in = shared_data("gltf/Box/glTF-Binary/Box.glb");
  const std::string out = dir + "/out.glb";
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"no-such-command"},
      {"bake", in},  // no -o
      {"bake", in, "-o", out, "--no-such-flag"},
      {"bake", in, "-o", out, "--source-vertex", "0", "--metric", "spherical"},
      {"bake", in, "-o", out, "--source-vertex", "0", "--sigma", "-1"},
      {"bake", in, "-o", out, "--source-vertex", "zero"},
      {"bake", in, "-o", out, "--source-point", "1,2"},
      {"bake", in, "-o", out, "--source-vertex", "0", "--neighbors", "2"},
  };
  for (const auto& args : cases) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    INFO(joined);
    const RunResult r = run_agmap(args);
    CHECK(r.exit_code == 2);
    CHECK(!r.err.empty());
    CHECK(!fs::exists(out));
    // One line as every agmap error has it ("agmap: bake: --metric: spherical not in {...}"),
    // then where to look; CLI11's own messages came without the prefix.
    CHECK(r.err.rfind(args.empty() || args[0] == "no-such-command" ? "agmap: " : "agmap: bake: ",
                      0) == 0);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 2);
    CHECK(r.err.find("Run with --help for more information.\n") != std::string::npos);
  }
}

TEST_CASE("agmap bake: job errors that depend on the input exit with 1") {
  const std::string dir = scratch_dir("cli_job_errors");
  const std::string in = shared_data("gltf/Box/glTF-Binary/Box.glb");
  const std::string out = dir + "/out.glb";
  struct Case {
    std::string output;
    std::vector<std::string> extra;
  };
  for (const Case& c :
       std::vector<Case>{{out, {"--source-vertex", "24"}},  // Box has 24 vertices: 0..23
                         {out, {}},                         // no source at all
                         {dir + "/out.png", {"--source-vertex", "0"}}}) {
    std::vector<std::string> args{"bake", in, "-o", c.output, "--metric", "euclidean"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const RunResult r = run_agmap(args);
    CHECK(r.exit_code == 1);
    CHECK(r.err_lines().size() == 1);
    CHECK(!fs::exists(out));
    CHECK(!fs::exists(dir + "/out.png"));
  }
}

TEST_CASE("agmap bake: no source option is refused before the input is read") {
  // It was found only after the load and weld (0.2-0.7 s on the bunny, seconds at 1M vertices).
  // A GLB cut short shows the order: the loader would name the truncation.
  const std::string dir = scratch_dir("cli_no_source");
  const std::string cut = dir + "/cut.glb";
  write_text(cut, read_text(shared_data("gltf/Duck/glTF-Binary/Duck.glb")).substr(0, 1000));
  const RunResult r = run_agmap({"bake", cut, "-o", dir + "/out.glb", "--quiet"});
  CHECK(r.exit_code == 1);
  CHECK(r.err_lines() ==
        std::vector<std::string>{"agmap: " + cut +
                                 ": no source vertex: give --source-vertex, --source-point, "
                                 "--source-boundary, --source-attribute or --source-per-part"});
  CHECK(!fs::exists(dir + "/out.glb"));
  // A missing input is still named as such.
  const RunResult missing = run_agmap({"bake", dir + "/none.glb", "-o", dir + "/out.glb"});
  CHECK(missing.exit_code == 1);
  CHECK(missing.err.find("no such file") != std::string::npos);
}

TEST_CASE("agmap: --version and --help succeed") {
  CHECK(run_agmap({"--version"}).exit_code == 0);
  CHECK(run_agmap({"--version"}).out.find("agmap") != std::string::npos);
  for (const char* cmd : {"bake", "inspect", "batch"}) {
    const RunResult r = run_agmap({cmd, "--help"});
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("Usage") != std::string::npos);
  }
}
