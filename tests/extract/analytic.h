// Analytic maps and small helpers shared by the extract tests: exact distances whose level sets,
// paths and skeletons are known in closed form.
#pragma once
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "agmap/extract/surface_query.h"
#include "agmap/mesh/shapes.h"
#include "agmap/mesh/surface.h"

namespace agmap::test {

constexpr double kPi = 3.14159265358979323846;

struct AnalyticMap {
  std::vector<double> distance;
  RowMatrixX3d direction;
  std::vector<int> label;  // index into the source list of the nearest source
};

// Euclidean distance to the nearest of `sources` (a flat surface makes it the geodesic one), the
// unit direction toward that source, and its index in `sources` as the label.
inline AnalyticMap nearest_source_map(const Surface& s, const std::vector<int>& sources) {
  AnalyticMap m;
  const int nv = static_cast<int>(s.V.rows());
  m.distance.assign(nv, std::numeric_limits<double>::infinity());
  m.direction = RowMatrixX3d::Zero(nv, 3);
  m.label.assign(nv, -1);
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < static_cast<int>(sources.size()); ++k) {
      const double d = (s.V.row(sources[k]) - s.V.row(v)).norm();
      if (d < m.distance[v]) {
        m.distance[v] = d;
        m.label[v] = k;
      }
    }
  for (int v = 0; v < nv; ++v)
    if (m.distance[v] > 0)
      m.direction.row(v) = (s.V.row(sources[m.label[v]]) - s.V.row(v)) / m.distance[v];
  return m;
}

// Great-circle distance on the sphere of radius r centred at the origin from vertex `pole`, and the
// tangent direction at each vertex toward the pole along the great circle.
inline AnalyticMap sphere_map(const Surface& s, int pole, double r) {
  AnalyticMap m;
  const int nv = static_cast<int>(s.V.rows());
  m.distance.resize(nv);
  m.direction = RowMatrixX3d::Zero(nv, 3);
  m.label.assign(nv, 0);
  const Eigen::Vector3d p = s.V.row(pole).normalized();
  for (int v = 0; v < nv; ++v) {
    const Eigen::Vector3d x = s.V.row(v).normalized();
    m.distance[v] = v == pole ? 0.0 : r * std::acos(std::clamp(x.dot(p), -1.0, 1.0));
    const Eigen::Vector3d t = p - p.dot(x) * x;
    if (v != pole && t.norm() > 1e-12) m.direction.row(v) = t.normalized();
  }
  return m;
}

// The closest point of the surface to p (brute force over every face).
inline SurfacePoint locate(const Surface& s, const Eigen::Vector3d& p) {
  SurfacePoint best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int f = 0; f < s.F.rows(); ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    const Eigen::Vector3d w = closest_point_on_triangle(p, a, b, c);
    const Eigen::Vector3d q = w[0] * a + w[1] * b + w[2] * c;
    if ((q - p).norm() < best_d) {
      best_d = (q - p).norm();
      best.face = f;
      best.bary = w;
      best.position = q;
    }
  }
  return best;
}

// The unit disk centred at the origin in z = 0: an n x n grid on [-1, 1]^2 mapped onto the disk by
// the elliptical square-to-disk map, so that the grid's boundary lands exactly on the circle.
inline Surface unit_disk(int n) {
  Surface s = grid_plane(n, n, 2.0, 2.0);
  for (int v = 0; v < s.V.rows(); ++v) {
    const double x = s.V(v, 0) - 1.0, y = s.V(v, 1) - 1.0;
    s.V(v, 0) = x * std::sqrt(1 - y * y / 2);
    s.V(v, 1) = y * std::sqrt(1 - x * x / 2);
  }
  return s;
}

// Distance from p to the segment [a, b].
inline double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace agmap::test
