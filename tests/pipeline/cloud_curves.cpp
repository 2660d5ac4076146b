// Known answers for curves through point clouds: on a sphere cloud the isocontours of the
// euclidean AG map from a pole are circles of latitude (one closed strip per level, at the radius
// r sin(u / r)), and AG paths run back along great circles, u strictly decreasing, to the source.
#include "agmap/pipeline/cloud_curves.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "agmap/error.h"
#include "agmap/pipeline/bake_points.h"
#include "support/accuracy.h"

using namespace agmap;
using agmap::test::sphere_points;

namespace {

int nearest(const RowMatrixX3d& P, const Eigen::Vector3d& q) {
  Eigen::Index best = 0;
  (P.rowwise() - q.transpose()).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

struct SphereCloud {
  double r = 1.5;
  RowMatrixX3d P;
  int pole = -1;
  CloudMap map;
};

// The euclidean map from the point nearest the north pole, normals estimated (none given).
SphereCloud sphere_cloud() {
  SphereCloud s;
  s.P = sphere_points(5000, s.r, 21);
  s.pole = nearest(s.P, Eigen::Vector3d(0, 0, s.r));
  s.P.row(s.pole) << 0, 0, s.r;  // exactly on the pole, so latitudes are exact
  BakeSettings settings;
  settings.metric = Metric::euclidean;
  s.map = cloud_ag_map(s.P, RowMatrixX3d(), {s.pole}, settings, "sphere");
  return s;
}

}  // namespace

TEST_CASE("cloud_curves: isocontours on a sphere cloud are circles of latitude") {
  const SphereCloud s = sphere_cloud();
  BakeSettings settings;
  settings.levels = {0.3, 1.0, 2.0, 3.2, 4.2};
  CurveReport report;
  const std::vector<Curve> curves = cloud_curves(settings, s.P, s.map, {s.pole}, {}, report);
  CHECK(curve_report_json(report)["isocontours"] == settings.levels.size());
  CHECK(curve_report_json(report)["triangulation"]["boundary_edges"] == 0);
  REQUIRE(curves.size() == settings.levels.size());  // one strip per level: no fragments
  for (size_t k = 0; k < curves.size(); ++k) {
    const Curve& c = curves[k];
    INFO("level " << c.level);
    CHECK(c.kind == CurveKind::isocontour);
    CHECK(c.closed);
    CHECK(c.level == settings.levels[k]);
    CHECK(c.points.size() > 20);
    // The map's own error (TI on a random cloud: about 1% of u) and the chords: within 2% of r.
    const double expected = s.r * std::sin(c.level / s.r);
    double worst = 0, mean = 0;
    for (const Eigen::Vector3d& p : c.points) {
      const double e = std::abs(std::hypot(p.x(), p.y()) * s.r / p.norm() - expected);
      worst = std::max(worst, e);
      mean += e / c.points.size();
    }
    CHECK(worst < 0.03 * s.r);
    CHECK(mean < 0.015 * s.r);
  }
}

TEST_CASE("cloud_curves: AG paths on a sphere cloud follow great circles to the source") {
  const SphereCloud s = sphere_cloud();
  const Eigen::Vector3d pole(0, 0, 1);
  std::vector<int> queries;
  for (const Eigen::Vector3d& q :
       {Eigen::Vector3d(1, 0, 0.2), Eigen::Vector3d(-0.3, 0.8, -0.5),
        Eigen::Vector3d(0.1, -0.6, -0.9), Eigen::Vector3d(0.7, 0.7, 0.6)})
    queries.push_back(nearest(s.P, s.r * q.normalized()));
  BakeSettings settings;
  settings.path_from = {0};  // asks for paths; the queries themselves are passed below
  CurveReport report;
  const std::vector<Curve> curves = cloud_curves(settings, s.P, s.map, {s.pole}, queries, report);
  REQUIRE(curves.size() == queries.size());
  for (size_t k = 0; k < curves.size(); ++k) {
    const Curve& c = curves[k];
    INFO("query " << queries[k]);
    CHECK(c.kind == CurveKind::path);
    CHECK(c.start == queries[k]);
    CHECK(c.source == s.pole);
    REQUIRE(c.points.size() > 5);
    CHECK((c.points.back() - s.P.row(s.pole).transpose()).norm() < 1e-12);
    CHECK(c.values.back() == 0);
    for (size_t i = 1; i < c.values.size(); ++i) CHECK(c.values[i] < c.values[i - 1]);
    // Off the great circle through the pole and the query: the distance to its plane.
    const Eigen::Vector3d q = s.P.row(queries[k]).normalized();
    const Eigen::Vector3d plane = pole.cross(q).normalized();
    double worst = 0;
    for (const Eigen::Vector3d& p : c.points) worst = std::max(worst, std::abs(p.dot(plane)));
    CHECK(worst < 0.05 * s.r);
    // As long as the arc, give or take the map's error and a slight zig-zag.
    const double arc = s.r * std::acos(std::clamp(q.dot(pole), -1.0, 1.0));
    CHECK(curve_length(c) == Approx(arc).epsilon(0.04));
  }
}

TEST_CASE("cloud_curves: offsets and the medial axis of two sources on a sphere cloud") {
  // Sources at the two poles: the medial axis is the equator, offsets are latitude circles.
  SphereCloud s;
  s.P = sphere_points(5000, s.r, 8);
  const int north = nearest(s.P, Eigen::Vector3d(0, 0, s.r)),
            south = nearest(s.P, Eigen::Vector3d(0, 0, -s.r));
  s.P.row(north) << 0, 0, s.r;
  s.P.row(south) << 0, 0, -s.r;
  BakeSettings settings;
  settings.metric = Metric::euclidean;
  const CloudMap map = cloud_ag_map(s.P, RowMatrixX3d(), {north, south}, settings, "sphere");
  settings.medial_axis = true;
  settings.offset_distances = {1.0};
  CurveReport report;
  const std::vector<Curve> curves = cloud_curves(settings, s.P, map, {north, south}, {}, report);
  int offsets = 0;
  double medial_length = 0, worst_z = 0;
  for (const Curve& c : curves) {
    if (c.kind == CurveKind::offset) {
      ++offsets;
      CHECK(c.closed);
      for (const Eigen::Vector3d& p : c.points)
        CHECK(std::abs(std::hypot(p.x(), p.y()) - s.r * std::sin(1.0 / s.r)) < 0.03 * s.r);
    } else if (c.kind == CurveKind::medial_axis) {
      medial_length += curve_length(c);
      for (const Eigen::Vector3d& p : c.points) worst_z = std::max(worst_z, std::abs(p.z()));
    }
  }
  CHECK(offsets == 2);  // one circle round each pole
  CHECK(worst_z < 0.05 * s.r);
  CHECK(medial_length > 0.9 * 2 * 3.14159265358979 * s.r);
}

TEST_CASE("check_cloud_curves: ridges refused on clouds, PLY curves need --curves-json") {
  BakeSettings s;
  s.input = "in.ply";
  s.output = "out.ply";
  CHECK_NOTHROW(check_cloud_curves(s));  // no curves asked
  s.isocontours = 4;
  CHECK_THROWS_WITH(check_cloud_curves(s), Catch::Contains("--curves-json"));
  s.curves_json = "c.json";
  CHECK_NOTHROW(check_cloud_curves(s));
  s.ridges = true;
  CHECK_THROWS_WITH(check_cloud_curves(s), Catch::Contains("--ridges"));
  s.ridges = false;
  s.output = "out.glb";
  s.curves_json.clear();
  s.valleys = true;
  CHECK_THROWS_AS(check_cloud_curves(s), Error);
}
