#include "agmap/mesh/adjacency.h"

#include <algorithm>

namespace agmap {

Adjacency vertex_adjacency(const Surface& surface) {
  const int nv = static_cast<int>(surface.V.rows());
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<size_t>(surface.F.rows()) * 6);
  for (int f = 0; f < surface.F.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = surface.F(f, c), b = surface.F(f, (c + 1) % 3);
      if (a == b) continue;
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Adjacency adj;
  adj.offsets.assign(nv + 1, 0);
  for (const auto& e : edges) ++adj.offsets[e.first + 1];
  for (int v = 0; v < nv; ++v) adj.offsets[v + 1] += adj.offsets[v];
  adj.neighbors.resize(edges.size());
  for (size_t i = 0; i < edges.size(); ++i) adj.neighbors[i] = edges[i].second;
  return adj;
}

}  // namespace agmap
