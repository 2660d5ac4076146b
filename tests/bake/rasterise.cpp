#include "agmap/bake/rasterise.h"

#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "agmap/mesh/shapes.h"
#include "bake/obj_mesh.h"
#include "support/paths.h"

using namespace agmap;

namespace {

// Corners of a surface whose per-corner UV is a function of the vertex position.
template <class UVOf, class ValueOf>
UVTriangles corners(const Surface& s, UVOf uv_of, ValueOf value_of) {
  UVTriangles t;
  t.uv.resize(3 * s.F.rows(), 2);
  for (int f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = s.V.row(s.F(f, k));
      t.uv.row(3 * f + k) = uv_of(p).transpose();
      t.value.push_back(value_of(p));
    }
  return t;
}

// Texel whose square holds the UV point (u, v) (glTF: row = v * height), clamped into the image.
std::pair<int, int> texel_of(const Texture& tex, double u, double v) {
  const int x = std::clamp(static_cast<int>(std::floor(u * tex.width)), 0, tex.width - 1);
  const int y = std::clamp(static_cast<int>(std::floor(v * tex.height)), 0, tex.height - 1);
  return {x, y};
}

// Largest gradient of the corner values in pixel units over all triangles: the interpolation
// error bound per texel of distance.
double max_pixel_gradient(const UVTriangles& t, int W, int H) {
  double g = 0;
  for (int f = 0; f < t.triangles(); ++f) {
    Eigen::Matrix2d E;
    Eigen::Vector2d dv;
    for (int k = 0; k < 2; ++k) {
      E(k, 0) = (t.uv(3 * f + k + 1, 0) - t.uv(3 * f, 0)) * W;
      E(k, 1) = (t.uv(3 * f + k + 1, 1) - t.uv(3 * f, 1)) * H;
      dv(k) = t.value[3 * f + k + 1] - t.value[3 * f];
    }
    if (std::abs(E.determinant()) < 1e-12) continue;
    g = std::max(g, E.partialPivLu().solve(dv).norm());
  }
  return g;
}

}  // namespace

TEST_CASE("rasterise: a linear map is exact at every texel and the square is covered") {
  const Surface s = grid_plane(7, 5);  // [0,1]^2, UV = (x, y)
  auto f = [](double u, double v) { return 3.0 * u - 2.0 * v + 1.0; };
  const UVTriangles t = corners(
      s, [](const Eigen::Vector3d& p) { return Eigen::Vector2d(p.x(), p.y()); },
      [&](const Eigen::Vector3d& p) { return f(p.x(), p.y()); });
  const Texture tex = rasterise(t, {64, 32});
  REQUIRE(tex.width == 64);
  REQUIRE(tex.height == 32);
  REQUIRE(tex.value_min == Approx(-1.0));
  REQUIRE(tex.value_max == Approx(4.0));
  REQUIRE(tex.degenerate_triangles == 0);
  REQUIRE(tex.clipped_triangles == 0);
  for (int y = 0; y < tex.height; ++y)
    for (int x = 0; x < tex.width; ++x) {
      REQUIRE(tex.state_at(x, y) == Texel::chart);
      // texel centre in UV; row y holds v = (y + 0.5) / height (v runs down the image)
      REQUIRE(tex.at(x, y) == Approx(f((x + 0.5) / 64.0, (y + 0.5) / 32.0)).margin(1e-5));
    }
}

TEST_CASE("rasterise: v runs down the image") {
  // One triangle in the top-left corner of UV space must land in the first rows.
  UVTriangles t;
  t.uv.resize(3, 2);
  t.uv << 0.0, 0.0, 0.25, 0.0, 0.0, 0.25;
  t.value = {1, 1, 1};
  const Texture tex = rasterise(t, {16, 16});
  REQUIRE(tex.state_at(0, 0) == Texel::chart);
  REQUIRE(tex.state_at(0, 15) == Texel::background);
  REQUIRE(tex.state_at(15, 0) == Texel::background);
  // In pixels the triangle is (0,0), (4,0), (0,4): its hypotenuse x + y = 4 crosses texel (2, 1),
  // only touches the corner of texel (2, 2) and the point (4, 0) of texel (4, 0): touching is
  // not coverage.
  REQUIRE(tex.state_at(2, 1) == Texel::chart);
  REQUIRE(tex.state_at(3, 0) == Texel::chart);
  REQUIRE(tex.state_at(2, 2) == Texel::background);
  REQUIRE(tex.state_at(3, 3) == Texel::background);
  REQUIRE(tex.state_at(4, 0) == Texel::background);
}

TEST_CASE("rasterise: conservative coverage leaves no texel inside a triangle as background") {
  // A sphere with a cylindrical projection: thin triangles near the poles, many sub-texel ones.
  const Surface s = uv_sphere(24, 48);
  const double pi = 3.14159265358979323846;
  const UVTriangles t = corners(
      s,
      [&](const Eigen::Vector3d& p) {
        // x/y -> angle in [0, 1) without the seam triangles wrapping: use z and x only.
        return Eigen::Vector2d(0.5 + 0.45 * p.x(),
                               0.5 - 0.45 * std::asin(std::clamp(p.z(), -1.0, 1.0)) / (pi / 2));
      },
      [](const Eigen::Vector3d& p) { return p.y(); });
  const Texture tex = rasterise(t, {256, 256});
  int checked = 0;
  for (int f = 0; f < t.triangles(); ++f) {
    const Eigen::Vector2d a = t.uv.row(3 * f), b = t.uv.row(3 * f + 1), c = t.uv.row(3 * f + 2);
    const double area2 = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (std::abs(area2) < 1e-14) continue;
    // Points strictly inside, down to 1e-6 (in barycentrics) from the edges and corners.
    const double ws[] = {1e-6, 0.1, 0.3, 0.5, 0.7, 0.9};
    for (double w0 : ws)
      for (double w1 : ws) {
        const double w2 = 1.0 - w0 - w1;
        if (w2 < 1e-6) continue;
        const Eigen::Vector2d q = w0 * a + w1 * b + w2 * c;
        const auto [x, y] = texel_of(tex, q.x(), q.y());
        REQUIRE(tex.state_at(x, y) == Texel::chart);
        ++checked;
      }
  }
  REQUIRE(checked > 10000);
}

TEST_CASE("rasterise: the texel at each vertex's UV holds its value within one texel's error") {
  // spot's own UVs (several charts, non-convex), the x coordinate as the map.
  const test::ObjMesh spot = test::load_obj_mesh(test::shared_data("meshes/spot/spot.obj"));
  REQUIRE(spot.corner_uv.rows() == 3 * spot.surface.F.rows());
  UVTriangles t;
  t.uv = spot.corner_uv;
  for (int f = 0; f < spot.surface.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) t.value.push_back(spot.surface.V(spot.surface.F(f, k), 0));
  const int N = 1024;
  const Texture tex = rasterise(t, {N, N});
  // The texel centre is at most half a diagonal (0.71 texel) from the vertex; the winning
  // triangle's nearest point is at most twice that from it along the chart.
  const double bound = max_pixel_gradient(t, N, N) * 2 * 0.71 + 1e-6;
  int checked = 0, off = 0;
  for (Eigen::Index c = 0; c < t.uv.rows(); ++c) {
    const auto [x, y] = texel_of(tex, t.uv(c, 0), t.uv(c, 1));
    REQUIRE(tex.state_at(x, y) == Texel::chart);
    ++checked;
    if (std::abs(tex.at(x, y) - t.value[c]) > bound) ++off;
  }
  REQUIRE(checked == 3 * spot.surface.F.rows());
  REQUIRE(off == 0);
}

TEST_CASE("rasterise: unreached corners stay NaN, reached ones keep their value") {
  UVTriangles t;
  t.uv.resize(3, 2);
  t.uv << 0.0, 0.0, 1.0, 0.0, 0.0, 1.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  t.value = {2.0, 4.0, nan};
  const Texture tex = rasterise(t, {32, 32});
  REQUIRE(tex.value_min == 2.0);
  REQUIRE(tex.value_max == 4.0);
  REQUIRE(std::isnan(tex.at(0, 31)));                // next to the unreached corner (0, 1)
  REQUIRE(tex.at(0, 0) == Approx(2.0).margin(0.1));  // the reached corners keep their values
  REQUIRE(tex.at(31, 0) == Approx(4.0).margin(0.1));
  // Along the reached edge v = 0 the map is the reached corners' interpolation.
  REQUIRE(tex.at(16, 0) == Approx(2.0 + 2.0 * 16.5 / 32.0).margin(0.1));
}

TEST_CASE("rasterise: several primitives go into one texture, bad input throws") {
  UVTriangles a, b;
  a.uv.resize(3, 2);
  a.uv << 0.0, 0.0, 0.5, 0.0, 0.0, 0.5;
  a.value = {1, 1, 1};
  b.uv.resize(3, 2);
  b.uv << 1.0, 1.0, 0.5, 1.0, 1.0, 0.5;
  b.value = {2, 2, 2};
  append_uv_triangles(a, b);
  REQUIRE(a.triangles() == 2);
  const Texture tex = rasterise(a, {16, 16});
  REQUIRE(tex.at(0, 0) == 1.0f);
  REQUIRE(tex.at(15, 15) == 2.0f);
  REQUIRE(tex.state_at(15, 0) == Texel::background);
  UVTriangles bad = a;
  bad.value.pop_back();
  REQUIRE_THROWS_AS(rasterise(bad), Error);
  REQUIRE_THROWS_AS(rasterise(a, {0, 16}), Error);
}

TEST_CASE("uv_triangles: corners take the welded vertex's value") {
  const Surface s = grid_plane(1, 1);
  Eigen::MatrixX2d uv = Eigen::MatrixX2d::Zero(3 * s.F.rows(), 2);
  const std::vector<double> value = {10, 11, 12, 13};
  const UVTriangles t = uv_triangles(s.F, uv, value);
  for (int f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) REQUIRE(t.value[3 * f + k] == value[s.F(f, k)]);
  REQUIRE_THROWS_AS(uv_triangles(s.F, uv, {1.0}), Error);
}
