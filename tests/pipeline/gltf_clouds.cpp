// glTF POINTS primitives as clouds beside meshes and split across primitives (issue 9): a file
// mixing a triangle plane and a POINTS sphere bakes both (sources on either, each reaching its own
// surface), --dump-values in the input numbering, validator-clean; a sphere split into three
// primitives, or three meshes under transformed nodes, gives the map of one primitive.
#include "agmap/pipeline/gltf_clouds.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "agmap/error.h"
#include "agmap/io/accessor.h"
#include "agmap/io/asset.h"
#include "agmap/io/document.h"
#include "agmap/pipeline/bake.h"
#include "support/accuracy.h"
#include "support/gltf_builder.h"
#include "support/paths.h"
#include "support/validator.h"

using namespace agmap;
using nlohmann::json;

namespace {

using Prim = test::GltfPrimitive;
using GltfBuilder = test::GltfScene;

// n points on the unit sphere around `centre`, point 0 at the north pole; unit outward normals.
std::vector<Eigen::Vector3d> sphere_points(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> P;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p(g(rng), g(rng), g(rng));
    P.push_back(i == 0 ? Eigen::Vector3d(0, 0, 1) : p.normalized());
  }
  return P;
}

Prim points_prim(const std::vector<Eigen::Vector3d>& P, size_t from, size_t to,
                 const Eigen::Vector3d& centre, bool normals) {
  Prim p;
  for (size_t i = from; i < to; ++i)
    for (int k = 0; k < 3; ++k) {
      p.positions.push_back(static_cast<float>(P[i][k] + centre[k]));
      if (normals) p.normals.push_back(static_cast<float>(P[i][k]));
    }
  return p;
}

std::vector<double> attribute(const Asset& a, int mesh, int prim, const std::string& name) {
  const auto& attrs = a.document->json["meshes"][mesh]["primitives"][prim]["attributes"];
  REQUIRE(attrs.contains(name));
  return read_accessor(*a.document, attrs[name].get<int>(), name != "_AG_REACHED");
}

std::vector<double> read_dump(const std::string& path) {
  std::ifstream f(path);
  std::vector<double> v;
  std::string line;
  while (std::getline(f, line)) v.push_back(line == "inf" ? INFINITY : std::stod(line));
  return v;
}

// bake(s) fails with one line that names the input and says `what`, and writes no output.
void check_refused(const BakeSettings& s, const std::string& what) {
  try {
    bake(s);
    FAIL("no error");
  } catch (const Error& e) {
    const std::string m = e.what();
    CHECK(m.find(s.input) != std::string::npos);
    CHECK(m.find(what) != std::string::npos);
    CHECK(m.find('\n') == std::string::npos);
  }
  CHECK_FALSE(std::ifstream(s.output).good());
}

BakeSettings euclidean(const std::string& in, const std::string& out) {
  BakeSettings s;
  s.input = in;
  s.output = out;
  s.metric = Metric::euclidean;
  s.unreached_value = -1;
  return s;
}

}  // namespace

TEST_CASE(
    "bake: a glTF mixing a triangle plane and a POINTS sphere bakes both, sources on either") {
  const std::string dir = agmap::test::scratch_dir("gltf_clouds_mixed");
  // Mesh 0: a 31 x 31 grid on z = 0 over [0, 3]^2 (primitive 0, triangles) and, in the same mesh,
  // a POINTS sphere of radius 1 around (6, 0, 0) (primitive 1).
  const int g = 31;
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
  const int nv = g * g, np = 2500;
  const std::vector<Eigen::Vector3d> S = sphere_points(np, 3);
  const Eigen::Vector3d centre(6, 0, 0);
  GltfBuilder b;
  b.meshes = {{plane, points_prim(S, 0, np, centre, false)}};
  b.add_root(0);
  const std::string in = dir + "/mixed.gltf";
  b.write(in);

  const Asset input = load_asset(in);
  REQUIRE(input.input_vertex_count == nv);
  REQUIRE(input.point_primitives.size() == 1);
  const agmap::test::ValidatorReport vin = agmap::test::validate_gltf(in);
  // From the plane's corner (0, 0, 0) and from the sphere's north pole S[0].
  std::vector<double> exact_mesh(nv), exact_cloud(np);
  for (int v = 0; v < nv; ++v)
    exact_mesh[v] = std::hypot(plane.positions[3 * v], plane.positions[3 * v + 1]);
  for (int i = 0; i < np; ++i) exact_cloud[i] = std::acos(std::clamp(S[i].dot(S[0]), -1.0, 1.0));

  SECTION("a source on the mesh and one on the cloud: each surface reached from its own") {
    BakeSettings s = euclidean(in, dir + "/mixed_out.glb");
    s.source_vertex = {0, nv};  // the plane's corner (0, 0, 0) and the sphere's north pole
    s.dump_values = dir + "/mixed_values.txt";
    s.report = dir + "/mixed_report.json";
    bake(s);
    const Asset a = load_asset(s.output);
    const std::vector<double> u_mesh = attribute(a, 0, 0, "_AG_DISTANCE"),
                              u_cloud = attribute(a, 0, 1, "_AG_DISTANCE");
    const std::vector<double> r_mesh = attribute(a, 0, 0, "_AG_REACHED"),
                              r_cloud = attribute(a, 0, 1, "_AG_REACHED");
    REQUIRE(u_mesh.size() == static_cast<size_t>(nv));
    REQUIRE(u_cloud.size() == static_cast<size_t>(np));
    CHECK(std::count(r_mesh.begin(), r_mesh.end(), 1.0) == nv);
    CHECK(std::count(r_cloud.begin(), r_cloud.end(), 1.0) == np);
    // Measured MRE: mesh 3.1e-4 to 3.9e-4, cloud 1.01e-3 (the 0.02 of old let a 10x regression by).
    CHECK(agmap::test::mean_relative_error(u_mesh, exact_mesh) < 1e-3);
    CHECK(agmap::test::mean_relative_error(u_cloud, exact_cloud) < 2.5e-3);

    // --dump-values: every input vertex, triangle vertices then points.
    const std::vector<double> dump = read_dump(s.dump_values);
    REQUIRE(dump.size() == static_cast<size_t>(nv + np));
    for (int v = 0; v < nv; ++v) REQUIRE(dump[v] == Approx(u_mesh[v]).margin(1e-6));
    for (int i = 0; i < np; ++i) REQUIRE(dump[nv + i] == Approx(u_cloud[i]).margin(1e-6));
    json report;
    std::ifstream(s.report) >> report;
    REQUIRE(report["meshes"].size() == 2);
    CHECK(report["meshes"][1]["kind"] == "points");
    CHECK(report["meshes"][1]["sources"] == 1);

    const agmap::test::ValidatorReport v = agmap::test::validate_gltf(s.output);
    INFO(v.summary());
    CHECK(agmap::test::new_validator_errors(vin, v).empty());
    CHECK(v.errors == 0);
  }

  SECTION("a source on the cloud alone (by --source-point): the mesh stays unreached") {
    BakeSettings s = euclidean(in, dir + "/cloud_only_out.glb");
    s.source_point = {Eigen::Vector3d(6.0, 0.0, 1.01)};  // nearer the pole than any plane vertex
    s.dump_values = dir + "/cloud_only_values.txt";
    bake(s);
    const Asset a = load_asset(s.output);
    const std::vector<double> r_mesh = attribute(a, 0, 0, "_AG_REACHED"),
                              u_mesh = attribute(a, 0, 0, "_AG_DISTANCE");
    const std::vector<double> u_cloud = attribute(a, 0, 1, "_AG_DISTANCE");
    CHECK(std::count(r_mesh.begin(), r_mesh.end(), 0.0) == nv);
    CHECK(std::count(u_mesh.begin(), u_mesh.end(), -1.0) == nv);
    CHECK(u_cloud[0] == 0.0);
    const std::vector<double> dump = read_dump(s.dump_values);
    REQUIRE(dump.size() == static_cast<size_t>(nv + np));
    CHECK(dump[0] == -1.0);  // the default stand-in for unreached
    CHECK(dump[nv] == 0.0);
    CHECK(agmap::test::validate_gltf(s.output).errors == 0);
  }

  SECTION("--as-points: the plane's vertices as a cloud, and the POINTS sphere baked as well") {
    // Before, --as-points left a file's POINTS primitives out of the bake without a word.
    BakeSettings s = euclidean(in, dir + "/as_points_out.glb");
    s.as_points = true;
    s.source_vertex = {0, nv};
    s.dump_values = dir + "/as_points_values.txt";
    s.report = dir + "/as_points_report.json";
    bake(s);
    const Asset a = load_asset(s.output);
    const std::vector<double> u_mesh = attribute(a, 0, 0, "_AG_DISTANCE"),
                              u_cloud = attribute(a, 0, 1, "_AG_DISTANCE");
    REQUIRE(u_mesh.size() == static_cast<size_t>(nv));
    REQUIRE(u_cloud.size() == static_cast<size_t>(np));
    // Measured MRE: mesh 3.1e-4 to 3.9e-4, cloud 1.01e-3 (the 0.02 of old let a 10x regression by).
    CHECK(agmap::test::mean_relative_error(u_mesh, exact_mesh) < 1e-3);
    CHECK(agmap::test::mean_relative_error(u_cloud, exact_cloud) < 2.5e-3);
    const std::vector<double> dump = read_dump(s.dump_values);
    REQUIRE(dump.size() == static_cast<size_t>(nv + np));
    for (int i = 0; i < np; ++i) REQUIRE(dump[nv + i] == Approx(u_cloud[i]).margin(1e-6));
    json report;
    std::ifstream(s.report) >> report;
    REQUIRE(report["meshes"].size() == 2);
    CHECK(report["meshes"][1]["kind"] == "points");
    CHECK(report["seconds"]["solve"].get<double>() > 0);
    const agmap::test::ValidatorReport v = agmap::test::validate_gltf(s.output);
    INFO(v.summary());
    CHECK(agmap::test::new_validator_errors(vin, v).empty());
  }

  SECTION("--source-attribute marks sources on triangle and on POINTS primitives") {
    // The same sources as the first section (the plane's corner, the sphere's pole), painted.
    GltfBuilder painted = b;
    painted.meshes[0][0].source.assign(nv, 0.0f);
    painted.meshes[0][0].source[0] = 1.0f;
    painted.meshes[0][1].source.assign(np, 0.0f);
    painted.meshes[0][1].source[0] = 1.0f;
    const std::string pin = dir + "/painted.gltf";
    painted.write(pin);
    BakeSettings s = euclidean(pin, dir + "/painted_out.glb");
    s.source_attribute = "_SOURCE";
    s.dump_values = dir + "/painted_values.txt";
    bake(s);
    const std::vector<double> dump = read_dump(s.dump_values);
    REQUIRE(dump.size() == static_cast<size_t>(nv + np));
    CHECK(dump[0] == 0.0);
    CHECK(dump[nv] == 0.0);
    std::vector<double> u_mesh(dump.begin(), dump.begin() + nv),
        u_cloud(dump.begin() + nv, dump.end());
    // Measured MRE: mesh 3.1e-4 to 3.9e-4, cloud 1.01e-3 (the 0.02 of old let a 10x regression by).
    CHECK(agmap::test::mean_relative_error(u_mesh, exact_mesh) < 1e-3);
    CHECK(agmap::test::mean_relative_error(u_cloud, exact_cloud) < 2.5e-3);

    // An attribute no primitive has: one line naming the file, no output.
    BakeSettings missing = euclidean(pin, dir + "/missing_out.glb");
    missing.source_attribute = "_NO_SUCH";
    check_refused(missing, "no triangle or POINTS primitive has the attribute");
  }

  SECTION("a source number past the points is refused, naming the file, with no output") {
    BakeSettings s = euclidean(in, dir + "/bad_out.glb");
    s.source_vertex = {nv + np};
    check_refused(s, "out of range");
  }
}

TEST_CASE(
    "bake: a sphere cloud split into three POINTS primitives or meshes gives the map of one "
    "primitive") {
  const std::string dir = agmap::test::scratch_dir("gltf_clouds_split");
  const int np = 3000;
  const std::vector<Eigen::Vector3d> S = sphere_points(np, 11);
  const Eigen::Vector3d zero(0, 0, 0);
  // The split: three unequal parts, the source (point 0) in the first.
  const size_t cut1 = 900, cut2 = 2100;

  auto bake_u = [&](const GltfBuilder& b, const std::string& name, PointCloudGrouping grouping) {
    const std::string in = dir + "/" + name + ".gltf", out = dir + "/" + name + "_out.glb";
    b.write(in);
    BakeSettings s = euclidean(in, out);
    s.source_vertex = {0};
    s.point_clouds = grouping;
    s.dump_values = dir + "/" + name + ".txt";
    bake(s);
    const agmap::test::ValidatorReport v = agmap::test::validate_gltf(out);
    INFO(v.summary());
    CHECK(v.errors == 0);
    return read_dump(s.dump_values);
  };

  GltfBuilder one;
  one.meshes = {{points_prim(S, 0, np, zero, false)}};
  one.add_root(0);
  const std::vector<double> u1 = bake_u(one, "one", PointCloudGrouping::scene);
  std::vector<double> exact(np);
  for (int i = 0; i < np; ++i) exact[i] = std::acos(std::clamp(S[i].dot(S[0]), -1.0, 1.0));
  REQUIRE(agmap::test::mean_relative_error(u1, exact) < 2.5e-3);  // measured 9.9e-4

  GltfBuilder three;  // one mesh, three primitives
  three.meshes = {{points_prim(S, 0, cut1, zero, false), points_prim(S, cut1, cut2, zero, false),
                   points_prim(S, cut2, np, zero, false)}};
  three.add_root(0);
  SECTION("three primitives of one mesh: the same points in the same order, the same map") {
    for (PointCloudGrouping grouping : {PointCloudGrouping::scene, PointCloudGrouping::mesh}) {
      const std::vector<double> u3 = bake_u(three, "three", grouping);
      REQUIRE(u3.size() == u1.size());
      for (int i = 0; i < np; ++i) REQUIRE(u3[i] == u1[i]);
    }
  }
  SECTION("--point-clouds primitive: only the source's primitive is reached") {
    const std::vector<double> u3 = bake_u(three, "three_apart", PointCloudGrouping::primitive);
    REQUIRE(u3.size() == u1.size());
    CHECK(std::all_of(u3.begin(), u3.begin() + cut1, [](double u) { return u >= 0; }));
    CHECK(std::all_of(u3.begin() + cut1, u3.end(), [](double u) { return u == -1.0; }));
  }
  SECTION(
      "three meshes under rotated, scaled, moved nodes: the scene cloud in world space, with "
      "normals") {
    // Node k maps stored positions x to world A_k x + t_k; store A_k^-1 (p - t_k) so that the world
    // points are the sphere's again.
    GltfBuilder moved;
    std::vector<Eigen::Affine3d> T;
    for (int k = 0; k < 3; ++k) {
      Eigen::Affine3d t = Eigen::Affine3d::Identity();
      t.translate(Eigen::Vector3d(k - 1.0, 2.0 * k, 0.5));
      t.rotate(Eigen::AngleAxisd(0.7 * (k + 1), Eigen::Vector3d(1, 2, 3 - k).normalized()));
      t.scale(k == 1 ? 2.0 : 0.5);
      T.push_back(t);
    }
    const size_t from[3] = {0, cut1, cut2}, to[3] = {cut1, cut2, static_cast<size_t>(np)};
    for (int k = 0; k < 3; ++k) {
      Prim p;
      const Eigen::Affine3d inv = T[k].inverse();
      const Eigen::Matrix3d n_back = T[k].linear().transpose();  // normals: (A^-T)^-1 = A^T
      for (size_t i = from[k]; i < to[k]; ++i) {
        const Eigen::Vector3d x = inv * S[i], n = (n_back * S[i]).normalized();
        for (int c = 0; c < 3; ++c)
          p.positions.push_back(static_cast<float>(x[c])),
              p.normals.push_back(static_cast<float>(n[c]));
      }
      moved.meshes.push_back({p});
      const Eigen::Matrix4d m = T[k].matrix();
      moved.add_root(k, std::vector<double>(m.data(), m.data() + 16));
    }
    // The same cloud with its normals given, in one primitive.
    GltfBuilder one_n;
    one_n.meshes = {{points_prim(S, 0, np, zero, true)}};
    one_n.add_root(0);
    const std::vector<double> u1n = bake_u(one_n, "one_normals", PointCloudGrouping::scene);
    const std::vector<double> um = bake_u(moved, "moved", PointCloudGrouping::scene);
    REQUIRE(um.size() == u1n.size());
    double worst = 0;
    for (int i = 0; i < np; ++i) worst = std::max(worst, std::abs(um[i] - u1n[i]));
    CHECK(worst < 1e-3);  // float storage of the moved points: world positions agree to ~1e-7
    CHECK(agmap::test::mean_relative_error(um, exact) < 2.5e-3);  // measured 9.9e-4
  }
  SECTION(
      "a mesh instanced twice cannot join a scene cloud: a one-line error naming the file; mesh "
      "works") {
    GltfBuilder twice = one;
    twice.add_root(
        0, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1});  // one already holds the first
    const std::string in = dir + "/twice.gltf";
    twice.write(in);
    BakeSettings s = euclidean(in, dir + "/twice_out.glb");
    s.source_vertex = {0};
    try {
      bake(s);
      FAIL("no error");
    } catch (const Error& e) {
      const std::string m = e.what();
      CHECK(m.find(in) != std::string::npos);
      CHECK(m.find("instanced by 2 nodes") != std::string::npos);
    }
    CHECK_FALSE(std::ifstream(s.output).good());
    const std::vector<double> u = bake_u(twice, "twice_mesh", PointCloudGrouping::mesh);
    for (int i = 0; i < np; ++i) REQUIRE(u[i] == u1[i]);
  }
}
