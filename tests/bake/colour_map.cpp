#include "agmap/bake/colour_map.h"

#include <catch2/catch.hpp>

#include "agmap/bake/rasterise.h"

using namespace agmap;

namespace {
Eigen::Vector3d rgb8(int r, int g, int b) { return Eigen::Vector3d(r, g, b) / 255.0; }
// A ramp texture: value = u over [0, 1] (texel centres), one rectangle covering the square.
Texture ramp(int W, int H) {
  UVTriangles t;
  t.uv.resize(6, 2);
  t.uv << 0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1;
  t.value = {0, 1, 1, 0, 1, 0};
  return rasterise(t, {W, H});
}
}  // namespace

TEST_CASE("colour_map: viridis matches matplotlib's table at its ends and middle") {
  // matplotlib viridis: #440154 at 0, #21918C at 0.5, #FDE725 at 1.
  REQUIRE((colour_map(ColourMap::viridis, 0.0) - rgb8(0x44, 0x01, 0x54)).cwiseAbs().maxCoeff() <
          0.02);
  REQUIRE((colour_map(ColourMap::viridis, 0.5) - rgb8(0x21, 0x91, 0x8C)).cwiseAbs().maxCoeff() <
          0.02);
  REQUIRE((colour_map(ColourMap::viridis, 1.0) - rgb8(0xFD, 0xE7, 0x25)).cwiseAbs().maxCoeff() <
          0.02);
  // clamped outside [0, 1]
  REQUIRE(colour_map(ColourMap::viridis, -3.0) == colour_map(ColourMap::viridis, 0.0));
  REQUIRE(colour_map(ColourMap::viridis, 7.0) == colour_map(ColourMap::viridis, 1.0));
}

TEST_CASE("colour_map: turbo runs dark blue -> green -> dark red, within [0,1]") {
  // Turbo's table: (0.190, 0.072, 0.232) at 0, (0.480, 0.016, 0.011) at 1; the polynomial fit
  // is loosest at the ends.
  REQUIRE((colour_map(ColourMap::turbo, 0.0) - Eigen::Vector3d(0.190, 0.072, 0.232))
              .cwiseAbs()
              .maxCoeff() < 0.13);
  REQUIRE((colour_map(ColourMap::turbo, 1.0) - Eigen::Vector3d(0.480, 0.016, 0.011))
              .cwiseAbs()
              .maxCoeff() < 0.1);
  const Eigen::Vector3d mid = colour_map(ColourMap::turbo, 0.5);
  REQUIRE(mid.y() > 0.9);  // the bright green-yellow middle
  for (double t = 0; t <= 1.0; t += 0.01) {
    const Eigen::Vector3d c = colour_map(ColourMap::turbo, t);
    REQUIRE(c.minCoeff() >= 0.0);
    REQUIRE(c.maxCoeff() <= 1.0);
  }
}

TEST_CASE("preview_pixels: colours follow the map, background is transparent, isolines drawn") {
  Texture tex = ramp(64, 8);
  tex.state[0] = Texel::background;  // one texel off the chart
  PreviewOptions opt;
  std::vector<std::uint8_t> px = preview_pixels(tex, opt);
  REQUIRE(px.size() == 64u * 8 * 4);
  REQUIRE(px[3] == 0);  // the background texel
  auto colour = [&](int x, int y) -> Eigen::Vector3d {
    const size_t i = 4 * (static_cast<size_t>(y) * 64 + x);
    return Eigen::Vector3d(px[i], px[i + 1], px[i + 2]) / 255.0;
  };
  // value_min/max are 0 and 1 from the corners; texel x holds (x + 0.5) / 64.
  REQUIRE((colour(63, 3) - colour_map(ColourMap::viridis, 63.5 / 64)).cwiseAbs().maxCoeff() <
          0.003);
  REQUIRE((colour(20, 3) - colour_map(ColourMap::viridis, 20.5 / 64)).cwiseAbs().maxCoeff() <
          0.003);
  REQUIRE(px[4 * (3 * 64 + 20) + 3] == 255);

  opt.isolines = {0.5, 0.25};
  px = preview_pixels(tex, opt);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 64; ++x) {
      // 0.5 falls between texels 31 (0.4921875) and 32 (0.5078125), equally near: the first is
      // painted; 0.25 between 15 (0.2421875) and 16 (0.2578125).
      if (x == 0 && y == 0) continue;  // the background texel
      INFO("texel " << x << ", " << y);
      REQUIRE((colour(x, y).norm() == 0.0) == (x == 31 || x == 15));
    }
}
