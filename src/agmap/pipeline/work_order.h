// The vertex order a mesh part is solved in: a large mesh whose own order is scattered (the convex
// hull of random points, a scan merged from pieces) is renumbered along a Morton curve
// (mesh/spatial_order.h) so that the neighbourhoods, the curvature fit and the march touch nearby
// memory, and everything it gives back is mapped to the input's numbering again. Every other mesh
// keeps its order, so its outputs are exactly what they were without this step.
#pragma once
#include <vector>

#include "agmap/mesh/spatial_order.h"
#include "agmap/pipeline/part.h"

namespace agmap {

// The order to work on `surface` in, or an empty order: only meshes of kMinWorkOrderVertices and
// up whose order_scatter exceeds kMaxWorkOrderScatter are renumbered (a random order scatters
// about 0.33, a grid in scan order about 1/sqrt(#V): 0.001 at 1M vertices).
constexpr int kMinWorkOrderVertices = 65536;
constexpr double kMaxWorkOrderScatter = 0.01;
VertexOrder work_order(const Surface& surface);

// ids (vertex ids in the input order, -1 kept) in the work order.
std::vector<int> to_work_ids(const std::vector<int>& ids, const VertexOrder& order);

// A part's bake made in the work order, put back into the input order: per-vertex values and
// directions, the sources, and the vertex ids (source, start) of the curves. Curve points are
// positions and the coverage counts do not depend on the order.
void to_input_order(PartBake& baked, const VertexOrder& order);

}  // namespace agmap
