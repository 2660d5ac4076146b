// A UV atlas for meshes without UVs or with overlapping ones: charts by region growing within
// normal cones, each flattened by CGAL's LSCM, packed without overlap into the unit square.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "agmap/bake/uv_distortion.h"
#include "agmap/mesh/surface.h"

namespace agmap {

// Where per-corner UVs force a vertex to be split: corners of one vertex with different UVs
// need different output vertices (glTF has one UV per vertex).
struct UVSplit {
  std::vector<int> vertex_of_corner;  // 3*#F: the new vertex of each corner
  std::vector<int> original_vertex;   // #new: the input vertex each new vertex copies
  std::vector<int> split_vertices;    // input vertices that got more than one copy, ascending
};

// In: F (#F x 3, indices into any vertex numbering, e.g. a primitive's input vertices) and
// corner_uv (3*#F x 2). Out: one new vertex per (vertex, distinct UV), numbered in order of
// first corner; corners with bit-identical UVs share a vertex. Throws agmap::Error on sizes.
UVSplit uv_vertex_split(const RowMatrixX3i& F, const Eigen::MatrixX2d& corner_uv);

struct UVAtlasOptions {
  double max_normal_deviation_degrees = 60;  // a chart's face normals stay within this of its mean
  double max_chart_stretch = 2.0;            // a chart flattened worse (L2 stretch) is cut smaller
  int texture_size = 2048;                   // the margin below is in texels of this size
  int margin_texels = 8;  // empty texels between charts (half of it at the border)
};

struct UVAtlas {
  Eigen::MatrixX2d uv;                   // 3*#F x 2 per corner, glTF convention, inside [0,1]^2
  std::vector<int> chart_of_face;        // #F
  std::vector<std::vector<int>> charts;  // faces of each chart, ascending
  UVSplit split;                         // the surface's vertices split at chart seams
  UVDistortion distortion;               // of the whole atlas, with square_use
  double uv_per_unit = 0;                // UV length of one unit of surface length (texel density)
};

// In: a welded surface (#V x 3, #F x 3, counter-clockwise outward). Out: an atlas in which
// every chart is a topological disk flattened by LSCM (CGAL Surface_mesh_parameterization) with
// every triangle positively oriented in (u, 1 - v) and no chart overlapping itself, charts
// rotated to their smallest bounding rectangles and packed by a skyline packer with the given
// margin, at the largest common scale that fits. Charts are grown best-first (smallest normal
// deviation) from seeds; a chart that flattens with flips, self-overlap or stretch above
// max_chart_stretch is regrown with a tighter cone, down to single triangles.
// Throws agmap::Error when the surface is empty or the charts cannot fit at this margin.
UVAtlas uv_atlas(const Surface& surface, const UVAtlasOptions& options = {});

}  // namespace agmap
