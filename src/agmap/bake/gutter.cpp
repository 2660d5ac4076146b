// Ring-by-ring dilation of the charts into the background.
#include "agmap/bake/gutter.h"

#include <cmath>
#include <limits>
#include <string>

#include "agmap/error.h"

namespace agmap {

void add_gutters(Texture& texture, int padding) {
  if (padding < 0) throw Error("add_gutters: padding " + std::to_string(padding) + " is negative");
  const int W = texture.width, H = texture.height;
  if (static_cast<size_t>(W) * H != texture.value.size() ||
      texture.value.size() != texture.state.size())
    throw Error("add_gutters: texture arrays do not match its size");
  // ring[i]: the ring that filled texel i (0 for chart texels); rings are read only from earlier
  // rings so the result does not depend on scan order.
  constexpr int unfilled = std::numeric_limits<int>::max();
  std::vector<int> ring(texture.value.size(), unfilled);
  std::vector<int> frontier;
  for (size_t i = 0; i < ring.size(); ++i)
    if (texture.state[i] != Texel::background) {
      ring[i] = 0;
      frontier.push_back(static_cast<int>(i));
    }
  for (int r = 1; r <= padding && !frontier.empty(); ++r) {
    std::vector<int> next;
    for (int i : frontier) {
      const int x = i % W, y = i / W;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
          const int j = ny * W + nx;
          if (ring[j] != unfilled) continue;
          ring[j] = r;  // claimed now, valued below once all its sources are known
          next.push_back(j);
        }
    }
    for (int j : next) {
      const int x = j % W, y = j / W;
      double sum = 0;
      int count = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
          const int k = ny * W + nx;
          if (ring[k] >= r) continue;
          if (std::isfinite(texture.value[k])) sum += texture.value[k], ++count;
        }
      texture.value[j] =
          count ? static_cast<float>(sum / count) : std::numeric_limits<float>::quiet_NaN();
      texture.state[j] = Texel::gutter;
    }
    frontier.swap(next);
  }
}

}  // namespace agmap
