// The extractors on maps from the real solver (TI, euclidean speed) rather than analytic ones:
// the same known answers, with tolerances for the solver's own error.
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/extract/isocontour.h"
#include "agmap/extract/medial_axis.h"
#include "agmap/extract/path.h"
#include "agmap/extract/sources.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "analytic.h"

using namespace agmap;
using namespace agmap::test;

TEST_CASE("ag_paths: on the TI solver's euclidean map of a plane, straight to the source") {
  const Surface s = grid_plane(30, 30);
  const double h = 1.0 / 30;
  const int source = 15 * 31 + 15;
  REQUIRE(s.V.row(source).isApprox(Eigen::RowVector3d(0.5, 0.5, 0)));
  const AGMap map = ag_map(s, euclidean_speed(s), {source});
  const std::vector<int> queries = spread_query_vertices(s, map.distance, 10);
  REQUIRE(queries.size() == 10);
  double worst = 0;
  for (const Curve& c : ag_paths(s, {&map.distance, &map.direction}, queries)) {
    CHECK(c.source == source);
    REQUIRE(c.points.size() >= 2);
    CHECK(c.points.back() == Eigen::Vector3d(s.V.row(source)));
    for (size_t i = 1; i < c.values.size(); ++i) CHECK(c.values[i] < c.values[i - 1]);
    for (const Eigen::Vector3d& p : c.points)
      worst = std::max(worst, segment_distance(p, c.points.front(), c.points.back()));
  }
  INFO("largest deviation from the straight line: " << worst / h << " edges");
  CHECK(worst < 0.5 * h);
}

TEST_CASE("isocontours: on the TI solver's map of a sphere, circles around the pole") {
  const Surface s = icosphere(3);
  const AGMap map = ag_map(s, euclidean_speed(s), {0});
  const Eigen::Vector3d pole = s.V.row(0).normalized();
  // The contours can be no better than the map at the vertices: measure the solver's error first.
  double vertex_error = 0;
  for (int v = 0; v < s.V.rows(); ++v)
    vertex_error =
        std::max(vertex_error,
                 std::abs(map.distance[v] -
                          std::acos(std::clamp(s.V.row(v).normalized().dot(pole), -1.0, 1.0))));
  INFO("solver's largest vertex error: " << vertex_error);
  IsocontourOptions options;
  options.levels = {0.5, 1.2, 2.0};
  const std::vector<Curve> curves = isocontours(s, map.distance, options);
  REQUIRE(curves.size() == 3);
  for (const Curve& c : curves) {
    CHECK(c.closed);
    double worst = 0;
    for (const Eigen::Vector3d& p : c.points)
      worst = std::max(worst, std::abs(std::acos(p.normalized().dot(pole)) - c.level));
    INFO("level " << c.level << ": largest angular error " << worst);
    CHECK(worst < vertex_error + 0.01);  // plus the chord error of edges about 0.15 long
    CHECK(curve_length(c) == Approx(2 * kPi * std::sin(c.level)).epsilon(0.03));
  }
}

TEST_CASE("medial_axis: on the TI solver's labels of a rectangle's boundary, the mid-line") {
  const Surface s = grid_plane(40, 20, 2.0, 1.0);
  const double h = 0.05;
  const std::vector<int> rim = boundary_vertices(s);
  const AGMap map = ag_map(s, euclidean_speed(s), rim);
  const std::vector<Curve> axis =
      medial_axis(s, map.distance, map.direction, map.source_label, rim);  // direction_angle
  REQUIRE(!axis.empty());
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> skeleton{
      {{0.5, 0.5, 0}, {1.5, 0.5, 0}},
      {{0, 0, 0}, {0.5, 0.5, 0}},
      {{0, 1, 0}, {0.5, 0.5, 0}},
      {{2, 0, 0}, {1.5, 0.5, 0}},
      {{2, 1, 0}, {1.5, 0.5, 0}}};
  double worst = 0, midline = std::numeric_limits<double>::infinity();
  for (const Curve& c : axis)
    for (const Eigen::Vector3d& p : c.points) {
      double d = std::numeric_limits<double>::infinity();
      for (const auto& seg : skeleton) d = std::min(d, segment_distance(p, seg.first, seg.second));
      worst = std::max(worst, d);
      midline = std::min(midline, std::abs(p.x() - 1.0) + std::abs(p.y() - 0.5));
    }
  INFO("farthest axis point from the skeleton: " << worst / h << " edges");
  // Measured 2.0 edges: the solver's directions near the axis are less clean than exact ones
  // (0.71 edges on the exact map), and the axis comes out in several pieces.
  CHECK(worst < 2.5 * h);
  CHECK(midline < h);  // the centre of the rectangle is on the axis
}
