#include "agmap/bake/uv_overlap.h"

#include <catch2/catch.hpp>

#include "agmap/mesh/shapes.h"
#include "bake/obj_mesh.h"
#include "support/paths.h"

using namespace agmap;

TEST_CASE("uv_overlap: a chart laid out once has none, duplicated it overlaps itself exactly") {
  const Surface s = grid_plane(6, 4);
  Eigen::MatrixX2d uv(3 * s.F.rows(), 2);
  for (int f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      uv.row(3 * f + k) << 0.5 * s.V(s.F(f, k), 0), 0.5 * s.V(s.F(f, k), 1);
  REQUIRE(uv_overlap(uv).pair_count == 0);  // neighbours share edges and corners only

  // A second primitive stacked on the same UVs (as mirrored or instanced charts are).
  Eigen::MatrixX2d twice(2 * uv.rows(), 2);
  twice << uv, uv;
  const UVOverlap o = uv_overlap(twice);
  const int n = static_cast<int>(s.F.rows());
  REQUIRE(o.pair_count == n);  // each triangle with its copy, nothing else
  REQUIRE(o.triangle_count == 2 * n);
  REQUIRE(o.area == Approx(0.25));  // the whole chart, [0, 0.5]^2
  for (const auto& p : o.pairs) REQUIRE(p[1] == p[0] + n);

  // Shifted by half a cell: partial overlaps with the copy's neighbours too.
  Eigen::MatrixX2d shifted = uv;
  shifted.col(0).array() += 0.25;
  Eigen::MatrixX2d both(2 * uv.rows(), 2);
  both << uv, shifted;
  REQUIRE(uv_overlap(both).area == Approx(0.125));  // [0.25, 0.5] x [0, 0.5]
}

TEST_CASE("uv_overlap: a mirrored triangle over a plain one shares a known area") {
  Eigen::MatrixX2d uv(6, 2);
  // Clockwise: x, y >= 0, x + y <= 0.5. Counter-clockwise: x >= 0.25, y >= 0, x + y <= 0.75.
  // Shared: x >= 0.25, y >= 0, x + y <= 0.5, a right triangle with legs 0.25.
  uv << 0, 0, 0, 0.5, 0.5, 0,  //
      0.25, 0, 0.75, 0, 0.25, 0.5;
  const UVOverlap o = uv_overlap(uv);
  REQUIRE(o.pair_count == 1);
  REQUIRE(o.area == Approx(0.03125));
  // Touching along an edge only is no overlap.
  uv.row(3) << 0.5, 0;
  uv.row(4) << 0, 0.5;
  uv.row(5) << 0.5, 0.5;
  REQUIRE(uv_overlap(uv).pair_count == 0);
}

TEST_CASE("uv_overlap: spot's own UVs fold once, slightly, a copied patch overlaps") {
  const test::ObjMesh spot = test::load_obj_mesh(test::shared_data("meshes/spot/spot.obj"));
  const UVOverlap o = uv_overlap(spot.corner_uv);
  // spot's UVs have one small fold: triangle 4413 lies flipped over its neighbours 1486, 4405
  // and 4412 (found by this test, checked by hand): 5 pairs, about 1e-7 of the square.
  REQUIRE(o.pair_count == 5);
  REQUIRE(o.triangle_count == 4);
  REQUIRE(o.area < 1e-7);
  for (const auto& p : o.pairs) REQUIRE((p[0] == 1486 || p[0] == 4405 || p[0] == 4412));
  // Append the first 100 triangles again, shifted by a tiny amount: a duplicated patch.
  Eigen::MatrixX2d more(spot.corner_uv.rows() + 300, 2);
  more << spot.corner_uv, spot.corner_uv.topRows(300).array() + 1e-4;
  const UVOverlap d = uv_overlap(more);
  REQUIRE(d.triangle_count >= 200);
  REQUIRE(d.pair_count >= 100 + 5);
  int with_copy = 0;
  for (const auto& p : d.pairs) with_copy += p[1] >= spot.surface.F.rows();
  REQUIRE(with_copy == d.pair_count - 5);  // all but the fold involve a copy
}
