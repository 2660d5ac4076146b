// The TI solver on precomputed neighbourhoods: point clouds (no faces) and shared rows.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <utility>
#include <vector>

#include "agmap/error.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/shapes.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"

using namespace agmap;

namespace {

// All vertices within straight-line distance r of each vertex, nearest first, the vertex itself
// excluded (brute force: the test clouds are small). radius is left empty when `with_radius` is
// false so that the solver derives it.
Neighbourhoods euclidean_balls(const RowMatrixX3d& V, double r, bool with_radius = true) {
  const int nv = int(V.rows());
  Neighbourhoods nb;
  nb.offsets.assign(nv + 1, 0);
  std::vector<std::pair<double, int>> row;
  for (int v = 0; v < nv; ++v) {
    row.clear();
    for (int w = 0; w < nv; ++w) {
      const double d = (V.row(v) - V.row(w)).norm();
      if (w != v && d <= r) row.emplace_back(d, w);
    }
    std::sort(row.begin(), row.end());
    for (const auto& [d, w] : row) {
      nb.index.push_back(w);
      nb.distance.push_back(float(d));
    }
    nb.offsets[v + 1] = int(nb.index.size());
  }
  if (with_radius) nb.radius.assign(nv, r);
  return nb;
}

Surface cloud_of(const Surface& s) {
  Surface c;
  c.V = s.V;  // F stays empty
  return c;
}

}  // namespace

TEST_CASE("ag_map ti: a grid plane as a point cloud gives the mesh's euclidean map") {
  // 41 x 41 grid, spacing 1/40; the mesh's own rows have radius about sigma = 4 spacings
  // (eq. 4 with n_i = 64), so the cloud uses r = 4 / 40. The two maps come from different row
  // radii near the border (the mesh's h_i grows there), so they agree to a small fraction of a
  // spacing rather than exactly; both are held to the mesh test's straight-line bounds.
  const Surface mesh = grid_plane(40, 40);
  const Surface cloud = cloud_of(mesh);
  const SpeedField f = euclidean_speed(mesh);  // normals of the plane; the cloud has no faces
  const int src = 20 * 41 + 13;
  const AGMap on_mesh = ag_map(mesh, f, {src});
  const AGMap on_cloud = ag_map(cloud, f, euclidean_balls(cloud.V, 4.0 / 40), {src});
  double max_diff = 0, max_err = 0, mean_rel = 0;
  for (int v = 0; v < mesh.V.rows(); ++v) {
    REQUIRE(std::isfinite(on_cloud.distance[v]));
    const double exact = (mesh.V.row(v) - mesh.V.row(src)).norm();
    max_diff = std::max(max_diff, std::abs(on_cloud.distance[v] - on_mesh.distance[v]));
    max_err = std::max(max_err, std::abs(on_cloud.distance[v] - exact));
    if (v != src) mean_rel += std::abs(on_cloud.distance[v] - exact) / exact;
  }
  mean_rel /= double(mesh.V.rows() - 1);
  CHECK(max_diff < 0.1 / 40);
  CHECK(max_err < 0.5 / 40);
  CHECK(mean_rel < 0.005);
  CHECK(on_cloud.stats.fallback_accepts == 0);
  CHECK(on_cloud.stats.h_max == Approx(0.1));
  CHECK(on_cloud.stats.mean_neighbours > 20);
  // Directions point back toward the source, as on the mesh.
  for (int v = 0; v < mesh.V.rows(); ++v) {
    if (v == src) continue;
    const Eigen::Vector3d back = (mesh.V.row(src) - mesh.V.row(v)).normalized();
    REQUIRE(on_cloud.direction.row(v).dot(back) > 0.9);
  }
}

TEST_CASE(
    "ag_map ti: the mesh's own neighbourhoods through the precomputed entry give the same map") {
  // Sharing rows between stages must not change the answer: identical rows, identical map.
  const Surface s = icosphere(3);
  const SpeedField f = euclidean_speed(s);
  // The solver shapes its rows with the speed's normals (neighbourhood.h); so does this caller.
  NeighbourhoodOptions no;
  no.keep_distance = false;
  const Neighbourhoods nb = geodesic_neighbourhoods(s, vertex_adjacency(s), no, &f.normal);
  const AGMap a = ag_map(s, f, {5});
  AGMapSolver solver(s, f, nb);
  const AGMap b = solver.solve({5});
  REQUIRE(a.distance.size() == b.distance.size());
  for (size_t v = 0; v < a.distance.size(); ++v) REQUIRE(a.distance[v] == b.distance[v]);
  CHECK(a.stats.h_max == b.stats.h_max);
  CHECK(a.stats.updates == b.stats.updates);
  CHECK(solver.neighbourhoods().index == nb.index);
}

TEST_CASE("ag_map ti: a sphere point cloud against the great-circle distance") {
  // Icosphere of 2562 vertices, area per vertex 4 pi / 2562, so eq. (4)'s h with sigma = 4 is
  // about 4 * 0.07 = 0.28; radius derived by the solver (left empty). Normals come from the
  // speed field alone. Bounds as the mesh test's: 0.031 max, 0.5% mean relative.
  const Surface mesh = icosphere(4);
  const Surface cloud = cloud_of(mesh);
  SpeedField f;
  f.metric = Metric::euclidean;
  f.normal = mesh.V.rowwise().normalized();  // the exact normals: no faces are needed
  axis_tangent_frames(f.normal, 0, f.e1, f.e2);
  const AGMap m = ag_map(cloud, f, euclidean_balls(cloud.V, 0.28, false), {0});
  const Eigen::Vector3d p = mesh.V.row(0).normalized();
  double max_err = 0, mean_rel = 0;
  for (int v = 0; v < mesh.V.rows(); ++v) {
    const double exact = std::acos(std::clamp(p.dot(mesh.V.row(v).normalized()), -1.0, 1.0));
    REQUIRE(std::isfinite(m.distance[v]));
    max_err = std::max(max_err, std::abs(m.distance[v] - exact));
    if (v != 0) mean_rel += std::abs(m.distance[v] - exact) / exact;
  }
  mean_rel /= double(mesh.V.rows() - 1);
  CHECK(max_err < 0.031);
  CHECK(mean_rel < 0.005);
  CHECK(m.stats.h_max <= 0.28);
  CHECK(m.stats.h_max > 0.25);
}

TEST_CASE("ag_map ti: precomputed neighbourhoods that break the contract throw agmap::Error") {
  const Surface mesh = grid_plane(4, 4);
  const Surface cloud = cloud_of(mesh);
  const SpeedField f = euclidean_speed(mesh);
  const Neighbourhoods good = euclidean_balls(cloud.V, 0.6);
  CHECK_NOTHROW(AGMapSolver(cloud, f, good));
  Neighbourhoods short_rows = good;
  short_rows.offsets.pop_back();
  CHECK_THROWS_AS(AGMapSolver(cloud, f, short_rows), Error);
  Neighbourhoods self = good;
  self.index[0] = 0;  // row 0 names vertex 0 itself
  CHECK_THROWS_AS(AGMapSolver(cloud, f, self), Error);
  Neighbourhoods outside = good;
  outside.index.back() = int(cloud.V.rows());
  CHECK_THROWS_AS(AGMapSolver(cloud, f, outside), Error);
  Neighbourhoods bad_radius = good;
  bad_radius.radius.pop_back();
  CHECK_THROWS_AS(AGMapSolver(cloud, f, bad_radius), Error);
  SolverOptions ts;
  ts.kind = SolverKind::ts;
  CHECK_THROWS_AS(AGMapSolver(cloud, f, good, ts), Error);
  CHECK_THROWS_AS(AGMapSolver(cloud, f, ts), Error);  // TS without faces
  SpeedField short_field = f;
  short_field.normal.conservativeResize(3, 3);
  CHECK_THROWS_AS(AGMapSolver(cloud, short_field, good), Error);
}
