// End to end: the command line behaves as its ecosystem expects. --help shows each value's type
// and default from the option table; `-` sends --report, --curves-json or --dump-values to stdout
// (progress then goes to stderr); --threads limits the parallel loops without changing a value;
// inspect reads PLY.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/paths.h"
#include "support/run.h"
#include "support/validator.h"

using namespace agmap::test;

namespace {

// The --help line of one option.
std::string help_line(const std::string& help, const std::string& flag) {
  std::istringstream ss(help);
  std::string line;
  while (std::getline(ss, line))
    if (line.find(flag + " ") != std::string::npos) return line;
  return "";
}

}  // namespace

TEST_CASE("agmap bake --help: types and defaults from the option table") {
  const RunResult r = run_agmap({"bake", "--help"});
  REQUIRE(r.exit_code == 0);
  INFO(r.out);
  CHECK(help_line(r.out, "--sigma").find("FLOAT=4") != std::string::npos);
  CHECK(help_line(r.out, "--neighbors").find("INT=64") != std::string::npos);
  CHECK(help_line(r.out, "--texture-size").find("INT=2048") != std::string::npos);
  CHECK(help_line(r.out, "--metric").find("=curvature") != std::string::npos);
  CHECK(help_line(r.out, "--report").find("PATH") != std::string::npos);
  CHECK(help_line(r.out, "--source-point").find("X,Y,Z") != std::string::npos);
  CHECK(help_line(r.out, "--threads").find("INT") != std::string::npos);
  // Chosen per input: no default shown.
  CHECK(help_line(r.out, "--B").find("=") == std::string::npos);
  CHECK(r.out.find(".ply") != std::string::npos);  // the input's help names PLY
  CHECK(r.out.find("TEXT ...") == std::string::npos);
  CHECK(help_line(r.out, "--sigma").find("...") == std::string::npos);  // takes one value
  CHECK(help_line(r.out, "--source-vertex").find("INT ...") != std::string::npos);  // repeatable
}

TEST_CASE("agmap bake: '-' writes --report, --curves-json or --dump-values to stdout") {
  const std::string dir = scratch_dir("cli_stdout");
  const std::string in = shared_data("gltf/Box/glTF-Binary/Box.glb");
  const std::vector<std::string> base = {
      "bake", in, "-o", dir + "/box.glb", "--source-vertex", "0", "--metric", "euclidean"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return run_agmap(args);
  };
  const RunResult report = with({"--report", "-"});
  INFO(report.err);
  REQUIRE(report.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(report.out);         // stdout is the report alone
  CHECK(j["meshes"][0]["reached_vertices"] == 8);                     // the box's 8 welded corners
  CHECK(report.err.find("agmap: [100%] done") != std::string::npos);  // progress on stderr
  CHECK_FALSE(std::filesystem::exists("-"));

  const RunResult dump = with({"--dump-values", "-", "-q"});
  REQUIRE(dump.exit_code == 0);
  std::istringstream lines(dump.out);
  std::string line;
  int n = 0, zeros = 0;
  while (std::getline(lines, line)) ++n, zeros += std::stod(line) == 0;
  CHECK(n == 24);     // one line per input vertex
  CHECK(zeros == 3);  // vertex 0 and its two copies at the same corner

  const RunResult curves = with({"--curves-json", "-", "--isocontours", "2", "-q"});
  REQUIRE(curves.exit_code == 0);
  CHECK(nlohmann::json::parse(curves.out)["curves"].size() >= 2);

  const RunResult two = with({"--report", "-", "--dump-values", "-"});
  CHECK(two.exit_code == 2);
  CHECK(two.err.find("only one output can be '-'") != std::string::npos);

  // A failed bake prints nothing on stdout.
  const RunResult failed = run_agmap({"bake", dir + "/missing.glb", "-o", dir + "/x.glb",
                                      "--source-vertex", "0", "--report", "-"});
  CHECK(failed.exit_code == 1);
  CHECK(failed.out.empty());
}

TEST_CASE("agmap bake --threads: the same values on one thread as on all") {
  const std::string dir = scratch_dir("cli_threads");
  const std::string in = shared_data("gltf/Duck/glTF-Binary/Duck.glb");
  const std::vector<std::string> base = {"bake",          in, "--source-vertex", "0", "-q",
                                         "--dump-values", "-"};
  std::vector<std::string> one = base, all = base;
  one.insert(one.end(), {"-o", dir + "/one.glb", "-t", "1"});
  all.insert(all.end(), {"-o", dir + "/all.glb"});
  const RunResult a = run_agmap(one), b = run_agmap(all);
  INFO(a.err << b.err);
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  CHECK(a.out == b.out);
  CHECK(run_agmap({"bake", in, "-o", dir + "/x.glb", "--source-vertex", "0", "--threads", "0"})
            .exit_code == 2);
}

TEST_CASE("agmap inspect: PLY files, text and JSON") {
  const std::string dir = scratch_dir("cli_inspect_ply");
  write_text(
      dir + "/tri.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "property float quality\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 1\n1 0 0 2\n0 1 0 3\n3 0 1 2\n");
  const RunResult j = run_agmap({"inspect", dir + "/tri.ply", "--json"});
  INFO(j.err);
  REQUIRE(j.exit_code == 0);
  const nlohmann::json info = nlohmann::json::parse(j.out);
  CHECK(info["format"] == "ply");
  CHECK(info["points"] == 3);
  REQUIRE(info["elements"].size() == 2);
  CHECK(info["elements"][0]["properties"] == nlohmann::json({"x", "y", "z", "quality"}));
  CHECK(info["elements"][1]["name"] == "face");
  CHECK(info["elements"][1]["count"] == 1);
  const RunResult t = run_agmap({"inspect", dir + "/tri.ply"});
  REQUIRE(t.exit_code == 0);
  CHECK(t.out.find("3 points") != std::string::npos);
  const RunResult bad = run_agmap({"inspect", dir + "/none.ply"});
  CHECK(bad.exit_code == 1);
  CHECK(bad.err.find("none.ply") != std::string::npos);
}

namespace {

// The "solve: N% accepted" lines of a bake's plain progress: never backwards, one per 10%, the
// middle one with an estimate of the time left.
void check_solve_lines(const std::string& out) {
  std::istringstream lines(out);
  std::string line;
  int solve_lines = 0;
  double last = -1;
  bool middle = false;
  while (std::getline(lines, line)) {
    const size_t at = line.find("solve: ");
    if (at == std::string::npos) continue;
    ++solve_lines;
    const double accepted = std::stod(line.substr(at + 7));
    CHECK(accepted >= last);  // never backwards
    last = accepted;
    if (accepted == 50) middle = line.find(" s left") != std::string::npos;
    CHECK(line.rfind("agmap: [", 0) == 0);  // the form the Blender addon parses
  }
  CHECK(middle);             // "solve: 50% accepted, ~N s left"
  CHECK(solve_lines >= 10);  // 0%, 10%, ..., 90% (one component, reached whole)
  CHECK(solve_lines <= 11);
}

}  // namespace

TEST_CASE("agmap bake: progress inside the solve, a plain line per 10% accepted") {
  const std::string dir = scratch_dir("cli_solve_progress");
  const RunResult r =
      run_agmap({"bake", shared_data("gltf/Duck/glTF-Binary/Duck.glb"), "-o", dir + "/duck.glb",
                 "--source-vertex", "0", "--metric", "euclidean"});
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  check_solve_lines(r.out);
}

TEST_CASE("agmap bake: a point cloud's solve reports its progress as a mesh's does") {
  // The Duck's welded vertices as a cloud (issue 15: clouds said nothing inside the solve).
  const std::string dir = scratch_dir("cli_cloud_solve_progress");
  const RunResult r =
      run_agmap({"bake", shared_data("gltf/Duck/glTF-Binary/Duck.glb"), "-o", dir + "/duck.glb",
                 "--as-points", "--source-vertex", "0", "--metric", "euclidean"});
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  check_solve_lines(r.out);
}

TEST_CASE("agmap bake: PLY output carries quality = ag_distance, which MeshLab shows") {
  const std::string dir = scratch_dir("cli_ply_quality");
  const std::string in = dir + "/sphere.ply", out = dir + "/out.ply";
  {
    std::ostringstream f;
    const int n = 800;
    f << "ply\nformat ascii 1.0\nelement vertex " << n
      << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    for (int i = 0; i < n; ++i) {  // a Fibonacci sphere: evenly spread, deterministic
      const double z = 1 - (2.0 * i + 1) / n, r = std::sqrt(1 - z * z), phi = i * 2.399963229728653;
      f << r * std::cos(phi) << ' ' << r * std::sin(phi) << ' ' << z << '\n';
    }
    write_text(in, f.str());
  }
  const RunResult r =
      run_agmap({"bake", in, "-o", out, "--source-vertex", "0", "--metric", "euclidean", "-q"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::istringstream text(read_text(out));
  std::string line;
  std::vector<std::string> props;
  while (std::getline(text, line) && line != "end_header")
    if (line.rfind("property ", 0) == 0) props.push_back(line.substr(line.rfind(' ') + 1));
  const auto column = [&](const std::string& name) {
    return std::find(props.begin(), props.end(), name) - props.begin();
  };
  const size_t q = column("quality"), d = column("ag_distance");
  REQUIRE(q < props.size());
  REQUIRE(d < props.size());
  int rows = 0;
  double largest = 0;
  while (std::getline(text, line)) {
    std::istringstream ss(line);
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    REQUIRE(v.size() == props.size());
    CHECK(v[q] == v[d]);
    largest = std::max(largest, v[q]);
    ++rows;
  }
  CHECK(rows == 800);
  CHECK(largest == Approx(M_PI).epsilon(0.05));  // the antipode of the source on the unit sphere
}
