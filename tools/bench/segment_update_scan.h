// The previous eq. (5) minimiser of the curvature speeds (an 8-point scan and 24 golden-section
// steps), kept out of the library for comparisons: the bench's tables and the test that the
// bounded search (solver/segment_update.h segment_update_curvature) only finds lower minima
// (tests/pipeline/curvature_minimiser.cpp). A march uses it through SolverTuning::minimiser:
//   options.detail.minimiser = bench::scan_minimiser;
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

#include "agmap/solver/segment_update.h"

namespace agmap::bench {

using detail::evaluate_at;
using detail::lower_bound_on;
using detail::SegmentUpdate;

// eq. (5) of a curvature speed (f1 or f2) for the segment whose ends project to A (x_j, value
// uj) and B (x_k, value uk), both given as 2-D coordinates in x's tangent frame relative to x.
// A == B is a point update. cutoff and f_top (speed_max(field, x), or any f_top >= f(x, .)) prune
// work that cannot matter: where the bound of lower_bound_on shows g >= cutoff on [0, 1], or on
// the bracket the golden section would refine, that work is skipped and the value returned is a
// number >= cutoff (not the minimum). Below cutoff the result is exactly the unpruned one
// (cutoff = inf: no pruning). f may make g non-convex in t, so a coarse scan finds the best
// bracket and a golden-section search refines it. Euclidean and l1 segments go to the library's
// segment_update (scan_minimiser below): their minimisers are exact there.
inline SegmentUpdate segment_update_scan(const SpeedField& field, int x, const double A[2],
                                         const double B[2], double uj, double uk,
                                         double cutoff = std::numeric_limits<double>::infinity(),
                                         double f_top = 1.0) {
  SegmentUpdate best, trial;
  const double d1 = A[0] - B[0], d2 = A[1] - B[1];
  const double dd = d1 * d1 + d2 * d2;
  const double scale = A[0] * A[0] + A[1] * A[1] + B[0] * B[0] + B[1] * B[1];
  if (!(dd > 1e-24 * scale)) {  // a point update (degenerate segment)
    evaluate_at(field, x, A, B, uj, uk, uj < uk ? 1.0 : 0.0, best);
    return best;
  }
  // nothing on [0, 1] can go below cutoff
  if (detail::prune_whole_segment(B, d1, d2, dd, uj, uk, f_top, cutoff, best)) return best;
  const bool prune = cutoff < std::numeric_limits<double>::infinity();
  evaluate_at(field, x, A, B, uj, uk, 0.0, best);
  evaluate_at(field, x, A, B, uj, uk, 1.0, trial);
  if (trial.value < best.value) best = trial;
  constexpr int kScan = 8;
  int best_i = best.t == 0 ? 0 : kScan;
  for (int i = 1; i < kScan; ++i) {
    evaluate_at(field, x, A, B, uj, uk, double(i) / kScan, trial);
    if (trial.value < best.value) {
      best = trial;
      best_i = i;
    }
  }
  double lo = double(std::max(best_i - 1, 0)) / kScan;
  double hi = double(std::min(best_i + 1, kScan)) / kScan;
  // The golden section only replaces best by a value below it; where the bound shows none in
  // [lo, hi] lies below min(best, cutoff) the outcome cannot change a caller's map.
  if (prune &&
      lower_bound_on(B, d1, d2, dd, uj, uk, f_top, lo, hi) >= std::min(best.value, cutoff)) {
    best.pruned = best.value >= cutoff;
    return best;
  }
  // Golden section on [lo, hi]: 24 steps shrink the bracket by 0.618^24 ~ 1e-5 of 1/4; g's error
  // at the minimum is second order in that.
  const double r = 0.6180339887498949;
  double c = hi - r * (hi - lo), e = lo + r * (hi - lo);
  SegmentUpdate gc, ge;
  evaluate_at(field, x, A, B, uj, uk, c, gc);
  evaluate_at(field, x, A, B, uj, uk, e, ge);
  for (int it = 0; it < 24; ++it) {
    if (gc.value < ge.value) {
      hi = e;
      e = c;
      ge = gc;
      c = hi - r * (hi - lo);
      evaluate_at(field, x, A, B, uj, uk, c, gc);
    } else {
      lo = c;
      c = e;
      gc = ge;
      e = lo + r * (hi - lo);
      evaluate_at(field, x, A, B, uj, uk, e, ge);
    }
  }
  if (gc.value < best.value) best = gc;
  if (ge.value < best.value) best = ge;
  return best;
}

// As SolverTuning::minimiser: the scan on the curvature speeds' segments, the library's
// segment_update on the others (euclidean, l1, point updates), as the march did with the scan on.
inline SegmentUpdate scan_minimiser(const SpeedField& field, int x, const double A[2],
                                    const double B[2], double uj, double uk, double cutoff,
                                    double f_top) {
  if (field.metric == Metric::curvature || field.metric == Metric::curvature_variation)
    return segment_update_scan(field, x, A, B, uj, uk, cutoff, f_top);
  return detail::segment_update(field, x, A, B, uj, uk, cutoff, f_top);
}

}  // namespace agmap::bench
