// End to end: a large mesh in a scattered vertex order is baked in a spatial order and mapped back
// (pipeline/bake.cpp, mesh/spatial_order.h); its map, in the input's numbering, is the map of the
// same mesh in scan order, which is baked without reordering.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <sstream>

#include "agmap/mesh/shapes.h"
#include "agmap/mesh/spatial_order.h"
#include "support/paths.h"
#include "support/run.h"

using namespace agmap;
using namespace agmap::test;

namespace {

void write_obj(const Surface& s, const std::string& path) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  REQUIRE(out);
  for (int v = 0; v < s.V.rows(); ++v)
    std::fprintf(out, "v %.17g %.17g %.17g\n", s.V(v, 0), s.V(v, 1), s.V(v, 2));
  for (int f = 0; f < s.F.rows(); ++f)
    std::fprintf(out, "f %d %d %d\n", s.F(f, 0) + 1, s.F(f, 1) + 1, s.F(f, 2) + 1);
  std::fclose(out);
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  return nlohmann::json::parse(in);
}

std::vector<double> dumped(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> v;
  std::string line;
  while (std::getline(in, line)) v.push_back(std::stod(line));  // -1: unreached
  return v;
}

}  // namespace

TEST_CASE(
    "bake: a scattered 66K-vertex mesh is solved in a spatial order, outputs in the input's "
    "numbering") {
  const std::string dir = scratch_dir("spatial_order_cli");
  // A 257 x 257 grid, gently bent so that distances are not tied, in scan order and shuffled.
  Surface grid = grid_plane(256, 256);
  for (int v = 0; v < grid.V.rows(); ++v)
    grid.V(v, 2) = 0.05 * std::sin(3 * grid.V(v, 0) + 2 * grid.V(v, 1));
  VertexOrder mix;
  mix.old_of_new.resize(grid.V.rows());
  std::iota(mix.old_of_new.begin(), mix.old_of_new.end(), 0);
  std::shuffle(mix.old_of_new.begin(), mix.old_of_new.end(), std::mt19937(3));
  mix.new_of_old.resize(grid.V.rows());
  for (size_t i = 0; i < mix.old_of_new.size(); ++i)
    mix.new_of_old[mix.old_of_new[i]] = static_cast<int>(i);
  const Surface mixed = reorder(grid, mix);
  REQUIRE(grid.V.rows() >= 65536);
  write_obj(grid, dir + "/grid.obj");
  write_obj(mixed, dir + "/mixed.obj");
  const int source = 128 * 257 + 128;
  const int corner = 0;  // a path is traced from the grid's corner vertex back to the source
  auto bake = [&](const std::string& name, int src, int from) {
    const RunResult r = run_agmap(
        {"bake", dir + "/" + name + ".obj", "-o", dir + "/" + name + ".glb", "--metric",
         "euclidean", "--source-vertex", std::to_string(src), "--path-from", std::to_string(from),
         "--dump-values", dir + "/" + name + ".txt", "--report", dir + "/" + name + ".json",
         "--curves-json", dir + "/" + name + "-curves.json", "--quiet"});
    REQUIRE(r.exit_code == 0);
    return dumped(dir + "/" + name + ".txt");
  };
  const std::vector<double> plain = bake("grid", source, corner);
  const std::vector<double> sorted = bake("mixed", mix.new_of_old[source], mix.new_of_old[corner]);
  // The scan-order grid keeps its order (scatter 0.004), the shuffled one is renumbered (0.33).
  const nlohmann::json plain_report = read_json(dir + "/grid.json");
  const nlohmann::json sorted_report = read_json(dir + "/mixed.json");
  CHECK_FALSE(plain_report["meshes"][0].contains("vertex_order"));
  CHECK(sorted_report["meshes"][0].value("vertex_order", "") == "morton");
  // The path's vertex ids come back in the shuffled file's numbering.
  const nlohmann::json plain_curves = read_json(dir + "/grid-curves.json");
  const nlohmann::json sorted_curves = read_json(dir + "/mixed-curves.json");
  const nlohmann::json& plain_path = plain_curves["curves"][0];
  const nlohmann::json& sorted_path = sorted_curves["curves"][0];
  REQUIRE(plain_path["kind"] == "path");
  REQUIRE(sorted_path["kind"] == "path");
  CHECK(plain_path["start"].get<int>() == corner);
  CHECK(sorted_path["start"].get<int>() == mix.new_of_old[corner]);
  CHECK(plain_path["source"].get<int>() == source);
  CHECK(sorted_path["source"].get<int>() == mix.new_of_old[source]);
  REQUIRE(plain.size() == size_t(grid.V.rows()));
  REQUIRE(sorted.size() == plain.size());
  // Vertex v of the grid is vertex new_of_old[v] of the shuffled file. The two solves visit
  // vertices in different orders, so ties may break differently; measured: max |difference| 0
  // (the bend leaves no ties that matter).
  double worst = 0;
  for (int v = 0; v < grid.V.rows(); ++v) {
    REQUIRE(sorted[mix.new_of_old[v]] >= 0);
    worst = std::max(worst, std::abs(sorted[mix.new_of_old[v]] - plain[v]));
  }
  CHECK(worst <= 1e-9);
}
