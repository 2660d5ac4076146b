// Colour maps as polynomials (no tables to ship) and the preview picture with isolines.
#include "agmap/bake/colour_map.h"

#include <algorithm>
#include <cmath>

namespace agmap {

Eigen::Vector3d colour_map(ColourMap map, double t) {
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  Eigen::Vector3d rgb;
  if (map == ColourMap::viridis) {
    // Degree-6 fit, Horner form: c0 + t (c1 + t (c2 + ...)).
    static const double c[7][3] = {{0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
                                   {0.1050930431085774, 1.404613529898575, 1.384590162594685},
                                   {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
                                   {-4.634230498983486, -5.799100973351585, -19.33244095627987},
                                   {6.228269936347081, 14.17993336680509, 56.69055260068105},
                                   {4.776384997670288, -13.74514537774601, -65.35303263337234},
                                   {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
    for (int ch = 0; ch < 3; ++ch) {
      double s = c[6][ch];
      for (int k = 5; k >= 0; --k) s = c[k][ch] + t * s;
      rgb[ch] = s;
    }
  } else {
    // Turbo: degree-5 polynomial per channel, coefficients of 1, t, ..., t^5.
    static const double c[3][6] = {
        {0.13572138, 4.61539260, -42.66032258, 132.13108234, -152.94239396, 59.28637943},
        {0.09140261, 2.19418839, 4.84296658, -14.18503333, 4.27729857, 2.82956604},
        {0.10667330, 12.64194608, -60.58204836, 110.36276771, -89.90310912, 27.34824973}};
    for (int ch = 0; ch < 3; ++ch) {
      double s = c[ch][5];
      for (int k = 4; k >= 0; --k) s = c[ch][k] + t * s;
      rgb[ch] = s;
    }
  }
  return rgb.cwiseMax(0.0).cwiseMin(1.0);
}

std::vector<std::uint8_t> preview_pixels(const Texture& texture, const PreviewOptions& options) {
  const int W = texture.width, H = texture.height;
  std::vector<std::uint8_t> rgba(static_cast<size_t>(W) * H * 4, 0);
  const double lo = texture.value_min, hi = texture.value_max;
  const double span = (std::isfinite(lo) && std::isfinite(hi) && hi > lo) ? hi - lo : 0.0;
  auto put = [&](size_t i, const std::array<std::uint8_t, 3>& c) {
    rgba[4 * i] = c[0], rgba[4 * i + 1] = c[1], rgba[4 * i + 2] = c[2], rgba[4 * i + 3] = 255;
  };
  for (size_t i = 0; i < texture.value.size(); ++i) {
    if (texture.state[i] == Texel::background) continue;
    const float v = texture.value[i];
    if (!std::isfinite(v)) {
      put(i, options.unreached_colour);
      continue;
    }
    const Eigen::Vector3d c = colour_map(options.map, span > 0 ? (v - lo) / span : 0.0);
    put(i, {static_cast<std::uint8_t>(std::lround(255 * c[0])),
            static_cast<std::uint8_t>(std::lround(255 * c[1])),
            static_cast<std::uint8_t>(std::lround(255 * c[2]))});
  }
  if (options.isolines.empty()) return rgba;
  auto filled = [&](size_t i) {
    return texture.state[i] != Texel::background && std::isfinite(texture.value[i]);
  };
  std::vector<char> on_line(texture.value.size(), 0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = static_cast<size_t>(y) * W + x;
      if (!filled(i)) continue;
      const size_t neighbours[2] = {x + 1 < W ? i + 1 : i, y + 1 < H ? i + W : i};
      for (size_t j : neighbours) {
        if (j == i || !filled(j)) continue;
        for (double level : options.isolines) {
          const double a = texture.value[i] - level, b = texture.value[j] - level;
          if (a * b > 0 || (a == 0 && b == 0))
            continue;  // no crossing; a flat patch at L is no line
          on_line[std::abs(a) <= std::abs(b) ? i : j] = 1;
        }
      }
    }
  for (size_t i = 0; i < on_line.size(); ++i)
    if (on_line[i]) put(i, options.isoline_colour);
  return rgba;
}

}  // namespace agmap
