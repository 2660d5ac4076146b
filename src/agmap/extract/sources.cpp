#include "agmap/extract/sources.h"

#include <algorithm>
#include <utility>

namespace agmap {

std::vector<int> boundary_vertices(const Surface& surface) {
  // Every directed half-edge; an undirected edge seen once is on the boundary.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * surface.F.rows());
  for (int f = 0; f < surface.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = surface.F(f, k), b = surface.F(f, (k + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::vector<int> out;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) {
      out.push_back(edges[i].first);
      out.push_back(edges[i].second);
    }
    i = j;
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<int> vertices_above(const std::vector<double>& values, double threshold) {
  std::vector<int> out;
  for (int v = 0; v < static_cast<int>(values.size()); ++v)
    if (values[v] > threshold) out.push_back(v);
  return out;
}

}  // namespace agmap
