// join_curves on hand-made pieces with known answers: a junction pairs the straightest ends, a
// ring of pieces closes, reversed pieces are turned, kinds stay apart, values follow their points.
#include "agmap/extract/curve.h"

#include <catch2/catch.hpp>

using namespace agmap;

namespace {

Curve piece(std::vector<Eigen::Vector3d> points, CurveKind kind = CurveKind::medial_axis) {
  Curve c;
  c.kind = kind;
  for (const auto& p : points) {
    c.points.push_back(p);
    c.values.push_back(p.x() + 10 * p.y());
  }
  return c;
}

Eigen::Vector3d P(double x, double y) { return {x, y, 0}; }

}  // namespace

TEST_CASE("join_curves: at a junction of three the straightest two are joined") {
  // A T: the bar (0,0)-(1,0)-(2,0) in two pieces, the stem (1,0)-(1,1).
  const std::vector<Curve> joined =
      join_curves({piece({P(0, 0), P(0.5, 0), P(1, 0)}), piece({P(1, 0), P(1, 0.5), P(1, 1)}),
                   piece({P(1, 0), P(1.5, 0), P(2, 0)})},
                  1e-9);
  REQUIRE(joined.size() == 2);
  REQUIRE(joined[0].points.size() == 5);  // the bar, the shared point once
  CHECK(joined[0].points.front().isApprox(P(0, 0)));
  CHECK(joined[0].points.back().isApprox(P(2, 0)));
  CHECK(curve_length(joined[0]) == Approx(2.0));
  CHECK(curve_length(joined[1]) == Approx(1.0));
  for (const Curve& c : joined) {
    REQUIRE(c.values.size() == c.points.size());
    for (size_t i = 0; i < c.points.size(); ++i)
      CHECK(c.values[i] == Approx(c.points[i].x() + 10 * c.points[i].y()));
  }
}

TEST_CASE("join_curves: a ring of pieces in any orientation closes") {
  // A unit square's four sides, the second and fourth reversed; ends within 1e-7 of each other.
  const std::vector<Curve> joined =
      join_curves({piece({P(0, 0), P(1, 0)}), piece({P(1, 1), P(1, 1e-7)}),
                   piece({P(1, 1), P(0, 1)}), piece({P(0, 1e-7), P(0, 1)})},
                  1e-6);
  REQUIRE(joined.size() == 1);
  CHECK(joined[0].closed);
  CHECK(joined[0].points.size() == 4);
  CHECK(curve_length(joined[0]) == Approx(4.0).epsilon(1e-6));
}

TEST_CASE("join_curves: other kinds, closed curves and far ends stay apart") {
  Curve closed = piece({P(5, 5), P(6, 5), P(6, 6)});
  closed.closed = true;
  const std::vector<Curve> joined =
      join_curves({piece({P(0, 0), P(1, 0)}), piece({P(1, 0), P(2, 0)}, CurveKind::ridge),
                   piece({P(2.001, 0), P(3, 0)}, CurveKind::ridge), closed},
                  1e-6);
  REQUIRE(joined.size() == 4);
  CHECK(joined[3].closed);
  CHECK(joined[3].points.size() == 3);
  // A chain of five collinear pieces becomes one.
  std::vector<Curve> chain;
  for (int k = 0; k < 5; ++k) chain.push_back(piece({P(k, 0), P(k + 1, 0)}));
  std::swap(chain[1], chain[3]);
  const std::vector<Curve> one = join_curves(chain, 1e-9);
  REQUIRE(one.size() == 1);
  CHECK(one[0].points.size() == 6);
  CHECK(curve_length(one[0]) == Approx(5.0));
}
