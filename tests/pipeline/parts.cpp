// Parts, --source-per-part and the unreached warning: on three spheres in one OBJ (three parts of
// one mesh, as Suzanne's eyes and head), with known counts and known nearest vertices.
#include "agmap/pipeline/parts.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "agmap/error.h"
#include "agmap/io/asset.h"
#include "agmap/mesh/point_neighbourhood.h"
#include "agmap/mesh/shapes.h"
#include "agmap/pipeline/bake.h"
#include "support/paths.h"
#include "support/run.h"

using namespace agmap;
using json = nlohmann::json;

namespace {

// Spheres of radius 1 at x = 0, 3, 6 (162 vertices each at subdivision 2), one OBJ.
std::string three_spheres(const std::string& dir) {
  const Surface s = icosphere(2);
  const std::string path = dir + "/three.obj";
  std::ofstream f(path);
  f.precision(17);
  for (int k = 0; k < 3; ++k)
    for (Eigen::Index v = 0; v < s.V.rows(); ++v)
      f << "v " << s.V(v, 0) + 3 * k << " " << s.V(v, 1) << " " << s.V(v, 2) << "\n";
  for (int k = 0; k < 3; ++k)
    for (Eigen::Index t = 0; t < s.F.rows(); ++t)
      f << "f " << s.F(t, 0) + 1 + k * s.V.rows() << " " << s.F(t, 1) + 1 + k * s.V.rows() << " "
        << s.F(t, 2) + 1 + k * s.V.rows() << "\n";
  return path;
}

std::vector<double> read_dump(const std::string& path) {
  std::vector<double> v;
  std::ifstream f(path);
  for (std::string line; std::getline(f, line);) v.push_back(std::stod(line));
  return v;
}

}  // namespace

TEST_CASE("mesh_parts: face-connected pieces numbered by lowest vertex, unused vertices in none") {
  RowMatrixX3i F(3, 3);
  F << 4, 5, 6,  //
      0, 1, 2,   //
      2, 3, 0;
  const Parts p = mesh_parts(F, 8);
  CHECK(p.count == 2);
  CHECK(p.of_vertex == std::vector<int>{0, 0, 0, 0, 1, 1, 1, -1});
}

TEST_CASE("cloud_parts: rows join points both ways") {
  RowMatrixX3d P(6, 3);
  P << 0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 5, 5, 5, 5.1, 5, 5, 5, 5.1, 5;
  NeighbourhoodOptions o;
  o.target_count = 3;
  o.sigma = 1.5;
  const Parts p = cloud_parts(point_neighbourhoods(P, o));
  CHECK(p.count == 2);
  CHECK(p.of_vertex == std::vector<int>{0, 0, 0, 1, 1, 1});
}

TEST_CASE("add_part_sources: the nearest vertex of each part without a source, else its first") {
  const Surface s = icosphere(1);  // 42 vertices
  RowMatrixX3d V(84, 3);
  V << s.V, s.V.rowwise() + Eigen::RowVector3d(3, 0, 0);
  RowMatrixX3i F(2 * s.F.rows(), 3);
  F << s.F, s.F.array() + 42;
  const Parts parts = mesh_parts(F, 84);
  REQUIRE(parts.count == 2);
  std::vector<int> sources = {5};
  CHECK(add_part_sources(parts, V, std::nullopt, sources) == 1);
  CHECK(sources == std::vector<int>{5, 42});  // the second sphere's first vertex
  sources = {};
  const Eigen::Vector3d point(10, 0, 0);  // beyond the second sphere's +x pole
  CHECK(add_part_sources(parts, V, point, sources) == 2);
  REQUIRE(sources.size() == 2);
  Eigen::Index best0, best1;
  (V.topRows(42).rowwise() - point.transpose()).rowwise().squaredNorm().minCoeff(&best0);
  (V.bottomRows(42).rowwise() - point.transpose()).rowwise().squaredNorm().minCoeff(&best1);
  CHECK(sources[0] == best0);
  CHECK(sources[1] == 42 + best1);
  CHECK(V(sources[1], 0) == Approx(4.0));  // the pole itself
}

TEST_CASE("unreached_warning: the counts, as a user reads them") {
  Coverage suzanne{"mesh 'Suzanne'", 7958, 7746, 3, 2};
  CHECK(unreached_warning({suzanne}) ==
        "7746 of 7958 vertices of mesh 'Suzanne' unreached: 2 of its 3 parts have no source "
        "(--source-per-part puts one on each)");
  Coverage wheels{"mesh 'Wheels'", 1000, 1000, 2, 2}, body{"mesh 'Body'", 3000, 0, 1, 0};
  CHECK(unreached_warning({body, wheels}) ==
        "1000 of 4000 vertices unreached: mesh 'Wheels' (1000 of 1000): its 2 parts have no source "
        "(--source-per-part puts one on each)");
  CHECK(unreached_warning({body}).empty());
  // Every part has a source and some vertices are still unreached (the CesiumMilkTruck's body
  // with --source-per-part): a source per part would not help, so the line does not offer it.
  Coverage truck{"mesh 'Cesium_Milk_Truck'", 1064, 46, 9, 0};
  CHECK(unreached_warning({truck}) ==
        "46 of 1064 vertices of mesh 'Cesium_Milk_Truck' unreached: no neighbourhood joins them to "
        "a source");
  CHECK(unreached_warning({truck, wheels}) ==
        "1046 of 2064 vertices unreached: mesh 'Cesium_Milk_Truck' (46 of 1064): no neighbourhood "
        "joins them to a source; mesh 'Wheels' (1000 of 1000): its 2 parts have no source "
        "(--source-per-part puts one on each)");
}

TEST_CASE(
    "bake: a source on one of three parts warns with the counts, --source-per-part reaches all") {
  const std::string dir = test::scratch_dir("pipeline_parts");
  const std::string in = three_spheres(dir);
  const test::RunResult r =
      test::run_agmap({"bake", in, "-o", dir + "/one.glb", "--source-vertex", "0", "--metric",
                       "euclidean", "--report", dir + "/one.json", "--quiet"});
  REQUIRE(r.exit_code == 0);
  // 3 x 162 welded vertices, 2 spheres unreached; the line also comes with --quiet.
  const std::string line =
      "agmap: warning: " + in +
      ": 324 of 486 vertices of mesh 'three' unreached: 2 of its 3 parts have no source "
      "(--source-per-part puts one on each)";
  CHECK(r.err_lines() == std::vector<std::string>{line});
  const json report = json::parse(test::read_text(dir + "/one.json"));
  CHECK(report["meshes"][0]["unreached_vertices"] == 324);
  CHECK(report["meshes"][0]["parts"] == 3);
  CHECK(report["meshes"][0]["parts_without_source"] == 2);
  REQUIRE(report["warnings"].size() == 1);
  CHECK(line.find(report["warnings"][0].get<std::string>()) != std::string::npos);

  // --source-per-part with a point far above the middle sphere: the point's own source is that
  // sphere's top vertex, and the others get theirs too (the direction to the point leans 0.003 rad
  // from the vertical, far less than the icosphere's 0.3 rad between vertices), so every sphere
  // holds the great-circle distance from its top.
  const test::RunResult all =
      test::run_agmap({"bake", in, "-o", dir + "/all.glb", "--source-point", "3,0,1000",
                       "--source-per-part", "--metric", "euclidean", "--dump-values",
                       dir + "/all.txt", "--report", dir + "/all.json", "--quiet"});
  INFO(all.err);
  REQUIRE(all.exit_code == 0);
  CHECK(all.err_lines().empty());
  const std::vector<double> u = read_dump(dir + "/all.txt");
  REQUIRE(u.size() == 486);
  const Surface s = icosphere(2);
  Eigen::Index top;
  s.V.col(2).maxCoeff(&top);
  for (int k = 0; k < 3; ++k) {
    CHECK(u[k * 162 + top] == 0.0);
    double sum = 0;
    for (int v = 0; v < 162; ++v) {
      const double exact = std::acos(std::clamp(s.V.row(v).dot(s.V.row(top)), -1.0, 1.0));
      if (v != top) sum += std::abs(u[k * 162 + v] - exact) / exact;
    }
    // Measured 0.58% on the sphere at x = 0 and 0.59% at x = 3 (TI is not exactly translation
    // invariant: the same sphere moved differs by up to 0.046 at single vertices); 0.8% leaves the
    // spread of the three; a source off the top would shift every distance on that sphere.
    CHECK(sum / 161 < 0.008);
  }
  CHECK(json::parse(test::read_text(dir + "/all.json"))["meshes"][0]["parts_without_source"] == 0);

  // Alone it is a source option of its own: every part gets its first vertex.
  const test::RunResult alone =
      test::run_agmap({"bake", in, "-o", dir + "/alone.glb", "--source-per-part", "--metric",
                       "euclidean", "--dump-values", dir + "/alone.txt", "--quiet"});
  REQUIRE(alone.exit_code == 0);
  const std::vector<double> ua = read_dump(dir + "/alone.txt");
  for (int k = 0; k < 3; ++k) CHECK(ua[k * 162] == 0.0);
}

TEST_CASE("bake: missing parent folders of every output are made") {
  const std::string dir = test::scratch_dir("pipeline_parts_folders");
  BakeSettings s;
  s.input = test::shared_data("gltf/Box/glTF-Binary/Box.glb");
  s.output = dir + "/out/deep/box.glb";
  s.report = dir + "/reports/r.json";
  s.dump_values = dir + "/values/d.txt";
  s.metric = Metric::euclidean;
  s.source_vertex = {0};
  bake(s);
  CHECK(std::filesystem::exists(s.output));
  CHECK(std::filesystem::exists(s.report));
  CHECK(std::filesystem::exists(s.dump_values));
  // A failed bake leaves no folder it made behind.
  BakeSettings bad = s;
  bad.output = dir + "/never/box.glb";
  bad.dump_values = dir + "/never_either/d.txt";
  bad.source_vertex = {100000};
  CHECK_THROWS_AS(bake(bad), Error);
  CHECK_FALSE(std::filesystem::exists(dir + "/never"));
  CHECK_FALSE(std::filesystem::exists(dir + "/never_either"));
}
