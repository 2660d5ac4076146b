// The speed evaluation sits in the solver's innermost loop, so it is inline.
#pragma once
#include <cmath>

namespace agmap {

inline double speed(const SpeedField& field, int v, double a1, double a2) {
  switch (field.metric) {
    case Metric::euclidean:
      return 1.0;
    case Metric::l1:
      // The radius of the L1 unit circle in direction a: travel time |dx| + |dy|.
      return 1.0 / (std::abs(a1) + std::abs(a2));
    case Metric::curvature: {
      // eq. (7): normal curvature k_a = a^T N a
      const double k = field.N(v, 0) * a1 * a1 + 2 * field.N(v, 1) * a1 * a2 + field.N(v, 2) * a2 * a2;
      return std::exp(-field.B_absolute * std::abs(k));
    }
    case Metric::curvature_variation: {
      // eq. (9): C(a, a, a)
      const double c = field.C(v, 0) * a1 * a1 * a1 + 3 * field.C(v, 1) * a1 * a1 * a2 +
                       3 * field.C(v, 2) * a1 * a2 * a2 + field.C(v, 3) * a2 * a2 * a2;
      return std::exp(-field.B_absolute * std::abs(c));
    }
  }
  return 1.0;
}

}  // namespace agmap
