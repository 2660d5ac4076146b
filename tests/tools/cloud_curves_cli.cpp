// End to end: curves through point clouds with the built agmap. A real asset (Spot, an OBJ) baked
// with --as-points writes AG_isocontours and AG_paths line nodes as a mesh bake does, clean for
// the Khronos validator; a PLY cloud writes its curves to --curves-json (a PLY holds no lines).
#include <tiny_gltf.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "support/paths.h"
#include "support/run.h"
#include "support/validator.h"

using namespace agmap::test;
using json = nlohmann::json;

TEST_CASE("agmap bake --as-points: Spot with isocontours and paths as glTF line nodes") {
  const std::string dir = scratch_dir("cloud_curves_spot");
  const std::string in = shared_data("meshes/spot/spot.obj");
  const std::string out = dir + "/spot.glb";
  const RunResult r = run_agmap({"bake",
                                 in,
                                 "-o",
                                 out,
                                 "--as-points",
                                 "--source-vertex",
                                 "0",
                                 "--metric",
                                 "euclidean",
                                 "--isocontours",
                                 "6",
                                 "--paths",
                                 "3",
                                 "--path-from",
                                 "1500",
                                 "--curves-json",
                                 dir + "/c.json",
                                 "--report",
                                 dir + "/r.json",
                                 "--quiet"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const ValidatorReport v = validate_gltf(out);
  INFO(v.summary());
  CHECK(v.errors == 0);

  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, out));
  int contour_strips = 0, path_strips = 0;
  for (const auto& node : model.nodes)
    for (int child : node.children) {
      const std::string& name = model.nodes[child].name;
      if (name != "AG_isocontours" && name != "AG_paths") continue;
      for (const auto& p : model.meshes[model.nodes[child].mesh].primitives) {
        CHECK(p.mode == TINYGLTF_MODE_LINE_STRIP);
        CHECK(p.attributes.count("POSITION") == 1);
        CHECK(p.attributes.count("_AG_DISTANCE") == 1);
        (name == "AG_paths" ? path_strips : contour_strips) += 1;
      }
    }
  CHECK(path_strips == 4);
  // Six levels; the ears, horns and legs split some of them, but no level falls into fragments:
  // at most three strips per level.
  CHECK(contour_strips >= 6);
  CHECK(contour_strips <= 18);

  const json curves = json::parse(read_text(dir + "/c.json"));
  int paths = 0;
  for (const auto& c : curves["curves"]) {
    if (c["kind"] != "path") continue;
    ++paths;
    CHECK(c["source"] == 0);
    CHECK(c["values"].back().get<double>() == 0);
    for (size_t i = 1; i < c["values"].size(); ++i)
      CHECK(c["values"][i].get<double>() < c["values"][i - 1].get<double>());
  }
  CHECK(paths == 4);
  const json report = json::parse(read_text(dir + "/r.json"));
  CHECK(report["meshes"][0]["curves"]["isocontours"] == contour_strips);
  CHECK(report["meshes"][0]["curves"]["triangulation"]["triangles"].get<int>() > 3000);
}

TEST_CASE("agmap bake: a PLY sphere cloud with --curves-json") {
  const std::string dir = scratch_dir("cloud_curves_ply");
  const std::string in = dir + "/sphere.ply", out = dir + "/out.ply";
  {
    std::mt19937_64 rng(4);
    std::normal_distribution<double> g;
    std::ofstream f(in);
    const int n = 3000;
    f << "ply\nformat ascii 1.0\nelement vertex " << n
      << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 1\n";
    for (int i = 1; i < n; ++i) {
      double x = g(rng), y = g(rng), z = g(rng);
      const double l = std::sqrt(x * x + y * y + z * z);
      f << x / l << ' ' << y / l << ' ' << z / l << '\n';
    }
  }
  // Without --curves-json the curves would have nowhere to go: refused, nothing written.
  RunResult r = run_agmap(
      {"bake", in, "-o", out, "--source-vertex", "0", "--metric", "euclidean", "--levels", "1"});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("--curves-json") != std::string::npos);
  r = run_agmap({"bake", in, "-o", out, "--source-vertex", "0", "--metric", "euclidean", "--ridges",
                 "--curves-json", dir + "/c.json"});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("not made on point clouds") != std::string::npos);

  r = run_agmap({"bake", in, "-o", out, "--source-vertex", "0", "--metric", "euclidean", "--levels",
                 "0.5,1.5", "--path-from", "7", "--curves-json", dir + "/c.json", "--quiet"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(read_text(out).find(" ag_distance\n") != std::string::npos);
  const json curves = json::parse(read_text(dir + "/c.json"));
  int contours = 0, paths = 0;
  for (const auto& c : curves["curves"]) {
    if (c["kind"] == "isocontour") {
      ++contours;
      CHECK(c["closed"] == true);
      const double level = c["level"].get<double>();
      for (const auto& p : c["points"]) {
        const double rho = std::hypot(p[0].get<double>(), p[1].get<double>());
        CHECK(std::abs(rho - std::sin(level)) < 0.03);
      }
    } else if (c["kind"] == "path") {
      ++paths;
      CHECK(c["start"] == 7);
      CHECK(c["source"] == 0);
    }
  }
  CHECK(contours == 2);
  CHECK(paths == 1);
}
