// Validation on the paper's Section 6.1 surfaces: the l1 metric on random points of the unit
// square and of the bent cylinder, whose exact maps are closed forms. Small point sets (3000) keep
// this to seconds; tools/bench runs the 22K-point tables.
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/geometry/sampled_surfaces.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "support/accuracy.h"

using namespace agmap;
using agmap::test::mean_relative_error;
using agmap::test::random_plane;

namespace {

constexpr double kPi = 3.14159265358979323846;

SolverOptions with_kind(SolverKind kind) {
  SolverOptions o;
  o.kind = kind;
  return o;
}

}  // namespace

// The paper's Fig. 7 compares TI with eq. (4)'s single h = max_i h_i against TS, and the issue
// asks the same of agmap's default per-vertex h_i, whose interior rows are smaller than the paper's
// max (boundary vertices set the max). Without front chords (solver/front_chords.h) the default
// was 1.3x TS's error here (2.6e-4 against 2.0e-4); with them 1.93e-4 (global h 4.3e-5).
TEST_CASE(
    "validation: l1 on a random plane is |dx| + |dy|, TI within 0.5% and no worse than TS, with "
    "global and per-vertex h") {
  const Surface plane = random_plane();
  const int source = agmap::test::nearest_vertex(plane.V, 0.5, 0.5, 0);
  std::vector<double> exact(plane.V.rows());
  for (int v = 0; v < plane.V.rows(); ++v)
    exact[v] =
        std::abs(plane.V(v, 0) - plane.V(source, 0)) + std::abs(plane.V(v, 1) - plane.V(source, 1));
  const SpeedField speed = l1_speed(plane, 0);
  SolverOptions paper = with_kind(SolverKind::ti);
  paper.neighbourhood.per_vertex = false;
  const double ti = mean_relative_error(ag_map(plane, speed, {source}, paper).distance, exact);
  const double ti_local = mean_relative_error(
      ag_map(plane, speed, {source}, with_kind(SolverKind::ti)).distance, exact);
  const double ts = mean_relative_error(
      ag_map(plane, speed, {source}, with_kind(SolverKind::ts)).distance, exact);
  INFO("TI (global h) MRE " << ti << ", TI (per-vertex h) MRE " << ti_local << ", TS MRE " << ts);
  REQUIRE(ti < 0.005);
  REQUIRE(ti <= ts);
  REQUIRE(ti_local < 0.005);
  REQUIRE(ti_local <= ts);
}

TEST_CASE("validation: l1 on the bent cylinder is |dz| + R |dtheta|, TI within 2%") {
  const BentCylinder cyl = bent_cylinder(random_plane());
  const Surface& s = cyl.surface;
  const int source = agmap::test::nearest_vertex(s.V, cyl.radius, 0, 0.5);  // theta = 0, mid-height
  const double theta0 = std::atan2(s.V(source, 1), s.V(source, 0));
  std::vector<double> exact(s.V.rows());
  for (int v = 0; v < s.V.rows(); ++v) {
    double dtheta = std::abs(std::atan2(s.V(v, 1), s.V(v, 0)) - theta0);
    dtheta = std::min(dtheta, 2 * kPi - dtheta);  // around either way: the seam is stitched
    exact[v] = std::abs(s.V(v, 2) - s.V(source, 2)) + cyl.radius * dtheta;
  }
  const SpeedField speed = l1_speed(s, 2);  // e1 = the axis, e2 = the circumference
  const AGMap map = ag_map(s, speed, {source}, with_kind(SolverKind::ti));
  const double ti = mean_relative_error(map.distance, exact);
  INFO("TI MRE " << ti);
  REQUIRE(ti < 0.02);
  // The farthest vertex, half-way round at the far rim (about 0.5 + pi R = 1), arrives in time:
  // the front went both ways round the stitched seam. 5%: at 3000 points h is about 0.9 R, and
  // projecting onto tangent planes shortens arcs (R sin theta for R theta); the bench's 22K rows
  // show it shrinking with h.
  REQUIRE(*std::max_element(map.distance.begin(), map.distance.end()) ==
          Approx(*std::max_element(exact.begin(), exact.end())).epsilon(0.05));
}
