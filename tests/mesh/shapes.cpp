#include "agmap/mesh/shapes.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "agmap/mesh/adjacency.h"

using namespace agmap;

namespace {
// Signed volume by the divergence theorem: positive for outward-oriented closed surfaces.
double signed_volume(const Surface& s) {
  double vol = 0;
  for (int f = 0; f < s.F.rows(); ++f)
    vol += s.V.row(s.F(f, 0)).dot(s.V.row(s.F(f, 1)).cross(s.V.row(s.F(f, 2)))) / 6.0;
  return vol;
}
}  // namespace

TEST_CASE("shapes: closed shapes are outward oriented with the right volume") {
  const double pi = 3.14159265358979323846;
  REQUIRE(signed_volume(icosphere(4)) == Approx(4.0 / 3.0 * pi).epsilon(0.01));
  REQUIRE(signed_volume(uv_sphere(64, 128)) == Approx(4.0 / 3.0 * pi).epsilon(0.01));
  REQUIRE(signed_volume(torus(128, 64, 1.0, 0.25)) ==
          Approx(2 * pi * pi * 1.0 * 0.0625).epsilon(0.01));
}

TEST_CASE("shapes: euler characteristic") {
  auto euler = [](const Surface& s) {
    Adjacency a = vertex_adjacency(s);
    return static_cast<long>(s.V.rows()) - static_cast<long>(a.neighbors.size() / 2) +
           static_cast<long>(s.F.rows());
  };
  REQUIRE(euler(icosphere(2)) == 2);
  REQUIRE(euler(uv_sphere(8, 12)) == 2);
  REQUIRE(euler(torus(12, 8)) == 0);
  REQUIRE(euler(cylinder(12, 5)) == 0);
  REQUIRE(euler(grid_plane(5, 7)) == 1);
  REQUIRE(euler(coarse_fan(40)) == 1);
}

TEST_CASE("shapes: coarse fan is an upward disc of the given radius") {
  const Surface s = coarse_fan(64, 2.0);
  REQUIRE(s.V.rows() == 65);
  REQUIRE(s.F.rows() == 64);
  double area = 0;
  for (int f = 0; f < s.F.rows(); ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    REQUIRE(n.z() > 0);  // counter-clockwise seen from +z
    area += 0.5 * n.norm();
  }
  for (int v = 1; v < s.V.rows(); ++v) REQUIRE(s.V.row(v).norm() == Approx(2.0));
  // The inscribed 64-gon: (n / 2) r^2 sin(2 pi / n).
  CHECK(area == Approx(32 * 4 * std::sin(2 * M_PI / 64)).epsilon(1e-12));
  REQUIRE_THROWS_AS(coarse_fan(2), Error);
}
