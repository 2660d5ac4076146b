// The ordered upwind update of eq. (5), shared by the TI and TS solvers: the arrival time at x
// through one front segment x_j x_k projected to x's tangent plane.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

#include "agmap/speed/speed.h"

namespace agmap::detail {

// The real roots of a t^2 + b t + c (a linear or constant polynomial when a == 0) into r, in no
// particular order; returns how many (0 to 2). The stable form: no cancellation in b +- sqrt(disc).
inline int quadratic_roots(double a, double b, double c, double r[2]) {
  int n = 0;
  if (a == 0) {
    if (b != 0) r[n++] = -c / b;
    return n;
  }
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return 0;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  r[n++] = q / a;
  if (q != 0) r[n++] = c / q;
  return n;
}

struct SegmentUpdate {
  double value;   // V_{x_j,x_k}(x) of eq. (5)
  double t;       // the minimising t in [0, 1]: the weight of x_j
  double a1, a2;  // the minimising unit direction a in x's frame, from x toward the front point
                  // (upwind); (0, 0) when x projects onto the front point itself
  bool pruned = false;  // settled by the lower bound (value >= cutoff, not the minimum)
};

// The front point p(t) = t A + (1 - t) B seen from x: sets out.t, tau = |p(t)|, interp =
// t u_j + (1 - t) u_k and the unit direction out.a1, a2 toward p(t). Returns true when p(t) is x
// itself: then a = (0, 0) and out.value = interp, and g needs no speed.
inline bool front_point_is_x(const double A[2], const double B[2], double uj, double uk, double t,
                             SegmentUpdate& out, double& tau, double& interp) {
  const double p1 = B[0] + t * (A[0] - B[0]), p2 = B[1] + t * (A[1] - B[1]);
  tau = std::sqrt(p1 * p1 + p2 * p2);
  interp = uk + t * (uj - uk);
  out.t = t;
  if (tau < 1e-300) {
    out.value = interp;
    out.a1 = out.a2 = 0;
    return true;
  }
  out.a1 = p1 / tau;
  out.a2 = p2 / tau;
  return false;
}

// Evaluate g(t) = tau(t) / f(x, a) + t u_j + (1 - t) u_k with p(t) = t A + (1 - t) B.
inline void evaluate_at(const SpeedField& field, int x, const double A[2], const double B[2],
                        double uj, double uk, double t, SegmentUpdate& out) {
  double tau, interp;
  if (front_point_is_x(A, B, uj, uk, t, out, tau, interp)) return;
  out.value = tau / speed(field, x, out.a1, out.a2) + interp;
}

// argmin over t in [lo, hi] of tau(t) + s (uk + t (uj - uk)) for s >= 0, with delta = s (uj - uk):
// the euclidean g scaled by s. Convex, so the stationary point clamped to [lo, hi]. g'(t) = 0
// gives (t - t0) |d| = -delta q / sqrt(|d|^2 - delta^2) (t0 the foot of the perpendicular from
// x, q its distance) when |delta| < |d|; otherwise g is monotone with the sign of delta.
inline double euclidean_argmin(const double B[2], double d1, double d2, double dd, double delta,
                               double lo, double hi) {
  if (delta * delta < dd) {
    const double t0 = -(B[0] * d1 + B[1] * d2) / dd;
    const double q1 = B[0] + t0 * d1, q2 = B[1] + t0 * d2;
    const double q = std::sqrt(q1 * q1 + q2 * q2);
    return std::clamp(t0 - delta * q / (std::sqrt(dd) * std::sqrt(dd - delta * delta)), lo, hi);
  }
  return delta > 0 ? lo : hi;
}

// A lower bound on g over [lo, hi] (d = A - B) from f <= f_top: g(t) >= tau(t) / f_top + interp(t),
// whose minimum is euclidean_argmin's with s = f_top. It is lowered by 1e-12 relative so that
// rounding never lets it pass a value g really reaches.
inline double lower_bound_on(const double B[2], double d1, double d2, double dd, double uj,
                             double uk, double f_top, double lo, double hi) {
  const double t = euclidean_argmin(B, d1, d2, dd, f_top * (uj - uk), lo, hi);
  const double p1 = B[0] + t * d1, p2 = B[1] + t * d2;
  const double g = std::sqrt(p1 * p1 + p2 * p2) / f_top + uk + t * (uj - uk);
  return g - 1e-12 * std::abs(g);
}

// The whole-segment prune every minimiser starts with: where a lower bound on g over [0, 1]
// (lower_bound_on) already reaches a finite cutoff, no point of the segment can matter to a
// caller that prunes, so out gets the bound itself (>= cutoff, not the minimum), marked pruned,
// and true is returned. The first form takes a bound already computed; the second computes it
// from f <= f_top, only when cutoff is finite.
inline bool prune_whole_segment(double bound, double cutoff, SegmentUpdate& out) {
  if (!(cutoff < std::numeric_limits<double>::infinity() && bound >= cutoff)) return false;
  out.value = bound;
  out.t = 0.5;
  out.a1 = out.a2 = 0;
  out.pruned = true;
  return true;
}
inline bool prune_whole_segment(const double B[2], double d1, double d2, double dd, double uj,
                                double uk, double f_top, double cutoff, SegmentUpdate& out) {
  return cutoff < std::numeric_limits<double>::infinity() &&
         prune_whole_segment(lower_bound_on(B, d1, d2, dd, uj, uk, f_top, 0.0, 1.0), cutoff, out);
}

// eq. (5) for l1 on a segment whose ends project to A (x_j, value uj) and B (x_k, value uk), both
// given as 2-D coordinates in x's tangent frame relative to x, A != B: tau / f = |p1| + |p2| is
// convex piecewise linear, so its minimum is at t = 0, 1 or a kink. cutoff and f_top as for
// segment_update (below): where the bound of lower_bound_on shows g >= cutoff on [0, 1] the work
// is skipped and the bound (>= cutoff) is returned.
inline SegmentUpdate segment_update_l1(const SpeedField& field, int x, const double A[2],
                                       const double B[2], double uj, double uk, double cutoff,
                                       double f_top, double d1, double d2, double dd) {
  SegmentUpdate best, trial;
  if (prune_whole_segment(B, d1, d2, dd, uj, uk, f_top, cutoff, best)) return best;
  evaluate_at(field, x, A, B, uj, uk, 0.0, best);
  evaluate_at(field, x, A, B, uj, uk, 1.0, trial);
  if (trial.value < best.value) best = trial;
  const double kinks[2] = {d1 != 0 ? -B[0] / d1 : -1.0, d2 != 0 ? -B[1] / d2 : -1.0};
  for (double t : kinks)
    if (t > 0 && t < 1) {
      evaluate_at(field, x, A, B, uj, uk, t, trial);
      if (trial.value < best.value) best = trial;
    }
  return best;
}

// The curvature speeds at one vertex x, read once per segment: f = exp(-B_absolute |w(a)|) with
// w the quadratic form k(a) = a^T N a (eq. 7) or the cubic C(a, a, a) (eq. 9). w is homogeneous
// (degree 2 or 3), so along p(t) = B + t (A - B) the sign of w(a(t)) is that of the polynomial
// P(t) = w(p(t)); its roots are the kinks of g, where |w| has a V and f a peak.
struct CurvatureForm {
  bool cubic = false;
  double B = 0;
  double c[4] = {0, 0, 0, 0};  // N11, N12, N22 (quadratic) or a, b, c, d of speed.h (cubic)
  // quadratic: the eigenvalues of N and an (unnormalised) eigenvector of lam_hi; lam_lo's is
  // its perpendicular.
  double lam_hi = 0, lam_lo = 0, e_hi[2] = {0, 0};
  // cubic: w(cos phi, sin phi) = P1 cos phi + Q1 sin phi + P3 cos 3 phi + Q3 sin 3 phi, so
  // |dw / dphi| <= |(P1, Q1)| + 3 |(P3, Q3)|.
  double lipschitz = 0;

  CurvatureForm(const SpeedField& field, int x)
      : cubic(field.metric == Metric::curvature_variation) {
    B = field.B_absolute;
    if (cubic) {
      for (int i = 0; i < 4; ++i) c[i] = field.C(x, i);
      const double p1 = 0.75 * (c[0] + c[2]), q1 = 0.75 * (c[1] + c[3]);
      const double p3 = 0.25 * (c[0] - 3 * c[2]), q3 = 0.25 * (3 * c[1] - c[3]);
      lipschitz = std::sqrt(p1 * p1 + q1 * q1) + 3 * std::sqrt(p3 * p3 + q3 * q3);
    } else {
      for (int i = 0; i < 3; ++i) c[i] = field.N(x, i);
      const double m = 0.5 * (c[0] + c[2]), h = 0.5 * (c[0] - c[2]);
      const double r = std::sqrt(h * h + c[1] * c[1]);
      lam_hi = m + r;
      lam_lo = m - r;
      // (N - lam_hi) e = 0: the better conditioned of the two rows' null vectors.
      if (h >= 0) {
        e_hi[0] = r + h;
        e_hi[1] = c[1];
      } else {
        e_hi[0] = c[1];
        e_hi[1] = r - h;
      }
    }
  }

  double form(double a1, double a2) const {
    if (cubic)
      return c[0] * a1 * a1 * a1 + 3 * c[1] * a1 * a1 * a2 + 3 * c[2] * a1 * a2 * a2 +
             c[3] * a2 * a2 * a2;
    return c[0] * a1 * a1 + 2 * c[1] * a1 * a2 + c[2] * a2 * a2;
  }

  // A lower bound on min |w| over the unit directions of the shorter arc from u to v (both unit;
  // wu = w(u), wv = w(v)). Antipodal u, v: over all directions.
  double min_abs(const double u[2], const double v[2], double wu, double wv) const {
    if ((wu < 0) != (wv < 0) || wu == 0 || wv == 0) return 0;
    const double s = u[0] * v[1] - u[1] * v[0], dot = u[0] * v[0] + u[1] * v[1];
    if (cubic) {
      // |w| is lipschitz-Lipschitz in the angle; the arc is at most atan2 + a rounding margin.
      const double arc = std::atan2(std::abs(s), dot) * (1 + 1e-12) + 1e-15;
      return std::clamp(0.5 * (std::abs(wu) + std::abs(wv) - lipschitz * arc), 0.0,
                        std::min(std::abs(wu), std::abs(wv)));
    }
    // k(phi) is a sinusoid in 2 phi, monotone between its extrema at the eigenvectors: its values
    // at the arc's ends and at the eigenvectors inside the arc bound it. +-e is inside the arc
    // exactly when cross(u, e) cross(e, v) >= 0 (k(e) = k(-e)); for antipodal u, v both are.
    double lo = std::min(std::abs(wu), std::abs(wv));
    const bool positive = wu > 0;
    const double eh[2] = {e_hi[0], e_hi[1]}, el[2] = {-e_hi[1], e_hi[0]};
    for (int i = 0; i < 2; ++i) {
      const double* e = i == 0 ? eh : el;
      const double lam = i == 0 ? lam_hi : lam_lo;
      const double cu = u[0] * e[1] - u[1] * e[0], cv = e[0] * v[1] - e[1] * v[0];
      if (cu * cv >= 0 || (std::abs(s) < 1e-12 && dot < 0)) {
        if ((lam > 0) != positive || lam == 0) return 0;
        lo = std::min(lo, std::abs(lam));
      }
    }
    return lo;
  }

  // The roots of P(t) = w(B + t d) in (0, 1), ascending, into out (at most 3); returns how many.
  int kinks(const double Bp[2], const double d[2], double out[3]) const {
    if (!cubic) {
      // P(t) = p2 t^2 + p1 t + p0
      const double p0 = form(Bp[0], Bp[1]), p2 = form(d[0], d[1]);
      const double p1 =
          2 * (c[0] * Bp[0] * d[0] + c[1] * (Bp[0] * d[1] + Bp[1] * d[0]) + c[2] * Bp[1] * d[1]);
      double r[2];
      const int n = quadratic_roots(p2, p1, p0, r);
      int m = 0;
      for (int i = 0; i < n; ++i)
        if (r[i] > 0 && r[i] < 1) out[m++] = r[i];
      if (m == 2 && out[0] > out[1]) std::swap(out[0], out[1]);
      return m;
    }
    // P(t) = C(B) + 3 t C(B, B, d) + 3 t^2 C(B, d, d) + t^3 C(d): split [0, 1] at the roots of P'
    // into monotone pieces and find the root of each piece whose ends differ in sign.
    auto bilinear = [&](const double* v, const double* w) {  // C(v, v, w)
      return w[0] * (c[0] * v[0] * v[0] + 2 * c[1] * v[0] * v[1] + c[2] * v[1] * v[1]) +
             w[1] * (c[1] * v[0] * v[0] + 2 * c[2] * v[0] * v[1] + c[3] * v[1] * v[1]);
    };
    const double k0 = form(Bp[0], Bp[1]), k1 = 3 * bilinear(Bp, d), k2 = 3 * bilinear(d, Bp),
                 k3 = form(d[0], d[1]);
    auto P = [&](double t) { return k0 + t * (k1 + t * (k2 + t * k3)); };
    double ends[4] = {0, 0, 0, 1};
    int ne = 1;
    {  // P'(t) = 3 k3 t^2 + 2 k2 t + k1
      double r[2];
      const int n = quadratic_roots(3 * k3, 2 * k2, k1, r);
      if (n == 2 && r[0] > r[1]) std::swap(r[0], r[1]);
      for (int i = 0; i < n; ++i)
        if (r[i] > 0 && r[i] < 1) ends[ne++] = r[i];
      ends[ne++] = 1;
    }
    int m = 0;
    for (int i = 0; i + 1 < ne; ++i) {
      double lo = ends[i], hi = ends[i + 1], plo = P(lo), phi = P(hi);
      if (!((plo < 0 && phi > 0) || (plo > 0 && phi < 0))) continue;
      // Illinois regula falsi, kept bracketing: P is monotone on [lo, hi].
      int side = 0;
      for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {
        const double t = (lo * phi - hi * plo) / (phi - plo);
        const double pt = P(t);
        if (pt == 0 || !(t > lo && t < hi)) {
          lo = hi = std::clamp(t, lo, hi);
          break;
        }
        if ((pt < 0) == (plo < 0)) {
          lo = t;
          plo = pt;
          if (side == -1) phi *= 0.5;
          side = -1;
        } else {
          hi = t;
          phi = pt;
          if (side == 1) plo *= 0.5;
          side = 1;
        }
      }
      const double root = 0.5 * (lo + hi);
      if (root > 0 && root < 1) out[m++] = root;
    }
    return m;
  }
};

// g'(t) of eq. (5) at an evaluated point (unit a = at.a1, at.a2 with w = w(a)), with sign the sign
// of w on the side of t that matters (at a kink g has two one-sided slopes):
// g = tau exp(B |w(a)|) + interp, tau' = a.d, tau a' = d - a (a.d).
// E = exp(B |w|) = 1 / f(a), as the evaluation computed it.
inline double slope(const CurvatureForm& kf, const SegmentUpdate& at, double E, double sign,
                    double d1, double d2, double uj, double uk) {
  const double a1 = at.a1, a2 = at.a2, ad = a1 * d1 + a2 * d2;
  double g1, g2;  // the gradient of w at a
  const double* c = kf.c;
  if (kf.cubic) {
    g1 = 3 * (c[0] * a1 * a1 + 2 * c[1] * a1 * a2 + c[2] * a2 * a2);
    g2 = 3 * (c[1] * a1 * a1 + 2 * c[2] * a1 * a2 + c[3] * a2 * a2);
  } else {
    g1 = 2 * (c[0] * a1 + c[1] * a2);
    g2 = 2 * (c[1] * a1 + c[2] * a2);
  }
  return E * (ad + kf.B * sign * (g1 * (d1 - a1 * ad) + g2 * (d2 - a2 * ad))) + (uj - uk);
}

// g(t) of eq. (5) with the curvature speed read from kf; w_out = w(a), E_out = 1 / f(a) (NaN
// when p(t) is x), unit a in out.
inline void evaluate_curvature(const CurvatureForm& kf, const double A[2], const double B[2],
                               double uj, double uk, double t, SegmentUpdate& out, double& w_out,
                               double& E_out) {
  double tau, interp;
  if (front_point_is_x(A, B, uj, uk, t, out, tau, interp)) {
    w_out = E_out = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  w_out = kf.form(out.a1, out.a2);
  E_out = std::exp(kf.B * std::abs(w_out));
  out.value = tau * E_out + interp;  // tau / f
}
inline void evaluate_curvature(const CurvatureForm& kf, const double A[2], const double B[2],
                               double uj, double uk, double t, SegmentUpdate& out, double& w_out) {
  double E_unused;
  evaluate_curvature(kf, A, B, uj, uk, t, out, w_out, E_unused);
}

// Brent's minimisation (golden section with parabolic steps) of g on [lo, hi]: to within
// about 1e-7 in t. Returns the best point it evaluated.
inline SegmentUpdate brent_on(const CurvatureForm& kf, const double A[2], const double B[2],
                              double uj, double uk, double lo, double hi) {
  constexpr double golden = 0.3819660112501051, tol_abs = 1e-7, tol_rel = 1e-10;
  double a = lo, b = hi;
  SegmentUpdate bx, cur;
  double w_unused;
  double x = a + golden * (b - a), w = x, v = x;
  evaluate_curvature(kf, A, B, uj, uk, x, bx, w_unused);
  double fx = bx.value, fw = fx, fv = fx;
  double d = 0, e = 0;
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (a + b), tol1 = tol_rel * std::abs(x) + tol_abs, tol2 = 2 * tol1;
    if (std::abs(x - m) <= tol2 - 0.5 * (b - a)) break;
    bool golden_step = true;
    if (std::abs(e) > tol1) {  // try a parabola through x, w, v
      double r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
      q = 2 * (q - r);
      if (q > 0) p = -p;
      q = std::abs(q);
      const double etemp = e;
      e = d;
      if (std::abs(p) < std::abs(0.5 * q * etemp) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = x < m ? tol1 : -tol1;
        golden_step = false;
      }
    }
    if (golden_step) {
      e = (x < m ? b : a) - x;
      d = golden * e;
    }
    const double u = x + (std::abs(d) >= tol1 ? d : (d > 0 ? tol1 : -tol1));
    evaluate_curvature(kf, A, B, uj, uk, u, cur, w_unused);
    const double fu = cur.value;
    if (fu <= fx) {
      (u < x ? b : a) = x;
      v = w, fv = fw;
      w = x, fw = fx;
      x = u, fx = fu;
      bx = cur;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw;
        w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  return bx;
}

// eq. (5) for the curvature speeds: a global search over [0, 1] that cannot miss the minimum
// through a cell it skips. The segment is cut into cells at most kCell of direction apart
// (phi(t) is monotone along the segment, and f depends on the direction only) and at the kinks
// of |w|; g is evaluated at the cuts, each cell gets the lower bound of lower_bound_on with the
// largest speed over its arc of directions (CurvatureForm::min_abs), and only cells whose bound
// is below the best value so far (and the cutoff) are refined by Brent's method, lowest bound
// first.
inline SegmentUpdate segment_update_curvature(const SpeedField& field, int x, const double A[2],
                                              const double B[2], double uj, double uk,
                                              double cutoff, double f_top, double d1, double d2,
                                              double dd) {
  const bool prune = cutoff < std::numeric_limits<double>::infinity();
  SegmentUpdate best;
  // Most updates are settled by the per-vertex bound alone (about 9 in 10 on spot): that test
  // first, then the same with the segment's own arc of directions (seg_top <= f_top).
  if (prune_whole_segment(B, d1, d2, dd, uj, uk, f_top, cutoff, best)) return best;
  const CurvatureForm kf(field, x);
  const double ta = std::sqrt(A[0] * A[0] + A[1] * A[1]), tb = std::sqrt(B[0] * B[0] + B[1] * B[1]);
  const bool directions = ta > 1e-300 && tb > 1e-300;
  double ua[2] = {0, 0}, ub[2] = {0, 0}, wa = 0, wb = 0;
  if (directions) {
    ua[0] = A[0] / ta, ua[1] = A[1] / ta, ub[0] = B[0] / tb, ub[1] = B[1] / tb;
    wa = kf.form(ua[0], ua[1]);
    wb = kf.form(ub[0], ub[1]);
  }
  // (exp(-0) is 1 exactly: no exp where min_abs is 0, a seventh of the bunny f1's cell tops)
  auto cell_top = [&](const double* u, const double* v, double wu, double wv) {
    const double m = kf.min_abs(u, v, wu, wv);
    return m == 0 ? std::min(f_top, 1.0) : std::min(f_top, std::exp(-kf.B * m));
  };
  const double seg_top = directions ? cell_top(ub, ua, wb, wa) : f_top;
  const double seg_bound = lower_bound_on(B, d1, d2, dd, uj, uk, seg_top, 0.0, 1.0);
  if (prune_whole_segment(seg_bound, cutoff, best)) return best;
  // The cuts: 0, 1, directions every kCell or less between them, the kinks.
  constexpr int kMaxCells = 16;
  constexpr double kCell = 3.14159265358979323846 / 8;
  double ts[kMaxCells + 4];
  int n = 0;
  ts[n++] = 0;
  if (directions) {
    const double s = ub[0] * ua[1] - ub[1] * ua[0], dot = ub[0] * ua[0] + ub[1] * ua[1];
    // An arc surely below kCell (tan kCell = 0.414, atan 0.4 = kCell - 0.012: far beyond
    // atan2's rounding) is one cell, whose arc is not read: the atan2 only for the others.
    const bool one_cell = dot > 0 && std::abs(s) < 0.4 * dot;
    const double arc = one_cell ? 0.0 : std::atan2(s, dot);  // signed, from B's direction to A's
    const int cells = std::clamp(int(std::ceil(std::abs(arc) / kCell)), 1, kMaxCells);
    if (cells > 1) {
      const double step = arc / cells, cs = std::cos(step), sn = std::sin(step);
      double r[2] = {ub[0], ub[1]};
      for (int i = 1; i < cells; ++i) {
        const double r0 = cs * r[0] - sn * r[1];
        r[1] = sn * r[0] + cs * r[1];
        r[0] = r0;
        // p(t) parallel to r: cross(B + t d, r) = 0.
        const double den = d1 * r[1] - d2 * r[0];
        if (den == 0) continue;
        const double t = (r[0] * B[1] - r[1] * B[0]) / den;
        if (t > 0 && t < 1) ts[n++] = t;
      }
    }
  }
  const double d[2] = {d1, d2};
  double roots[3];
  const int nk = kf.kinks(B, d, roots);
  for (int i = 0; i < nk; ++i) ts[n++] = roots[i];
  ts[n++] = 1;
  std::sort(ts + 1, ts + n - 1);
  SegmentUpdate at[kMaxCells + 4];
  double w[kMaxCells + 4], E[kMaxCells + 4];
  int best_i = 0;
  for (int i = 0; i < n; ++i) {
    if (i == 0 && directions) {  // the ends' directions are exactly ub and ua
      E[i] = std::exp(kf.B * std::abs(wb));
      at[i] = {tb * E[i] + uk, 0.0, ub[0], ub[1]};
      w[i] = wb;
    } else if (i == n - 1 && directions) {
      E[i] = std::exp(kf.B * std::abs(wa));
      at[i] = {ta * E[i] + uj, 1.0, ua[0], ua[1]};
      w[i] = wa;
    } else {
      evaluate_curvature(kf, A, B, uj, uk, ts[i], at[i], w[i], E[i]);
    }
    if (at[i].value < at[best_i].value) best_i = i;
  }
  best = at[best_i];
  // Cells by lower bound; a single cell is the whole segment, whose bound is known.
  double bound[kMaxCells + 3];
  int order[kMaxCells + 3];
  const int cells = n - 1;
  for (int i = 0; i < cells; ++i) {
    order[i] = i;
    if (cells == 1) {
      bound[i] = seg_bound;
      continue;
    }
    const bool known = !std::isnan(w[i]) && !std::isnan(w[i + 1]);
    const double u0[2] = {at[i].a1, at[i].a2}, u1[2] = {at[i + 1].a1, at[i + 1].a2};
    const double top = known ? cell_top(u0, u1, w[i], w[i + 1]) : f_top;
    bound[i] = lower_bound_on(B, d1, d2, dd, uj, uk, top, ts[i], ts[i + 1]);
  }
  std::sort(order, order + cells,
            [&](int a, int b) { return bound[a] < bound[b] || (bound[a] == bound[b] && a < b); });
  bool skipped = false;
  for (int k = 0; k < cells; ++k) {
    const int i = order[k];
    if (bound[i] >= best.value) break;  // and every later cell
    if (prune && bound[i] >= cutoff) {
      skipped = true;
      break;
    }
    // Slopes at the cell's ends of the same sign: g is taken as monotone on the cell, its
    // minimum the end already evaluated (the dense-scan tests check this guess).
    if (!std::isnan(w[i]) && !std::isnan(w[i + 1])) {
      const double sign =
          std::abs(w[i]) > std::abs(w[i + 1]) ? (w[i] < 0 ? -1 : 1) : (w[i + 1] < 0 ? -1 : 1);
      const double sl = slope(kf, at[i], E[i], sign, d1, d2, uj, uk),
                   sh = slope(kf, at[i + 1], E[i + 1], sign, d1, d2, uj, uk);
      if ((sl >= 0 && sh >= 0) || (sl <= 0 && sh <= 0)) {
        // and at the middle, where a dip between two rising ends would show
        SegmentUpdate mid;
        double wm, Em;
        evaluate_curvature(kf, A, B, uj, uk, 0.5 * (ts[i] + ts[i + 1]), mid, wm, Em);
        if (mid.value < best.value) best = mid;
        const double sm = slope(kf, mid, Em, sign, d1, d2, uj, uk);
        if ((sl >= 0 && sm >= 0 && sh >= 0 && mid.value >= at[i].value) ||
            (sl <= 0 && sm <= 0 && sh <= 0 && mid.value >= at[i + 1].value))
          continue;
      }
    }
    const SegmentUpdate r = brent_on(kf, A, B, uj, uk, ts[i], ts[i + 1]);
    if (r.value < best.value) best = r;
  }
  best.pruned = skipped && best.value >= cutoff;
  return best;
}

// eq. (5) for the segment whose ends project to A (x_j, value uj) and B (x_k, value uk), both
// given as 2-D coordinates in x's tangent frame relative to x. A == B is a point update.
// cutoff and f_top (speed_max(field, x), or any f_top >= f(x, .)) prune work that cannot matter:
// where a lower bound shows g >= cutoff on [0, 1], or on a part of it the minimiser would
// refine, that work is skipped and the value returned is a number >= cutoff (not the minimum).
// Below cutoff the result is exactly the unpruned one (cutoff = inf: no pruning), so a caller
// that keeps a value only when it is below cutoff sees no difference.
//   euclidean: g is convex; its stationary point has a closed form (euclidean_argmin).
//   l1: segment_update_l1 (above).
//   curvature speeds: segment_update_curvature's bounded search (above).
// (The previous minimiser of the curvature speeds, an 8-point scan and a golden-section search,
// is kept for comparisons in tools/bench/segment_update_scan.h; SolverTuning::minimiser.)
inline SegmentUpdate segment_update(const SpeedField& field, int x, const double A[2],
                                    const double B[2], double uj, double uk,
                                    double cutoff = std::numeric_limits<double>::infinity(),
                                    double f_top = 1.0) {
  const double d1 = A[0] - B[0], d2 = A[1] - B[1];
  const double dd = d1 * d1 + d2 * d2;
  const double scale = A[0] * A[0] + A[1] * A[1] + B[0] * B[0] + B[1] * B[1];
  if (field.metric == Metric::euclidean) {
    // The commonest case, inline.
    SegmentUpdate r;
    const double t = dd > 1e-24 * scale ? euclidean_argmin(B, d1, d2, dd, uj - uk, 0.0, 1.0)
                                        : (uj < uk ? 1.0 : 0.0);
    double tau, interp;
    if (!front_point_is_x(A, B, uj, uk, t, r, tau, interp)) r.value = tau + interp;
    return r;
  }
  if (!(dd > 1e-24 * scale)) {  // a point update (degenerate segment)
    SegmentUpdate r;
    evaluate_at(field, x, A, B, uj, uk, uj < uk ? 1.0 : 0.0, r);
    return r;
  }
  if (field.metric == Metric::l1)
    return segment_update_l1(field, x, A, B, uj, uk, cutoff, f_top, d1, d2, dd);
  return segment_update_curvature(field, x, A, B, uj, uk, cutoff, f_top, d1, d2, dd);
}

}  // namespace agmap::detail
