// Source sets beyond single vertices (issue 5, "Sources beyond vertices"): every boundary vertex,
// or the vertices where a per-vertex attribute (e.g. one painted by an artist) is above a
// threshold, so that maps can start from connected sets (offset curves, medial axes).
#pragma once
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

// The vertices on boundary edges (edges used by exactly one face), ascending. Empty for a closed
// surface. surface: #V x 3, #F x 3.
std::vector<int> boundary_vertices(const Surface& surface);

// The vertices v with values[v] > threshold (NaN is never above), ascending. values: #V per
// welded vertex, as the pipeline passes the attribute. Empty when none is above: the caller
// decides whether that is an error (the solver rejects an empty source set).
std::vector<int> vertices_above(const std::vector<double>& values, double threshold = 0.5);

}  // namespace agmap
