// Rasterising triangle corners into a scalar texture in UV space (conventions in texture.h).
#pragma once
#include "agmap/bake/texture.h"

namespace agmap {

struct RasteriseOptions {
  int width = 2048;
  int height = 2048;
};

// In: triangles (3*#T corners with UVs and values). Out: a width x height Texture whose `chart`
// texels are exactly those whose closed square overlaps some triangle with positive area
// (conservative coverage, so no texel a chart touches is left as background). Each chart texel
// takes the value at the point of its triangle nearest to the texel centre (the centre itself
// when it is inside), interpolated barycentrically; when a texel is touched by several
// triangles, the one nearest its centre wins. Unreached corners (non-finite values): a texel is
// NaN when its largest-weight corner is unreached, otherwise it interpolates the reached corners
// with their weights renormalised, so the reached/unreached border runs half-way across a
// triangle and every reached vertex keeps its value. Throws agmap::Error on bad sizes.
Texture rasterise(const UVTriangles& triangles, const RasteriseOptions& options = {});

}  // namespace agmap
