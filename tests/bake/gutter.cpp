#include "agmap/bake/gutter.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/bake/rasterise.h"
#include "agmap/error.h"

using namespace agmap;

namespace {
// An axis-aligned UV rectangle [u0,u1] x [v0,v1] as two triangles with a constant value.
void add_rect(UVTriangles& t, double u0, double v0, double u1, double v1, double value) {
  UVTriangles r;
  r.uv.resize(6, 2);
  r.uv << u0, v0, u1, v0, u1, v1, u0, v0, u1, v1, u0, v1;
  r.value.assign(6, value);
  append_uv_triangles(t, r);
}
}  // namespace

TEST_CASE("add_gutters: a chart grows by exactly `padding` rings with its values") {
  UVTriangles t;
  add_rect(t, 0.25, 0.25, 0.5, 0.5, 5.0);  // texels 16..31 of 64
  Texture tex = rasterise(t, {64, 64});
  add_gutters(tex, 3);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      // Chebyshev distance from the chart's texel block [16, 31]^2
      const int d = std::max({16 - x, x - 31, 16 - y, y - 31, 0});
      if (d == 0) {
        REQUIRE(tex.state_at(x, y) == Texel::chart);
      } else if (d <= 3) {
        REQUIRE(tex.state_at(x, y) == Texel::gutter);
        REQUIRE(tex.at(x, y) == 5.0f);
      } else {
        REQUIRE(tex.state_at(x, y) == Texel::background);
        REQUIRE(std::isnan(tex.at(x, y)));
      }
    }
}

TEST_CASE("add_gutters: neighbouring charts split the gap, each filling its own side") {
  UVTriangles t;
  add_rect(t, 0.0, 0.0, 0.25, 1.0, 1.0);  // texel columns 0..7 of 32
  add_rect(t, 0.5, 0.0, 0.75, 1.0, 2.0);  // columns 16..23: a gap of 8 columns (8..15)
  Texture tex = rasterise(t, {32, 32});
  add_gutters(tex, 8);
  for (int y = 0; y < 32; ++y) {
    for (int x = 8; x <= 11; ++x) REQUIRE(tex.at(x, y) == 1.0f);   // nearer the first chart
    for (int x = 12; x <= 15; ++x) REQUIRE(tex.at(x, y) == 2.0f);  // nearer the second
    for (int x = 24; x < 32; ++x) REQUIRE(tex.at(x, y) == 2.0f);   // right of the second, 8 rings
    for (int x = 8; x < 32; ++x)
      REQUIRE(tex.state_at(x, y) == (x < 16 || x > 23 ? Texel::gutter : Texel::chart));
  }
}

TEST_CASE("add_gutters: NaN texels do not feed gutters, zero padding changes nothing") {
  UVTriangles t;
  add_rect(t, 0.0, 0.0, 0.5, 1.0, std::numeric_limits<double>::quiet_NaN());
  Texture tex = rasterise(t, {16, 16});
  const Texture before = tex;
  add_gutters(tex, 0);
  REQUIRE(tex.state == before.state);
  add_gutters(tex, 2);
  REQUIRE(tex.state_at(9, 4) == Texel::gutter);
  REQUIRE(std::isnan(tex.at(9, 4)));
  REQUIRE(tex.state_at(10, 4) == Texel::background);
  REQUIRE_THROWS_AS(add_gutters(tex, -1), Error);
}
