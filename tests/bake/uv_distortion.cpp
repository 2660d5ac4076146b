#include "agmap/bake/uv_distortion.h"

#include <catch2/catch.hpp>

#include "agmap/error.h"
#include "agmap/mesh/shapes.h"

using namespace agmap;

namespace {
// The grid plane's own (x, y) as UVs through an affine map (a, b) scaling x and y, in glTF's
// v-down convention so that positive orientation is kept.
Eigen::MatrixX2d plane_uv(const Surface& s, double a, double b) {
  Eigen::MatrixX2d uv(3 * s.F.rows(), 2);
  for (int f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      uv.row(3 * f + k) << a * s.V(s.F(f, k), 0), 1.0 - b * s.V(s.F(f, k), 1);
  return uv;
}
}  // namespace

TEST_CASE("uv_distortion: an isometry up to scale has none") {
  const Surface s = grid_plane(4, 4, 2.0, 2.0);
  const UVDistortion d = uv_distortion(s, plane_uv(s, 0.25, 0.25));
  REQUIRE(d.stretch_l2 == Approx(1.0));
  REQUIRE(d.stretch_max == Approx(1.0));
  REQUIRE(d.area_max == Approx(1.0));
  REQUIRE(d.angle_max == Approx(1.0));
  REQUIRE(d.square_use == Approx(0.25));
  REQUIRE(d.flipped == 0);
}

TEST_CASE("uv_distortion: a 2:1 stretch has the closed-form measures") {
  // UV = (2x, y) / sqrt(2) keeps total area; the map UV -> surface has singular values
  // sqrt(2) / 2 ... i.e. G = sqrt(2), g = 1 / sqrt(2) after area normalisation.
  const Surface s = grid_plane(3, 3);
  const UVDistortion d = uv_distortion(s, plane_uv(s, 0.5, 0.25));
  const double G = std::sqrt(2.0), g = 1.0 / std::sqrt(2.0);
  REQUIRE(d.stretch_max == Approx(G));
  REQUIRE(d.stretch_l2 == Approx(std::sqrt((G * G + g * g) / 2)));
  REQUIRE(d.angle_mean == Approx(2.0));
  REQUIRE(d.area_mean == Approx(1.0));
  // Mirrored (v up): every triangle flipped, measures unchanged.
  Eigen::MatrixX2d mirrored = plane_uv(s, 0.5, 0.25);
  mirrored.col(1) = (1.0 - mirrored.col(1).array()).matrix();
  REQUIRE(uv_distortion(s, mirrored).flipped == s.F.rows());
  REQUIRE_THROWS_AS(uv_distortion(s, Eigen::MatrixX2d(3, 2)), Error);
}
