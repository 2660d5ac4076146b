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
