#include "agmap/extract/surface_query.h"

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace agmap {

VertexFaces vertex_faces(const Surface& surface) {
  const int nv = static_cast<int>(surface.V.rows());
  VertexFaces vf;
  vf.offsets.assign(nv + 1, 0);
  for (int f = 0; f < surface.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++vf.offsets[surface.F(f, k) + 1];
  for (int v = 0; v < nv; ++v) vf.offsets[v + 1] += vf.offsets[v];
  vf.index.resize(vf.offsets[nv]);
  std::vector<int> fill(vf.offsets.begin(), vf.offsets.end() - 1);
  for (int f = 0; f < surface.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) vf.index[fill[surface.F(f, k)]++] = f;
  return vf;
}

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return {1, 0, 0};  // degenerate triangle: its first corner
  const double v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

double interpolate(const Surface& surface, const std::vector<double>& values,
                   const SurfacePoint& point) {
  const auto f = surface.F.row(point.face);
  return point.bary[0] * values[f[0]] + point.bary[1] * values[f[1]] + point.bary[2] * values[f[2]];
}

Eigen::Vector3d face_normal(const Surface& surface, int f) {
  const Eigen::Vector3d a = surface.V.row(surface.F(f, 0)), b = surface.V.row(surface.F(f, 1)),
                        c = surface.V.row(surface.F(f, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d face_gradient(const Surface& surface, const std::vector<double>& values, int f) {
  const int i = surface.F(f, 0), j = surface.F(f, 1), k = surface.F(f, 2);
  const Eigen::Vector3d a = surface.V.row(i), b = surface.V.row(j), c = surface.V.row(k);
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double area2 = n.squaredNorm();
  if (!(area2 > 0)) return Eigen::Vector3d::Zero();
  // grad u = sum_i u_i (n x e_i) / |n|^2 with e_i the edge opposite corner i, counter-clockwise.
  return (values[i] * n.cross(c - b) + values[j] * n.cross(a - c) + values[k] * n.cross(b - a)) /
         area2;
}

double mean_edge_length(const Surface& surface, const Adjacency& adjacency) {
  double total = 0;
  long long count = 0;
  const int nv = static_cast<int>(surface.V.rows());
  for (int v = 0; v < nv; ++v)
    for (const int* w = adjacency.begin(v); w != adjacency.end(v); ++w)
      if (*w > v) {
        total += (surface.V.row(*w) - surface.V.row(v)).norm();
        ++count;
      }
  return count ? total / static_cast<double>(count) : 0.0;
}

void edge_dijkstra(const Surface& surface, const Adjacency& adjacency,
                   const std::vector<int>& sources, const std::vector<char>& allowed,
                   double max_distance, std::vector<double>& distance) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int s : sources) {
    if (!allowed.empty() && !allowed[s]) continue;
    distance[s] = 0;
    queue.emplace(0.0, s);
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    for (const int* w = adjacency.begin(v); w != adjacency.end(v); ++w) {
      if (!allowed.empty() && !allowed[*w]) continue;
      const double nd = d + (surface.V.row(*w) - surface.V.row(v)).norm();
      if (nd < distance[*w] && nd <= max_distance) {
        distance[*w] = nd;
        queue.emplace(nd, *w);
      }
    }
  }
}

}  // namespace agmap
