// euclidean and l1 speed fields: frames, bounds, metric names.
#include "agmap/speed/basic.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "agmap/mesh/shapes.h"

using namespace agmap;

TEST_CASE("l1_speed: frame from the projected world axis on a sphere") {
  Surface s = uv_sphere(12, 24);
  for (int axis = 0; axis < 3; ++axis) {
    SpeedField f = l1_speed(s, axis);
    CHECK(f.metric == Metric::l1);
    CHECK(f.anisotropy() == Approx(std::sqrt(2.0)));
    for (int v = 0; v < s.V.rows(); ++v) {
      const Eigen::Vector3d n = f.normal.row(v), e1 = f.e1.row(v), e2 = f.e2.row(v);
      REQUIRE(n.norm() == Approx(1.0));
      REQUIRE(e1.norm() == Approx(1.0));
      REQUIRE(std::abs(e1.dot(n)) < 1e-12);
      REQUIRE((e2 - n.cross(e1)).norm() < 1e-12);
      // The sphere's normals point outward (vertex_normals orients the closed surface).
      REQUIRE(n.dot(s.V.row(v).normalized()) > 0.99);
      const Eigen::Vector3d w = Eigen::Vector3d::Unit(axis);
      if (std::abs(n(axis)) < 1 - 1e-6) {
        // e1 is the normalised projection of the axis: parallel to w - (w.n) n, same sense.
        const Eigen::Vector3d t = (w - w.dot(n) * n).normalized();
        REQUIRE((e1 - t).norm() < 1e-9);
      } else {
        // At a pole of that axis the next axis is projected instead.
        REQUIRE(std::abs(e1.dot(Eigen::Vector3d::Unit((axis + 1) % 3))) > 0.99);
      }
    }
  }
}

TEST_CASE("l1_speed: f is 1 on the frame axes and 1/sqrt(2) on the diagonals") {
  Surface s = grid_plane(2, 2);
  SpeedField f = l1_speed(s, 0);
  CHECK(speed(f, 0, 1, 0) == Approx(1.0));
  CHECK(speed(f, 0, 0, -1) == Approx(1.0));
  CHECK(speed(f, 0, std::sqrt(0.5), std::sqrt(0.5)) == Approx(f.f_min));
  // On a plane in z = 0 with axis x: e1 = x, e2 = z x x = y.
  CHECK((f.e1.row(4) - Eigen::RowVector3d(1, 0, 0)).norm() < 1e-12);
  CHECK((f.e2.row(4) - Eigen::RowVector3d(0, 1, 0)).norm() < 1e-12);
  REQUIRE_THROWS_AS(l1_speed(s, 3), Error);
  REQUIRE_THROWS_AS(l1_speed(s, -1), Error);
}

TEST_CASE("euclidean_speed: unit speed, gamma 1, full frames") {
  Surface s = torus(24, 12);
  SpeedField f = euclidean_speed(s);
  CHECK(f.metric == Metric::euclidean);
  CHECK(f.anisotropy() == 1.0);
  CHECK(speed(f, 3, 0.6, 0.8) == 1.0);
  REQUIRE(f.e1.rows() == s.V.rows());
  for (int v = 0; v < s.V.rows(); ++v) REQUIRE(std::abs(f.e1.row(v).dot(f.normal.row(v))) < 1e-12);
}

TEST_CASE("parse_metric: names round-trip and unknown names throw") {
  for (Metric m : {Metric::euclidean, Metric::l1, Metric::curvature, Metric::curvature_variation})
    CHECK(parse_metric(metric_name(m)) == m);
  CHECK(std::string(metric_name(Metric::curvature_variation)) == "curvature-variation");
  REQUIRE_THROWS_AS(parse_metric("L1"), Error);
  REQUIRE_THROWS_AS(parse_metric(""), Error);
}
