// eq. (5) on one segment: the closed forms and the general minimiser against a fine scan of t.
#include "agmap/solver/segment_update.h"

#include <catch2/catch.hpp>
#include <cmath>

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
  const double cases[][6] = {{-1, 1, 1, 1, 0.3, 0.1},  {-1, 1, 1, 1, 0, 0},      {0.2, 2, 0.4, 1, 1, 0},
                             {-3, 0.5, 2, 0.7, 0.9, 1.4}, {1, -1, -1, -1, 0.5, 0.5}, {-1, 1, 1, 1, 5, 0}};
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
  const double cases[][6] = {{-1, 1, 1, 1, 0.3, 0.1}, {-1, 2, 2, -1, 0, 0}, {0.5, 2, 0.4, -1, 1, 0.2}};
  for (const auto& c : cases) {
    const double A[2] = {c[0], c[1]}, B[2] = {c[2], c[3]};
    REQUIRE(segment_update(f, 0, A, B, c[4], c[5]).value == Approx(brute(f, A, B, c[4], c[5])).epsilon(1e-5));  // the scan misses kinks by 5e-6 in t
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
  const double cases[][6] = {{-2, 1, 2, 1, 0, 0}, {-2, 1, 2, 1, 0.3, 0}, {-1, 1.5, 3, 0.5, 0.2, 0.1}};
  for (const auto& c : cases) {
    const double A[2] = {c[0], c[1]}, B[2] = {c[2], c[3]};
    REQUIRE(segment_update(f, 0, A, B, c[4], c[5]).value == Approx(brute(f, A, B, c[4], c[5])).epsilon(1e-7));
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
