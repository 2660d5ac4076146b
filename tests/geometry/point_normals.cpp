#include "agmap/geometry/point_normals.h"

#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "agmap/error.h"
#include "agmap/mesh/shapes.h"
#include "support/accuracy.h"

using namespace agmap;
using agmap::test::sphere_points;

TEST_CASE("point_normals: a sphere cloud gets radial normals, all outward") {
  const RowMatrixX3d P = sphere_points(3000, 2.0, 5);
  for (NormalEstimator est : {NormalEstimator::jet, NormalEstimator::pca}) {
    PointNormalOptions opt;
    opt.estimator = est;
    const PointNormals pn = point_normals(P, opt);
    REQUIRE(pn.parts == 1);
    REQUIRE(pn.unoriented == 0);
    double worst = 1;
    for (int i = 0; i < P.rows(); ++i) {
      REQUIRE(pn.normal.row(i).norm() == Approx(1.0));
      worst = std::min(worst, pn.normal.row(i).dot(P.row(i).normalized()));
    }
    INFO("smallest n . radial " << worst);
    REQUIRE(worst > 0.98);  // every normal outward: seeded up at the top point, spread by the MST
  }
  // Without orientation CGAL's signs are arbitrary: a good share points inward.
  PointNormalOptions raw;
  raw.orient = false;
  const PointNormals pn = point_normals(P, raw);
  int inward = 0;
  for (int i = 0; i < P.rows(); ++i) inward += pn.normal.row(i).dot(P.row(i)) < 0;
  REQUIRE(inward > 100);
}

TEST_CASE("point_normals: two separate parts are each oriented, bad input throws") {
  // Two spheres far apart: the k-nearest graph has two parts, both oriented outward.
  RowMatrixX3d a = sphere_points(800, 1.0, 1), b = sphere_points(800, 1.0, 2);
  RowMatrixX3d P(1600, 3);
  P << a, (b.rowwise() + Eigen::RowVector3d(10, 0, 0));
  const PointNormals pn = point_normals(P);
  REQUIRE(pn.parts == 2);
  for (int i = 0; i < 1600; ++i) {
    const Eigen::RowVector3d c =
        i < 800 ? Eigen::RowVector3d(0, 0, 0) : Eigen::RowVector3d(10, 0, 0);
    REQUIRE(pn.normal.row(i).dot((P.row(i) - c).normalized()) > 0.95);
  }
  REQUIRE_THROWS_AS(point_normals(RowMatrixX3d(2, 3)), Error);
  PointNormalOptions bad;
  bad.neighbors = 2;
  REQUIRE_THROWS_AS(point_normals(P, bad), Error);
}

TEST_CASE("point_normals: a torus cloud, not convex, gets every normal away from the tube's core") {
  // R = 1, r = 0.35, 6000 points uniform in both angles (denser on the inner side): the minimum
  // spanning tree has to carry the seed's side (top of the tube, +z) around the hole and inside.
  const double R = 1.0, r = 0.35;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  RowMatrixX3d P(6000, 3), core(6000, 3);
  for (int i = 0; i < P.rows(); ++i) {
    const double u = angle(rng), v = angle(rng);
    core.row(i) << R * std::cos(u), R * std::sin(u), 0;
    P.row(i) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
        r * std::sin(v);
  }
  const PointNormals pn = point_normals(P);
  REQUIRE(pn.parts == 1);
  REQUIRE(pn.unoriented == 0);
  double worst = 1;
  for (int i = 0; i < P.rows(); ++i)
    worst = std::min(worst, pn.normal.row(i).dot((P.row(i) - core.row(i)).normalized()));
  INFO("smallest n . outward " << worst);
  REQUIRE(worst > 0.9);  // measured 0.99991; one flipped point would give about -1
}

TEST_CASE("align_curvature: turning the normal negates every normal curvature and cubic") {
  const Surface s = icosphere(3, 1.0);
  Curvature c = curvature(s);
  const Curvature old = c;
  const RowMatrixX3d inward = -c.normal;
  REQUIRE(align_curvature(c, inward) == int(s.V.rows()));
  REQUIRE(align_curvature(c, inward) == 0);  // already aligned
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(0, 6.283185307);
  for (int v = 0; v < s.V.rows(); v += 7) {
    REQUIRE(c.k_min[v] <= c.k_max[v]);
    REQUIRE(c.k_min[v] == Approx(-1.0).margin(0.05));
    REQUIRE(
        Eigen::RowVector3d(c.e2.row(v))
            .isApprox(Eigen::RowVector3d(c.normal.row(v)).cross(Eigen::RowVector3d(c.e1.row(v))),
                      1e-9));
    const double t = angle(rng);
    // One tangent direction, in both frames.
    const Eigen::RowVector3d a = std::cos(t) * old.e1.row(v) + std::sin(t) * old.e2.row(v);
    auto quad = [&](const Curvature& k) {
      const double x = a.dot(k.e1.row(v)), y = a.dot(k.e2.row(v));
      return k.N(v, 0) * x * x + 2 * k.N(v, 1) * x * y + k.N(v, 2) * y * y;
    };
    auto cubic = [&](const Curvature& k) {
      const double x = a.dot(k.e1.row(v)), y = a.dot(k.e2.row(v));
      return k.C(v, 0) * x * x * x + 3 * k.C(v, 1) * x * x * y + 3 * k.C(v, 2) * x * y * y +
             k.C(v, 3) * y * y * y;
    };
    REQUIRE(quad(c) == Approx(-quad(old)).margin(1e-9));
    REQUIRE(cubic(c) == Approx(-cubic(old)).margin(1e-9));
  }
}

TEST_CASE(
    "point_normals: the parallel estimation gives the sequential normals, whatever the thread "
    "count") {
  const RowMatrixX3d P = sphere_points(20000, 1.5, 9);
  for (NormalEstimator est : {NormalEstimator::jet, NormalEstimator::pca}) {
    PointNormalOptions opt;
    opt.estimator = est;
    opt.parallel = false;
    const PointNormals sequential = point_normals(P, opt);
    opt.parallel = true;
    for (int threads : {1, 2, 4, 7}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      const PointNormals parallel = point_normals(P, opt);
      INFO("threads " << threads);
      REQUIRE(parallel.parts == sequential.parts);
      REQUIRE(parallel.unoriented == sequential.unoriented);
      REQUIRE((parallel.normal.array() == sequential.normal.array()).all());  // bit for bit
    }
  }
}
