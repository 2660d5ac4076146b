// Weld by position with a spatial hash of cells one tolerance wide: a vertex is compared only with
// the representatives in its own and the 26 neighbouring cells.
#include "agmap/mesh/weld.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace agmap {

namespace {

struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct CellHash {
  size_t operator()(const CellKey& k) const {
    uint64_t h = static_cast<uint64_t>(k.x) * 73856093ULL;
    h ^= static_cast<uint64_t>(k.y) * 19349663ULL + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    h ^= static_cast<uint64_t>(k.z) * 83492791ULL + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

struct ExactKey {
  double x, y, z;
  bool operator==(const ExactKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct ExactHash {
  size_t operator()(const ExactKey& k) const {
    std::hash<double> h;
    size_t s = h(k.x);
    s ^= h(k.y) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
    s ^= h(k.z) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
    return s;
  }
};

double bbox_diagonal(const RowMatrixX3d& V) {
  if (V.rows() == 0) return 0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

}  // namespace

std::vector<int> position_clusters(const RowMatrixX3d& positions, double tolerance,
                                   int* cluster_count) {
  const int n = static_cast<int>(positions.rows());
  std::vector<int> cluster(n, -1);
  int count = 0;
  if (!(tolerance > 0)) {
    // Exact positions; -0.0 and 0.0 compare equal and hash alike after the + 0.0.
    std::unordered_map<ExactKey, int, ExactHash> seen;
    seen.reserve(n);
    for (int i = 0; i < n; ++i) {
      ExactKey k{positions(i, 0) + 0.0, positions(i, 1) + 0.0, positions(i, 2) + 0.0};
      auto it = seen.emplace(k, count);
      if (it.second) ++count;
      cluster[i] = it.first->second;
    }
  } else {
    std::unordered_map<CellKey, std::vector<int>, CellHash> cells;  // cell -> representatives
    cells.reserve(n);
    std::vector<int> rep_vertex;  // cluster -> its representative input vertex
    const double inv = 1.0 / tolerance;
    const double tol2 = tolerance * tolerance;
    // Cells counted from the box corner keep the integer keys small (about extent / tolerance).
    const Eigen::RowVector3d lo =
        n > 0 ? Eigen::RowVector3d(positions.colwise().minCoeff()) : Eigen::RowVector3d::Zero();
    auto cell_of = [&](double v, double l) {
      const double c = std::floor((v - l) * inv);
      return static_cast<int64_t>(std::min(c, 4.0e18));
    };
    for (int i = 0; i < n; ++i) {
      const Eigen::RowVector3d p = positions.row(i);
      const CellKey c{cell_of(p.x(), lo.x()), cell_of(p.y(), lo.y()), cell_of(p.z(), lo.z())};
      int found = -1;
      double best = tol2;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = cells.find(CellKey{c.x + dx, c.y + dy, c.z + dz});
            if (it == cells.end()) continue;
            for (int r : it->second) {
              const double d2 = (positions.row(rep_vertex[r]) - p).squaredNorm();
              if (d2 <= best && (found < 0 || d2 < best || r < found)) {
                best = d2;
                found = r;
              }
            }
          }
      if (found < 0) {
        found = count++;
        rep_vertex.push_back(i);
        cells[c].push_back(found);
      }
      cluster[i] = found;
    }
  }
  if (cluster_count) *cluster_count = count;
  return cluster;
}

WeldResult weld_vertices(const RowMatrixX3d& positions, const RowMatrixX3i& triangles,
                         const WeldOptions& options) {
  WeldResult result;
  const int n = static_cast<int>(positions.rows());
  if (!positions.allFinite()) throw std::invalid_argument("weld_vertices: non-finite position");
  for (int f = 0; f < triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (triangles(f, k) < 0 || triangles(f, k) >= n)
        throw std::invalid_argument("weld_vertices: face index out of range");

  const double diag = bbox_diagonal(positions);
  result.tolerance = options.relative_tolerance > 0 ? options.relative_tolerance * diag : 0.0;
  int clusters = 0;
  const std::vector<int> cluster = position_clusters(positions, result.tolerance, &clusters);

  // The first input vertex of each cluster gives the welded position.
  std::vector<int> first_of_cluster(clusters, -1);
  for (int i = 0; i < n; ++i)
    if (first_of_cluster[cluster[i]] < 0) first_of_cluster[cluster[i]] = i;

  const double area_tol =
      options.relative_area_tolerance >= 0 ? options.relative_area_tolerance * diag * diag : -1.0;
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(triangles.rows());
  for (int f = 0; f < triangles.rows(); ++f) {
    const int a = cluster[triangles(f, 0)], b = cluster[triangles(f, 1)],
              c = cluster[triangles(f, 2)];
    if (a == b || b == c || a == c) {
      ++result.degenerate_faces;
      continue;
    }
    if (area_tol >= 0) {
      const Eigen::Vector3d pa = positions.row(first_of_cluster[a]).transpose();
      const Eigen::Vector3d pb = positions.row(first_of_cluster[b]).transpose();
      const Eigen::Vector3d pc = positions.row(first_of_cluster[c]).transpose();
      if ((pb - pa).cross(pc - pa).norm() <= area_tol) {
        ++result.degenerate_faces;
        continue;
      }
    }
    kept.emplace_back(a, b, c);
  }

  // Compact: only clusters that a kept face uses, numbered by first input vertex.
  std::vector<char> used(clusters, 0);
  for (const auto& t : kept) used[t[0]] = used[t[1]] = used[t[2]] = 1;
  std::vector<int> welded_of_cluster(clusters, -1);
  int w = 0;
  for (int i = 0; i < n; ++i) {
    const int c = cluster[i];
    if (used[c] && welded_of_cluster[c] < 0) {
      welded_of_cluster[c] = w++;
      result.input_of_welded.push_back(i);
    }
  }
  result.surface.V.resize(w, 3);
  for (int v = 0; v < w; ++v) result.surface.V.row(v) = positions.row(result.input_of_welded[v]);
  result.surface.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t f = 0; f < kept.size(); ++f)
    for (int k = 0; k < 3; ++k)
      result.surface.F(static_cast<Eigen::Index>(f), k) = welded_of_cluster[kept[f][k]];
  result.welded_of_input.resize(n);
  for (int i = 0; i < n; ++i) {
    result.welded_of_input[i] = welded_of_cluster[cluster[i]];
    if (result.welded_of_input[i] < 0) ++result.unreferenced_vertices;
  }
  return result;
}

}  // namespace agmap
