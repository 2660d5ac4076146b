// Maps under the curvature speed f1 (paper eq. 7) where the answer is known: on a sphere f1 is
// isotropic and constant, so its map is the euclidean one scaled by exp(B_absolute / R).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "agmap/geometry/curvature.h"
#include "agmap/mesh/shapes.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "agmap/speed/curvature_speed.h"
#include "bench/tensor_speed.h"
#include "support/obj_positions.h"
#include "support/paths.h"

using namespace agmap;

TEST_CASE(
    "curvature_maps: f1 map on a sphere is the great-circle distance times exp(B_absolute / R)") {
  const double R = 2.0;
  const Surface s = icosphere(4, R);  // 2562 vertices
  const Curvature k = curvature(s);
  CurvatureSpeedOptions opt;
  opt.B = 0.1;  // B_absolute = 0.1 * 2 sqrt(3) R = 0.69, exp(B_absolute / R) = 1.41
  const SpeedField f1 = curvature_speed(s, k, opt);
  const double scale = std::exp(f1.B_absolute / R);
  REQUIRE(scale == Approx(std::exp(0.1 * 2 * std::sqrt(3.0))));
  REQUIRE(f1.anisotropy() < 1.01);  // umbilic: the same speed in every direction

  const int source = 0;
  // Both near fronts: the local one (solver/ti.cpp local_bounds) is about the row here, as f1 is
  // nearly isotropic all over the sphere.
  const NearFront mode = GENERATE(NearFront::global, NearFront::local);
  INFO("near front " << (mode == NearFront::local ? "local" : "global"));
  SolverOptions options;
  options.near_front = mode;
  const AGMap curved = ag_map(s, f1, {source}, options);
  const AGMap flat = ag_map(s, euclidean_speed(s), {source});
  const Eigen::Vector3d p0 = s.V.row(source).transpose() / R;
  double worst_ratio = 0, worst_geodesic = 0;
  int compared = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    const Eigen::Vector3d p = s.V.row(v).transpose() / R;
    const double great_circle = R * std::acos(std::clamp(p.dot(p0), -1.0, 1.0));
    if (great_circle < 0.5)
      continue;  // a few spacings from the source, where relative errors are large
    REQUIRE(std::isfinite(curved.distance[v]));
    // Against the euclidean TI map: the solver's discretisation error cancels, and what is left
    // is the speed's deviation from exp(-B_absolute / R) (|k - 1/R| < 2e-3 gives 0.14%).
    worst_ratio =
        std::max(worst_ratio, std::abs(curved.distance[v] / flat.distance[v] / scale - 1));
    // Against the closed form: the TI solver's own error on a sphere (a few tenths of a percent).
    worst_geodesic =
        std::max(worst_geodesic, std::abs(curved.distance[v] / (scale * great_circle) - 1));
    ++compared;
  }
  INFO("worst relative deviation of the ratio "
       << worst_ratio << ", of the map from the closed form " << worst_geodesic << " over "
       << compared << " vertices");
  REQUIRE(compared > 2400);
  // Measured 3.6e-4 and 9.8e-3 with both near fronts (main 1544225; 2.5e-3 and 5.1e-3 before
  // the vertex-frames change a42a6c2). A B off by the length scale would give 41%.
  CHECK(worst_ratio < 5e-3);
  CHECK(worst_geodesic < 1.5e-2);
  if (mode == NearFront::local) CHECK(curved.stats.mean_near_front_gamma < 1.02);
}

TEST_CASE("curvature_maps: f1 on a sphere scales with B as exp(B_absolute / R), not with B alone") {
  // Two radii, one dimensionless B: B_absolute / R = B * L / R is the same on both (L = 2 sqrt(3)
  // R), so the maps divided by R agree, and the antipode lies at pi R exp(B L / R).
  for (double R : {0.01, 50.0}) {
    INFO("R = " << R);
    const Surface s = icosphere(3, R);
    CurvatureSpeedOptions opt;
    opt.B = 0.2;
    const SpeedField f1 = curvature_speed(s, curvature(s), opt);
    const AGMap m = ag_map(s, f1, {0});
    const AGMap flat = ag_map(s, euclidean_speed(s), {0});
    const Eigen::Vector3d p0 = s.V.row(0);
    int antipode = 0;
    for (int v = 1; v < s.V.rows(); ++v)
      if ((s.V.row(v).transpose() - p0).norm() > (s.V.row(antipode).transpose() - p0).norm())
        antipode = v;
    const double scale = std::exp(0.2 * 2 * std::sqrt(3.0));  // 2.0: the same for both radii
    REQUIRE(f1.B_absolute / R == Approx(0.2 * 2 * std::sqrt(3.0)));
    INFO("f1 / (pi R scale) " << m.distance[antipode] / (3.14159265358979323846 * R * scale)
                              << ", euclidean / (pi R) "
                              << flat.distance[antipode] / (3.14159265358979323846 * R));
    // The two maps see different normals (jet fitting against angle-weighted), and the rows
    // follow the normals (neighbourhood.h), so they agree to 1%, not exactly (measured 0.5%).
    REQUIRE(m.distance[antipode] / flat.distance[antipode] == Approx(scale).epsilon(1e-2));
    // 642 vertices: the TI maps are 1-1.5% short of pi R at the antipode.
    REQUIRE(m.distance[antipode] == Approx(3.14159265358979323846 * R * scale).epsilon(0.03));
  }
}

namespace {

// Vertices strictly below every mesh neighbour that are not sources: a true AG map has none
// (u falls along every optimal path), so each one is a defect of the discrete map.
int spurious_minima(const Surface& s, const std::vector<double>& u, int source) {
  std::vector<std::vector<int>> nbrs(s.V.rows());
  for (int f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      nbrs[s.F(f, c)].push_back(s.F(f, (c + 1) % 3)),
          nbrs[s.F(f, (c + 1) % 3)].push_back(s.F(f, c));
  int count = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    if (v == source || nbrs[v].empty() || !std::isfinite(u[v])) continue;
    bool lowest = true;
    for (int w : nbrs[v]) lowest = lowest && u[v] < u[w];
    count += lowest;
  }
  return count;
}

}  // namespace

TEST_CASE(
    "curvature_maps: the default f1 map on a torus has no more spurious minima than the euclidean "
    "one") {
  // Issue 14: with eq. (4)'s balls and a near front walked to gamma h through the solid, this
  // map had 73 vertices below all their neighbours (euclidean: 0); with the near front kept on
  // the surface (solver/ti.cpp collect_region) it has 0 (bench curvature, torus 120x40).
  const Surface s = torus(120, 40, 1.0, 0.3);  // 4800 vertices, curvature from 0.77 to 3.3
  const Curvature k = curvature(s);
  const SpeedField f1 = curvature_speed(s, k);  // the default: gamma 4
  REQUIRE(f1.anisotropy() == Approx(4).epsilon(1e-6));
  const AGMap curved = ag_map(s, f1, {0});
  const AGMap flat = ag_map(s, euclidean_speed(s), {0});
  const int m1 = spurious_minima(s, curved.distance, 0), me = spurious_minima(s, flat.distance, 0);
  INFO("f1 minima " << m1 << ", euclidean " << me << ", f1 mean near front "
                    << curved.stats.mean_near_front);
  CHECK(me == 0);
  // euclidean + 0.1% of the vertices (issue 14's target) is 4; measured 0.
  CHECK(m1 <= me + 4);
  // The near front per vertex was 1072 evaluations; measured 100.5 (the walk along the surface;
  // main baf2ab9, which counts an evaluation once since 1b34426).
  CHECK(curved.stats.mean_near_front < 300);
}

namespace {

// A plane whose left half (x < 0.5) has f = 1 in every direction and whose right half has the
// curvature speed of a cylinder bent about y: k_a = k a_x^2, so f = exp(-B k a_x^2), 1/4 across
// (gamma 4) and 1 along y. f <= 1 everywhere, so from a source in the left half the straight
// segment is optimal for every left-half vertex: u is the straight-line distance there.
SpeedField half_anisotropic(const Surface& s) {
  const double k = 1.0;
  SpeedField f = bench::zero_tensor_speed(s, std::log(4.0) / k);
  const int nv = int(s.V.rows());
  for (int v = 0; v < nv; ++v) {
    if (s.V(v, 0) < 0.5) continue;
    const double a1 = f.e1(v, 0), a2 = f.e2(v, 0);  // world x in v's frame
    f.N(v, 0) = k * a1 * a1, f.N(v, 1) = k * a1 * a2, f.N(v, 2) = k * a2 * a2;
  }
  f.f_min = 0.25, f.f_max = 1.0;
  return f;
}

}  // namespace

TEST_CASE(
    "curvature_maps: the local near front keeps the straight-line distance where f is isotropic, "
    "with fewer eq. (5) updates") {
  const Surface s = grid_plane(60, 60);  // 3721 vertices, spacing 1/60
  const SpeedField f = half_anisotropic(s);
  REQUIRE(f.anisotropy() == Approx(4));
  int source = 0;
  for (int v = 0; v < s.V.rows(); ++v)
    if ((s.V.row(v) - Eigen::RowVector3d(0.25, 0.5, 0)).norm() <
        (s.V.row(source) - Eigen::RowVector3d(0.25, 0.5, 0)).norm())
      source = v;
  SolverOptions local, global;
  local.near_front = NearFront::local;
  global.near_front = NearFront::global;
  const AGMap ml = ag_map(s, f, {source}, local);
  const AGMap mg = ag_map(s, f, {source}, global);
  double max_l = 0, max_g = 0, mean_l = 0, mean_g = 0, mre = 0;
  int left = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    if (v == source || s.V(v, 0) >= 0.4) continue;  // 6 spacings from the speed's jump
    const double exact = (s.V.row(v) - s.V.row(source)).norm();
    max_l = std::max(max_l, std::abs(ml.distance[v] - exact));
    max_g = std::max(max_g, std::abs(mg.distance[v] - exact));
    mean_l += std::abs(ml.distance[v] - exact) / exact;
    mean_g += std::abs(mg.distance[v] - exact) / exact;
    mre += std::abs(ml.distance[v] - mg.distance[v]) / mg.distance[v];
    ++left;
  }
  mean_l /= left, mean_g /= left, mre /= left;
  INFO("left half: " << left << " vertices; local max " << max_l << " mean rel " << mean_l
                     << "; global max " << max_g << " mean rel " << mean_g
                     << "; local vs global MRE " << mre << "; NF local " << ml.stats.mean_near_front
                     << " global " << mg.stats.mean_near_front << "; local gamma mean "
                     << ml.stats.mean_near_front_gamma);
  REQUIRE(left > 1400);
  // The euclidean grid test's tolerances (tests/solver/ti.cpp): half a spacing, 0.5% mean.
  // Measured (main baf2ab9, as on 1544225): local max 8.9e-4, mean 7.9e-4 (its near front is
  // about the row on the left half, so it has the euclidean march's error); global max 1.5e-4,
  // mean 3.1e-5.
  CHECK(max_l < 0.5 / 60);
  CHECK(mean_l < 0.005);
  CHECK(max_g < 0.5 / 60);
  CHECK(mean_g < 0.005);
  // The finding behind the global default: the global near front's far updates are not
  // spurious here, they are a wider stencil and 25x more accurate (measured mean 0.04x local's).
  CHECK(mean_g < 0.25 * mean_l);
  CHECK(mg.stats.mean_near_front_gamma == 4);
  // Measured 2.84: about 1 on the left half (0.42 of the vertices), 4 on the right.
  CHECK(ml.stats.mean_near_front_gamma < 3.2);
  // Measured 613 against 862 (0.71; main baf2ab9, which counts an evaluation once since 1b34426:
  // 640 against 889 before).
  CHECK(ml.stats.mean_near_front < 0.8 * mg.stats.mean_near_front);
}

TEST_CASE(
    "curvature_maps: on fandisk the local near front is smaller and moves the default f1 map "
    "little") {
  const Surface s = test::read_obj_positions(test::shared_data("meshes/fandisk.obj"));
  REQUIRE(s.V.rows() == 6475);
  const SpeedField f1 = curvature_speed(s, curvature(s));  // the default: gamma 4
  SolverOptions local, global;
  local.near_front = NearFront::local;
  global.near_front = NearFront::global;
  const AGMap ml = ag_map(s, f1, {0}, local);
  const AGMap mg = ag_map(s, f1, {0}, global);
  double mre = 0, worst = 0;
  int compared = 0;
  for (int v = 1; v < s.V.rows(); ++v) {
    REQUIRE(std::isfinite(ml.distance[v]));
    const double e = std::abs(ml.distance[v] - mg.distance[v]) / mg.distance[v];
    mre += e, worst = std::max(worst, e), ++compared;
  }
  mre /= compared;
  INFO("local vs global: MRE " << mre << ", largest " << worst << "; NF local "
                               << ml.stats.mean_near_front << " global " << mg.stats.mean_near_front
                               << "; local gamma mean " << ml.stats.mean_near_front_gamma);
  // Measured in this test on main baf2ab9: MRE 7.0e-5, largest 4.0e-3, NF 282 against 359 (0.79),
  // local gamma 3.62 (on 1544225, before 1b34426 counted an evaluation once and before the upwind
  // node, 74302bd and ca38597, changed the map: 2.8e-5, 3.3e-3, 298 against 375). Since the
  // upwind charge hops along the whole path (session 9) MRE 9.1e-5, largest 1.04e-2: the charge
  // reads rows up to the front point, so an update the local near front leaves out moves the
  // time by more. On f9442ca MRE 5.8e-5, largest 7.5e-3; after session 12's power-sum normal
  // equations in the jet fit (a change of the curvature by at most 1.4e-13 of its largest value
  // on fandisk) MRE 2.0e-4, largest 2.2e-2: the two maps are that sensitive to their inputs.
  // Bounds about twice that; issue 14's bar for a default is 5e-4 MRE; the other shared meshes
  // miss it (tools/bench/README.md), which is why global stays the default.
  CHECK(mre < 4e-4);
  CHECK(worst < 4e-2);
  CHECK(ml.stats.mean_near_front < 0.9 * mg.stats.mean_near_front);
  CHECK(ml.stats.mean_near_front_gamma < 3.8);
  CHECK(mg.stats.mean_near_front_gamma == Approx(4).epsilon(1e-6));
}

TEST_CASE(
    "curvature_maps: an isotropic speed that changes smoothly along x gives the line through the "
    "source its exact integral of 1 / f, from the fast side and from the slow side") {
  // f = exp(-ln 4 w(x)) in every direction, w the smoothstep from 0 at x = 0.4 to 1 at x = 0.6:
  // f = 1 left of the step, 1/4 right of it (gamma 4, so the near front reaches 4 rows). For a
  // target on the source's horizontal line the straight segment is optimal (any detour in y adds
  // length at every x), so u is the integral of 1 / f(x) dx from the source. A long update across
  // the step must not be charged at its fast end (session 8's first upwind charge charged the part
  // of the path beyond x's row at the front point's speed: 14% low from the fast side).
  const Surface s = grid_plane(60, 60);  // 3721 vertices, spacing 1/60
  SpeedField f = bench::zero_tensor_speed(s, std::log(4.0));
  const int nv = int(s.V.rows());
  auto w = [](double x) {
    const double t = std::clamp((x - 0.4) / 0.2, 0.0, 1.0);
    return t * t * (3 - 2 * t);
  };
  for (int v = 0; v < nv; ++v) f.N(v, 0) = f.N(v, 2) = w(s.V(v, 0));  // k_a = w for every a
  f.f_min = 0.25, f.f_max = 1.0;
  for (const double x_source : {0.25, 0.75}) {
    int source = 0;
    for (int v = 0; v < nv; ++v)
      if ((s.V.row(v) - Eigen::RowVector3d(x_source, 0.5, 0)).norm() <
          (s.V.row(source) - Eigen::RowVector3d(x_source, 0.5, 0)).norm())
        source = v;
    SolverOptions plain, row_only;
    plain.detail.upwind_node = false;
    row_only.detail.upwind_hops = false;
    const AGMap m = ag_map(s, f, {source}), p = ag_map(s, f, {source}, plain);
    const AGMap o = ag_map(s, f, {source}, row_only);
    auto exact = [&](double x) {  // midpoint rule, 4000 steps: far below the solver's error
      const double x0 = s.V(source, 0), dx = (x - x0) / 4000;
      double sum = 0;
      for (int i = 0; i < 4000; ++i) sum += std::exp(std::log(4.0) * w(x0 + (i + 0.5) * dx));
      return std::abs(sum * dx);
    };
    double mean = 0, worst = 0, mean_plain = 0, mean_row = 0;
    int count = 0;
    for (int v = 0; v < nv; ++v) {
      const double x = s.V(v, 0);
      if (std::abs(s.V(v, 1) - s.V(source, 1)) > 1e-9) continue;
      if (x_source < 0.5 ? x < 0.4 : x > 0.6) continue;  // the step and beyond
      const double u = exact(x), e = (m.distance[v] - u) / u;
      mean += std::abs(e), worst = std::max(worst, std::abs(e)), ++count;
      mean_plain += std::abs(p.distance[v] - u) / u;
      mean_row += std::abs(o.distance[v] - u) / u;
    }
    mean /= count, mean_plain /= count, mean_row /= count;
    INFO("source x " << x_source << ": " << count << " vertices on the line: mean relative error "
                     << mean << ", worst " << worst << "; eq. (5) alone " << mean_plain
                     << "; x's row alone (no hops) " << mean_row);
    REQUIRE(count > 30);
    // Measured (session 8): from the fast side (source x 0.25) 0.50% mean (worst 1.5%), eq. (5)
    // alone 2.2%, session 7's upwind node 2.1%; from the slow side (0.75) 1.9% (worst 2.4%), eq.
    // (5) alone 37% and the node 34% (a fast x reached from the slow band at its own speed: the
    // sink). Session 9's hops price the whole path from the rows along it, not only x's row and
    // the slower of its two ends beyond: fast side 0.036% (worst 0.17%), slow side unchanged. The
    // bounds are about three and two times the measured values (the fast side's 0.1% fails
    // without the hops), and the charge must at least halve eq. (5)'s error.
    CHECK(mean < (x_source < 0.5 ? 0.001 : 0.04));
    CHECK(mean < 0.5 * mean_plain);
    if (x_source < 0.5) CHECK(mean < 0.25 * mean_row);  // the hops' gain (measured 0.036 / 0.50)
  }
}

namespace {
// A closed slab [0,1]^2 x [-h, h]: the grid_plane(n, n) on top (outward +z), the same grid
// underneath (outward -z) and one band of wall quads round the rim. Top vertex (i, j) is
// j (n + 1) + i, the bottom one (n + 1)^2 more.
Surface slab(int n, double h) {
  const Surface top = grid_plane(n, n);
  const int nv = int(top.V.rows()), nf = int(top.F.rows());
  std::vector<int> rim;  // the boundary loop, counter-clockwise seen from +z
  for (int i = 0; i < n; ++i) rim.push_back(i);
  for (int j = 0; j < n; ++j) rim.push_back(j * (n + 1) + n);
  for (int i = n; i > 0; --i) rim.push_back(n * (n + 1) + i);
  for (int j = n; j > 0; --j) rim.push_back(j * (n + 1));
  Surface s;
  s.V.resize(2 * nv, 3);
  s.V << top.V, top.V;
  s.V.col(2).head(nv).setConstant(h);
  s.V.col(2).tail(nv).setConstant(-h);
  s.F.resize(2 * nf + 2 * int(rim.size()), 3);
  for (int f = 0; f < nf; ++f) {
    s.F.row(f) = top.F.row(f);
    s.F.row(nf + f) << top.F(f, 0) + nv, top.F(f, 2) + nv, top.F(f, 1) + nv;
  }
  for (size_t e = 0; e < rim.size(); ++e) {
    const int a = rim[e], b = rim[(e + 1) % rim.size()], f = 2 * nf + 2 * int(e);
    s.F.row(f) << a, a + nv, b + nv;
    s.F.row(f + 1) << a, b + nv, b;
  }
  return s;
}
}  // namespace

TEST_CASE(
    "curvature_maps: across a thin sheet the f1 map goes round the rim, not through the sheet") {
  // The far side of a thin sheet is within a row of its near side in space, but its normals
  // point the other way: x's tangent plane is no chart of it (march.h improve_from), and an
  // update from it measured there is a path through the solid. Every path from the top to the
  // bottom side crosses the wall, so with f <= 1 the bottom vertex q is no earlier than
  // L(q) = min over rim points r of |s - r| + |r - q| (in the plane) + the wall's 2h.
  const int n = 24;
  const double h = 0.005;  // the sheet 0.01 thick, a quarter of the spacing 1/24
  const Surface s = slab(n, h);
  SpeedField f = bench::zero_tensor_speed(s, -std::log(0.9));
  for (int v = 0; v < s.V.rows(); ++v) f.N(v, 0) = 1;  // f = 0.9 along e1, 1 along e2
  f.f_min = 0.9, f.f_max = 1.0;                        // gamma 1.11: the curvature path
  const int nv = (n + 1) * (n + 1), source = (n / 2) * (n + 1) + n / 2;  // the top's centre
  auto lower = [&](int q) {
    const Eigen::Vector2d a = s.V.row(source).head<2>().transpose(), b = s.V.row(q).head<2>();
    double best = 1e300;
    for (int side = 0; side < 4; ++side)
      for (int i = 0; i <= 2000; ++i) {
        const double t = i / 2000.0;
        const Eigen::Vector2d r = side == 0   ? Eigen::Vector2d(t, 0)
                                  : side == 1 ? Eigen::Vector2d(1, t)
                                  : side == 2 ? Eigen::Vector2d(t, 1)
                                              : Eigen::Vector2d(0, t);
        best = std::min(best, (a - r).norm() + (r - b).norm());
      }
    return best - 1e-3 + 2 * h;  // less the sampling's 1/2000 (at most |a - r| + |r - b|'s slack)
  };
  SolverOptions through;
  through.detail.skip_folded_segments = false;
  const AGMap m = ag_map(s, f, {source}), t = ag_map(s, f, {source}, through);
  double worst = 1e300, worst_through = 1e300;
  for (int q = nv; q < 2 * nv; ++q) {
    const double l = lower(q);
    REQUIRE(std::isfinite(m.distance[q]));
    worst = std::min(worst, m.distance[q] / l);
    worst_through = std::min(worst_through, t.distance[q] / l);
  }
  INFO("least u / L on the bottom side: " << worst << ", with updates through the sheet "
                                          << worst_through);
  // Measured 1.0012: no bottom vertex earlier than any path round the rim (the map is slower
  // than L, f being 0.9 to 1; the bound leaves 1% for the march's own error).
  CHECK(worst > 0.99);
  // Measured 0.41 with eq. (5) on every segment: bottom vertices near the rim took the top's
  // time through the sheet, so this mesh does exercise the rule.
  CHECK(worst_through < 0.8);
}

TEST_CASE("curvature_maps: f1 and f2 maps do not depend on which faces are wound the other way") {
  // Measured before reversed_faces (geometry/curvature.cpp): with 30% of spot's faces reversed
  // the fit's face-normal sums cancelled in part, 155 vertices fitted other samples, and the
  // f1 map moved 0.155% MRE (2.1% at worst), f2 0.035% (1.2%). Reversed as (c, b, a), the fit
  // was identical but vertex_normals' face normals, from the first corner, differed in the last
  // bit and moved the f1 map 0.048% (2.1%): both sum winding_free_normal now. The fit, the
  // vertex normals and so both maps are bit-identical, however the faces are reversed.
  const Surface s = test::read_obj_positions(test::shared_data("meshes/spot/spot.obj"));
  const Curvature k = curvature(s);
  const int source = s.F.minCoeff();
  for (const int style : {0, 1})
    for (const bool f2 : {false, true}) {
      INFO((style ? "(c, b, a) " : "(a, c, b) ") << (f2 ? "f2" : "f1"));
      Surface flipped = s;
      unsigned state = 12345;
      for (int f = 0; f < s.F.rows(); ++f) {
        state = state * 1664525u + 1013904223u;
        if ((state >> 16) % 10 < 3) std::swap(flipped.F(f, style ? 0 : 1), flipped.F(f, 2));
      }
      const Curvature kf = curvature(flipped);
      const SpeedField speed = f2 ? curvature_variation_speed(s, k) : curvature_speed(s, k),
                       speed_flipped = f2 ? curvature_variation_speed(flipped, kf)
                                          : curvature_speed(flipped, kf);
      const AGMap m = ag_map(s, speed, {source}), mf = ag_map(flipped, speed_flipped, {source});
      int differ = 0;
      for (size_t v = 0; v < m.distance.size(); ++v) differ += m.distance[v] != mf.distance[v];
      CHECK(differ == 0);
    }
}

namespace {
// f1 on a cylinder of radius R unrolled: k_a = cos^2(phi) / R for a direction at phi from the
// circumference, f = exp(-B_absolute cos^2(phi) / R), the same at every point, so the map is a
// norm of the unrolled displacement (s, z): the gauge of the convex hull of the Wulff shape
// {f(a) a} (f1's slow circumference is reached faster by zigzags, 2.75 for 1 / f = 4), the
// least over the displacement's three nearest wraps round the cylinder.
struct CylinderF1 {
  static constexpr int kAngles = 720;  // the support function's resolution: error below 1e-4
  std::vector<double> cx, cy, support;
  explicit CylinderF1(double b_over_r) {
    for (int i = 0; i < kAngles; ++i) {
      const double t = 2 * 3.14159265358979323846 * i / kAngles;
      cx.push_back(std::cos(t)), cy.push_back(std::sin(t));
    }
    for (int i = 0; i < kAngles; ++i) {
      double h = 0;
      for (int j = 0; j < kAngles; ++j)
        h = std::max(h, std::exp(-b_over_r * cx[j] * cx[j]) * (cx[j] * cx[i] + cy[j] * cy[i]));
      support.push_back(h);
    }
  }
  double gauge(double s, double z) const {
    double best = 0;
    for (int i = 0; i < kAngles; ++i) best = std::max(best, (cx[i] * s + cy[i] * z) / support[i]);
    return best;
  }
};
}  // namespace

TEST_CASE(
    "curvature_maps: f1 on a cylinder is the closed form's norm of the unrolled displacement, and "
    "the "
    "upwind charge turns its direction with the normal") {
  const double R = 1, L = 4;
  const int segments = 80, rows = 50;  // spacing 0.079 round, 0.08 along
  const Surface s = cylinder(segments, rows, R, L);
  const SpeedField f1 = curvature_speed(s, curvature(s));  // the default: gamma 4
  REQUIRE(f1.anisotropy() == Approx(4).epsilon(1e-3));
  const CylinderF1 exact(f1.B_absolute / R);
  REQUIRE(exact.gauge(1, 0) == Approx(2.745).epsilon(1e-3));  // zigzags: below 1 / f = 4
  const int source = (rows / 2) * segments;                   // mid-height, angle 0
  SolverOptions projected;
  projected.detail.transport_directions = false;
  const AGMap m = ag_map(s, f1, {source}), p = ag_map(s, f1, {source}, projected);
  double mean = 0, signed_mean = 0, worst = 0, mean_projected = 0;
  int count = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    const double dz = s.V(v, 2) - s.V(source, 2);
    const double th = std::atan2(s.V(v, 1), s.V(v, 0));  // the source is at angle 0
    if (std::abs(dz) > L / 4 || std::hypot(R * th, dz) < 0.25) continue;  // rims: fit; source
    double u = 1e300;
    for (int wrap = -1; wrap <= 1; ++wrap)
      u = std::min(u, exact.gauge(R * (th + 2 * 3.14159265358979323846 * wrap), dz));
    REQUIRE(std::isfinite(m.distance[v]));
    const double e = (m.distance[v] - u) / u;
    mean += std::abs(e), signed_mean += e, worst = std::max(worst, std::abs(e));
    mean_projected += std::abs(p.distance[v] - u) / u;
    ++count;
  }
  mean /= count, signed_mean /= count, mean_projected /= count;
  INFO(count << " vertices: mean relative error " << mean << " (signed " << signed_mean
             << "), worst " << worst << "; with the directions projected " << mean_projected);
  REQUIRE(count > 1000);
  // Measured at 20 degrees (main 12dae91 + transport_directions): mean 0.88% (signed -0.88%:
  // below the closed form everywhere), worst 1.15%; with the directions projected to each node's
  // plane 2.01% (on 120 x 76 at the bench's spacing 1.84% against 0.83%, the latter plain eq. (5)'s
  // own error: the rest is the tangent-plane chart's, tools/bench/README.md "Directions carried to
  // the nodes"). Bounds about 1.3x the measured error, and the rotation must keep at least most of
  // its gain.
  // At the default 10-degree near front (session 11): 0.37% (worst 0.45%) against 0.90%
  // projected.
  CHECK(mean < 0.005);
  CHECK(worst < 0.006);
  CHECK(mean_projected > 0.007);
  CHECK(mean < 0.6 * mean_projected);
}
