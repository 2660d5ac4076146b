// The triangulation-specific OUM baseline against closed-form maps, and against TI.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "agmap/error.h"
#include "agmap/mesh/shapes.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"

using namespace agmap;

namespace {
SolverOptions ts_options() {
  SolverOptions o;
  o.kind = SolverKind::ts;
  return o;
}
}  // namespace

// Same tolerance argument as for TI (tests/solver/ti.cpp): first order, half a spacing.
TEST_CASE("ag_map ts: euclidean on a flat grid is the straight-line distance") {
  Surface s = grid_plane(60, 60);
  SpeedField f = euclidean_speed(s);
  const int src = 30 * 61 + 30;
  AGMap m = ag_map(s, f, {src}, ts_options());
  double max_err = 0;
  for (int v = 0; v < s.V.rows(); ++v)
    max_err = std::max(max_err, std::abs(m.distance[v] - (s.V.row(v) - s.V.row(src)).norm()));
  CHECK(max_err < 0.5 / 60);
  // h is the longest edge: the diagonal of a grid cell.
  CHECK(m.stats.h_max == Approx(std::sqrt(2.0) / 60));
  CHECK(m.stats.max_neighbours == 8);  // alternating diagonals: 4 to 8 edges per vertex
}

TEST_CASE("ag_map ts: l1 on a grid is |dx| + |dy|") {
  Surface s = grid_plane(40, 40);
  SpeedField f = l1_speed(s, 0);
  AGMap m = ag_map(s, f, {0}, ts_options());
  double mean_rel = 0;
  for (int v = 1; v < s.V.rows(); ++v) {
    const double exact = std::abs(s.V(v, 0) - s.V(0, 0)) + std::abs(s.V(v, 1) - s.V(0, 1));
    REQUIRE(m.distance[v] == Approx(exact).margin(0.5 / 40));
    mean_rel += std::abs(m.distance[v] - exact) / exact;
  }
  CHECK(mean_rel / double(s.V.rows() - 1) < 0.01);
}

TEST_CASE("ag_map ts: TS and TI agree on a fine regular grid") {
  // Both converge to |x - s|; on a 81 x 81 grid each is within half a spacing of it, so they
  // are within one spacing of each other, and far closer on average.
  Surface s = grid_plane(80, 80);
  SpeedField f = euclidean_speed(s);
  const int src = 10 * 81 + 60;
  AGMap ti = ag_map(s, f, {src});
  AGMap ts = ag_map(s, f, {src}, ts_options());
  double mean = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    REQUIRE(ti.distance[v] == Approx(ts.distance[v]).margin(1.0 / 80));
    mean += std::abs(ti.distance[v] - ts.distance[v]);
  }
  CHECK(mean / double(s.V.rows()) < 0.25 / 80);
}

TEST_CASE("ag_map ts: two sources, unreachable component, labels") {
  Surface g = grid_plane(20, 20);
  const int nv = int(g.V.rows());
  Surface s;
  s.V.resize(2 * nv, 3);
  s.V << g.V, g.V;
  s.V.bottomRows(nv).col(2).array() += 1.0;  // a parallel sheet, not connected
  s.F.resize(2 * g.F.rows(), 3);
  s.F << g.F, (g.F.array() + nv).matrix();
  SpeedField f = euclidean_speed(s);
  const int a = 10 * 21 + 2, b = 10 * 21 + 18;  // x = 0.1 and 0.9
  AGMap m = ag_map(s, f, {a, b}, ts_options());
  for (int v = 0; v < nv; ++v) {
    const double da = (s.V.row(v) - s.V.row(a)).norm(), db = (s.V.row(v) - s.V.row(b)).norm();
    REQUIRE(m.distance[v] == Approx(std::min(da, db)).margin(0.5 / 20));
    if (s.V(v, 0) < 0.5 - 1.0 / 20) REQUIRE(m.source_label[v] == 0);
    if (s.V(v, 0) > 0.5 + 1.0 / 20) REQUIRE(m.source_label[v] == 1);
  }
  for (int v = nv; v < 2 * nv; ++v) {
    REQUIRE(m.distance[v] == std::numeric_limits<double>::infinity());
    REQUIRE(m.source_label[v] == -1);
  }
}

TEST_CASE("ag_map ts: bad input throws agmap::Error") {
  Surface s = grid_plane(3, 3);
  SpeedField f = euclidean_speed(s);
  REQUIRE_THROWS_AS(ag_map(s, f, {}, ts_options()), Error);
  REQUIRE_THROWS_AS(ag_map(s, f, {100}, ts_options()), Error);
  AGMapSolver solver(s, f, ts_options());
  CHECK(solver.neighbourhoods().index.empty());
}

TEST_CASE("ag_map ts: on a thin cylinder no value is below the geodesic") {
  // A cylinder of radius 0.05 and length 2 in 4-8 rows: its longest edge (0.25-0.5) is longer
  // than its diameter, so the NF radius reaches the far side, whose segments projected to a
  // vertex's tangent plane land on it. On main 69ca13e values went down to 7-15% of the geodesic
  // (MRE 4.4-7.0%); the truck's wheels, 28% MRE against CGAL's exact geodesics. With the fold rule
  // (segments ending across 90 degrees skipped, x's point update in their place) none is below;
  // MRE measured 1.11-1.71%. Exact on the polygonal cylinder: unrolled, the straight line over
  // the perimeter's share of the polygon.
  for (int segments : {8, 12, 16})
    for (int rows : {4, 8}) {
      INFO(segments << " segments, " << rows << " rows");
      const double R = 0.05;
      const Surface s = cylinder(segments, rows, R, 2.0);
      const AGMap m = ag_map(s, euclidean_speed(s), {0}, ts_options());
      const double side = 2 * R * std::sin(M_PI / segments), th0 = std::atan2(s.V(0, 1), s.V(0, 0));
      double sum = 0;
      for (int v = 1; v < s.V.rows(); ++v) {
        double dth = std::abs(std::atan2(s.V(v, 1), s.V(v, 0)) - th0);
        dth = std::min(dth, 2 * M_PI - dth);
        const double exact = std::hypot(s.V(v, 2) - s.V(0, 2), dth / (2 * M_PI / segments) * side);
        INFO("vertex " << v);
        REQUIRE(m.distance[v] >= exact * (1 - 1e-9));
        sum += (m.distance[v] - exact) / exact;
      }
      CHECK(sum / double(s.V.rows() - 1) < 0.025);
    }
}
