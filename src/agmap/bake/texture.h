// The plain data the texture stage works on: triangle corners to bake, and the baked texture.
//
// UV convention (glTF 2.0): u runs right, v runs down; (0, 0) is the top-left corner of the image
// and (1, 1) the bottom-right. Texel (x, y) covers the square [x, x+1) x [y, y+1) of pixel space
// (px, py) = (u * width, v * height), so texel column = floor(u * width) and texel row =
// floor(v * height), row 0 being the first row of the file. Texel centres are at (x+0.5, y+0.5).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

// Triangles given by their corners, as glTF stores them: a vertex split at a UV seam appears once
// per corner. Several primitives of one mesh are simply appended (see append_uv_triangles).
struct UVTriangles {
  Eigen::MatrixX2d uv;        // 3*#T x 2; rows 3t, 3t+1, 3t+2 are the corners of triangle t
  std::vector<double> value;  // 3*#T; the map at each corner; non-finite = unreached
  int triangles() const { return static_cast<int>(uv.rows() / 3); }
};

// Corners of a welded surface's faces: uv is 3*#F x 2 per corner (row 3f+k is corner k of face f,
// as uv_atlas returns it), vertex_value is #V (the per-welded-vertex map). Throws agmap::Error on
// mismatched sizes.
UVTriangles uv_triangles(const RowMatrixX3i& F, const Eigen::MatrixX2d& corner_uv,
                         const std::vector<double>& vertex_value);

// Appends `more` to `into` (one texture per mesh: every primitive's corners go into one set).
void append_uv_triangles(UVTriangles& into, const UVTriangles& more);

enum class Texel : std::uint8_t {
  background = 0,  // no triangle and no gutter: alpha 0 in the PNG
  chart = 1,       // touched by at least one triangle (conservative coverage)
  gutter = 2,      // filled by add_gutters from the chart texels around it
};

struct Texture {
  int width = 0;
  int height = 0;
  std::vector<float>
      value;  // width*height, row-major (value[y*width + x]); NaN: unreached or background
  std::vector<Texel> state;  // width*height
  // The finite range of the corner values that were baked; the PNG is normalised over it.
  double value_min = std::numeric_limits<double>::quiet_NaN();
  double value_max = std::numeric_limits<double>::quiet_NaN();
  int degenerate_triangles = 0;  // zero UV area: not rasterised (their neighbours cover them)
  int clipped_triangles = 0;     // reaching outside [0,1]^2: cut at the border, not wrapped

  float at(int x, int y) const { return value[static_cast<size_t>(y) * width + x]; }
  Texel state_at(int x, int y) const { return state[static_cast<size_t>(y) * width + x]; }
};

}  // namespace agmap
