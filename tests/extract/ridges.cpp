#include "agmap/extract/ridges.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "analytic.h"

using namespace agmap;
using namespace agmap::test;

namespace {

// z = sin(x) over [0, 4 pi] x [0, 3]: ridges (crests, convex) at x = pi/2 + 2k pi, valleys
// (troughs) at x = 3 pi/2 + 2k pi, straight lines along y.
Surface sine_surface(int nx, int ny) {
  Surface s = grid_plane(nx, ny, 4 * kPi, 3.0);
  for (int v = 0; v < s.V.rows(); ++v) s.V(v, 2) = std::sin(s.V(v, 0));
  return s;
}

// Its curvature in closed form, in geometry/curvature.h's conventions (upward normals, k > 0 where
// the surface bends away from the normal, e2 = normal x e1, C's a = D_e1 k_min, d = D_e2 k_max).
// Along x the normal curvature is kappa = sin x / (1 + cos^2 x)^(3/2); along y it is 0.
Curvature sine_curvature(const Surface& s) {
  const int nv = static_cast<int>(s.V.rows());
  Curvature c;
  c.normal.resize(nv, 3);
  c.e1.resize(nv, 3);
  c.e2.resize(nv, 3);
  c.k_min.resize(nv);
  c.k_max.resize(nv);
  c.N = decltype(c.N)::Zero(nv, 3);
  c.C = decltype(c.C)::Zero(nv, 4);
  for (int v = 0; v < nv; ++v) {
    const double x = s.V(v, 0), cx = std::cos(x), sx = std::sin(x), L = std::sqrt(1 + cx * cx);
    const Eigen::Vector3d n(-cx / L, 0, 1 / L), tx(1 / L, 0, cx / L), ty(0, 1, 0);
    const double kappa = sx / std::pow(L, 3);
    // d kappa / ds along tx: kappa'(x) / L.
    const double dkappa = cx * std::pow(L, -5) * (1 + cx * cx + 3 * sx * sx) / L;
    c.normal.row(v) = n;
    if (kappa >= 0) {
      c.k_min[v] = 0;
      c.k_max[v] = kappa;
      c.e1.row(v) = ty;
      c.e2.row(v) = n.cross(ty);  // = -tx
      c.C(v, 3) = -dkappa;
    } else {
      c.k_min[v] = kappa;
      c.k_max[v] = 0;
      c.e1.row(v) = tx;
      c.e2.row(v) = n.cross(tx);  // = ty
      c.C(v, 0) = dkappa;
    }
    c.N(v, 0) = c.k_min[v];
    c.N(v, 2) = c.k_max[v];
  }
  return c;
}

// Distance in x from the nearest line x = phase + 2 k pi.
double line_distance(double x, double phase) {
  const double t = std::fmod(x - phase + 10 * kPi, 2 * kPi);
  return std::min(t, 2 * kPi - t);
}

}  // namespace

TEST_CASE("feature_groups: samples of z = sin x lie on its crest and trough lines") {
  const Surface s = sine_surface(130, 30);  // dx = 0.097, not a divisor of pi/2
  const double dx = 4 * kPi / 130;
  const Curvature c = sine_curvature(s);
  for (FeatureKind kind : {FeatureKind::ridge, FeatureKind::valley}) {
    const double phase = kind == FeatureKind::ridge ? kPi / 2 : 3 * kPi / 2;
    const FeatureSet f = feature_groups(s, c, kind);
    CHECK(f.kind == kind);
    CHECK(f.mean_curvature_threshold == Approx(0.1).margin(0.01));  // 0.2 of |H| = 1/2 at the lines
    REQUIRE(f.groups.size() == 2);
    for (int v : f.samples) CHECK(line_distance(s.V(v, 0), phase) <= dx / 2 + 1e-9);
    for (const FeatureGroup& g : f.groups) {
      CHECK(g.vertices.size() >= 31);  // the whole line: a sample per grid row at least
      CHECK(std::find(g.vertices.begin(), g.vertices.end(), g.seed) != g.vertices.end());
      REQUIRE(!g.queries.empty());
      // The queries reach the line's ends (y = 0 and y = 3) between them and the seed.
      double lo = s.V(g.seed, 1), hi = lo;
      for (int q : g.queries) {
        lo = std::min(lo, s.V(q, 1));
        hi = std::max(hi, s.V(q, 1));
      }
      CHECK(lo == Approx(0.0).margin(1e-9));
      CHECK(hi == Approx(3.0).margin(1e-9));
    }
  }
}

TEST_CASE("feature_groups: the mean-curvature threshold removes weak features") {
  const Surface s = sine_surface(130, 30);
  const Curvature c = sine_curvature(s);
  FeatureOptions options;
  options.mean_curvature_threshold = 0.6;  // above |H| = 0.5 everywhere
  CHECK(feature_groups(s, c, FeatureKind::ridge, options).samples.empty());
  Curvature wrong = c;
  wrong.k_min.resize(3);
  CHECK_THROWS_AS(feature_groups(s, wrong, FeatureKind::ridge), Error);
}

TEST_CASE("feature_curves: curves traced back on a map from the seeds follow the lines") {
  const Surface s = sine_surface(130, 30);
  const double dx = 4 * kPi / 130;
  const Curvature c = sine_curvature(s);
  for (FeatureKind kind : {FeatureKind::ridge, FeatureKind::valley}) {
    const double phase = kind == FeatureKind::ridge ? kPi / 2 : 3 * kPi / 2;
    const FeatureSet f = feature_groups(s, c, kind);
    // Along a straight crest the f2 speed is 1 (C(a, a, a) = 0 there) and the minimal curve to a
    // seed on the same line is the line itself; the exact distance to the nearest seed stands in
    // for the solver's f2 map here (the pipeline passes the real one).
    const AnalyticMap m = nearest_source_map(s, f.seeds());
    const std::vector<Curve> curves = feature_curves(s, f, {&m.distance, &m.direction});
    REQUIRE(curves.size() >= 2);
    double total = 0;
    for (const Curve& curve : curves) {
      CHECK(curve.kind == (kind == FeatureKind::ridge ? CurveKind::ridge : CurveKind::valley));
      const std::vector<int> seeds = f.seeds();
      CHECK(std::find(seeds.begin(), seeds.end(), curve.source) != seeds.end());
      for (size_t i = 1; i < curve.values.size(); ++i) CHECK(curve.values[i] < curve.values[i - 1]);
      for (const Eigen::Vector3d& p : curve.points)
        CHECK(line_distance(p.x(), phase) <= dx / 2 + 1e-9);
      total += curve_length(curve);
    }
    CHECK(total == Approx(2 * 3.0).margin(0.2));  // both lines, end to end
  }
}
