#include "agmap/extract/offset.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "agmap/extract/sources.h"
#include "analytic.h"

using namespace agmap;
using namespace agmap::test;

TEST_CASE("offset_curves: offsets of a flat disk's boundary are circles") {
  const Surface s = unit_disk(40);
  const std::vector<int> rim = boundary_vertices(s);
  REQUIRE(rim.size() == 160);
  // The exact distance to the circle (the boundary), which the map from the rim converges to.
  std::vector<double> u(s.V.rows());
  for (int v = 0; v < s.V.rows(); ++v) u[v] = std::max(0.0, 1.0 - s.V.row(v).norm());
  OffsetOptions options;
  options.distances = {0.1, 0.3, 0.5, 0.7};
  const std::vector<Curve> curves = offset_curves(s, u, options);
  REQUIRE(curves.size() == 4);
  for (size_t k = 0; k < curves.size(); ++k) {
    const Curve& c = curves[k];
    CHECK(c.kind == CurveKind::offset);
    CHECK(c.closed);
    CHECK(c.level == options.distances[k]);
    const double radius = 1.0 - c.level;
    for (const Eigen::Vector3d& p : c.points) CHECK(p.norm() == Approx(radius).margin(2e-3));
    CHECK(curve_length(c) == Approx(2 * kPi * radius).epsilon(0.005));
  }
}

TEST_CASE("offset_distances: evenly from the source set, or as given") {
  const std::vector<double> u{0.0, 2.0, 6.0, std::numeric_limits<double>::infinity()};
  OffsetOptions options;
  options.count = 2;
  const std::vector<double> d = offset_distances(u, options);
  REQUIRE(d.size() == 2);
  CHECK(d[0] == Approx(2.0));
  CHECK(d[1] == Approx(4.0));
  options.distances = {1.5};
  CHECK(offset_distances(u, options) == std::vector<double>{1.5});
  options.distances = {-1.0};
  CHECK_THROWS_AS(offset_distances(u, options), Error);
}
