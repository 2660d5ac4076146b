// A vertex order that keeps nearby vertices near in memory: vertices sorted along a Morton
// (Z-order) curve of their positions. The neighbourhood gathering, the curvature fit and the
// march touch rows of spatially close vertices; in a scrambled order (a convex hull of random
// points, a scan merged from pieces) each such access misses the caches (the measurement:
// tools/bench/README.md, "Measurements behind code choices").
#pragma once
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

struct VertexOrder {
  std::vector<int> new_of_old;  // #V: the position of input vertex v in the new order
  std::vector<int> old_of_new;  // #V: the input vertex at each new position
  bool empty() const { return new_of_old.empty(); }
};

// Morton order of V (#V x 3) over its bounding box, 21 bits per axis; ties keep the input order.
// Non-finite positions sort last. The result does not depend on the number of threads.
VertexOrder spatial_order(const RowMatrixX3d& V);

// How scattered the input order is: the mean over face edges of |a - b| / #V (about 1/3 for a
// random order, 1/sqrt(#V) for a grid in scan order, 0 for no faces).
double order_scatter(const Surface& surface);

// `surface` with its vertices renumbered by `order` (V permuted, F's ids mapped, faces kept in
// their order).
Surface reorder(const Surface& surface, const VertexOrder& order);

// values: `width` entries per vertex in the new order; returns them in the input order.
template <class T>
std::vector<T> to_input_order(const std::vector<T>& values, int width, const VertexOrder& order) {
  std::vector<T> out(values.size());
  const size_t n = order.new_of_old.size();
  for (size_t v = 0; v < n; ++v)
    for (int c = 0; c < width; ++c)
      out[v * width + c] = values[size_t(order.new_of_old[v]) * width + c];
  return out;
}

}  // namespace agmap
