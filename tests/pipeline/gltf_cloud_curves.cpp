// Curves on glTF POINTS clouds (issue 9) checked in world space, where a viewer draws them: a unit
// sphere cloud under a translated node and a scaled child node is a sphere of radius 1.5 in the
// world; the isocontours of the euclidean map from its north pole are circles of latitude on it,
// AG paths end on the source with u decreasing, a file mixing a triangle mesh and the cloud gets
// curves on both, and every output passes the Khronos glTF-Validator.
#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>

#include "agmap/error.h"
#include "agmap/io/accessor.h"
#include "agmap/io/asset.h"
#include "agmap/io/document.h"
#include "agmap/pipeline/bake.h"
#include "support/gltf_builder.h"
#include "support/paths.h"
#include "support/validator.h"

using namespace agmap;
using nlohmann::json;

namespace {

using Prim = test::GltfPrimitive;
using GltfBuilder = test::GltfScene;

// n points on the unit sphere, point 0 exactly at the north pole (0, 0, 1).
Prim sphere_prim(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Prim p;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x =
        i == 0 ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    for (int k = 0; k < 3; ++k) p.positions.push_back(static_cast<float>(x[k]));
  }
  return p;
}

// A g x g grid on z = 0 over [0, 3]^2, two triangles per cell.
Prim plane_prim(int g) {
  Prim plane;
  plane.mode = 4;
  for (int j = 0; j < g; ++j)
    for (int i = 0; i < g; ++i)
      plane.positions.insert(plane.positions.end(), {3.0f * i / (g - 1), 3.0f * j / (g - 1), 0.0f});
  for (int j = 0; j + 1 < g; ++j)
    for (int i = 0; i + 1 < g; ++i) {
      const unsigned a = j * g + i, b = a + 1, c = a + g, d = c + 1;
      plane.indices.insert(plane.indices.end(), {a, b, d, a, d, c});
    }
  return plane;
}

// The sphere's placement: a parent node moving by t, a child node scaling by s and holding the
// cloud's mesh, so that the world sphere has centre t and radius s.
const Eigen::Vector3d kCentre(2.0, -1.0, 3.0);
constexpr double kRadius = 1.5;

json parent_node(int child) {
  return {{"name", "moved"},
          {"translation", {kCentre.x(), kCentre.y(), kCentre.z()}},
          {"children", {child}}};
}
json scaled_node(int mesh) {
  return {{"name", "scaled"}, {"mesh", mesh}, {"scale", {kRadius, kRadius, kRadius}}};
}

Eigen::Matrix4d local_matrix(const nlohmann::ordered_json& node) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.contains("matrix")) {
    for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = node["matrix"][k].get<double>();
    return m;
  }
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  if (node.contains("translation"))
    a.translate(Eigen::Vector3d(node["translation"][0].get<double>(),
                                node["translation"][1].get<double>(),
                                node["translation"][2].get<double>()));
  if (node.contains("rotation"))
    a.rotate(
        Eigen::Quaterniond(node["rotation"][3].get<double>(), node["rotation"][0].get<double>(),
                           node["rotation"][1].get<double>(), node["rotation"][2].get<double>()));
  if (node.contains("scale"))
    a.scale(Eigen::Vector3d(node["scale"][0].get<double>(), node["scale"][1].get<double>(),
                            node["scale"][2].get<double>()));
  return a.matrix();
}

// One drawn polyline: its points in world space (the node transforms of scene 0 applied), its
// _AG_DISTANCE values and its node's extras.
struct WorldLine {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> values;
  nlohmann::ordered_json extras;
  bool root = false;  // its node is a root of the scene
};

std::vector<WorldLine> world_lines(const Asset& a, const std::string& node_name) {
  const auto& j = a.document->json;
  std::vector<WorldLine> out;
  std::function<void(int, const Eigen::Matrix4d&, bool)> walk = [&](int n,
                                                                    const Eigen::Matrix4d& parent,
                                                                    bool root) {
    const auto& node = j["nodes"][n];
    const Eigen::Matrix4d world = parent * local_matrix(node);
    if (node.value("name", std::string()) == node_name && node.contains("mesh")) {
      for (const auto& prim : j["meshes"][node["mesh"].get<int>()]["primitives"]) {
        REQUIRE(prim["mode"] == 3);  // LINE_STRIP
        const std::vector<double> p =
            read_accessor(*a.document, prim["attributes"]["POSITION"].get<int>());
        WorldLine line;
        line.values = read_accessor(*a.document, prim["attributes"]["_AG_DISTANCE"].get<int>());
        for (size_t i = 0; i + 2 < p.size(); i += 3)
          line.points.push_back((world * Eigen::Vector4d(p[i], p[i + 1], p[i + 2], 1)).head<3>());
        if (node.contains("extras")) line.extras = node["extras"];
        line.root = root;
        out.push_back(std::move(line));
      }
    }
    if (node.contains("children"))
      for (const auto& c : node["children"]) walk(c.get<int>(), world, false);
  };
  for (const auto& r : j["scenes"][j.value("scene", 0)]["nodes"])
    walk(r.get<int>(), Eigen::Matrix4d::Identity(), true);
  return out;
}

BakeSettings euclidean(const std::string& in, const std::string& out) {
  BakeSettings s;
  s.input = in;
  s.output = out;
  s.metric = Metric::euclidean;
  s.unreached_value = -1;
  return s;
}

// Isocontours at `levels` of the map from the world sphere's north pole: one closed line per
// level, every point on the sphere and on the circle of latitude at geodesic distance u * unit
// (unit: world length per unit of the map, which is solved in the cloud's frame).
void check_latitude_circles(const std::vector<WorldLine>& lines, const std::vector<double>& levels,
                            double unit = 1.0) {
  REQUIRE(lines.size() == levels.size());
  std::vector<double> seen;
  for (const WorldLine& line : lines) {
    REQUIRE(line.points.size() > 20);
    CHECK((line.points.front() - line.points.back()).norm() <
          1e-6);  // closed: the strip repeats its first point
    const double u = line.values.front();
    seen.push_back(u);
    const double expected = kRadius * std::sin(u * unit / kRadius);
    double worst_radius = 0, worst_latitude = 0;
    for (const Eigen::Vector3d& p : line.points) {
      const Eigen::Vector3d d = p - kCentre;
      worst_radius = std::max(worst_radius, std::abs(d.norm() - kRadius));
      worst_latitude = std::max(worst_latitude,
                                std::abs(std::hypot(d.x(), d.y()) * kRadius / d.norm() - expected));
    }
    INFO("level " << u);
    CHECK(worst_radius < 0.02 * kRadius);  // chords of a 3000-point cloud sag slightly inside
    CHECK(worst_latitude < 0.03 * kRadius);
  }
  std::sort(seen.begin(), seen.end());
  for (size_t k = 0; k < levels.size(); ++k) CHECK(seen[k] == Approx(levels[k]).margin(1e-6));
}

void check_valid(const std::string& path) {
  const agmap::test::ValidatorReport v = agmap::test::validate_gltf(path);
  INFO(v.summary());
  CHECK(v.errors == 0);
}

}  // namespace

TEST_CASE(
    "bake: curves on a glTF POINTS sphere under moved and scaled nodes lie on it in world space") {
  const std::string dir = agmap::test::scratch_dir("gltf_cloud_curves");
  const int np = 3000;
  GltfBuilder b;
  b.meshes = {{sphere_prim(np, 5)}};
  b.nodes = json::array({parent_node(1), scaled_node(0)});
  b.roots = {0};
  const std::string in = dir + "/sphere.gltf";
  b.write(in);
  const std::vector<double> levels = {0.6, 1.5, 2.4, 3.6};

  SECTION(
      "--point-clouds scene: isocontours are root nodes in world coordinates, circles of "
      "latitude") {
    BakeSettings s = euclidean(in, dir + "/scene_out.glb");
    s.source_vertex = {0};
    s.levels = levels;
    s.curves_json = dir + "/scene_curves.json";
    s.report = dir + "/scene_report.json";
    bake(s);
    const Asset a = load_asset(s.output);
    const std::vector<WorldLine> lines = world_lines(a, "AG_isocontours");
    for (const WorldLine& l : lines) {
      CHECK(l.root);
      CHECK(l.extras["agmap"]["cloud"] == 0);
    }
    check_latitude_circles(lines, levels);
    // --curves-json: the same points (world), naming the cloud and its primitives.
    json doc;
    std::ifstream(s.curves_json) >> doc;
    REQUIRE(doc["curves"].size() == levels.size());
    for (const json& c : doc["curves"]) {
      CHECK(c["kind"] == "isocontour");
      CHECK(c["cloud"] == 0);
      CHECK(c["coordinates"] == "world");
      CHECK(c["primitives"] == json::array({{{"mesh", 0}, {"primitive", 0}}}));
      CHECK_FALSE(c.contains("mesh"));
      const Eigen::Vector3d p(c["points"][0][0].get<double>(), c["points"][0][1].get<double>(),
                              c["points"][0][2].get<double>());
      CHECK(std::abs((p - kCentre).norm() - kRadius) < 0.02 * kRadius);
    }
    json report;
    std::ifstream(s.report) >> report;
    CHECK(report["meshes"][0]["cloud"] == 0);
    CHECK(report["meshes"][0]["curves"]["isocontours"] == levels.size());
    check_valid(s.output);
  }

  SECTION("--point-clouds mesh: the curves are children of the mesh's node, in its frame") {
    BakeSettings s = euclidean(in, dir + "/mesh_out.gltf");
    s.source_vertex = {0};
    s.levels = {0.4, 1.0, 1.6, 2.4};  // on the unit sphere as stored: the map is mesh-local
    s.point_clouds = PointCloudGrouping::mesh;
    s.curves_json = dir + "/mesh_curves.json";
    bake(s);
    const Asset a = load_asset(s.output);
    const std::vector<WorldLine> lines = world_lines(a, "AG_isocontours");
    for (const WorldLine& l : lines) CHECK_FALSE(l.root);
    check_latitude_circles(lines, s.levels, kRadius);
    json doc;
    std::ifstream(s.curves_json) >> doc;
    REQUIRE(doc["curves"].size() == s.levels.size());
    for (const json& c : doc["curves"]) {
      CHECK(c["coordinates"] == "mesh-local");
      const Eigen::Vector3d p(c["points"][0][0].get<double>(), c["points"][0][1].get<double>(),
                              c["points"][0][2].get<double>());
      CHECK(std::abs(p.norm() - 1.0) < 0.02);  // the unit sphere as stored
    }
    check_valid(s.output);
  }

  SECTION(
      "--path-from points: paths end on the source with u decreasing, numbered in the input "
      "numbering") {
    BakeSettings s = euclidean(in, dir + "/paths_out.glb");
    s.source_vertex = {0};
    s.path_from = {17, 1234, 2999};
    s.curves_json = dir + "/paths_curves.json";
    bake(s);
    const Asset a = load_asset(s.output);
    const std::vector<WorldLine> lines = world_lines(a, "AG_paths");
    REQUIRE(lines.size() == s.path_from.size());
    const Eigen::Vector3d pole = kCentre + Eigen::Vector3d(0, 0, kRadius);
    const Prim sphere = sphere_prim(np, 5);
    for (const WorldLine& l : lines) {
      REQUIRE(l.points.size() > 3);
      CHECK((l.points.back() - pole).norm() < 1e-5);
      CHECK(l.values.back() == 0);
      for (size_t i = 1; i < l.values.size(); ++i) CHECK(l.values[i] < l.values[i - 1]);
      for (const Eigen::Vector3d& p : l.points)
        CHECK(std::abs((p - kCentre).norm() - kRadius) < 0.02 * kRadius);
    }
    json doc;
    std::ifstream(s.curves_json) >> doc;
    REQUIRE(doc["curves"].size() == s.path_from.size());
    std::vector<long long> starts;
    for (const json& c : doc["curves"]) {
      CHECK(c["kind"] == "path");
      CHECK(c["source"] == 0);
      starts.push_back(c["start"].get<long long>());
      // It starts at its query point, in world coordinates.
      const int q = c["start"].get<int>();
      const Eigen::Vector3d start =
          kCentre + kRadius * Eigen::Vector3d(sphere.positions[3 * q], sphere.positions[3 * q + 1],
                                              sphere.positions[3 * q + 2]);
      const Eigen::Vector3d p(c["points"][0][0].get<double>(), c["points"][0][1].get<double>(),
                              c["points"][0][2].get<double>());
      CHECK((p - start).norm() < 1e-5);
    }
    std::sort(starts.begin(), starts.end());
    CHECK(starts == std::vector<long long>(s.path_from.begin(), s.path_from.end()));
    check_valid(s.output);
  }

  SECTION("ridges stay refused on a POINTS-only file; a --path-from past the points is refused") {
    BakeSettings s = euclidean(in, dir + "/ridges_out.glb");
    s.source_vertex = {0};
    s.ridges = true;
    CHECK_THROWS_WITH(bake(s), Catch::Contains("--ridges"));
    s.ridges = false;
    s.path_from = {np};
    CHECK_THROWS_WITH(bake(s), Catch::Contains(in) && Catch::Contains("--path-from 3000"));
    CHECK_FALSE(std::ifstream(s.output).good());
  }
}

TEST_CASE("bake: a glTF mixing a triangle plane and a POINTS sphere gets curves on both") {
  const std::string dir = agmap::test::scratch_dir("gltf_cloud_curves_mixed");
  const int g = 31, nv = g * g, np = 3000;
  GltfBuilder b;
  b.meshes = {{plane_prim(g)}, {sphere_prim(np, 9)}};
  b.nodes = json::array({{{"name", "plane"}, {"mesh", 0}}, parent_node(2), scaled_node(1)});
  b.roots = {0, 1};
  const std::string in = dir + "/mixed.gltf";
  b.write(in);
  const agmap::test::ValidatorReport vin = agmap::test::validate_gltf(in);

  BakeSettings s = euclidean(in, dir + "/mixed_out.glb");
  s.source_vertex = {0, nv};  // the plane's corner (0, 0, 0) and the sphere's north pole
  s.levels = {1.0, 2.0};
  s.path_from = {nv - 1, nv + 42};  // the plane's far corner and a point of the sphere
  s.curves_json = dir + "/mixed_curves.json";
  bake(s);
  const Asset a = load_asset(s.output);

  // The plane's isocontours: quarter circles round (0, 0, 0) under its own node; the sphere's:
  // latitude circles, roots of the scene.
  std::vector<WorldLine> plane_lines, sphere_lines;
  for (WorldLine& l : world_lines(a, "AG_isocontours"))
    (l.root ? sphere_lines : plane_lines).push_back(std::move(l));
  REQUIRE(plane_lines.size() == 2);
  for (const WorldLine& l : plane_lines) {
    CHECK(l.extras.is_null());
    for (const Eigen::Vector3d& p : l.points) CHECK(std::abs(p.norm() - l.values.front()) < 0.02);
  }
  check_latitude_circles(sphere_lines, s.levels);

  const std::vector<WorldLine> paths = world_lines(a, "AG_paths");
  REQUIRE(paths.size() == 2);
  int on_plane = 0, on_sphere = 0;
  for (const WorldLine& l : paths) {
    for (size_t i = 1; i < l.values.size(); ++i) CHECK(l.values[i] < l.values[i - 1]);
    if (l.root) {
      ++on_sphere;
      CHECK((l.points.back() - (kCentre + Eigen::Vector3d(0, 0, kRadius))).norm() < 1e-5);
    } else {
      ++on_plane;
      CHECK(l.points.back().norm() < 1e-6);
    }
  }
  CHECK(on_plane == 1);
  CHECK(on_sphere == 1);

  json doc;
  std::ifstream(s.curves_json) >> doc;
  int mesh_curves = 0, cloud_curves = 0;
  for (const json& c : doc["curves"]) (c.contains("cloud") ? cloud_curves : mesh_curves) += 1;
  CHECK(mesh_curves == 3);
  CHECK(cloud_curves == 3);

  const agmap::test::ValidatorReport v = agmap::test::validate_gltf(s.output);
  INFO(v.summary());
  CHECK(agmap::test::new_validator_errors(vin, v).empty());
  CHECK(v.errors == 0);
}
