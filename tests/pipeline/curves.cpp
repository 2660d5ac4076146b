// bake_curves: the curve stage of a mesh bake; here its ridges and valleys, whose f2 maps take
// the bake's vertex normals and TI rows (FeatureInputs) instead of computing them again.
#include "agmap/pipeline/curves.h"

#include <catch2/catch.hpp>

#include "agmap/geometry/curvature.h"
#include "agmap/io/asset.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/normals.h"
#include "agmap/speed/basic.h"
#include "support/paths.h"

using namespace agmap;

namespace {

Surface spot() {
  const Asset asset = load_asset(test::shared_data("meshes/spot/spot.obj"));
  REQUIRE(asset.meshes.size() == 1);
  return asset.meshes[0].surface;
}

void require_same(const std::vector<Curve>& a, const std::vector<Curve>& b) {
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].kind == b[i].kind);
    CHECK(a[i].source == b[i].source);
    CHECK(a[i].start == b[i].start);
    CHECK(a[i].closed == b[i].closed);
    REQUIRE(a[i].points.size() == b[i].points.size());
    for (size_t k = 0; k < a[i].points.size(); ++k) {
      CHECK(a[i].points[k] == b[i].points[k]);
      CHECK(a[i].values[k] == b[i].values[k]);
    }
  }
}

void require_same(const FeatureReport& a, const FeatureReport& b) {
  CHECK(a.seeds == b.seeds);
  CHECK(a.solved == b.solved);
  CHECK(a.f2_gamma == b.f2_gamma);
  CHECK(a.f2_B_absolute == b.f2_B_absolute);
  CHECK(a.curves == b.curves);
}

}  // namespace

TEST_CASE(
    "bake_curves: ridges and valleys on the bake's normals and rows equal those gathered anew "
    "(spot, ti and ts)") {
  const Surface surface = spot();
  const Curvature curv = curvature(surface);
  const RowMatrixX3d normals = vertex_normals(surface);
  BakeSettings s;
  s.input = "spot.obj";
  s.ridges = true;
  s.valleys = true;
  for (SolverKind kind : {SolverKind::ti, SolverKind::ts}) {
    INFO((kind == SolverKind::ti ? "ti" : "ts"));
    SolverOptions options;
    options.kind = kind;
    const SpeedField eu = euclidean_speed(surface);
    const AGMap map = ag_map(surface, eu, {0}, options);
    // The TI rows as a curvature bake gathers them (pipeline/part.cpp bake_mesh).
    NeighbourhoodOptions row_options = options.neighbourhood;
    row_options.keep_distance = false;
    CurvatureOptions copt;
    copt.neighbourhood = options.neighbourhood;
    SurfaceRows rows = surface_rows(surface, vertex_adjacency(surface),
                                    fit_neighbourhood_options(copt), &row_options, normals);
    REQUIRE(rows.solver);

    CurveReport anew, reused;
    const std::vector<Curve> a = bake_curves(s, surface, map, {0}, {}, &curv, options, anew);
    FeatureInputs reuse;
    reuse.normals = &normals;
    reuse.rows = &*rows.solver;
    const std::vector<Curve> b =
        bake_curves(s, surface, map, {0}, {}, &curv, options, reused, reuse);
    require_same(a, b);
    REQUIRE(anew.ridges);
    REQUIRE(reused.ridges);
    REQUIRE(anew.valleys);
    REQUIRE(reused.valleys);
    require_same(*anew.ridges, *reused.ridges);
    require_same(*anew.valleys, *reused.valleys);
    // The TI f2 solver took the rows over (moved from: the reuse happened); TS has no rows.
    CHECK(rows.solver->offsets.empty() == (kind == SolverKind::ti));
    // Both kinds were solved and traced (measured on spot: ti 29 ridge and 8 valley curves, ts
    // 30 and 8; bounds at half), so the equality above covers the one f2 solver both share.
    CHECK(anew.ridges->curves >= 15);
    CHECK(anew.valleys->curves >= 4);
  }
}
