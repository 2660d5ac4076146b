// Perceptual colour maps and the colour-mapped preview picture artists look at.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "agmap/bake/texture.h"

namespace agmap {

enum class ColourMap { viridis, turbo };

// t in [0, 1] (clamped; NaN gives 0) -> linear-looking sRGB-encoded RGB in [0, 1]^3, from the
// published polynomial fits: viridis (Matt Zucker's degree-6 least-squares fit of matplotlib's
// viridis table) and turbo (Google's polynomial approximation published with the map, 2019).
Eigen::Vector3d colour_map(ColourMap map, double t);

struct PreviewOptions {
  ColourMap map = ColourMap::viridis;
  std::vector<double> isolines;  // levels in the map's units; none: no lines
  std::array<std::uint8_t, 3> isoline_colour = {0, 0, 0};
  std::array<std::uint8_t, 3> unreached_colour = {128, 128,
                                                  128};  // NaN texels inside charts/gutters
};

// In: a texture (value_min/value_max give the colour range). Out: width*height*4 bytes RGBA8,
// row-major in the texture's row order. Background texels are (0,0,0,0); the rest are opaque.
// An isoline at level L passes between two 4-neighbour texels whose values lie on either side
// of L (or one equals L); the texel of the pair nearer to L is painted, giving 1-texel lines.
std::vector<std::uint8_t> preview_pixels(const Texture& texture,
                                         const PreviewOptions& options = {});

}  // namespace agmap
