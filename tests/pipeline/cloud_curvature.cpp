// The curvature speeds f1 (eq. 7) and f2 (eq. 9) on point clouds (paper Section 6.4: jet fitting
// on the cloud's Euclidean neighbourhoods, estimated normals), against closed forms: on a sphere f1
// is isotropic and constant, so the map is the euclidean one times exp(B_absolute / R); on a
// cylinder f1 is 1 along the axis and exp(-B_absolute / R) around it; C = 0 on both, so f2 = 1.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "agmap/pipeline/bake_points.h"
#include "agmap/speed/curvature_speed.h"
#include "support/accuracy.h"

using namespace agmap;

namespace {

// Point 0 exactly at the north pole (0, 0, R).
RowMatrixX3d sphere_cloud(int n, double R, unsigned seed) {
  RowMatrixX3d P = agmap::test::sphere_points(n, R, seed);
  P.row(0) << 0, 0, R;
  return P;
}

// Uniform on the cylinder x^2 + y^2 = R^2, |z| <= half_height; point 0 at (R, 0, 0).
RowMatrixX3d cylinder_cloud(int n, double R, double half_height, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> t(-M_PI, M_PI), z(-half_height, half_height);
  RowMatrixX3d P(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = i == 0 ? 0.0 : t(rng), h = i == 0 ? 0.0 : z(rng);
    P.row(i) << R * std::cos(a), R * std::sin(a), h;
  }
  return P;
}

BakeSettings with_metric(Metric metric, double B) {
  BakeSettings s;
  s.metric = metric;
  s.B = B;
  return s;
}

}  // namespace

TEST_CASE("cloud_ag_map: f1 on a sphere cloud is the euclidean map times exp(B_absolute / R)") {
  for (double R : {0.02, 3.0}) {
    INFO("R = " << R);
    const RowMatrixX3d P = sphere_cloud(4000, R, 21);
    const double B = 0.1;  // B_absolute = B L, L ~ 2 sqrt(3) R: exp(B_absolute / R) ~ 1.41
    const CloudMap flat =
        cloud_ag_map(P, RowMatrixX3d(), {0}, with_metric(Metric::euclidean, B), "sphere");
    const CloudMap f1 =
        cloud_ag_map(P, RowMatrixX3d(), {0}, with_metric(Metric::curvature, B), "sphere");
    const double B_absolute = part_report_json(f1.report)["speed"]["B_absolute"].get<double>();
    REQUIRE(B_absolute / part_report_json(f1.report)["speed"]["length_scale"].get<double>() ==
            Approx(B));
    const double scale = std::exp(B_absolute / R);
    REQUIRE(scale > 1.35);
    REQUIRE(f1.curvature.rows() == P.rows());
    // The jet fit on the cloud: k_min = k_max = 1/R (outward normals: positive as on the
    // icosphere).
    int compared = 0;
    double worst = 0, mean = 0;
    for (int v = 0; v < P.rows(); ++v) {
      const double arc = R * std::acos(std::clamp(P.row(v).dot(P.row(0)) / (R * R), -1.0, 1.0));
      if (arc < 0.15 * R) continue;  // a few spacings from the source
      REQUIRE(std::isfinite(f1.map.distance[v]));
      const double e = std::abs(f1.map.distance[v] / flat.map.distance[v] / scale - 1);
      worst = std::max(worst, e);
      mean += e;
      ++compared;
    }
    mean /= compared;
    INFO("ratio to exp(B_absolute / R): mean deviation " << mean << ", worst " << worst);
    CHECK(mean < 1e-3);   // measured 2.6e-5 (exact samples, no noise)
    CHECK(worst < 5e-3);  // measured 2.1e-4
    double k_err = 0;
    for (int v = 0; v < P.rows(); ++v)
      k_err = std::max(k_err, std::max(std::abs(f1.curvature(v, 0) * R - 1),
                                       std::abs(f1.curvature(v, 1) * R - 1)));
    INFO("worst |k R - 1| " << k_err);
    CHECK(k_err < 0.01);  // measured 2.8e-4
  }
}

TEST_CASE(
    "cloud_ag_map: f1 on a cylinder cloud is euclidean along the axis, exp(B_absolute / R) slower "
    "around it") {
  const double R = 1.0, half = 2.0;
  const RowMatrixX3d P = cylinder_cloud(8000, R, half, 5);
  // b = B_absolute / R = 0.3 keeps the unit ball of the metric convex (b <= 1/2), so straight lines
  // on the unrolled cylinder are its geodesics.
  const double L = std::sqrt(4 * R * R + 4 * R * R + 4 * half * half);
  const double B = 0.3 * R / L;
  const CloudMap flat =
      cloud_ag_map(P, RowMatrixX3d(), {0}, with_metric(Metric::euclidean, B), "cylinder");
  const CloudMap f1 =
      cloud_ag_map(P, RowMatrixX3d(), {0}, with_metric(Metric::curvature, B), "cylinder");
  const double b = part_report_json(f1.report)["speed"]["B_absolute"].get<double>() / R;
  REQUIRE(b == Approx(0.3).epsilon(0.02));
  double axial = 0, around = 0;
  int n_axial = 0, n_around = 0;
  for (int v = 0; v < P.rows(); ++v) {
    const double a = std::atan2(P(v, 1), P(v, 0)), z = P(v, 2);
    const double ratio = f1.map.distance[v] / flat.map.distance[v];
    if (std::abs(a) < 0.05 && std::abs(z) > 0.3 &&
        std::abs(z) < half - 0.3) {  // along the axis: f1 = 1
      axial += std::abs(ratio - 1);
      ++n_axial;
    }
    if (std::abs(z) < 0.05 && std::abs(a) > 0.3) {  // around: f1 = exp(-b) everywhere on the circle
      around += std::abs(ratio / std::exp(b) - 1);
      ++n_around;
    }
  }
  REQUIRE(n_axial > 20);
  REQUIRE(n_around > 20);
  axial /= n_axial, around /= n_around;
  INFO("mean deviation along the axis " << axial << " (of 1), around " << around
                                        << " (of exp(b) = " << std::exp(b) << ")");
  CHECK(axial < 0.005);  // measured 1.1e-3
  CHECK(around < 0.01);  // measured 3.8e-3
}

TEST_CASE("cloud_ag_map: f2 on sphere and cylinder clouds (C = 0) is the euclidean map") {
  // A B that would matter: B_absolute |C| = 0.5 at |C| = 1 / R^2, the size of C on a torus of tube
  // R.
  for (int shape = 0; shape < 2; ++shape) {
    const double R = 1.0;
    const RowMatrixX3d P = shape == 0 ? sphere_cloud(4000, R, 8) : cylinder_cloud(8000, R, 2.0, 9);
    const double L = shape == 0 ? 2 * std::sqrt(3.0) * R : std::sqrt(8 * R * R + 16);
    const double B = 0.5 * R * R / (L * L);
    const CloudMap flat =
        cloud_ag_map(P, RowMatrixX3d(), {0}, with_metric(Metric::euclidean, B), "cloud");
    const CloudMap f2 =
        cloud_ag_map(P, RowMatrixX3d(), {0}, with_metric(Metric::curvature_variation, B), "cloud");
    REQUIRE(part_report_json(f2.report)["speed"]["B_absolute"].get<double>() ==
            Approx(0.5 * R * R).epsilon(0.02));
    double mean = 0;
    int compared = 0;
    for (int v = 0; v < P.rows(); ++v) {
      if ((P.row(v) - P.row(0)).norm() < 0.3 * R) continue;
      mean += std::abs(f2.map.distance[v] / flat.map.distance[v] - 1);
      ++compared;
    }
    mean /= compared;
    INFO((shape == 0 ? "sphere" : "cylinder")
         << ": mean deviation of the f2 map from the euclidean " << mean << ", |C| p50 "
         << part_report_json(f2.report)["speed"]["abs_C"]["p50"]);
    CHECK(mean < 0.005);  // measured 3.1e-4 (sphere), 1.7e-4 (cylinder)
  }
}
