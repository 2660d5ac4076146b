// Validation of the euclidean map against exact answers: CGAL's exact polyhedral geodesics on a
// real mesh (spot, 2930 vertices, sharing positions across its UV seams: no welding needed), where
// TI must be no worse than CGAL's heat method, and great circles on refined icospheres, where the
// error must fall with refinement.
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/geometry/reference_geodesic.h"
#include "agmap/mesh/shapes.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "support/accuracy.h"
#include "support/obj_positions.h"
#include "support/paths.h"

using namespace agmap;
using agmap::test::mean_relative_error;

TEST_CASE(
    "validation: euclidean TI on spot is no worse than the heat method against exact geodesics") {
  const Surface spot = test::read_obj_positions(test::shared_data("meshes/spot/spot.obj"));
  REQUIRE(spot.V.rows() == 2930);
  const int source = 0;
  const std::vector<double> exact = exact_geodesic_distance(spot, {source});
  const double heat = mean_relative_error(heat_method_distance(spot, {source}), exact);
  const double ti =
      mean_relative_error(ag_map(spot, euclidean_speed(spot), {source}).distance, exact);
  INFO("MRE: TI " << ti << ", heat method " << heat);
  // Measured: TI 5.6e-3, heat method 1.69e-2.
  REQUIRE(heat < 0.025);  // the reference itself is sane
  REQUIRE(ti <= heat);
  REQUIRE(ti < 8e-3);
}

TEST_CASE("validation: euclidean TI converges to great circles as the icosphere is refined") {
  std::vector<double> errors;
  for (int level : {3, 4, 5}) {  // 642, 2562, 10242 vertices
    const Surface s = icosphere(level);
    const int source = 0;
    std::vector<double> exact(s.V.rows());
    for (int v = 0; v < s.V.rows(); ++v)
      exact[v] = std::acos(std::clamp(s.V.row(v).dot(s.V.row(source)), -1.0, 1.0));
    errors.push_back(mean_relative_error(ag_map(s, euclidean_speed(s), {source}).distance, exact));
  }
  INFO("MRE at 642, 2562, 10242 vertices: " << errors[0] << ", " << errors[1] << ", " << errors[2]);
  REQUIRE(errors[1] < errors[0]);
  REQUIRE(errors[2] < errors[1]);
  // Each level halves the edge length; a first-order method would cut the error by 2 per level.
  REQUIRE(errors[2] < 0.7 * errors[0]);
  // Measured: 2.25e-3, 8.2e-4, 4.9e-4 (about 1.5x above each of these fails).
  REQUIRE(errors[0] < 3.4e-3);
  REQUIRE(errors[1] < 1.25e-3);
  REQUIRE(errors[2] < 7.5e-4);
}

namespace {

// The unit square without its open upper-right quarter (0.5, 1] x (0.5, 1], from a 40 x 40 grid:
// a planar domain with one reflex corner at (0.5, 0.5).
Surface l_shaped_domain() {
  const Surface grid = grid_plane(40, 40);
  std::vector<int> keep_face, remap(grid.V.rows(), -1);
  for (int f = 0; f < grid.F.rows(); ++f) {
    Eigen::RowVector3d c =
        (grid.V.row(grid.F(f, 0)) + grid.V.row(grid.F(f, 1)) + grid.V.row(grid.F(f, 2))) / 3;
    if (!(c.x() > 0.5 && c.y() > 0.5)) keep_face.push_back(f);
  }
  Surface s;
  s.F.resize(static_cast<int>(keep_face.size()), 3);
  int nv = 0;
  for (size_t i = 0; i < keep_face.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      int& r = remap[grid.F(keep_face[i], c)];
      if (r < 0) r = nv++;
      s.F(static_cast<int>(i), c) = r;
    }
  s.V.resize(nv, 3);
  for (int v = 0; v < grid.V.rows(); ++v)
    if (remap[v] >= 0) s.V.row(remap[v]) = grid.V.row(v);
  return s;
}

// Geodesic distance in that domain: the straight line where it stays inside, else the way round
// the reflex corner c.
double l_shaped_distance(const Eigen::RowVector3d& s, const Eigen::RowVector3d& x) {
  const Eigen::RowVector3d c(0.5, 0.5, 0);
  // t-interval of the segment s + t (x - s) strictly inside x > 0.5 and y > 0.5
  double lo = 0, hi = 1;
  for (int a = 0; a < 2; ++a) {
    const double p = s[a], d = x[a] - s[a];
    if (std::abs(d) < 1e-15) {
      if (!(p > 0.5 + 1e-12)) return (x - s).norm();
      continue;
    }
    const double t = (0.5 - p) / d;
    if (d > 0)
      lo = std::max(lo, t);
    else
      hi = std::min(hi, t);
  }
  const bool blocked = hi - lo > 1e-9;
  return blocked ? (c - s).norm() + (x - c).norm() : (x - s).norm();
}

}  // namespace

TEST_CASE(
    "validation: euclidean TI round a reflex boundary corner (no shortcut outside the surface)") {
  // Source in the lower-right arm; the upper-left arm lies in the corner's shadow. A chord across
  // the missing quarter shortcuts the geodesic there, which is what the rows' boundary visibility
  // (mesh/neighbourhood.h) prevents.
  const Surface s = l_shaped_domain();
  const int source = test::nearest_vertex(s.V, 0.75, 0.25, 0);
  std::vector<double> exact(s.V.rows());
  for (int v = 0; v < s.V.rows(); ++v) exact[v] = l_shaped_distance(s.V.row(source), s.V.row(v));
  const AGMap map = ag_map(s, euclidean_speed(s), {source});
  int shortcuts = 0;
  double worst = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    if (!(exact[v] > 0)) continue;
    const double r = (map.distance[v] - exact[v]) / exact[v];
    worst = std::min(worst, r);
    shortcuts += r < -0.01;
  }
  const double mre = mean_relative_error(map.distance, exact);
  INFO("MRE " << mre << ", worst underestimate " << worst
              << ", vertices more than 1% short: " << shortcuts);
  CHECK(mre < 1.2e-3);  // measured 6.9e-4
  CHECK(shortcuts == 0);
  // The same rows without the boundary test (normals withheld: plain eq. (4) balls) do shortcut:
  // the test above can fail.
  SolverOptions plain;
  plain.neighbourhood.boundary_visibility = false;
  const AGMap blind = ag_map(s, euclidean_speed(s), {source}, plain);
  int blind_shortcuts = 0;
  for (int v = 0; v < s.V.rows(); ++v)
    if (exact[v] > 0 && (blind.distance[v] - exact[v]) / exact[v] < -0.01) ++blind_shortcuts;
  INFO("without boundary visibility: " << blind_shortcuts << " vertices more than 1% short");
  CHECK(blind_shortcuts > 20);
}
