// Front chords (front_chords.h): an empty-ball test per row member, over the members nearer the
// centre (only those can lie in the ball).
#include "agmap/solver/front_chords.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace agmap {

FrontChords front_chords(const Surface& surface, const Neighbourhoods& nb,
                         const FrontChordOptions& options, const RowMatrixX3d* normals) {
  FrontChords out;
  const int nv = int(surface.V.rows());
  if (!(options.clearance > 0) || nb.offsets.size() != size_t(nv) + 1) return out;
  const double* V = surface.V.data();
  const double c2 = std::min(1.0, options.clearance) * std::min(1.0, options.clearance);
  const double max_spacings =
      surface.F.rows() > 0 ? options.max_spacings : options.cloud_max_spacings;
  const bool limit = max_spacings > 0 && nb.spacing.size() == size_t(nv);
  const double* N =
      normals && normals->rows() == nv && options.max_normal_angle > 0 ? normals->data() : nullptr;
  const double min_cos = std::cos(options.max_normal_angle);
  auto d2 = [V](int a, int b) {
    const double x = V[3 * a] - V[3 * b], y = V[3 * a + 1] - V[3 * b + 1],
                 z = V[3 * a + 2] - V[3 * b + 2];
    return x * x + y * y + z * z;
  };
  // Two passes over the rows, count then fill, so the compressed rows need no merge and each row
  // is written by one task: the same output for any thread count.
  auto for_chords = [&](int x, auto&& emit) {
    for (const int* p = nb.begin(x); p != nb.end(x); ++p) {
      const int y = *p;
      const double l2 = d2(x, y);
      if (N &&
          N[3 * x] * N[3 * y] + N[3 * x + 1] * N[3 * y + 1] + N[3 * x + 2] * N[3 * y + 2] < min_cos)
        continue;
      if (limit) {
        // The smaller end's spacing: where density changes (the Duck) a chord measured by its
        // coarse end spans several of its fine end's faces (tools/bench/README.md).
        const double r = max_spacings * std::min(nb.spacing[x], nb.spacing[y]);
        if (l2 > r * r) continue;
      }
      const double m[3] = {0.5 * (V[3 * x] + V[3 * y]), 0.5 * (V[3 * x + 1] + V[3 * y + 1]),
                           0.5 * (V[3 * x + 2] + V[3 * y + 2])};
      const double ball2 = 0.25 * c2 * l2;
      bool blocked = false;
      for (const int* q = nb.begin(x); q != nb.end(x) && !blocked; ++q) {
        if (*q == y) continue;
        // A point of the ball is nearer x than |x y|, so farther members cannot block.
        if (d2(x, *q) >= l2) continue;
        const double a = V[3 * *q] - m[0], b = V[3 * *q + 1] - m[1], c = V[3 * *q + 2] - m[2];
        blocked = a * a + b * b + c * c < ball2;
      }
      if (!blocked) emit(y);
    }
  };
  out.offsets.assign(size_t(nv) + 1, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, nv, 512), [&](const tbb::blocked_range<int>& r) {
    for (int x = r.begin(); x < r.end(); ++x) {
      int count = 0;
      for_chords(x, [&](int) { ++count; });
      out.offsets[size_t(x) + 1] = count;
    }
  });
  for (int x = 0; x < nv; ++x) out.offsets[size_t(x) + 1] += out.offsets[x];
  out.index.resize(size_t(out.offsets[nv]));
  tbb::parallel_for(tbb::blocked_range<int>(0, nv, 512), [&](const tbb::blocked_range<int>& r) {
    for (int x = r.begin(); x < r.end(); ++x) {
      int at = out.offsets[x];
      for_chords(x, [&](int y) { out.index[size_t(at++)] = y; });
    }
  });
  if (out.index.empty()) out.offsets.clear();
  return out;
}

}  // namespace agmap
