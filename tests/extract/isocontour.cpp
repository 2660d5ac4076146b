#include "agmap/extract/isocontour.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "agmap/mesh/shapes.h"
#include "analytic.h"

using namespace agmap;
using namespace agmap::test;

TEST_CASE("evenly_spaced_levels: strictly inside the reached range") {
  const std::vector<double> u{1.0, 5.0, std::numeric_limits<double>::infinity(), 3.0};
  const std::vector<double> levels = evenly_spaced_levels(u, 3);
  REQUIRE(levels.size() == 3);
  CHECK(levels[0] == Approx(2.0));
  CHECK(levels[1] == Approx(3.0));
  CHECK(levels[2] == Approx(4.0));
  CHECK(evenly_spaced_levels({2.0, 2.0}, 4).empty());
  CHECK(evenly_spaced_levels(u, 0).empty());
}

TEST_CASE("isocontours: every point lies on its level") {
  const Surface s = icosphere(3);
  const AnalyticMap m = sphere_map(s, 0, 1.0);
  IsocontourOptions options;
  options.count = 7;
  const std::vector<Curve> curves = isocontours(s, m.distance, options);
  REQUIRE(curves.size() >= 7);
  int points = 0;
  for (const Curve& c : curves) {
    REQUIRE(c.points.size() == c.values.size());
    CHECK(c.kind == CurveKind::isocontour);
    for (size_t i = 0; i < c.points.size(); ++i) {
      CHECK(c.values[i] == c.level);
      const SurfacePoint p = locate(s, c.points[i]);
      CHECK((p.position - c.points[i]).norm() < 1e-12);  // on the surface
      CHECK(interpolate(s, m.distance, p) == Approx(c.level).margin(1e-9));
      ++points;
    }
  }
  CHECK(points > 100);
}

TEST_CASE("isocontours: circles of the right radius on a sphere around a pole") {
  const Surface s = icosphere(4);
  const int pole = 5;
  const AnalyticMap m = sphere_map(s, pole, 1.0);
  const Eigen::Vector3d p = s.V.row(pole).normalized();
  IsocontourOptions options;
  options.levels = {0.3, 0.8, 1.5, 2.4};
  const std::vector<Curve> curves = isocontours(s, m.distance, options);
  // One closed curve per level, nothing else: no gaps break a circle, nothing is doubled.
  REQUIRE(curves.size() == 4);
  for (size_t k = 0; k < curves.size(); ++k) {
    const Curve& c = curves[k];
    CHECK(c.closed);
    CHECK(c.level == options.levels[k]);
    double worst = 0;
    for (const Eigen::Vector3d& x : c.points)
      worst = std::max(worst, std::abs(std::acos(x.normalized().dot(p)) - c.level));
    // Points sit on chords; the linear interpolant of the exact distance is off by O(h^2).
    CHECK(worst < 3e-3);
    CHECK(curve_length(c) == Approx(2 * kPi * std::sin(c.level)).epsilon(0.01));
  }
}

TEST_CASE("isocontour: vertices exactly on the level make one clean polyline") {
  const Surface s = grid_plane(10, 10);
  std::vector<double> u(s.V.rows());
  for (int v = 0; v < s.V.rows(); ++v) u[v] = s.V(v, 0);
  const double level = s.V(3, 0);  // a grid column: every vertex of it lies exactly on the level
  REQUIRE(level > 0.2);
  const std::vector<Curve> curves = isocontour(s, u, level);
  REQUIRE(curves.size() == 1);
  const Curve& c = curves[0];
  CHECK_FALSE(c.closed);
  CHECK(c.points.size() == 11);  // one point per vertex of the column, no duplicates
  for (const Eigen::Vector3d& x : c.points) CHECK(x.x() == level);
  CHECK(curve_length(c) == Approx(1.0).margin(1e-12));
  // Larger u to the left seen from +z: walking in -y keeps +x on the left.
  CHECK(c.points.back().y() < c.points.front().y());
}

TEST_CASE("isocontour: a circle on a plane closes with no gaps, larger u outside") {
  const Surface s = grid_plane(40, 40);
  std::vector<double> u(s.V.rows());
  const Eigen::Vector3d centre(0.5, 0.5, 0);
  for (int v = 0; v < s.V.rows(); ++v) u[v] = (s.V.row(v).transpose() - centre).norm();
  const std::vector<Curve> curves = isocontour(s, u, 0.3);
  REQUIRE(curves.size() == 1);
  const Curve& c = curves[0];
  CHECK(c.closed);
  for (const Eigen::Vector3d& x : c.points) {
    CHECK((x - centre).norm() <= 0.3 + 1e-12);  // chords of a convex function's level lie inside
    CHECK((x - centre).norm() > 0.3 - 1e-3);
  }
  // Larger u on the left means the curve runs clockwise seen from +z: negative signed area.
  double area = 0;
  for (size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3d& a = c.points[i];
    const Eigen::Vector3d& b = c.points[(i + 1) % c.points.size()];
    area += 0.5 * (a.x() * b.y() - b.x() * a.y());
  }
  CHECK(area == Approx(-kPi * 0.09).epsilon(0.01));
}

TEST_CASE("isocontour: contours end where the map is unreached") {
  const Surface s = grid_plane(10, 10);
  std::vector<double> u(s.V.rows());
  for (int v = 0; v < s.V.rows(); ++v)
    u[v] = s.V(v, 1) > 0.55 ? std::numeric_limits<double>::infinity() : s.V(v, 0);
  const std::vector<Curve> curves = isocontour(s, u, 0.45);
  REQUIRE(curves.size() == 1);
  CHECK_FALSE(curves[0].closed);
  for (const Eigen::Vector3d& x : curves[0].points) CHECK(x.y() <= 0.5 + 1e-12);
  CHECK(curve_length(curves[0]) == Approx(0.5).margin(1e-9));
}

TEST_CASE("isocontours: a wrong-sized map is an error") {
  const Surface s = grid_plane(2, 2);
  CHECK_THROWS_AS(isocontours(s, std::vector<double>(3, 0.0)), Error);
}
