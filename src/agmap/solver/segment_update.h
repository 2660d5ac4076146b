// The ordered upwind update of eq. (5), shared by the TI and TS solvers: the arrival time at x
// through one front segment x_j x_k projected to x's tangent plane.
#pragma once
#include <algorithm>
#include <cmath>

#include "agmap/speed/speed.h"

namespace agmap::detail {

struct SegmentUpdate {
  double value;   // V_{x_j,x_k}(x) of eq. (5)
  double t;       // the minimising t in [0, 1]: the weight of x_j
  double a1, a2;  // the minimising unit direction a in x's frame, from x toward the front point
                  // (upwind); (0, 0) when x projects onto the front point itself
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

// eq. (5) for the segment whose ends project to A (x_j, value uj) and B (x_k, value uk), both
// given as 2-D coordinates in x's tangent frame relative to x. A == B is a point update.
//   euclidean: g is convex; its stationary point has a closed form (below).
//   l1: tau / f = |p1| + |p2| is convex piecewise linear; its minimum is at t = 0, 1 or a kink.
//   others: f may make g non-convex in t, so a coarse scan finds the best bracket and a golden
//   section search refines it.
inline SegmentUpdate segment_update(const SpeedField& field, int x, const double A[2], const double B[2],
                                    double uj, double uk) {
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
    const double delta = uj - uk;
    double t;
    if (delta * delta < dd) {
      const double t0 = -(B[0] * d1 + B[1] * d2) / dd;
      const double q1 = B[0] + t0 * d1, q2 = B[1] + t0 * d2;
      const double q = std::sqrt(q1 * q1 + q2 * q2);
      t = std::clamp(t0 - delta * q / (std::sqrt(dd) * std::sqrt(dd - delta * delta)), 0.0, 1.0);
    } else {
      t = delta > 0 ? 0.0 : 1.0;
    }
    evaluate_at(field, x, A, B, uj, uk, t, best);
    return best;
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
