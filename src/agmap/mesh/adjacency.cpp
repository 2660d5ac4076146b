#include "agmap/mesh/adjacency.h"

#include <algorithm>

namespace agmap {

Adjacency vertex_adjacency(const Surface& surface) {
  // Each vertex's neighbours with repeats, bucketed by vertex (two counting passes over the
  // faces), then each short row sorted and deduplicated: the rows a sort of all 6 #F directed
  // edges gave, without that sort (it was 2.3 ms of spot's 30 ms curvature stage, serial).
  const int nv = static_cast<int>(surface.V.rows());
  const int nf = static_cast<int>(surface.F.rows());
  Adjacency adj;
  std::vector<int> start(static_cast<size_t>(nv) + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = surface.F(f, c), b = surface.F(f, (c + 1) % 3);
      if (a == b) continue;
      ++start[a + 1];
      ++start[b + 1];
    }
  for (int v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<int> all(static_cast<size_t>(start[nv]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = surface.F(f, c), b = surface.F(f, (c + 1) % 3);
      if (a == b) continue;
      all[fill[a]++] = b;
      all[fill[b]++] = a;
    }
  std::vector<int>().swap(fill);
  adj.offsets.assign(static_cast<size_t>(nv) + 1, 0);
  int kept = 0;
  for (int v = 0; v < nv; ++v) {
    int* row = all.data() + start[v];
    int* end = all.data() + start[v + 1];
    std::sort(row, end);
    end = std::unique(row, end);
    // Rows are compacted in place: the kept entries never overtake the ones still to read.
    for (int* w = row; w != end; ++w) all[kept++] = *w;
    adj.offsets[v + 1] = kept;
  }
  all.resize(static_cast<size_t>(kept));
  all.shrink_to_fit();
  adj.neighbors = std::move(all);
  return adj;
}

}  // namespace agmap
