// Grid broad phase over bounding boxes, then exact triangle-triangle intersection area by
// clipping one triangle against the other's three half-planes (Sutherland-Hodgman).
#include "agmap/bake/uv_overlap.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "agmap/error.h"

namespace agmap {
namespace {

using Vec2 = Eigen::Vector2d;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

// Area shared by two counter-clockwise triangles.
double shared_area(const std::array<Vec2, 3>& a, const std::array<Vec2, 3>& b) {
  std::vector<Vec2> poly(a.begin(), a.end()), next;
  for (int k = 0; k < 3 && !poly.empty(); ++k) {
    const Vec2 p = b[k], e = b[(k + 1) % 3] - b[k];
    next.clear();
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vec2& s = poly[i];
      const Vec2& t = poly[(i + 1) % poly.size()];
      const double ds = cross(e, s - p), dt = cross(e, t - p);  // > 0: inside (left of edge)
      if (ds >= 0) next.push_back(s);
      if ((ds >= 0) != (dt >= 0)) next.push_back(s + (t - s) * (ds / (ds - dt)));
    }
    poly.swap(next);
  }
  return poly.size() < 3 ? 0.0 : polygon_area(poly);
}

}  // namespace

UVOverlap uv_overlap(const Eigen::MatrixX2d& corner_uv, const UVOverlapOptions& options) {
  if (corner_uv.rows() % 3 != 0)
    throw Error("uv_overlap: " + std::to_string(corner_uv.rows()) +
                " corner UVs is not 3 per triangle");
  const int n = static_cast<int>(corner_uv.rows() / 3);
  UVOverlap out;
  std::vector<std::array<Vec2, 3>> tri(n);
  std::vector<char> usable(n, 0);
  Eigen::AlignedBox2d all;
  for (int t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) tri[t][k] = corner_uv.row(3 * t + k).transpose();
    const double a2 = cross(tri[t][1] - tri[t][0], tri[t][2] - tri[t][0]);
    if (!std::isfinite(a2) || std::abs(a2) <= 2 * options.min_area) continue;
    if (a2 < 0) std::swap(tri[t][1], tri[t][2]);  // clip in counter-clockwise order
    usable[t] = 1;
    for (int k = 0; k < 3; ++k) all.extend(tri[t][k]);
  }
  if (all.isEmpty()) return out;
  // About one triangle per cell on average.
  const int cells = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(n))), 1, 4096);
  const Vec2 lo = all.min(), size = (all.max() - all.min()).cwiseMax(1e-300);
  auto cell = [&](double x, double y) {
    const int cx = std::clamp(static_cast<int>((x - lo.x()) / size.x() * cells), 0, cells - 1);
    const int cy = std::clamp(static_cast<int>((y - lo.y()) / size.y() * cells), 0, cells - 1);
    return std::array<int, 2>{cx, cy};
  };
  std::vector<Eigen::AlignedBox2d> box(n);
  std::vector<std::vector<int>> grid(static_cast<size_t>(cells) * cells);
  for (int t = 0; t < n; ++t) {
    if (!usable[t]) continue;
    for (int k = 0; k < 3; ++k) box[t].extend(tri[t][k]);
    const auto c0 = cell(box[t].min().x(), box[t].min().y()),
               c1 = cell(box[t].max().x(), box[t].max().y());
    for (int cy = c0[1]; cy <= c1[1]; ++cy)
      for (int cx = c0[0]; cx <= c1[0]; ++cx)
        grid[static_cast<size_t>(cy) * cells + cx].push_back(t);
  }
  std::vector<char> involved(n, 0);
  for (int cy = 0; cy < cells; ++cy)
    for (int cx = 0; cx < cells; ++cx) {
      const auto& here = grid[static_cast<size_t>(cy) * cells + cx];
      for (size_t i = 0; i < here.size(); ++i)
        for (size_t j = i + 1; j < here.size(); ++j) {
          const int a = std::min(here[i], here[j]), b = std::max(here[i], here[j]);
          const Eigen::AlignedBox2d common = box[a].intersection(box[b]);
          if (common.isEmpty()) continue;
          // Test each pair once: in the cell holding the low corner of the boxes' intersection.
          if (cell(common.min().x(), common.min().y()) != std::array<int, 2>{cx, cy}) continue;
          const double area = shared_area(tri[a], tri[b]);
          if (area <= options.min_area) continue;
          ++out.pair_count;
          out.area += area;
          involved[a] = involved[b] = 1;
          if (static_cast<int>(out.pairs.size()) < options.max_pairs) out.pairs.push_back({a, b});
        }
    }
  out.triangle_count = static_cast<int>(std::count(involved.begin(), involved.end(), 1));
  std::sort(out.pairs.begin(), out.pairs.end());
  return out;
}

}  // namespace agmap
