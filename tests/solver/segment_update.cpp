// eq. (5) on one segment: the closed forms and the general minimiser against a fine scan of t.
#include "agmap/solver/segment_update.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "bench/segment_update_scan.h"

using namespace agmap;
using namespace agmap::detail;

namespace {

SpeedField one_vertex(Metric metric) {
  SpeedField f;
  f.metric = metric;
  f.normal = RowMatrixX3d(1, 3);
  f.normal << 0, 0, 1;
  f.e1 = RowMatrixX3d(1, 3);
  f.e1 << 1, 0, 0;
  f.e2 = RowMatrixX3d(1, 3);
  f.e2 << 0, 1, 0;
  return f;
}

// min over 200001 samples of t: the reference the minimisers must match.
double brute(const SpeedField& f, const double A[2], const double B[2], double uj, double uk) {
  double best = 1e300;
  SegmentUpdate r;
  for (int i = 0; i <= 200000; ++i) {
    evaluate_at(f, 0, A, B, uj, uk, i / 200000.0, r);
    best = std::min(best, r.value);
  }
  return best;
}

}  // namespace

TEST_CASE("segment_update: euclidean closed form matches a scan of t") {
  SpeedField f = one_vertex(Metric::euclidean);
  const double cases[][6] = {{-1, 1, 1, 1, 0.3, 0.1},   {-1, 1, 1, 1, 0, 0},
                             {0.2, 2, 0.4, 1, 1, 0},    {-3, 0.5, 2, 0.7, 0.9, 1.4},
                             {1, -1, -1, -1, 0.5, 0.5}, {-1, 1, 1, 1, 5, 0}};
  for (const auto& c : cases) {
    const double A[2] = {c[0], c[1]}, B[2] = {c[2], c[3]};
    const SegmentUpdate r = segment_update(f, 0, A, B, c[4], c[5]);
    REQUIRE(r.value == Approx(brute(f, A, B, c[4], c[5])).epsilon(1e-8));
    REQUIRE(r.t >= 0);
    REQUIRE(r.t <= 1);
    REQUIRE(std::hypot(r.a1, r.a2) == Approx(1.0));
  }
  // Symmetric case: the foot of the perpendicular, a pointing straight at the segment.
  const double A[2] = {-1, 1}, B[2] = {1, 1};
  const SegmentUpdate r = segment_update(f, 0, A, B, 0, 0);
  CHECK(r.value == Approx(1.0));
  CHECK(r.t == Approx(0.5));
  CHECK(r.a2 == Approx(1.0));
}

TEST_CASE("segment_update: l1 kinks match a scan of t") {
  SpeedField f = one_vertex(Metric::l1);
  const double cases[][6] = {
      {-1, 1, 1, 1, 0.3, 0.1}, {-1, 2, 2, -1, 0, 0}, {0.5, 2, 0.4, -1, 1, 0.2}};
  for (const auto& c : cases) {
    const double A[2] = {c[0], c[1]}, B[2] = {c[2], c[3]};
    REQUIRE(
        segment_update(f, 0, A, B, c[4], c[5]).value ==
        Approx(brute(f, A, B, c[4], c[5])).epsilon(1e-5));  // the scan misses kinks by 5e-6 in t
  }
  // Through the segment's crossing of the e2 axis: tau / f = |0| + |1| = 1.
  const double A[2] = {-1, 1}, B[2] = {1, 1};
  CHECK(segment_update(f, 0, A, B, 0, 0).value == Approx(1.0));
}

TEST_CASE("segment_update: the bounded minimiser handles a non-convex speed") {
  // Curvature metric with a saddle N = diag(4, -4): f = exp(-B |4 (a1^2 - a2^2)|) is fast along
  // the diagonals and slow on the axes, so g(t) has two separated minima across the segment.
  SpeedField f = one_vertex(Metric::curvature);
  f.N = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>(1, 3);
  f.N << 4, 0, -4;
  f.B_absolute = 0.6;
  const double cases[][6] = {
      {-2, 1, 2, 1, 0, 0}, {-2, 1, 2, 1, 0.3, 0}, {-1, 1.5, 3, 0.5, 0.2, 0.1}};
  for (const auto& c : cases) {
    const double A[2] = {c[0], c[1]}, B[2] = {c[2], c[3]};
    REQUIRE(segment_update(f, 0, A, B, c[4], c[5]).value ==
            Approx(brute(f, A, B, c[4], c[5])).epsilon(1e-7));
  }
}

TEST_CASE("segment_update: a point update is distance over speed plus the value") {
  SpeedField f = one_vertex(Metric::euclidean);
  const double P[2] = {3, 4};
  const SegmentUpdate r = segment_update(f, 0, P, P, 2, 2);
  CHECK(r.value == Approx(7.0));
  CHECK(r.a1 == Approx(0.6));
  CHECK(r.a2 == Approx(0.8));
}

namespace {

// The global minimum of g on [0, 1]: the best of 10^5 + 1 samples of t, refined by golden
// section over the two sample gaps beside it (the reference the curvature minimiser must match).
double dense(const SpeedField& f, const double A[2], const double B[2], double uj, double uk) {
  constexpr int n = 100000;
  SegmentUpdate r;
  double best = 1e300;
  int best_i = 0;
  for (int i = 0; i <= n; ++i) {
    evaluate_at(f, 0, A, B, uj, uk, double(i) / n, r);
    if (r.value < best) best = r.value, best_i = i;
  }
  double lo = std::max(best_i - 1, 0) / double(n), hi = std::min(best_i + 1, n) / double(n);
  for (int it = 0; it < 60; ++it) {
    const double c = hi - 0.618033988749895 * (hi - lo), e = lo + 0.618033988749895 * (hi - lo);
    SegmentUpdate gc, ge;
    evaluate_at(f, 0, A, B, uj, uk, c, gc);
    evaluate_at(f, 0, A, B, uj, uk, e, ge);
    best = std::min({best, gc.value, ge.value});
    (gc.value < ge.value ? hi : lo) = gc.value < ge.value ? e : c;
  }
  return best;
}

struct RandomCase {
  SpeedField f;
  double A[2], B[2], uj, uk;
};

// Random tensors (saddles, definite, near-parabolic; gamma up to ~50) and segments: across x,
// beside it, far away and short, through x, and with end values as a front would give them.
RandomCase random_case(Metric metric, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1), P(0, 1);
  RandomCase c{one_vertex(metric), {0, 0}, {0, 0}, 0, 0};
  if (metric == Metric::curvature) {
    c.f.N = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>(1, 3);
    c.f.N << 5 * U(rng), 5 * U(rng), 5 * U(rng);
    if (P(rng) < 0.2)
      c.f.N(0, 2) = c.f.N(0, 1) * c.f.N(0, 1) / (c.f.N(0, 0) + 1e-9 * U(rng));  // parabolic
  } else {
    c.f.C = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>(1, 4);
    c.f.C << 5 * U(rng), 5 * U(rng), 5 * U(rng), 5 * U(rng);
  }
  c.f.B_absolute = 0.8 * P(rng);
  const double kind = P(rng);
  const double cx = 3 * U(rng), cy = 3 * U(rng), len = kind < 0.5 ? 0.2 + 2 * P(rng) : 0.3 * P(rng);
  const double th = 3.14159265358979323846 * U(rng);
  c.A[0] = cx + len * std::cos(th), c.A[1] = cy + len * std::sin(th);
  c.B[0] = cx - len * std::cos(th), c.B[1] = cy - len * std::sin(th);
  if (kind > 0.9) c.A[0] = -c.B[0], c.A[1] = -c.B[1];               // x on the segment
  if (kind > 0.97) c.A[0] = c.B[0] * 1e-9, c.A[1] = c.B[1] * 1e-9;  // x at an end
  const double dist = std::hypot(c.A[0] - c.B[0], c.A[1] - c.B[1]);
  c.uk = 1 + P(rng);
  c.uj = std::max(0.0, c.uk + dist * U(rng) * (P(rng) < 0.5 ? 1 : 3));
  return c;
}

}  // namespace

TEST_CASE(
    "segment_update: curvature minimiser matches a dense scan on random segments and tensors") {
  std::mt19937 rng(11);
  for (Metric metric : {Metric::curvature, Metric::curvature_variation}) {
    int old_worse = 0;
    double worst = 0, old_worst = 0;
    const int trials = 3000;
    for (int trial = 0; trial < trials; ++trial) {
      const RandomCase c = random_case(metric, rng);
      const double ref = dense(c.f, c.A, c.B, c.uj, c.uk);
      const SegmentUpdate r = segment_update(c.f, 0, c.A, c.B, c.uj, c.uk);
      const SegmentUpdate old = bench::scan_minimiser(c.f, 0, c.A, c.B, c.uj, c.uk,
                                                      std::numeric_limits<double>::infinity(), 1.0);
      INFO(metric_name(metric) << " trial " << trial << ": A " << c.A[0] << "," << c.A[1] << " B "
                               << c.B[0] << "," << c.B[1] << " uj " << c.uj << " uk " << c.uk
                               << " new " << r.value << " ref " << ref << " old " << old.value);
      // The value is g at the t returned, so it cannot be below the true minimum; the reference is
      // that minimum to ~1e-12 except at a kink (x on the segment), where the minimiser may be
      // lower.
      SegmentUpdate at;
      evaluate_at(c.f, 0, c.A, c.B, c.uj, c.uk, r.t, at);
      REQUIRE(r.value == Approx(at.value).epsilon(1e-12).margin(1e-12));
      REQUIRE(r.t >= 0);
      REQUIRE(r.t <= 1);
      REQUIRE(r.value >= ref - 1e-6 * std::abs(ref));
      REQUIRE(r.value <= ref + 1e-6 * std::abs(ref));
      worst = std::max(worst, r.value / ref - 1);
      old_worst = std::max(old_worst, old.value / ref - 1);
      old_worse += old.value > ref * (1 + 1e-6);
    }
    WARN(metric_name(metric) << ": new minimiser worst excess " << worst << "; old: worst "
                             << old_worst << ", " << old_worse << " of " << trials
                             << " above 1e-6");
  }
}
