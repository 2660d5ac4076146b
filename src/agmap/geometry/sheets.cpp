#include "agmap/geometry/sheets.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

#include "agmap/error.h"

namespace agmap {
namespace {

// The surface graph: i ~ j for j among the first `k` entries of i's row (or i among j's) when the
// edge lies near the tangent planes of both ends (|d . n| <= in_plane |d|). An edge straight
// across a gap between (anti)parallel sheets runs along both normals and is left out; edges
// along a crease or round a thin, finely sampled tube lie in the tangent planes and are kept.
std::vector<std::vector<int>> surface_graph(const RowMatrixX3d& points, const RowMatrixX3d& normal,
                                            const Neighbourhoods& nb, int k, double in_plane) {
  const int np = static_cast<int>(points.rows());
  std::vector<std::vector<int>> out(np);
  std::vector<std::vector<int>> forward(np);
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 512), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v) {
      int taken = 0;
      for (const int* w = nb.begin(v); w != nb.end(v) && taken < k; ++w, ++taken) {
        const Eigen::RowVector3d d = points.row(*w) - points.row(v);
        const double len = d.norm();
        if (!(len > 0)) continue;
        if (std::abs(d.dot(normal.row(v))) <= in_plane * len &&
            std::abs(d.dot(normal.row(*w))) <= in_plane * len)
          forward[v].push_back(*w);
      }
    }
  });
  for (int v = 0; v < np; ++v)
    for (int w : forward[v]) out[v].push_back(w), out[w].push_back(v);
  for (auto& row : out) {
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
  }
  return out;
}

}  // namespace

SheetReport two_sheet_points(const RowMatrixX3d& points, const RowMatrixX3d& normal,
                             const Neighbourhoods& neighbourhoods, const SheetOptions& options) {
  const int np = static_cast<int>(points.rows());
  if (normal.rows() != np)
    throw Error("two-sheet check: " + std::to_string(normal.rows()) + " normals for " +
                std::to_string(np) + " points");
  if (static_cast<int>(neighbourhoods.offsets.size()) != np + 1 ||
      static_cast<int>(neighbourhoods.spacing.size()) != np)
    throw Error("two-sheet check: the neighbourhoods do not belong to these points");
  SheetReport out;
  out.two_sheets.assign(np, 0);
  if (np == 0) return out;

  // Candidates: neighbours well off the point's tangent plane with (anti)parallel normals.
  std::vector<std::vector<int>> candidates(np);
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 256), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v) {
      const Eigen::RowVector3d p = points.row(v), n = normal.row(v);
      const double near = options.min_distance * neighbourhoods.spacing[v];
      for (const int* w = neighbourhoods.begin(v); w != neighbourhoods.end(v); ++w) {
        const Eigen::RowVector3d d = points.row(*w) - p;
        const double len = d.norm();
        if (!(len > near)) continue;
        if (std::abs(d.dot(n)) > options.out_of_plane * len &&
            std::abs(normal.row(*w).dot(n)) > options.parallel)
          candidates[v].push_back(*w);
      }
    }
  });
  bool any = false;
  for (const auto& c : candidates)
    any = any || static_cast<int>(c.size()) >= options.min_neighbours;
  if (!any) return out;

  // A candidate is on another sheet only when the surface does not lead there within
  // options.detour times the straight distance: a crease or a thin but finely sampled part
  // bends away and back within a short walk, two sheets across a gap do not.
  const std::vector<std::vector<int>> graph =
      options.detour > 0 ? surface_graph(points, normal, neighbourhoods, options.graph_neighbours,
                                         options.in_plane)
                         : std::vector<std::vector<int>>();
  tbb::enumerable_thread_specific<std::vector<double>>
      scratch;  // per thread: distances, reset after use
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 64), [&](const tbb::blocked_range<int>& r) {
    std::vector<double>& dist = scratch.local();
    std::vector<int> touched;
    using Item = std::pair<double, int>;
    for (int v = r.begin(); v < r.end(); ++v) {
      const std::vector<int>& cand = candidates[v];
      if (static_cast<int>(cand.size()) < options.min_neighbours) continue;
      if (options.detour <= 0) {
        out.two_sheets[v] = 1;
        continue;
      }
      double reach = 0;
      for (int w : cand)
        reach = std::max(reach, options.detour * (points.row(w) - points.row(v)).norm());
      // Dijkstra from v on the surface graph, cut at `reach`.
      if (dist.empty()) dist.assign(np, std::numeric_limits<double>::infinity());
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
      dist[v] = 0;
      touched.push_back(v);
      heap.emplace(0.0, v);
      while (!heap.empty()) {
        const auto [d, a] = heap.top();
        heap.pop();
        if (d > dist[a] || d > reach) continue;
        for (int b : graph[a]) {
          const double nd = d + (points.row(b) - points.row(a)).norm();
          if (nd < dist[b] && nd <= reach) {
            if (std::isinf(dist[b])) touched.push_back(b);
            dist[b] = nd;
            heap.emplace(nd, b);
          }
        }
      }
      int off = 0;
      for (int w : cand)
        if (!(dist[w] <= options.detour * (points.row(w) - points.row(v)).norm())) ++off;
      if (off >= options.min_neighbours) out.two_sheets[v] = 1;
      for (int t : touched) dist[t] = std::numeric_limits<double>::infinity();
      touched.clear();
    }
  });
  for (char c : out.two_sheets) out.count += c;
  return out;
}

}  // namespace agmap
