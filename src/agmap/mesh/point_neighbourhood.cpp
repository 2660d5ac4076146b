#include "agmap/mesh/point_neighbourhood.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <string>

#include "agmap/error.h"

namespace agmap {
namespace {

// nanoflann's dataset interface over the rows of a #P x 3 matrix (no copy).
struct CloudAdaptor {
  const RowMatrixX3d& P;
  size_t kdtree_get_point_count() const { return static_cast<size_t>(P.rows()); }
  double kdtree_get_pt(size_t i, size_t d) const {
    return P(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                                 CloudAdaptor, 3, unsigned>;

void check_points(const RowMatrixX3d& P) {
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (!P.row(i).allFinite())
      throw Error("point neighbourhoods: point " + std::to_string(i) + " is not finite");
}

struct Row {
  std::vector<int> index;
  std::vector<float> distance;
};

// The k nearest points of point v (itself included when it is not a duplicate), as (id, d^2).
void knn(const Tree& tree, const RowMatrixX3d& P, int v, size_t k, std::vector<unsigned>& ids,
         std::vector<double>& d2) {
  ids.resize(k);
  d2.resize(k);
  const double q[3] = {P(v, 0), P(v, 1), P(v, 2)};
  const size_t found = tree.knnSearch(q, k, ids.data(), d2.data());
  ids.resize(found);
  d2.resize(found);
}

// Every point within `radius` of v but v, nearest first, capped at max_count.
void ball(const Tree& tree, const RowMatrixX3d& P, int v, double radius, int max_count,
          bool keep_distance, std::vector<std::pair<unsigned, double>>& hits, Row& row) {
  hits.clear();
  const double q[3] = {P(v, 0), P(v, 1), P(v, 2)};
  nanoflann::SearchParams params;
  params.sorted = true;
  // nanoflann's L2 adaptor works in squared distances; the bound is strict, so pad it by an ulp
  // so that a point exactly at h_i (regular grids) is kept, as the geodesic version keeps it.
  tree.radiusSearch(q, std::nextafter(radius * radius, std::numeric_limits<double>::infinity()),
                    hits, params);
  row.index.clear();
  row.distance.clear();
  for (const auto& [id, d2] : hits) {
    if (static_cast<int>(id) == v) continue;
    if (static_cast<int>(row.index.size()) >= max_count) break;
    row.index.push_back(static_cast<int>(id));
    if (keep_distance) row.distance.push_back(static_cast<float>(std::sqrt(d2)));
  }
}

}  // namespace

Neighbourhoods point_neighbourhoods(const RowMatrixX3d& points,
                                    const NeighbourhoodOptions& options) {
  if (options.target_count < 3) throw Error("point neighbourhoods: --neighbors must be at least 3");
  if (!(options.sigma > 0)) throw Error("point neighbourhoods: --sigma must be positive");
  if (options.max_count < 1) throw Error("point neighbourhoods: max_count must be at least 1");
  check_points(points);
  const int np = static_cast<int>(points.rows());
  Neighbourhoods out;
  out.offsets.assign(np + 1, 0);
  out.radius.assign(np, 0.0);
  out.spacing.assign(np, 0.0);
  if (np == 0) return out;
  const CloudAdaptor adaptor{points};
  Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  const double pi = 3.14159265358979323846;

  // eq. (4) per point: s_i from the n_i nearest (i included), then h_i = sigma sqrt(pi s_i^2 /
  // n_i).
  const size_t n = static_cast<size_t>(std::min(options.target_count, np));
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 256), [&](const tbb::blocked_range<int>& r) {
    std::vector<unsigned> ids;
    std::vector<double> d2;
    for (int v = r.begin(); v < r.end(); ++v) {
      knn(tree, points, v, n, ids, d2);
      const double s = d2.empty() ? 0.0 : std::sqrt(d2.back());
      const double spacing = ids.size() > 1 ? std::sqrt(pi * s * s / double(ids.size())) : 0.0;
      out.spacing[v] = spacing;
      out.radius[v] = options.sigma * spacing;
    }
  });
  double h_max = 0, h_min = std::numeric_limits<double>::infinity();
  for (int v = 0; v < np; ++v) {
    h_max = std::max(h_max, out.radius[v]);
    h_min = std::min(h_min, out.radius[v]);
  }
  if (!options.per_vertex) {
    std::fill(out.radius.begin(), out.radius.end(), h_max);
    h_min = h_max;
  }
  out.h_max = h_max;
  out.h_min = h_min;

  // Rows in batches, gathered in parallel and appended in point order (as geodesic_neighbourhoods).
  const int batch = 8192;
  std::vector<Row> rows(std::min(np, batch));
  for (int b0 = 0; b0 < np; b0 += batch) {
    const int b1 = std::min(np, b0 + batch);
    tbb::parallel_for(tbb::blocked_range<int>(b0, b1, 256), [&](const tbb::blocked_range<int>& r) {
      std::vector<std::pair<unsigned, double>> hits;
      for (int v = r.begin(); v < r.end(); ++v)
        ball(tree, points, v, out.radius[v], options.max_count, options.keep_distance, hits,
             rows[v - b0]);
    });
    for (int v = b0; v < b1; ++v) {
      const Row& row = rows[v - b0];
      out.index.insert(out.index.end(), row.index.begin(), row.index.end());
      if (options.keep_distance)
        out.distance.insert(out.distance.end(), row.distance.begin(), row.distance.end());
      out.offsets[v + 1] = static_cast<int>(out.index.size());
    }
  }
  return out;
}

std::vector<std::vector<int>> nearest_points(const RowMatrixX3d& points, int k) {
  if (k < 1) throw Error("nearest points: k must be at least 1");
  check_points(points);
  const int np = static_cast<int>(points.rows());
  std::vector<std::vector<int>> out(np);
  if (np == 0) return out;
  const CloudAdaptor adaptor{points};
  Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  const size_t want = static_cast<size_t>(std::min(k + 1, np));
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 256), [&](const tbb::blocked_range<int>& r) {
    std::vector<unsigned> ids;
    std::vector<double> d2;
    for (int v = r.begin(); v < r.end(); ++v) {
      knn(tree, points, v, want, ids, d2);
      for (unsigned id : ids)
        if (static_cast<int>(id) != v && static_cast<int>(out[v].size()) < k)
          out[v].push_back(static_cast<int>(id));
    }
  });
  return out;
}

Adjacency neighbourhood_graph(const Neighbourhoods& neighbourhoods, int k) {
  if (k < 1) throw Error("neighbourhood graph: k must be at least 1");
  const int np =
      neighbourhoods.offsets.empty() ? 0 : static_cast<int>(neighbourhoods.offsets.size()) - 1;
  std::vector<std::vector<int>> rows(np);
  for (int v = 0; v < np; ++v) {
    const int count = std::min(k, neighbourhoods.count(v));
    for (int j = 0; j < count; ++j) {
      const int w = neighbourhoods.begin(v)[j];
      if (w == v) continue;
      rows[v].push_back(w);
      rows[w].push_back(v);
    }
  }
  Adjacency adj;
  adj.offsets.assign(np + 1, 0);
  for (int v = 0; v < np; ++v) {
    std::sort(rows[v].begin(), rows[v].end());
    rows[v].erase(std::unique(rows[v].begin(), rows[v].end()), rows[v].end());
    adj.neighbors.insert(adj.neighbors.end(), rows[v].begin(), rows[v].end());
    adj.offsets[v + 1] = static_cast<int>(adj.neighbors.size());
  }
  return adj;
}

}  // namespace agmap
