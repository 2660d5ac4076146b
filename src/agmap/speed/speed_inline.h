// The speed evaluation sits in the solver's innermost loop, so it is inline.
#pragma once
#include <cmath>

namespace agmap {

// f1 of eq. (7), exp(-B |k_a|) with the normal curvature k_a = a^T N a, from N's three entries
// (N11, N12, N22) in the vertex frame; a = (a1, a2) a unit direction there. speed() and the
// solver's packed node records (march.h NodeRecord) both evaluate it, so they agree bit for bit.
inline double curvature_speed_of(double B, double n11, double n12, double n22, double a1,
                                 double a2) {
  const double k = n11 * a1 * a1 + 2 * n12 * a1 * a2 + n22 * a2 * a2;
  return std::exp(-B * std::abs(k));
}

// f2 of eq. (9), exp(-B |C(a, a, a)|), from the cubic's coefficients (a, b, c, d) in the frame.
inline double curvature_variation_speed_of(double B, double c0, double c1, double c2, double c3,
                                           double a1, double a2) {
  const double c =
      c0 * a1 * a1 * a1 + 3 * c1 * a1 * a1 * a2 + 3 * c2 * a1 * a2 * a2 + c3 * a2 * a2 * a2;
  return std::exp(-B * std::abs(c));
}

inline double speed(const SpeedField& field, int v, double a1, double a2) {
  switch (field.metric) {
    case Metric::euclidean:
      return 1.0;
    case Metric::l1:
      // The radius of the L1 unit circle in direction a: travel time |dx| + |dy|.
      return 1.0 / (std::abs(a1) + std::abs(a2));
    case Metric::curvature:
      return curvature_speed_of(field.B_absolute, field.N(v, 0), field.N(v, 1), field.N(v, 2), a1,
                                a2);
    case Metric::curvature_variation:
      return curvature_variation_speed_of(field.B_absolute, field.C(v, 0), field.C(v, 1),
                                          field.C(v, 2), field.C(v, 3), a1, a2);
  }
  return 1.0;
}

// max over unit a of f(x_v, a), in closed form: 1 for euclidean and l1 (on the axes); for f1
// exp(-B min_a |a^T N a|), where min_a |k(a)| is 0 unless N is definite (both principal
// curvatures of one sign), then the smaller |eigenvalue|; for f2 1, as a cubic form vanishes in
// some direction. The solver's lower bounds on eq. (5) use it per vertex, a tighter f2 of eq. (3).
inline double speed_max(const SpeedField& field, int v) {
  if (field.metric != Metric::curvature) return 1.0;
  const double a = field.N(v, 0), b = field.N(v, 1), c = field.N(v, 2);
  const double det = a * c - b * b;
  if (!(det > 0)) return 1.0;  // indefinite or degenerate: an asymptotic direction, k = 0
  const double mean = 0.5 * (a + c), half = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  const double smallest = std::abs(mean) - half;  // both eigenvalues share mean's sign
  return std::exp(-field.B_absolute * std::max(0.0, smallest));
}

}  // namespace agmap
