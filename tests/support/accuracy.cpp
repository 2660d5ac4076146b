#include "support/accuracy.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "agmap/geometry/sampled_surfaces.h"

namespace agmap::test {

double mean_relative_error(const std::vector<double>& u, const std::vector<double>& exact) {
  REQUIRE(u.size() == exact.size());
  double sum = 0;
  long n = 0;
  for (size_t i = 0; i < u.size(); ++i) {
    REQUIRE(std::isfinite(u[i]));
    if (exact[i] > 0) {
      sum += std::abs(u[i] - exact[i]) / exact[i];
      ++n;
    }
  }
  REQUIRE(n > 0);
  return sum / n;
}

Surface random_plane(int count) {
  SquareSampleOptions o;
  o.count = count;
  return delaunay_plane(sample_unit_square(o));
}

RowMatrixX3d sphere_points(int n, double r, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  RowMatrixX3d P(n, 3);
  for (int i = 0; i < n; ++i)
    P.row(i) = r * Eigen::RowVector3d(g(rng), g(rng), g(rng)).normalized();
  return P;
}

int nearest_vertex(const RowMatrixX3d& V, double x, double y, double z) {
  Eigen::Index best = 0;
  (V.rowwise() - Eigen::RowVector3d(x, y, z)).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

}  // namespace agmap::test
