// Vertex-vertex adjacency of a triangle mesh in compressed rows, built once and shared by
// neighbourhoods, the TS solver and the curve tracers.
#pragma once
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

struct Adjacency {
  std::vector<int> offsets;    // #V+1; neighbours of v are index[offsets[v] .. offsets[v+1])
  std::vector<int> neighbors;  // sorted ascending within each row, no duplicates, no self
  int count(int v) const { return offsets[v + 1] - offsets[v]; }
  const int* begin(int v) const { return neighbors.data() + offsets[v]; }
  const int* end(int v) const { return neighbors.data() + offsets[v + 1]; }
};

// Vertices referenced by no face get an empty row.
Adjacency vertex_adjacency(const Surface& surface);

}  // namespace agmap
