#include "agmap/geometry/sampled_surfaces.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <set>

#include "agmap/error.h"
#include "agmap/mesh/adjacency.h"

using namespace agmap;

namespace {

double signed_xy_area(const Surface& s, int f) {
  const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

double area_3d(const Surface& s) {
  double total = 0;
  for (int f = 0; f < s.F.rows(); ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    total += 0.5 * (b - a).cross(c - a).norm();
  }
  return total;
}

// Every interior edge has exactly two faces that run it in opposite directions; returns the number
// of edges with one face (the boundary), or -1 if the mesh is not an oriented manifold.
int boundary_edges(const Surface& s) {
  std::map<std::pair<int, int>, int> directed;
  for (int f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (++directed[{s.F(f, c), s.F(f, (c + 1) % 3)}] > 1) return -1;
  int boundary = 0;
  for (const auto& [e, count] : directed)
    if (!directed.count({e.second, e.first})) ++boundary;
  return boundary;
}

long euler(const Surface& s) {
  Adjacency a = vertex_adjacency(s);
  return static_cast<long>(s.V.rows()) - static_cast<long>(a.neighbors.size() / 2) +
         static_cast<long>(s.F.rows());
}

double min_angle_degrees(const Surface& s) {
  double worst = 180;
  for (int f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d p = s.V.row(s.F(f, c)), q = s.V.row(s.F(f, (c + 1) % 3)),
                            r = s.V.row(s.F(f, (c + 2) % 3));
      const Eigen::Vector3d u = q - p, v = r - p;
      worst = std::min(worst, std::atan2(u.cross(v).norm(), u.dot(v)) * 180 / 3.14159265358979);
    }
  return worst;
}

}  // namespace

TEST_CASE("sample_unit_square: counts, corners, mirrored sides, determinism") {
  SquareSampleOptions o;
  o.count = 2000;
  const RowMatrixX2d p = sample_unit_square(o);
  REQUIRE(p.rows() == 2000);
  REQUIRE(p.minCoeff() >= 0.0);
  REQUIRE(p.maxCoeff() <= 1.0);
  const int k = 45;  // round(sqrt(2000))
  std::set<std::pair<double, double>> corners;
  int left = 0, right = 0, bottom = 0, top = 0;
  std::set<double> left_y, right_y;
  for (int i = 0; i < p.rows(); ++i) {
    const double x = p(i, 0), y = p(i, 1);
    if ((x == 0 || x == 1) && (y == 0 || y == 1)) corners.insert({x, y});
    if (x == 0) left_y.insert(y), ++left;
    if (x == 1) right_y.insert(y), ++right;
    if (y == 0 && x > 0 && x < 1) ++bottom;
    if (y == 1 && x > 0 && x < 1) ++top;
  }
  REQUIRE(corners.size() == 4);
  REQUIRE(left == k + 2);
  REQUIRE(right == k + 2);
  REQUIRE(bottom == k);
  REQUIRE(top == k);
  REQUIRE(left_y == right_y);
  // The right side comes last, so dropping it leaves the other ids unchanged.
  for (int i = 0; i < k + 2; ++i) REQUIRE(p(p.rows() - 1 - i, 0) == 1.0);
  REQUIRE(sample_unit_square(o) == p);
  o.seed = 2;
  REQUIRE(sample_unit_square(o) != p);
  o.count = 10;
  REQUIRE_THROWS_AS(sample_unit_square(o), Error);
}

TEST_CASE("delaunay_plane: a counter-clockwise disk of unit area on the given points") {
  SquareSampleOptions o;
  o.count = 3000;
  const RowMatrixX2d p = sample_unit_square(o);
  const Surface s = delaunay_plane(p);
  REQUIRE(s.V.rows() == 3000);
  for (int i = 0; i < p.rows(); ++i) {
    REQUIRE(s.V(i, 0) == p(i, 0));
    REQUIRE(s.V(i, 1) == p(i, 1));
    REQUIRE(s.V(i, 2) == 0.0);
  }
  double total = 0;
  for (int f = 0; f < s.F.rows(); ++f) {
    REQUIRE(signed_xy_area(s, f) > 0);
    total += signed_xy_area(s, f);
  }
  REQUIRE(total == Approx(1.0).epsilon(1e-12));
  const int b = 4 * 55 + 4;  // the boundary has one edge per boundary sample: k = 55 per side
  REQUIRE(boundary_edges(s) == b);
  // Euler: a triangulated disk with V vertices and b boundary vertices has 2V - b - 2 triangles.
  REQUIRE(s.F.rows() == 2 * 3000 - b - 2);
  REQUIRE(euler(s) == 1);
  RowMatrixX2d twice(2, 2);
  twice << 0.5, 0.5, 0.5, 0.5;
  REQUIRE_THROWS_AS(delaunay_plane(twice), Error);
}

TEST_CASE("skinny_retriangulation: same points, valid flips, much skinnier triangles") {
  SquareSampleOptions o;
  o.count = 3000;
  const Surface plane = delaunay_plane(sample_unit_square(o));
  const SkinnyResult skinny = skinny_retriangulation(plane);
  const Surface& s = skinny.surface;
  REQUIRE(s.V == plane.V);
  REQUIRE(s.F.rows() == plane.F.rows());
  // Many of the roughly 3V interior edges flipped.
  REQUIRE(skinny.flips > 3000);
  double total = 0;
  for (int f = 0; f < s.F.rows(); ++f) {
    REQUIRE(signed_xy_area(s, f) > 0);
    total += signed_xy_area(s, f);
  }
  REQUIRE(total == Approx(1.0).epsilon(1e-12));
  REQUIRE(boundary_edges(s) == boundary_edges(plane));
  REQUIRE(euler(s) == 1);
  // Delaunay maximises the smallest angle; the flips must have made it far worse.
  REQUIRE(min_angle_degrees(s) < 0.5 * min_angle_degrees(plane));
  // The face sets differ, not just their order.
  std::set<std::set<int>> a, b;
  for (int f = 0; f < s.F.rows(); ++f) {
    a.insert({plane.F(f, 0), plane.F(f, 1), plane.F(f, 2)});
    b.insert({s.F(f, 0), s.F(f, 1), s.F(f, 2)});
  }
  std::vector<std::set<int>> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  REQUIRE(common.size() < 0.5 * a.size());
}

TEST_CASE("bent_cylinder: stitched seam, outward faces, area of the square") {
  SquareSampleOptions o;
  o.count = 3000;
  const Surface plane = delaunay_plane(sample_unit_square(o));
  const BentCylinder cyl = bent_cylinder(plane);
  const double pi = 3.14159265358979323846;
  REQUIRE(cyl.radius == Approx(1 / (2 * pi)));
  REQUIRE(cyl.surface.V.rows() == 3000 - (55 + 2));  // the x = 1 side merged into x = 0
  for (int v = 0; v < cyl.surface.V.rows(); ++v) {
    REQUIRE(std::hypot(cyl.surface.V(v, 0), cyl.surface.V(v, 1)) == Approx(cyl.radius));
    REQUIRE(cyl.surface.V(v, 2) == plane.V(v, 1));  // ids kept for all but the merged side
    REQUIRE(cyl.of_plane[v] == v);
  }
  // Open cylinder: only the two rims are boundary (bottom and top samples plus corners).
  REQUIRE(boundary_edges(cyl.surface) == 2 * (55 + 1));
  REQUIRE(euler(cyl.surface) == 0);
  // Chords inscribe the circle, so the area is a little under 1 (relative gap ~ (2 pi h)^2 / 24).
  const double area = area_3d(cyl.surface);
  REQUIRE(area < 1.0);
  REQUIRE(area > 0.999);
  // Outward: the face normal points away from the axis.
  for (int f = 0; f < cyl.surface.F.rows(); ++f) {
    const Eigen::Vector3d a = cyl.surface.V.row(cyl.surface.F(f, 0)),
                          b = cyl.surface.V.row(cyl.surface.F(f, 1)),
                          c = cyl.surface.V.row(cyl.surface.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const Eigen::Vector3d centre = (a + b + c) / 3;
    REQUIRE(n.x() * centre.x() + n.y() * centre.y() > 0);
  }
  // The skinny version stitches the same way: same vertices, same boundary. (Its area is not the
  // cylinder's: long chords across the curvature tilt the skinny triangles, a Schwarz lantern.)
  const BentCylinder skinny = bent_cylinder(skinny_retriangulation(plane).surface);
  REQUIRE(skinny.surface.V == cyl.surface.V);
  REQUIRE(boundary_edges(skinny.surface) == 2 * (55 + 1));
  REQUIRE(euler(skinny.surface) == 0);
}

TEST_CASE("bumpy_plane: the sampled plane's triangles, lifted to its height field") {
  SquareSampleOptions so;
  so.count = 3000;
  so.seed = 3;
  const Surface flat = delaunay_plane(sample_unit_square(so));
  const Surface s = bumpy_plane(3000, 3);
  REQUIRE(s.V.rows() == flat.V.rows());
  REQUIRE(s.F == flat.F);
  double lowest = 0, highest = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    CHECK(s.V(v, 0) == flat.V(v, 0));
    CHECK(s.V(v, 1) == flat.V(v, 1));
    const double z = 0.06 * std::sin(6 * M_PI * s.V(v, 0)) * std::sin(4 * M_PI * s.V(v, 1));
    CHECK(s.V(v, 2) == z);
    lowest = std::min(lowest, s.V(v, 2)), highest = std::max(highest, s.V(v, 2));
  }
  // 3 x 2 bumps of height 0.06: 3000 points come within 1% of both extremes.
  CHECK(highest > 0.0594);
  CHECK(lowest < -0.0594);
  CHECK(highest <= 0.06);
  CHECK(lowest >= -0.06);
}
