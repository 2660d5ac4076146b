// glTF POINTS primitives baked as point clouds: a sampled sphere with positions only, through
// bake(), against the great-circle distance; the output validator-clean, the input bytes kept.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "agmap/io/accessor.h"
#include "agmap/io/asset.h"
#include "agmap/io/document.h"
#include "agmap/io/inspect.h"
#include "agmap/pipeline/bake.h"
#include "support/accuracy.h"
#include "support/gltf_builder.h"
#include "support/paths.h"
#include "support/validator.h"

using namespace agmap;

TEST_CASE("bake: a glTF POINTS sphere is baked as a cloud, _AG_DISTANCE against the great circle") {
  const std::string dir = agmap::test::scratch_dir("gltf_points");
  const int n = 3000;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::vector<float> pos;
  std::vector<Eigen::Vector3d> P;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p(g(rng), g(rng), g(rng));
    p.normalize();
    if (i == 0) p = Eigen::Vector3d(0, 0, 1);
    P.push_back(p);
    for (int k = 0; k < 3; ++k) pos.push_back(static_cast<float>(p[k]));
  }
  const std::string in = dir + "/sphere_points.gltf", out = dir + "/sphere_points_out.glb";
  {
    test::GltfScene scene;  // one mesh holding one POINTS primitive (POSITION only)
    test::GltfPrimitive points;
    points.positions = pos;
    scene.meshes = {{points}};
    scene.add_root(0);
    scene.write(in);
  }
  {
    // inspect lists the primitive as a cloud with its place in the input-vertex numbering.
    const nlohmann::json info = inspect_json(load_asset(in));
    REQUIRE(info["point_clouds"].size() == 1);
    CHECK(info["point_clouds"][0]["points"] == n);
    CHECK(info["point_clouds"][0]["first_input_vertex"] == 0);
    CHECK(info["point_clouds"][0]["normals"] == false);
  }
  BakeSettings s;
  s.input = in;
  s.output = out;
  s.metric = Metric::euclidean;
  s.source_vertex = {0};
  s.unreached_value = -1;
  const BakeResult r = bake(s);
  REQUIRE(r.report["input_kind"] == "gltf points");

  const Asset a = load_asset(out);
  REQUIRE(a.meshes.empty());
  REQUIRE(a.point_primitives.size() == 1);
  const auto& json = a.document->json;
  const auto& attrs = json["meshes"][0]["primitives"][0]["attributes"];
  REQUIRE(json["meshes"][0]["primitives"][0]["mode"] == 0);
  REQUIRE(attrs.contains("_AG_DISTANCE"));
  REQUIRE(attrs.contains("_AG_REACHED"));
  REQUIRE(json["accessors"][attrs["_AG_REACHED"].get<int>()]["componentType"] == 5121);
  const std::vector<double> u = read_accessor(*a.document, attrs["_AG_DISTANCE"].get<int>());
  const std::vector<double> reached =
      read_accessor(*a.document, attrs["_AG_REACHED"].get<int>(), false);
  REQUIRE(u.size() == static_cast<size_t>(n));
  std::vector<double> exact(n);
  int unreached = 0;
  for (int i = 0; i < n; ++i) {
    exact[i] = std::acos(std::clamp(P[i].dot(P[0]), -1.0, 1.0));
    if (reached[i] == 0) {
      ++unreached;
      CHECK(u[i] == -1.0);
    }
  }
  CHECK(unreached == 0);
  CHECK(agmap::test::mean_relative_error(u, exact) < 3e-3);  // measured 1.28e-3

  // The original POSITION bytes are kept.
  const std::vector<double> p = read_accessor(*a.document, attrs["POSITION"].get<int>());
  REQUIRE(p.size() == pos.size());
  for (size_t k = 0; k < p.size(); ++k) REQUIRE(static_cast<float>(p[k]) == pos[k]);

  const agmap::test::ValidatorReport v = agmap::test::validate_gltf(out);
  INFO(v.summary());
  CHECK(v.errors == 0);
}
