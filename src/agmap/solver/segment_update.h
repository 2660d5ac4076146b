// The ordered upwind update of eq. (5), shared by the TI and TS solvers: the arrival time at x
// through one front segment x_j x_k projected to x's tangent plane.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

#include "agmap/speed/speed.h"

namespace agmap::detail {

struct SegmentUpdate {
  double value;   // V_{x_j,x_k}(x) of eq. (5)
  double t;       // the minimising t in [0, 1]: the weight of x_j
  double a1, a2;  // the minimising unit direction a in x's frame, from x toward the front point
                  // (upwind); (0, 0) when x projects onto the front point itself
  bool pruned = false;  // settled by the lower bound (value >= cutoff, not the minimum)
};

// Evaluate g(t) = tau(t) / f(x, a) + t u_j + (1 - t) u_k with p(t) = t A + (1 - t) B.
inline void evaluate_at(const SpeedField& field, int x, const double A[2], const double B[2],
                        double uj, double uk, double t, SegmentUpdate& out) {
  const double p1 = B[0] + t * (A[0] - B[0]), p2 = B[1] + t * (A[1] - B[1]);
  const double tau = std::sqrt(p1 * p1 + p2 * p2);
  const double interp = uk + t * (uj - uk);
  out.t = t;
  if (tau < 1e-300) {
    out.value = interp;
    out.a1 = out.a2 = 0;
    return;
  }
  out.a1 = p1 / tau;
  out.a2 = p2 / tau;
  out.value = tau / speed(field, x, out.a1, out.a2) + interp;
}

// argmin over t in [lo, hi] of tau(t) + s (uk + t (uj - uk)) for s >= 0, with delta = s (uj - uk):
// the euclidean g scaled by s. Convex, so the stationary point clamped to [lo, hi]. g'(t) = 0
// gives (t - t0) |d| = -delta q / sqrt(|d|^2 - delta^2) (t0 the foot of the perpendicular from
// x, q its distance) when |delta| < |d|; otherwise g is monotone with the sign of delta.
inline double euclidean_argmin(const double B[2], double d1, double d2, double dd, double delta, double lo,
                               double hi) {
  if (delta * delta < dd) {
    const double t0 = -(B[0] * d1 + B[1] * d2) / dd;
    const double q1 = B[0] + t0 * d1, q2 = B[1] + t0 * d2;
    const double q = std::sqrt(q1 * q1 + q2 * q2);
    return std::clamp(t0 - delta * q / (std::sqrt(dd) * std::sqrt(dd - delta * delta)), lo, hi);
  }
  return delta > 0 ? lo : hi;
}

// A lower bound on g over [lo, hi] (d = A - B) from f <= f_top: g(t) >= tau(t) / f_top + interp(t), whose
// minimum is euclidean_argmin's with s = f_top.
// It is lowered by 1e-12 relative so that rounding never lets it pass a value g really reaches.
inline double lower_bound_on(const double B[2], double d1, double d2, double dd, double uj, double uk,
                             double f_top, double lo, double hi) {
  const double t = euclidean_argmin(B, d1, d2, dd, f_top * (uj - uk), lo, hi);
  const double p1 = B[0] + t * d1, p2 = B[1] + t * d2;
  const double g = std::sqrt(p1 * p1 + p2 * p2) / f_top + uk + t * (uj - uk);
  return g - 1e-12 * std::abs(g);
}

// eq. (5) for the segment whose ends project to A (x_j, value uj) and B (x_k, value uk), both
// given as 2-D coordinates in x's tangent frame relative to x. A == B is a point update.
// cutoff and f_top (speed_max(field, x), or any f_top >= f(x, .)) prune work that cannot matter:
// where the bound of lower_bound_on shows g >= cutoff on [0, 1], or on the bracket the general
// minimiser would refine, that work is skipped and the value returned is a number >= cutoff
// (not the minimum). Below cutoff the result is exactly the unpruned one (cutoff = inf: no
// pruning), so a caller that keeps a value only when it is below cutoff sees no difference.
//   euclidean: g is convex; its stationary point has a closed form (below).
//   l1: tau / f = |p1| + |p2| is convex piecewise linear; its minimum is at t = 0, 1 or a kink.
//   others: f may make g non-convex in t, so a coarse scan finds the best bracket and a golden
//   section search refines it.
inline SegmentUpdate segment_update(const SpeedField& field, int x, const double A[2], const double B[2],
                                    double uj, double uk,
                                    double cutoff = std::numeric_limits<double>::infinity(), double f_top = 1.0) {
  SegmentUpdate best, trial;
  const double d1 = A[0] - B[0], d2 = A[1] - B[1];
  const double dd = d1 * d1 + d2 * d2;
  const double scale = A[0] * A[0] + A[1] * A[1] + B[0] * B[0] + B[1] * B[1];
  if (!(dd > 1e-24 * scale)) {  // a point update (degenerate segment)
    evaluate_at(field, x, A, B, uj, uk, uj < uk ? 1.0 : 0.0, best);
    return best;
  }
  if (field.metric == Metric::euclidean) {
    // g(t) = sqrt(q^2 + (t - t0)^2 |d|^2) + uk + t delta with t0 the foot of the perpendicular
    // from x; g'(t) = 0 gives (t - t0) |d| = -delta q / sqrt(|d|^2 - delta^2) when |delta| < |d|.
    // g is convex, so the stationary point clamped to [0, 1] is the minimiser; when
    // |delta| >= |d| g is monotone with the sign of delta.
    evaluate_at(field, x, A, B, uj, uk, euclidean_argmin(B, d1, d2, dd, uj - uk, 0.0, 1.0), best);
    return best;
  }
  const bool prune = cutoff < std::numeric_limits<double>::infinity();
  if (prune) {
    const double bound = lower_bound_on(B, d1, d2, dd, uj, uk, f_top, 0.0, 1.0);
    if (bound >= cutoff) {
      best.value = bound;
      best.t = 0.5;
      best.a1 = best.a2 = 0;
      best.pruned = true;
      return best;
    }
  }
  evaluate_at(field, x, A, B, uj, uk, 0.0, best);
  evaluate_at(field, x, A, B, uj, uk, 1.0, trial);
  if (trial.value < best.value) best = trial;
  switch (field.metric) {
    case Metric::euclidean:
      return best;  // handled above
    case Metric::l1: {
      const double kinks[2] = {d1 != 0 ? -B[0] / d1 : -1.0, d2 != 0 ? -B[1] / d2 : -1.0};
      for (double t : kinks)
        if (t > 0 && t < 1) {
          evaluate_at(field, x, A, B, uj, uk, t, trial);
          if (trial.value < best.value) best = trial;
        }
      return best;
    }
    default: {
      constexpr int kScan = 8;
      double lo = 0, hi = 1;
      int best_i = best.t == 0 ? 0 : kScan;
      for (int i = 1; i < kScan; ++i) {
        evaluate_at(field, x, A, B, uj, uk, double(i) / kScan, trial);
        if (trial.value < best.value) {
          best = trial;
          best_i = i;
        }
      }
      lo = double(std::max(best_i - 1, 0)) / kScan;
      hi = double(std::min(best_i + 1, kScan)) / kScan;
      // The golden section only replaces best by a value below it; where the bound shows none
      // in [lo, hi] lies below min(best, cutoff) the outcome cannot change a caller's map.
      if (prune && lower_bound_on(B, d1, d2, dd, uj, uk, f_top, lo, hi) >= std::min(best.value, cutoff)) {
        best.pruned = best.value >= cutoff;
        return best;
      }
      // Golden section on [lo, hi]: 24 steps shrink the bracket by 0.618^24 ~ 1e-5 of 1/4;
      // g's error at the minimum is second order in that.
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
  }
}

}  // namespace agmap::detail
