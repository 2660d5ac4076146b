#include "agmap/geometry/sheets.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/geometry/point_normals.h"
#include "agmap/mesh/point_neighbourhood.h"
#include "agmap/mesh/shapes.h"

using namespace agmap;

namespace {

// Two grids of 31 x 31 points (spacing 1/30) in z = 0 and z = gap.
RowMatrixX3d two_sheets(double gap) {
  const Surface g = grid_plane(30, 30);
  RowMatrixX3d P(2 * g.V.rows(), 3);
  P.topRows(g.V.rows()) = g.V;
  P.bottomRows(g.V.rows()) = g.V;
  P.bottomRows(g.V.rows()).col(2).array() += gap;
  return P;
}

}  // namespace

TEST_CASE("two_sheet_points: parallel sheets closer than h are detected, one sheet is not") {
  // 64 neighbours over two sheets of spacing 1/30: h is about sigma sqrt(pi s^2 / 64) ~ 0.09.
  const RowMatrixX3d one = grid_plane(30, 30).V;
  const Neighbourhoods nb1 = point_neighbourhoods(one, {});
  const SheetReport r1 = two_sheet_points(one, point_normals(one).normal, nb1);
  REQUIRE(r1.count == 0);

  const RowMatrixX3d P = two_sheets(0.04);
  const Neighbourhoods nb = point_neighbourhoods(P, {});
  REQUIRE(nb.h_min > 0.04);  // the gap is inside every neighbourhood
  const SheetReport r = two_sheet_points(P, point_normals(P).normal, nb);
  INFO(r.count << " of " << P.rows());
  REQUIRE(r.count == P.rows());  // every point sees the other sheet right above or below it
  // Opposite normals (a thin plate with outward normals) are caught the same way.
  RowMatrixX3d N = RowMatrixX3d::Zero(P.rows(), 3);
  N.col(2).topRows(one.rows()).setConstant(-1);
  N.col(2).bottomRows(one.rows()).setConstant(1);
  REQUIRE(two_sheet_points(P, N, nb).count == P.rows());

  // Sheets farther apart than h stay apart.
  const RowMatrixX3d far = two_sheets(0.5);
  const Neighbourhoods nbf = point_neighbourhoods(far, {});
  REQUIRE(nbf.h_max < 0.5);
  REQUIRE(two_sheet_points(far, point_normals(far).normal, nbf).count == 0);
}

TEST_CASE("two_sheet_points: a curved sheet (sphere) sampled finely is one sheet") {
  const Surface s = icosphere(4, 1.0);
  const Neighbourhoods nb = point_neighbourhoods(s.V, {});
  const SheetReport r = two_sheet_points(s.V, point_normals(s.V).normal, nb);
  REQUIRE(r.count == 0);
}

namespace {

// Points of the L-shaped sheet z = 0 (x in [-1, 0]) and x = 0 (z in [-1, 0)), spacing 1/30 in
// both directions: a convex 90-degree crease along the y axis.
RowMatrixX3d crease_points() {
  std::vector<Eigen::RowVector3d> P;
  for (int j = 0; j <= 30; ++j)
    for (int i = 0; i <= 30; ++i) {
      P.emplace_back(-i / 30.0, j / 30.0, 0.0);
      if (i > 0) P.emplace_back(0.0, j / 30.0, -i / 30.0);
    }
  RowMatrixX3d out(P.size(), 3);
  for (size_t i = 0; i < P.size(); ++i) out.row(i) = P[i];
  return out;
}

// A tube of radius r along x, `around` points per ring, rings one arc spacing apart over [0, 1].
RowMatrixX3d tube_points(double r, int around) {
  const double step = 2 * M_PI * r / around;
  const int rings = static_cast<int>(1.0 / step) + 1;
  RowMatrixX3d P(rings * around, 3);
  for (int k = 0; k < rings; ++k)
    for (int a = 0; a < around; ++a) {
      const double t = 2 * M_PI * (a + 0.5 * (k % 2)) / around;
      P.row(k * around + a) << k * step, r * std::cos(t), r * std::sin(t);
    }
  return P;
}

}  // namespace

TEST_CASE("two_sheet_points: a sharp 90-degree crease is one sheet") {
  const RowMatrixX3d P = crease_points();
  const Neighbourhoods nb = point_neighbourhoods(P, {});
  const RowMatrixX3d N = point_normals(P).normal;  // blended across the crease by the jet fit
  SheetOptions plane_tests_only;
  plane_tests_only.detour = 0;
  const int before = two_sheet_points(P, N, nb, plane_tests_only).count;
  const int after = two_sheet_points(P, N, nb).count;
  INFO("flagged without the surface walk " << before << ", with " << after << " of " << P.rows());
  CHECK(before >
        0);  // what the plane and normal tests alone say: the false alarm this guards against
  CHECK(after == 0);
}

TEST_CASE("two_sheet_points: a thin but finely sampled tube is one sheet, a plate as thin is two") {
  const double r = 0.02;
  const RowMatrixX3d P = tube_points(r, 12);
  NeighbourhoodOptions wide;
  wide.sigma = 6;  // h about 5.5 spacings, the tube's diameter 3.8
  const Neighbourhoods nb = point_neighbourhoods(P, wide);
  REQUIRE(nb.h_min > 2 * r);    // the far side of the tube is inside every neighbourhood
  RowMatrixX3d N(P.rows(), 3);  // exact outward normals
  for (int i = 0; i < P.rows(); ++i) N.row(i) = Eigen::RowVector3d(0, P(i, 1), P(i, 2)) / r;
  SheetOptions plane_tests_only;
  plane_tests_only.detour = 0;
  const int before = two_sheet_points(P, N, nb, plane_tests_only).count;
  const int after = two_sheet_points(P, N, nb).count;
  INFO("flagged without the surface walk " << before << ", with " << after << " of " << P.rows());
  CHECK(before > P.rows() / 2);
  CHECK(after == 0);
  CHECK(two_sheet_points(P, point_normals(P).normal, nb).count == 0);  // with estimated normals too

  // Two flat sheets 2r apart with the same spacing are two sheets: no walk joins them nearby.
  const RowMatrixX3d S = two_sheets(2 * r);
  const Neighbourhoods nbs = point_neighbourhoods(S, {});
  REQUIRE(two_sheet_points(S, point_normals(S).normal, nbs).count == S.rows());
}
