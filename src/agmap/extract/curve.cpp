#include "agmap/extract/curve.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace agmap {

const char* curve_kind_name(CurveKind kind) {
  switch (kind) {
    case CurveKind::path:
      return "path";
    case CurveKind::isocontour:
      return "isocontour";
    case CurveKind::offset:
      return "offset";
    case CurveKind::medial_axis:
      return "medial_axis";
    case CurveKind::ridge:
      return "ridge";
    case CurveKind::valley:
      return "valley";
  }
  return "unknown";
}

double curve_length(const Curve& curve) {
  double length = 0;
  const size_t n = curve.points.size();
  for (size_t i = 1; i < n; ++i) length += (curve.points[i] - curve.points[i - 1]).norm();
  if (curve.closed && n > 2) length += (curve.points[0] - curve.points[n - 1]).norm();
  return length;
}

namespace {

// Curve ends 2c (start) and 2c + 1 (end) at one meeting point, found through a grid of cells of
// the tolerance's size.
struct EndPoints {
  std::vector<int> point_of_end;          // per end: its meeting point
  std::vector<std::vector<int>> ends_at;  // per meeting point: the ends there
};

EndPoints meeting_points(const std::vector<Curve>& curves, const std::vector<char>& open,
                         double tolerance) {
  EndPoints e;
  e.point_of_end.assign(2 * curves.size(), -1);
  std::vector<Eigen::Vector3d> where;
  std::map<std::tuple<long long, long long, long long>, std::vector<int>>
      grid;  // cell -> meeting points
  // The grid only narrows the search (the distance test decides), so any cell of at least the
  // tolerance is correct. It is also kept at least 1e-12 of the ends' extent, so that cell indices
  // stay far inside long long: a tolerance of 0 (only identical ends meet) once gave 1e-300 cells
  // and indices that overflowed (UBSan, the TI medial axis of a disc).
  double extent = 0;
  for (size_t c = 0; c < curves.size(); ++c)
    if (open[c])
      extent = std::max({extent, curves[c].points.front().cwiseAbs().maxCoeff(),
                         curves[c].points.back().cwiseAbs().maxCoeff()});
  const double cell = std::max({tolerance, 1e-12 * extent, 1e-300});
  auto index = [cell](double v) {
    return static_cast<long long>(std::clamp(std::floor(v / cell), -1e15, 1e15));
  };
  for (size_t c = 0; c < curves.size(); ++c) {
    if (!open[c]) continue;
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d& p = side == 0 ? curves[c].points.front() : curves[c].points.back();
      const long long x = index(p.x()), y = index(p.y()), z = index(p.z());
      int found = -1;
      for (long long dx = -1; dx <= 1 && found < 0; ++dx)
        for (long long dy = -1; dy <= 1 && found < 0; ++dy)
          for (long long dz = -1; dz <= 1 && found < 0; ++dz) {
            auto it = grid.find({x + dx, y + dy, z + dz});
            if (it == grid.end()) continue;
            for (int m : it->second)
              if ((where[m] - p).norm() <= tolerance) {
                found = m;
                break;
              }
          }
      if (found < 0) {
        found = static_cast<int>(where.size());
        where.push_back(p);
        e.ends_at.emplace_back();
        grid[{x, y, z}].push_back(found);
      }
      e.point_of_end[2 * c + side] = found;
      e.ends_at[found].push_back(static_cast<int>(2 * c + side));
    }
  }
  return e;
}

// The unit direction in which a curve leaves the meeting point at `end`.
Eigen::Vector3d leaving(const Curve& c, int side) {
  const size_t n = c.points.size();
  const Eigen::Vector3d& at = side == 0 ? c.points[0] : c.points[n - 1];
  // A few points in, so that one short zigzag segment does not decide the direction.
  const size_t k = std::min<size_t>(3, n - 1);
  const Eigen::Vector3d d = (side == 0 ? c.points[k] : c.points[n - 1 - k]) - at;
  const double len = d.norm();
  return len > 0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::Zero();
}

}  // namespace

std::vector<Curve> join_curves(std::vector<Curve> curves, double tolerance) {
  const size_t n = curves.size();
  std::vector<char> open(n, 0);
  for (size_t c = 0; c < n; ++c) open[c] = !curves[c].closed && curves[c].points.size() >= 2;
  const EndPoints e = meeting_points(curves, open, tolerance);
  // Pairs of ends joined at their meeting point: straightest first (the two leaving directions
  // most nearly opposite), same kind only.
  std::vector<int> partner(2 * n, -1);
  for (const std::vector<int>& ends : e.ends_at) {
    std::vector<std::tuple<double, int, int>> pairs;
    for (size_t a = 0; a < ends.size(); ++a)
      for (size_t b = a + 1; b < ends.size(); ++b) {
        const int ea = ends[a], eb = ends[b];
        if (ea / 2 == eb / 2 && curves[ea / 2].points.size() <= 2)
          continue;  // a segment onto itself
        if (curves[ea / 2].kind != curves[eb / 2].kind) continue;
        const double straightness =
            leaving(curves[ea / 2], ea % 2).dot(leaving(curves[eb / 2], eb % 2));
        pairs.emplace_back(straightness, ea, eb);
      }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [s, ea, eb] : pairs)
      if (partner[ea] < 0 && partner[eb] < 0) partner[ea] = eb, partner[eb] = ea;
  }
  std::vector<Curve> out;
  std::vector<char> used(n, 0);
  std::vector<size_t> seen(n, n);  // walking back from curve c: the curves passed, stamped c
  // Appends curve c entered at `side` (0: from its start) to `into`, the shared point once.
  auto append = [&](Curve& into, const Curve& c, int side) {
    const size_t m = c.points.size();
    for (size_t i = 0; i < m; ++i) {
      const size_t k = side == 0 ? i : m - 1 - i;
      if (i == 0 && !into.points.empty()) continue;
      into.points.push_back(c.points[k]);
      into.values.push_back(k < c.values.size() ? c.values[k] : std::nan(""));
    }
    if (!(into.level == c.level)) into.level = std::nan("");
  };
  auto walk = [&](size_t first, int entry_side) {
    Curve joined = curves[first];
    joined.points.clear();
    joined.values.clear();
    size_t c = first;
    int side = entry_side;
    while (true) {
      used[c] = 1;
      append(joined, curves[c], side);
      const int exit_end = static_cast<int>(2 * c) + (1 - side);
      const int next = partner[exit_end];
      if (next < 0) break;
      if (static_cast<size_t>(next / 2) == first && next % 2 == entry_side) {
        joined.closed = true;  // back at the start
        joined.points.pop_back();
        joined.values.pop_back();
        break;
      }
      if (used[next / 2]) break;
      c = static_cast<size_t>(next / 2);
      side = next % 2;
    }
    if (joined.closed && joined.points.size() < 3) joined.closed = false;
    out.push_back(std::move(joined));
  };
  for (size_t c = 0; c < n; ++c) {
    if (used[c]) continue;
    if (!open[c]) {
      used[c] = 1;
      out.push_back(std::move(curves[c]));
      continue;
    }
    // Start from a free end of this chain: walk back from c's start along partners first.
    size_t at = c;
    int side = 0;  // we will enter `at` at this side
    while (partner[2 * at + side] >= 0) {
      const int prev = partner[2 * at + side];
      if (seen[prev / 2] == c || used[prev / 2]) break;
      seen[at] = c;
      at = static_cast<size_t>(prev / 2);
      side = 1 - prev % 2;
      if (at == c) break;  // a cycle: start anywhere
    }
    walk(at, side);
  }
  return out;
}

}  // namespace agmap
