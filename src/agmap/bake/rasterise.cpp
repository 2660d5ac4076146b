// Conservative scan conversion of UV triangles, with barycentric interpolation of corner values.
#include "agmap/bake/rasterise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "agmap/error.h"

namespace agmap {
namespace {

using Vec2 = Eigen::Vector2d;

// Separating-axis test between a triangle and the closed unit texel square at (x, y): they
// overlap with positive area unless some axis (the two box axes, the three edge normals)
// separates them. Touching along an edge or at a point does not count.
bool overlaps_texel(const Vec2 p[3], int x, int y) {
  const double eps = 1e-9;
  auto separated = [&](const Vec2& axis) {
    double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
    for (int k = 0; k < 3; ++k) {
      const double t = axis.dot(p[k]);
      tmin = std::min(tmin, t);
      tmax = std::max(tmax, t);
    }
    const double c = axis.x() * (x + 0.5) + axis.y() * (y + 0.5);
    const double r = 0.5 * (std::abs(axis.x()) + std::abs(axis.y()));
    const double scale = eps * (std::abs(c) + r + 1.0);
    return tmax <= c - r + scale || tmin >= c + r - scale;
  };
  if (separated(Vec2(1, 0)) || separated(Vec2(0, 1))) return false;
  for (int k = 0; k < 3; ++k) {
    const Vec2 e = p[(k + 1) % 3] - p[k];
    if (separated(Vec2(-e.y(), e.x()))) return false;
  }
  return true;
}

// Barycentric weights of the point of triangle p nearest to q, and the distance to it.
double nearest_weights(const Vec2 p[3], double area2, const Vec2& q, double w[3]) {
  // area2: twice the signed area, nonzero here (degenerate triangles are skipped).
  const double b0 = ((p[1] - q).x() * (p[2] - q).y() - (p[1] - q).y() * (p[2] - q).x()) / area2;
  const double b1 = ((p[2] - q).x() * (p[0] - q).y() - (p[2] - q).y() * (p[0] - q).x()) / area2;
  const double b2 = 1.0 - b0 - b1;
  if (b0 >= 0 && b1 >= 0 && b2 >= 0) {
    w[0] = b0, w[1] = b1, w[2] = b2;
    return 0.0;
  }
  // Outside: the nearest point lies on one of the edges.
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const int j = (k + 1) % 3;
    const Vec2 e = p[j] - p[k];
    const double t = std::clamp((q - p[k]).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const double d = (p[k] + t * e - q).norm();
    if (d < best) {
      best = d;
      w[0] = w[1] = w[2] = 0.0;
      w[k] = 1.0 - t;
      w[j] = t;
    }
  }
  return best;
}

float interpolate(const double w[3], const double v[3]) {
  int largest = 0;
  for (int k = 1; k < 3; ++k)
    if (w[k] > w[largest]) largest = k;
  if (!std::isfinite(v[largest])) return std::numeric_limits<float>::quiet_NaN();
  double sum = 0, weight = 0;
  for (int k = 0; k < 3; ++k)
    if (std::isfinite(v[k])) sum += w[k] * v[k], weight += w[k];
  return static_cast<float>(sum / weight);
}

}  // namespace

Texture rasterise(const UVTriangles& triangles, const RasteriseOptions& options) {
  if (options.width <= 0 || options.height <= 0 || options.width > 65536 || options.height > 65536)
    throw Error("rasterise: texture size " + std::to_string(options.width) + " x " +
                std::to_string(options.height) + " is out of range (1..65536)");
  if (triangles.uv.rows() % 3 != 0 ||
      static_cast<Eigen::Index>(triangles.value.size()) != triangles.uv.rows())
    throw Error("rasterise: " + std::to_string(triangles.uv.rows()) + " corner UVs and " +
                std::to_string(triangles.value.size()) +
                " corner values (need 3 of each per triangle)");
  const int W = options.width, H = options.height;
  Texture tex;
  tex.width = W;
  tex.height = H;
  const size_t n = static_cast<size_t>(W) * H;
  tex.value.assign(n, std::numeric_limits<float>::quiet_NaN());
  tex.state.assign(n, Texel::background);
  // Distance from each texel centre to the triangle that set it: nearest wins.
  std::vector<float> owner_distance(n, std::numeric_limits<float>::infinity());

  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (int t = 0; t < triangles.triangles(); ++t) {
    Vec2 p[3];
    double v[3];
    bool finite_uv = true;
    for (int k = 0; k < 3; ++k) {
      p[k] = Vec2(triangles.uv(3 * t + k, 0) * W, triangles.uv(3 * t + k, 1) * H);
      finite_uv = finite_uv && p[k].allFinite();
      v[k] = triangles.value[3 * static_cast<size_t>(t) + k];
    }
    const double area2 =
        finite_uv ? (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x()
                  : 0.0;
    // Relative threshold: a sliver below 1e-12 of its bounding box in area has no inside.
    const double extent =
        finite_uv ? std::max((p[1] - p[0]).squaredNorm(), (p[2] - p[0]).squaredNorm()) : 0.0;
    if (!(std::abs(area2) > 1e-12 * extent) || extent == 0.0) {
      ++tex.degenerate_triangles;
      continue;
    }
    for (int k = 0; k < 3; ++k)
      if (std::isfinite(v[k])) vmin = std::min(vmin, v[k]), vmax = std::max(vmax, v[k]);

    const double xmin = std::min({p[0].x(), p[1].x(), p[2].x()}),
                 xmax = std::max({p[0].x(), p[1].x(), p[2].x()});
    const double ymin = std::min({p[0].y(), p[1].y(), p[2].y()}),
                 ymax = std::max({p[0].y(), p[1].y(), p[2].y()});
    if (xmin < 0 || ymin < 0 || xmax > W || ymax > H) ++tex.clipped_triangles;
    const int x0 = std::max(0, static_cast<int>(std::floor(xmin))),
              x1 = std::min(W - 1, static_cast<int>(std::floor(xmax)));
    const int y0 = std::max(0, static_cast<int>(std::floor(ymin))),
              y1 = std::min(H - 1, static_cast<int>(std::floor(ymax)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (!overlaps_texel(p, x, y)) continue;
        double w[3];
        const double d = nearest_weights(p, area2, Vec2(x + 0.5, y + 0.5), w);
        const size_t i = static_cast<size_t>(y) * W + x;
        if (d < owner_distance[i]) {
          owner_distance[i] = static_cast<float>(d);
          tex.value[i] = interpolate(w, v);
          tex.state[i] = Texel::chart;
        }
      }
  }
  if (vmin <= vmax) tex.value_min = vmin, tex.value_max = vmax;
  return tex;
}

}  // namespace agmap
