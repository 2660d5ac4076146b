#include "agmap/speed/curvature_speed.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "agmap/mesh/normals.h"
#include "agmap/mesh/shapes.h"

using namespace agmap;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The smallest and largest speed over every vertex and `n` directions.
std::pair<double, double> sampled_range(const SpeedField& f, int n = 64) {
  double lo = 1e300, hi = 0;
  for (int v = 0; v < f.normal.rows(); ++v)
    for (int i = 0; i < n; ++i) {
      const double t = 2 * kPi * i / n;
      const double s = speed(f, v, std::cos(t), std::sin(t));
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  return {lo, hi};
}

Surface scaled(Surface s, double factor) {
  s.V *= factor;
  return s;
}

}  // namespace

TEST_CASE("length_scale: bounding-box diagonal of the used vertices") {
  Surface s = grid_plane(2, 3, 2.0, 3.0);
  REQUIRE(length_scale(s) == Approx(std::sqrt(13.0)));
  s.V.conservativeResize(s.V.rows() + 1, 3);
  s.V.row(s.V.rows() - 1) << 100, 100, 100;  // used by no face: ignored
  REQUIRE(length_scale(s) == Approx(std::sqrt(13.0)));
  REQUIRE(length_scale(Surface{}) == 0);
}

TEST_CASE("curvature_speed: f1 on a sphere is isotropic, exp(-B_absolute / R)") {
  const double R = 2.0;
  const Surface s = icosphere(4, R);
  const Curvature k = curvature(s);
  CurvatureSpeedOptions opt;
  opt.B = 0.5;
  CurvatureSpeedStats st;
  const SpeedField f = curvature_speed(s, k, opt, &st);
  const double L = 2 * std::sqrt(3.0) * R;  // the icosphere touches +-R on every axis
  REQUIRE(st.length_scale == Approx(L));
  REQUIRE(f.B_absolute == Approx(0.5 * L));  // units: B_absolute * (1/R) is dimensionless
  REQUIRE(st.B == Approx(0.5));
  REQUIRE(std::string(st.mode) == "B");
  REQUIRE(f.metric == Metric::curvature);
  const double expected = std::exp(-f.B_absolute / R);
  for (int v = 0; v < s.V.rows(); ++v)
    for (int i = 0; i < 16; ++i) {
      const double t = kPi * i / 16;
      // k is within 2e-3 of 1/R, so the exponent within B_absolute * 2e-3
      REQUIRE(speed(f, v, std::cos(t), std::sin(t)) ==
              Approx(expected).epsilon(f.B_absolute * 2.5e-3));
    }
  REQUIRE(f.anisotropy() < 1 + f.B_absolute * 5e-3);
  // Asked for gamma = 4, a sphere cannot give it: B = ln 4 / K and the achieved gamma is ~1.
  CurvatureSpeedOptions ga;
  ga.anisotropy = 4;
  const SpeedField g = curvature_speed(s, k, ga, &st);
  REQUIRE(g.B_absolute == Approx(std::log(4.0) * R).epsilon(5e-3));
  REQUIRE(st.gamma < 1.01);
  REQUIRE(st.requested_gamma == 4);
}

TEST_CASE("curvature_speed: dimensionless B gives the same speeds on a scaled mesh") {
  const Surface s = torus(96, 32, 1.0, 0.3);
  for (double factor : {0.01, 100.0}) {
    const Surface t = scaled(s, factor);
    CurvatureSpeedOptions opt;
    opt.B = 0.05;
    const SpeedField a = curvature_speed(s, curvature(s), opt);
    const SpeedField b = curvature_speed(t, curvature(t), opt);
    REQUIRE(b.B_absolute == Approx(a.B_absolute * factor));  // f1: B_absolute ~ length
    REQUIRE(b.f_min == Approx(a.f_min).epsilon(1e-6));
    const SpeedField a2 = curvature_variation_speed(s, curvature(s), opt);
    const SpeedField b2 = curvature_variation_speed(t, curvature(t), opt);
    REQUIRE(b2.B_absolute == Approx(a2.B_absolute * factor * factor));  // f2: ~ length^2
    REQUIRE(b2.f_min == Approx(a2.f_min).epsilon(1e-6));
    for (int v = 0; v < s.V.rows(); v += 7) {
      REQUIRE(speed(b, v, 0.6, 0.8) == Approx(speed(a, v, 0.6, 0.8)).epsilon(1e-6));
      REQUIRE(speed(b2, v, 0.6, 0.8) == Approx(speed(a2, v, 0.6, 0.8)).epsilon(1e-6));
    }
  }
}

TEST_CASE("curvature_speed: anisotropy reaches gamma and f_min, f_max bound the speed") {
  // The torus's inner half is hyperbolic, so some direction is flat and gamma is reached exactly.
  const Surface s = torus(96, 32, 1.0, 0.3);
  const Curvature k = curvature(s);
  for (double gamma : {1.0, 2.0, 4.0, 10.0}) {
    CurvatureSpeedOptions opt;
    opt.anisotropy = gamma;
    CurvatureSpeedStats st;
    for (int which = 0; which < 2; ++which) {
      const SpeedField f =
          which == 0 ? curvature_speed(s, k, opt, &st) : curvature_variation_speed(s, k, opt, &st);
      REQUIRE(f.anisotropy() == Approx(gamma).epsilon(1e-12));
      REQUIRE(st.gamma == Approx(gamma).epsilon(1e-12));
      REQUIRE(f.f_max == Approx(1.0));
      const auto [lo, hi] = sampled_range(f);
      REQUIRE(lo >= f.f_min * (1 - 1e-12));
      REQUIRE(hi <= f.f_max * (1 + 1e-12));
      // The bound is attained (to the sampling of directions): it is honest, not loose.
      REQUIRE(lo <= f.f_min * std::pow(gamma, 0.01));
    }
  }
  // Neither given: the default gamma 4.
  CurvatureSpeedStats st;
  const SpeedField d = curvature_speed(s, k, {}, &st);
  REQUIRE(std::string(st.mode) == "default");
  REQUIRE(d.anisotropy() == Approx(4.0));
}

TEST_CASE("curvature_speed: a few wild vertices cannot blow gamma up") {
  const Surface s = torus(96, 32, 1.0, 0.3);
  const Curvature clean = curvature(s);
  Curvature noisy = clean;
  // 1% of the vertices with absurd curvature and variation, as a bad jet fit would give.
  int wild = 0;
  for (int v = 0; v < s.V.rows(); v += 100, ++wild) {
    noisy.k_max[v] = noisy.N(v, 2) = 1e6;
    noisy.C.row(v) << 1e8, -1e8, 1e8, 1e8;
  }
  CurvatureSpeedOptions opt;
  opt.anisotropy = 4;
  CurvatureSpeedStats sc, sn;
  const SpeedField fc = curvature_speed(s, clean, opt, &sc);
  const SpeedField fn = curvature_speed(s, noisy, opt, &sn);
  REQUIRE(fn.anisotropy() == Approx(4));
  REQUIRE(sn.B_absolute == Approx(sc.B_absolute).epsilon(0.02));
  REQUIRE(sn.clamped_vertices >= wild);
  // The statistics still show them (carried into the vertex normals' frames: 1e6 to rounding).
  REQUIRE(sn.k_max.max == Approx(1e6).epsilon(1e-9));
  REQUIRE(sampled_range(fn).first >= fn.f_min * (1 - 1e-12));
  const SpeedField gc = curvature_variation_speed(s, clean, opt, &sc);
  const SpeedField gn = curvature_variation_speed(s, noisy, opt, &sn);
  REQUIRE(gn.anisotropy() == Approx(4));
  REQUIRE(sn.B_absolute == Approx(sc.B_absolute).epsilon(0.05));
  REQUIRE(sampled_range(gn).first >= gn.f_min * (1 - 1e-9));
  // With the clamp at the maximum (percentile 100) one wild vertex decides B: far smaller.
  opt.percentile = 100;
  const SpeedField fw = curvature_speed(s, noisy, opt, &sn);
  REQUIRE(fw.B_absolute < 1e-4 * fc.B_absolute);
}

TEST_CASE("curvature_variation_speed: f2 on the torus follows C's closed form") {
  // On a torus the only non-zero entry of C is b = D_(around tube) k_min, so C(a, a, a) = 3 b x^2
  // y: zero along either principal direction and largest, 2 |b| / sqrt(3), where x^2 = 2/3.
  const double R = 1.0, r = 0.25;
  const Surface s = torus(192, 48, R, r);
  const Curvature k = curvature(s);
  CurvatureSpeedOptions opt;
  opt.B = 0.01;
  opt.percentile = 100;  // no clamp: compare with the raw closed form
  CurvatureSpeedStats st;
  const SpeedField f = curvature_variation_speed(s, k, opt, &st);
  REQUIRE(f.metric == Metric::curvature_variation);
  REQUIRE(f.B_absolute == Approx(0.01 * std::pow(length_scale(s), 2)));
  for (int v = 0; v < s.V.rows(); ++v) {
    const Eigen::Vector3d p = s.V.row(v);
    const double w = std::atan2(p.z(), std::hypot(p.x(), p.y()) - R);
    const double b = R * std::abs(std::sin(w)) / (r * std::pow(R + r * std::cos(w), 2));
    REQUIRE(speed(f, v, 1, 0) == Approx(1).margin(f.B_absolute * 0.25));  // |a| < 0.25 (b ~ 4)
    REQUIRE(speed(f, v, 0, 1) ==
            Approx(1).margin(f.B_absolute * 0.25));  // |d| < 0.25: measured 0.19
    const double x = std::sqrt(2.0 / 3), y = std::sqrt(1.0 / 3);
    const double s1 = std::max(speed(f, v, x, y), speed(f, v, x, -y));  // the sign of e2 is free
    REQUIRE(-std::log(s1) / f.B_absolute == Approx(2 * b / std::sqrt(3.0)).margin(0.3));
  }
  // Stats: |C|_max peaks near the top and bottom circles at about 2 * 4.4 / sqrt(3).
  REQUIRE(st.C.max > 4.5);
  REQUIRE(st.C.max < 5.6);
  REQUIRE(st.C.p50 <= st.C.p90);
  REQUIRE(st.C.p90 <= st.C.p95);
  REQUIRE(st.C.p95 <= st.C.p99);
  REQUIRE(st.C.p99 <= st.C.max);
  REQUIRE(st.k_max.p50 == Approx(1 / r).epsilon(0.01));        // around the tube everywhere
  REQUIRE(st.k_min.max == Approx(1 / (R - r)).epsilon(0.01));  // the inner equator
}

TEST_CASE("curvature_speed: rejects conflicting and bad options") {
  const Surface s = torus(32, 12);
  const Curvature k = curvature(s);
  CurvatureSpeedOptions both;
  both.B = 1;
  both.anisotropy = 4;
  REQUIRE_THROWS_AS(curvature_speed(s, k, both), Error);
  CurvatureSpeedOptions neg;
  neg.B = -1;
  REQUIRE_THROWS_AS(curvature_variation_speed(s, k, neg), Error);
  CurvatureSpeedOptions low;
  low.anisotropy = 0.5;
  REQUIRE_THROWS_AS(curvature_speed(s, k, low), Error);
  CurvatureSpeedOptions huge;
  huge.B = 1e6;  // exp(-B L k) underflows: no honest f_min
  REQUIRE_THROWS_AS(curvature_speed(s, k, huge), Error);
  REQUIRE_THROWS_AS(curvature_speed(grid_plane(2, 2), k), Error);  // another surface's curvature
}

TEST_CASE("curvature_variation_speed: on a sphere C is the fit's noise and gamma stays near 1") {
  // C = 0 on a sphere; the jet fit leaves |C|_max 95th percentile / K1^2 = 9.6e-4 on icosphere 4
  // (measured; 1.3e-4 on icosphere 5, 0.42 on the torus of the tests above). Below the noise floor
  // (0.1 K1^2) B is chosen for the floor, so gamma = 4^(9.6e-4 / 0.1) = 1.013.
  const Surface s = icosphere(4, 2.0);
  const Curvature k = curvature(s);
  CurvatureSpeedStats st;
  const SpeedField f = curvature_variation_speed(s, k, {}, &st);
  INFO("gamma " << st.gamma << ", bound " << st.bound << ", floor " << st.noise_floor);
  CHECK(st.noise_floor == Approx(0.1 / 4).epsilon(1e-3));  // K1 = 1 / R = 0.5
  CHECK(st.bound < 1e-2 * st.noise_floor);
  CHECK(st.gamma > 1);
  CHECK(st.gamma < 1.03);
  CHECK(f.anisotropy() == Approx(st.gamma));
  // The same with an explicit anisotropy: a sphere cannot give it, as for f1.
  CurvatureSpeedOptions opt;
  opt.anisotropy = 4;
  CHECK(curvature_variation_speed(s, k, opt, &st).anisotropy() < 1.03);
  // Without the floor the noise is scaled up to the full gamma.
  opt.variation_noise_floor = 0;
  CHECK(curvature_variation_speed(s, k, opt, &st).anisotropy() == Approx(4));
  // An explicit B is used as given.
  CurvatureSpeedOptions given;
  given.B = 0.5;
  CHECK(curvature_variation_speed(s, k, given, &st).B_absolute ==
        Approx(0.5 * st.length_scale * st.length_scale));
  // Bad floors are refused.
  opt.variation_noise_floor = -1;
  CHECK_THROWS_WITH(curvature_variation_speed(s, k, opt), Catch::Contains("noise floor"));
}

TEST_CASE("curvature_speed: the vertex normals given are the ones the field uses") {
  // A bake computes the vertex normals once (its rows are cut by them) and passes them in: that
  // form must equal the one that computes them, and must really read the normals given (here the
  // torus's flipped inward: the field's normals follow them).
  const Surface s = torus(48, 16);
  const Curvature k = curvature(s);
  const RowMatrixX3d normals = vertex_normals(s);
  for (bool variation : {false, true}) {
    INFO((variation ? "f2" : "f1"));
    auto make = [&](const RowMatrixX3d* n) {
      if (variation)
        return n ? curvature_variation_speed(s, k, *n) : curvature_variation_speed(s, k);
      return n ? curvature_speed(s, k, *n) : curvature_speed(s, k);
    };
    const SpeedField own = make(nullptr), given = make(&normals);
    REQUIRE(given.normal == own.normal);
    REQUIRE(given.e1 == own.e1);
    REQUIRE(given.N == own.N);
    REQUIRE(given.C == own.C);
    REQUIRE(given.f_min == own.f_min);
    REQUIRE(given.normal == normals);
    const RowMatrixX3d inward = -normals;
    const SpeedField flipped = make(&inward);
    REQUIRE(flipped.normal == inward);
    // The speed does not depend on the orientation (N and C change sign with the normal, f reads
    // their magnitude): the same speed in every 3-D direction, read in either frame.
    for (int v = 0; v < s.V.rows(); v += 7)
      for (double phi : {0.0, 0.7, 1.9}) {
        const double c = std::cos(phi), sn = std::sin(phi);
        const Eigen::Vector3d a = c * Eigen::Vector3d(own.e1.row(v)) +
                                  sn * Eigen::Vector3d(own.e2.row(v));  // a direction in 3-D
        const double b1 = a.dot(Eigen::Vector3d(flipped.e1.row(v))),
                     b2 = a.dot(Eigen::Vector3d(flipped.e2.row(v)));
        REQUIRE(speed(flipped, v, b1, b2) == Approx(speed(own, v, c, sn)).epsilon(1e-9));
      }
  }
  REQUIRE_THROWS_AS(curvature_speed(s, k, RowMatrixX3d(normals.topRows(5))), Error);
}
