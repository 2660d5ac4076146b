#include "agmap/mesh/shapes.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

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
}
