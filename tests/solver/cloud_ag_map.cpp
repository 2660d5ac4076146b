// The point-cloud solve (solver/cloud_ag_map.h) on its own: a sphere cloud without normals against
// great circles, its progress as the points are accepted, the curvature fit, and bad input.
#include "agmap/solver/cloud_ag_map.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "agmap/error.h"
#include "support/accuracy.h"

using namespace agmap;

TEST_CASE("cloud_ag_map: a sphere cloud without normals, euclidean against great circles") {
  const RowMatrixX3d P = test::sphere_points(4000, 1.0, 11);
  const int source = test::nearest_vertex(P, 0, 0, 1);
  CloudSolveOptions options;
  std::vector<double> seen;
  options.progress = [&seen](double accepted) { seen.push_back(accepted); };
  CloudGeometry g = cloud_geometry(P, {}, options);
  REQUIRE(g.normals_estimated);
  REQUIRE(g.two_sheet_points == 0);
  REQUIRE(g.neighbourhoods.offsets.size() == 4001);
  REQUIRE(g.speed.curvature.rows() == 0);  // euclidean: no fit asked for
  int outward = 0;
  for (int v = 0; v < P.rows(); ++v) outward += g.normal.row(v).dot(P.row(v)) > 0.98;
  CHECK(outward == P.rows());

  const AGMap map = cloud_ag_map(g, {source}, options);
  std::vector<double> exact(P.rows());
  for (int v = 0; v < P.rows(); ++v)
    exact[v] = std::acos(std::clamp(P.row(v).dot(P.row(source)), -1.0, 1.0));
  const double mre = test::mean_relative_error(map.distance, exact);
  INFO("MRE " << mre);
  CHECK(mre < 2.5e-3);  // measured 9.5e-4, as the same cloud through the pipeline's bake

  // Progress: the accepted fraction, never backwards, about every 1/200 of the points, to the end.
  INFO(seen.size() << " progress calls");
  REQUIRE(!seen.empty());
  CHECK(std::is_sorted(seen.begin(), seen.end()));
  CHECK(seen.back() >= 0.99);
  CHECK(seen.back() <= 1.0);
  CHECK(seen.size() >= 150);  // measured 199 calls for 4000 points
  CHECK(seen.size() <= 250);
}

TEST_CASE("cloud_ag_map: curvature speed on a sphere cloud fits k = 1 everywhere") {
  const RowMatrixX3d P = test::sphere_points(3000, 1.0, 5);
  CloudSolveOptions options;
  options.metric = Metric::curvature;
  const CloudGeometry g = cloud_geometry(P, {}, options);
  REQUIRE(g.speed.curvature.rows() == P.rows());
  REQUIRE(g.speed.curvature_direction.rows() == P.rows());
  REQUIRE(g.speed.field.normal.rows() == P.rows());
  // The unit sphere's principal curvatures are both 1 (sign by orientation): the median fit is
  // 0.9999 (measured; bound 0.2%), and the length scale of B is the cloud's bounding-box
  // diagonal, 2 sqrt(3) for the whole sphere (measured 3.4591: the random points reach the box's
  // faces to within 0.15%).
  std::vector<double> k;
  for (int v = 0; v < P.rows(); ++v) k.push_back(std::abs(g.speed.curvature(v, 1)));
  std::nth_element(k.begin(), k.begin() + k.size() / 2, k.end());
  CHECK(k[k.size() / 2] == Approx(1.0).epsilon(0.002));
  CHECK(g.speed.stats.length_scale == Approx(2 * std::sqrt(3.0)).epsilon(0.005));
}

TEST_CASE("cloud_ag_map: bad input throws one clear error") {
  const RowMatrixX3d P = test::sphere_points(200, 1.0, 3);
  CloudSolveOptions options;
  REQUIRE_THROWS_WITH(cloud_geometry(P.topRows(2), {}, options),
                      "a point cloud needs at least 3 points, got 2");
  REQUIRE_THROWS_WITH(cloud_geometry(P, P.topRows(7), options), "7 normals for 200 points");
  CloudGeometry g = cloud_geometry(P, {}, options);
  REQUIRE_THROWS_WITH(cloud_ag_map(g, {200}, options),
                      "source point 200 is out of range (the cloud has 200 points)");
}
