// Gutters: growing every chart outward so that bilinear filtering and mipmaps read chart values,
// not background, across chart borders.
#pragma once
#include "agmap/bake/texture.h"

namespace agmap {

// In/out: texture. Dilates the filled texels (chart and earlier gutter) by `padding` rings in the
// 8-neighbourhood: ring r takes the background texels at Chebyshev distance r from the charts
// and gives each the mean of its filled neighbours from rings < r (unreached, NaN, neighbours
// are skipped; NaN if all are NaN), marking them Texel::gutter. Charts closer than 2 * padding
// split the space between them, each ring belonging to the chart that reaches it first.
// padding = 0 does nothing; negative padding throws agmap::Error.
void add_gutters(Texture& texture, int padding = 8);

}  // namespace agmap
