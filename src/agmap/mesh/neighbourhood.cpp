#include "agmap/mesh/neighbourhood.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "agmap/error.h"

namespace agmap {
namespace {

struct Scratch {
  std::vector<double> dist;
  std::vector<int> touched;
  explicit Scratch(size_t n) : dist(n, std::numeric_limits<double>::infinity()) {}
};

struct Row {
  std::vector<int> index;
  std::vector<float> distance;
};

// A best-first search from `source` until the n-th settled vertex (which defines s_i) and then
// out to the radius that s_i implies, or to `fixed_radius` when that is given. The key is the
// straight-line distance to `source` (default) or the edge-path distance (opt.edge_paths, plain
// Dijkstra). With the straight-line key a vertex joins the row only if the mesh connects it to
// the source inside the ball, so other sheets that pass close by stay out, and the rows do not
// depend on how the points are triangulated; edge paths zigzag across skinny triangles and
// overestimate distances there, which moves s_i, h_i and the rows with the triangulation.
void gather(const Surface& surface, const Adjacency& adj, int source, const NeighbourhoodOptions& opt,
            double fixed_radius, Scratch& scratch, Row& row, double& spacing, double& radius) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  scratch.dist[source] = 0.0;
  scratch.touched.push_back(source);
  heap.emplace(0.0, source);
  row.index.clear();
  row.distance.clear();
  const double pi = 3.14159265358979323846;
  double limit = fixed_radius > 0 ? fixed_radius : std::numeric_limits<double>::infinity();
  int settled = 0;
  double last = 0.0;
  bool have_spacing = false;
  while (!heap.empty()) {
    auto [d, v] = heap.top();
    heap.pop();
    if (d > scratch.dist[v]) continue;
    if (d > limit) break;
    if (v != source) {
      row.index.push_back(v);
      row.distance.push_back(static_cast<float>(d));
      if (static_cast<int>(row.index.size()) >= opt.max_count) break;
    }
    ++settled;
    last = std::max(last, d);  // best-first by straight-line distance need not be monotone
    if (!have_spacing && settled >= opt.target_count) {
      // eq. (4): pi s_i^2 / n_i is the area per vertex near p_i.
      spacing = std::sqrt(pi * last * last / opt.target_count);
      have_spacing = true;
      if (fixed_radius <= 0) limit = opt.sigma * spacing;
    }
    for (const int* w = adj.begin(v); w != adj.end(v); ++w) {
      const double nd = opt.edge_paths ? d + (surface.V.row(v) - surface.V.row(*w)).norm()
                                       : (surface.V.row(source) - surface.V.row(*w)).norm();
      if (nd < scratch.dist[*w]) {
        if (scratch.dist[*w] == std::numeric_limits<double>::infinity()) scratch.touched.push_back(*w);
        scratch.dist[*w] = nd;
        heap.emplace(nd, *w);
      }
    }
  }
  if (!have_spacing) {
    // A component smaller than n_i vertices: its own extent is the spacing estimate.
    spacing = settled > 1 ? std::sqrt(pi * last * last / settled) : 0.0;
    if (fixed_radius <= 0) {
      // Everything reachable was gathered already.
      limit = opt.sigma * spacing;
    }
  }
  radius = fixed_radius > 0 ? fixed_radius : (have_spacing ? limit : std::max(last, opt.sigma * spacing));
  if (!opt.edge_paths && !std::is_sorted(row.distance.begin(), row.distance.end())) {
    // A vertex reached round a hole or fold arrives after farther ones: restore nearest first.
    std::vector<std::pair<float, int>> order(row.index.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = {row.distance[k], row.index[k]};
    std::sort(order.begin(), order.end());
    for (size_t k = 0; k < order.size(); ++k) row.distance[k] = order[k].first, row.index[k] = order[k].second;
  }
  // With sigma * sqrt(pi / n_i) < 1 the radius falls inside the n_i vertices already gathered.
  while (!row.distance.empty() && row.distance.back() > radius) {
    row.distance.pop_back();
    row.index.pop_back();
  }
  for (int t : scratch.touched) scratch.dist[t] = std::numeric_limits<double>::infinity();
  scratch.touched.clear();
}

}  // namespace

Neighbourhoods geodesic_neighbourhoods(const Surface& surface, const Adjacency& adjacency,
                                       const NeighbourhoodOptions& options) {
  if (options.target_count < 3) throw Error("neighbourhoods: --neighbors must be at least 3");
  if (!(options.sigma > 0)) throw Error("neighbourhoods: --sigma must be positive");
  const int nv = static_cast<int>(surface.V.rows());
  Neighbourhoods out;
  out.radius.assign(nv, 0.0);
  out.spacing.assign(nv, 0.0);
  tbb::enumerable_thread_specific<Scratch> scratch([nv] { return Scratch(nv); });

  // Rows are gathered in parallel a batch at a time and appended in vertex order, so the only
  // per-vertex storage is the final flat arrays (plus one batch of rows), not a vector pair per
  // vertex: that held peak memory at about twice the result.
  const int batch = 8192;
  std::vector<Row> rows(std::min(nv, batch));
  auto pass = [&](bool fixed, double h, bool store) {
    if (store) {
      out.offsets.assign(nv + 1, 0);
      out.index.clear();
      out.distance.clear();
    }
    for (int b0 = 0; b0 < nv; b0 += batch) {
      const int b1 = std::min(nv, b0 + batch);
      tbb::parallel_for(tbb::blocked_range<int>(b0, b1, 256), [&](const tbb::blocked_range<int>& r) {
        Scratch& s = scratch.local();
        for (int v = r.begin(); v < r.end(); ++v) {
          double spacing = 0, radius = 0;
          gather(surface, adjacency, v, options, fixed ? h : 0.0, s, rows[v - b0], spacing, radius);
          if (!fixed) out.spacing[v] = spacing;
          out.radius[v] = radius;
        }
      });
      if (!store) continue;
      if (b0 == 0 && b1 < nv) {
        // Reserve from the first batch's mean row length with 15% slack, so the arrays do not
        // double past what they need.
        size_t first = 0;
        for (int v = b0; v < b1; ++v) first += rows[v - b0].index.size();
        const size_t estimate = static_cast<size_t>(1.15 * double(first) / double(b1 - b0) * double(nv)) + 64;
        out.index.reserve(estimate);
        if (options.keep_distance) out.distance.reserve(estimate);
      }
      for (int v = b0; v < b1; ++v) {
        const Row& row = rows[v - b0];
        out.index.insert(out.index.end(), row.index.begin(), row.index.end());
        if (options.keep_distance) out.distance.insert(out.distance.end(), row.distance.begin(), row.distance.end());
        out.offsets[v + 1] = static_cast<int>(out.index.size());
      }
    }
  };
  pass(false, 0.0, options.per_vertex);
  double h_max = 0, h_min = std::numeric_limits<double>::infinity();
  for (int v = 0; v < nv; ++v) {
    if (adjacency.count(v) == 0) continue;
    h_max = std::max(h_max, out.radius[v]);
    h_min = std::min(h_min, out.radius[v]);
  }
  if (!std::isfinite(h_min)) h_min = 0;
  if (!options.per_vertex) {
    if (h_max > 0) {
      pass(true, h_max, true);
    } else {
      out.offsets.assign(nv + 1, 0);  // no edges anywhere: every row is empty
    }
    h_min = h_max;
  }
  out.h_max = h_max;
  out.h_min = h_min;
  return out;
}

}  // namespace agmap
