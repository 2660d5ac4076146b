// The triangulation-invariant solver against closed-form maps.
#include <tbb/global_control.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <queue>

#include "agmap/error.h"
#include "agmap/geometry/curvature.h"
#include "agmap/geometry/sampled_surfaces.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/point_neighbourhood.h"
#include "agmap/mesh/shapes.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "agmap/speed/curvature_speed.h"

using namespace agmap;

namespace {

double dist(const Surface& s, int a, int b) { return (s.V.row(a) - s.V.row(b)).norm(); }

// Two copies of a surface side by side, not connected.
Surface two_components(const Surface& s, double offset) {
  Surface out;
  const int nv = int(s.V.rows()), nf = int(s.F.rows());
  out.V.resize(2 * nv, 3);
  out.F.resize(2 * nf, 3);
  out.V.topRows(nv) = s.V;
  out.V.bottomRows(nv) = s.V;
  out.V.bottomRows(nv).col(0).array() += offset;
  out.F.topRows(nf) = s.F;
  out.F.bottomRows(nf) = s.F.array() + nv;
  return out;
}

// The unit square, x <= 1/2 at spacing 1/fine (a grid, inner points jittered by a fifth of a
// spacing so that the Delaunay triangulation is unique) and x > 1/2 at spacing 1/coarse (a plain
// grid): a density jump across x = 1/2, as where a glTF asset joins big flat quads to dense detail.
Surface split_density_plane(int fine, int coarse) {
  std::vector<double> xy;
  for (int i = 0; 2 * i <= fine; ++i)
    for (int j = 0; j <= fine; ++j) {
      double x = double(i) / fine, y = double(j) / fine;
      if (i > 0 && 2 * i < fine && j > 0 && j < fine) {
        x += 0.2 / fine * std::sin(12.9898 * i + 78.233 * j);
        y += 0.2 / fine * std::cos(39.3468 * i + 11.135 * j);
      }
      xy.push_back(x);
      xy.push_back(y);
    }
  for (int i = coarse / 2 + 1; i <= coarse; ++i)
    for (int j = 0; j <= coarse; ++j) {
      xy.push_back(double(i) / coarse);
      xy.push_back(double(j) / coarse);
    }
  RowMatrixX2d points(xy.size() / 2, 2);
  for (size_t k = 0; k < xy.size() / 2; ++k) points(k, 0) = xy[2 * k], points(k, 1) = xy[2 * k + 1];
  return delaunay_plane(points);
}

// A map of split_density_plane from src against the straight line: the coarse half's mean and
// largest relative excess, the lowest relative error anywhere, and the unreached vertices.
struct JumpError {
  double mean = 0, worst = 0, lowest = 0;
  int coarse = 0, unreached = 0;
};
JumpError split_plane_error(const Surface& s, const AGMap& m, int src) {
  JumpError e;
  for (int v = 0; v < s.V.rows(); ++v) {
    if (v == src) continue;
    if (!std::isfinite(m.distance[v])) {
      ++e.unreached;
      continue;
    }
    const double r = m.distance[v] / dist(s, v, src) - 1;
    e.lowest = std::min(e.lowest, r);
    if (s.V(v, 0) > 0.5 + 1e-9) {
      e.mean += std::abs(r);
      e.worst = std::max(e.worst, r);
      ++e.coarse;
    }
  }
  if (e.coarse > 0) e.mean /= e.coarse;
  return e;
}

int nearest_vertex(const Surface& s, double x, double y) {
  int best = 0;
  for (int v = 1; v < s.V.rows(); ++v)
    if (std::hypot(s.V(v, 0) - x, s.V(v, 1) - y) < std::hypot(s.V(best, 0) - x, s.V(best, 1) - y))
      best = v;
  return best;
}

}  // namespace

// Tolerances on the 61 x 61 grid (spacing 1/60): the OUM is first order, and its largest error
// comes from linear interpolation of the cone u = |x - s| along front segments of length L at
// distance r from the source, about L^2 / (8 r): a fraction of one spacing summed over the march.
// We allow half a spacing in the maximum and 0.5% in the mean relative error; the known
// first-order behaviour (TS about 0.3% here) would fail a bound ten times tighter.
TEST_CASE("ag_map ti: euclidean on a flat grid is the straight-line distance") {
  Surface s = grid_plane(60, 60);
  SpeedField f = euclidean_speed(s);
  const int src = 30 * 61 + 30;
  AGMap m = ag_map(s, f, {src});
  double max_err = 0, mean_rel = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    const double exact = dist(s, v, src);
    max_err = std::max(max_err, std::abs(m.distance[v] - exact));
    if (v != src) mean_rel += std::abs(m.distance[v] - exact) / exact;
  }
  mean_rel /= double(s.V.rows() - 1);
  CHECK(m.distance[src] == 0);
  CHECK(max_err < 0.5 / 60);
  CHECK(mean_rel < 0.005);
  // The candidate sets close the front on a plane: no vertex needed the fallback.
  CHECK(m.stats.fallback_accepts == 0);
  CHECK(m.stats.mean_neighbours > 20);
  CHECK(m.stats.gamma == 1);
  CHECK(m.stats.updates > 0);
}

TEST_CASE("ag_map ti: the paper's global h gives the straight-line distance too") {
  Surface s = grid_plane(40, 40);
  SpeedField f = euclidean_speed(s);
  SolverOptions opt;
  opt.neighbourhood.per_vertex = false;
  AGMap m = ag_map(s, f, {0}, opt);
  for (int v = 0; v < s.V.rows(); ++v) REQUIRE(std::abs(m.distance[v] - dist(s, v, 0)) < 0.5 / 40);
  CHECK(m.stats.h_min == m.stats.h_max);
}

TEST_CASE("ag_map ti: l1 on a grid is |dx| + |dy|") {
  // The grid's vertices lie on the axes of the l1 frame (e1 = x, e2 = y), where the l1 map is
  // exactly representable by axis-aligned segments; a few percent of a spacing remain from
  // diagonal segments. Mean relative error under 1% is the accuracy target.
  Surface s = grid_plane(50, 50);
  SpeedField f = l1_speed(s, 0);
  const int src = 20 * 51 + 30;
  AGMap m = ag_map(s, f, {src});
  CHECK(m.stats.gamma == Approx(std::sqrt(2.0)));
  double max_err = 0, mean_rel = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    const double exact = std::abs(s.V(v, 0) - s.V(src, 0)) + std::abs(s.V(v, 1) - s.V(src, 1));
    max_err = std::max(max_err, std::abs(m.distance[v] - exact));
    if (v != src) mean_rel += std::abs(m.distance[v] - exact) / exact;
  }
  mean_rel /= double(s.V.rows() - 1);
  CHECK(max_err < 0.5 / 50);
  CHECK(mean_rel < 0.01);
}

TEST_CASE("ag_map ti: a point on a sphere against the great-circle distance") {
  // Icosphere of 2562 vertices (edge about 0.06 on the unit sphere). The largest error is at the
  // antipode, where all fronts meet after a path of length pi: 1% of that (0.031) in the maximum
  // and 0.5% mean relative. The paper's orthogonal projection shortens chords spanning d by
  // about d^2 / (6 R^2) per update and measurably fails these bounds (several times the error);
  // the default arc-length projection is exact for great circles.
  Surface s = icosphere(4);
  SpeedField f = euclidean_speed(s);
  const int src = 0;
  AGMap m = ag_map(s, f, {src});
  const Eigen::Vector3d p = s.V.row(src).normalized();
  double max_err = 0, mean_rel = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    const double exact = std::acos(std::clamp(p.dot(s.V.row(v).normalized()), -1.0, 1.0));
    REQUIRE(std::isfinite(m.distance[v]));
    max_err = std::max(max_err, std::abs(m.distance[v] - exact));
    if (v != src) mean_rel += std::abs(m.distance[v] - exact) / exact;
  }
  mean_rel /= double(s.V.rows() - 1);
  CHECK(max_err < 0.031);
  CHECK(mean_rel < 0.005);
  SolverOptions paper;
  paper.detail.projection = TangentProjection::orthogonal;
  AGMap mo = ag_map(s, f, {src}, paper);
  double mean_rel_o = 0;
  for (int v = 1; v < s.V.rows(); ++v) {
    const double exact = std::acos(std::clamp(p.dot(s.V.row(v).normalized()), -1.0, 1.0));
    mean_rel_o += std::abs(mo.distance[v] - exact) / exact;
  }
  CHECK(mean_rel_o / double(s.V.rows() - 1) > 2 * mean_rel);
}

TEST_CASE("ag_map ti: two sources give the min of the two maps and split labels on the bisector") {
  Surface s = grid_plane(40, 40);
  SpeedField f = euclidean_speed(s);
  const int a = 20 * 41 + 8, b = 20 * 41 + 32;  // on y = 0.5, at x = 0.2 and 0.8
  AGMapSolver solver(s, f);
  AGMap both = solver.solve({a, b});
  AGMap ma = solver.solve({a});
  AGMap mb = solver.solve({b});
  for (int v = 0; v < s.V.rows(); ++v) {
    // Each map is first order; the min of two such maps matches the joint march up to their error.
    REQUIRE(both.distance[v] == Approx(std::min(ma.distance[v], mb.distance[v])).margin(0.5 / 40));
    const double x = s.V(v, 0);
    // The bisector is x = 0.5; one spacing either side of it may go either way.
    if (x < 0.5 - 1.0 / 40) REQUIRE(both.source_label[v] == 0);
    if (x > 0.5 + 1.0 / 40) REQUIRE(both.source_label[v] == 1);
  }
  CHECK(both.source_label[a] == 0);
  CHECK(both.source_label[b] == 1);
}

TEST_CASE("ag_map ti: an unreachable component stays at infinity with label -1") {
  Surface s = two_components(grid_plane(10, 10), 3.0);
  SpeedField f = euclidean_speed(s);
  AGMap m = ag_map(s, f, {5});
  const int nv = int(s.V.rows()) / 2;
  for (int v = 0; v < nv; ++v) REQUIRE(std::isfinite(m.distance[v]));
  for (int v = nv; v < 2 * nv; ++v) {
    REQUIRE(m.distance[v] == std::numeric_limits<double>::infinity());
    REQUIRE(m.source_label[v] == -1);
    REQUIRE(m.direction.row(v).norm() == 0);
  }
  // A source in each component reaches both.
  AGMap both = ag_map(s, f, {5, nv + 5});
  for (int v = 0; v < 2 * nv; ++v) REQUIRE(std::isfinite(both.distance[v]));
}

TEST_CASE("ag_map ti: a patch hanging on edges longer than the rows reach is reached") {
  // Two grids joined into one flat rectangle by a strip of edges 2 long (mesh/shapes.h
  // bridged_grids): on main 66cd5cc no row crossed the strip and the far grid stayed unreached
  // (the CesiumMilkTruck body's 46 vertices). Now one strip edge is in the rows. The rectangle is
  // convex, so the exact map is the straight-line distance; a TI map through the one joining edge
  // is no shorter, and no longer than the edge-graph path (point updates along rows give that).
  const Surface s = bridged_grids(10, 2.0);
  const SpeedField f = euclidean_speed(s);
  const int source = 45;  // (5/9, 4/9) on the first grid
  for (bool global_h : {false, true}) {
    INFO((global_h ? "global h" : "per-vertex h"));
    SolverOptions o;
    o.neighbourhood.per_vertex = !global_h;
    const AGMap m = ag_map(s, f, {source}, o);
    // Dijkstra over the mesh edges from the source
    const Adjacency adj = vertex_adjacency(s);
    std::vector<double> graph(size_t(s.V.rows()), std::numeric_limits<double>::infinity());
    std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>>
        heap;
    graph[size_t(source)] = 0, heap.push({0.0, source});
    while (!heap.empty()) {
      const auto [d, v] = heap.top();
      heap.pop();
      if (d > graph[size_t(v)]) continue;
      for (const int* w = adj.begin(v); w != adj.end(v); ++w) {
        const double dw = d + (s.V.row(*w) - s.V.row(v)).norm();
        if (dw < graph[size_t(*w)]) graph[size_t(*w)] = dw, heap.push({dw, *w});
      }
    }
    for (int v = 0; v < int(s.V.rows()); ++v) {
      INFO("vertex " << v);
      REQUIRE(std::isfinite(m.distance[v]));
      const double exact = (s.V.row(v) - s.V.row(source)).norm();
      REQUIRE(m.distance[v] >= exact - 1e-9);
      REQUIRE(m.distance[v] <= graph[size_t(v)] + 1e-9);
    }
  }
}

TEST_CASE("ag_map ti: characteristic directions point toward the source on a plane") {
  Surface s = grid_plane(40, 40);
  SpeedField f = euclidean_speed(s);
  const int src = 20 * 41 + 20;
  AGMap m = ag_map(s, f, {src});
  CHECK(m.direction.row(src).norm() == 0);
  for (int v = 0; v < s.V.rows(); ++v) {
    const double r = dist(s, v, src);
    if (r < 3.0 / 40) continue;  // next to the source the front is a handful of segments
    const Eigen::Vector3d toward = (s.V.row(src) - s.V.row(v)).normalized();
    const Eigen::Vector3d d = m.direction.row(v);
    REQUIRE(d.norm() == Approx(1.0));
    // The direction comes from a front segment whose ends are within a spacing or two: the angle
    // to the true direction is at most about atan(spacing / r) ~ 0.34 rad at r = 3 spacings.
    REQUIRE(d.dot(toward) > std::cos(0.35));
  }
}

TEST_CASE("ag_map ti: a general speed through the bounded 1-D minimiser") {
  // The curvature metric with a constant isotropic tensor N = k I has |k_a| = k in every
  // direction, so f = exp(-B k) is constant and u is the euclidean map divided by it; this runs
  // the coarse scan and golden section of eq. (5) rather than the euclidean closed form.
  Surface s = grid_plane(30, 30);
  SpeedField e = euclidean_speed(s);
  SpeedField f = e;
  f.metric = Metric::curvature;
  f.N.resize(s.V.rows(), 3);
  f.N.col(0).setConstant(2.0);
  f.N.col(1).setZero();
  f.N.col(2).setConstant(2.0);
  f.B_absolute = 0.5;
  f.f_min = f.f_max = std::exp(-1.0);
  AGMap me = ag_map(s, e, {0});
  AGMap mf = ag_map(s, f, {0});
  for (int v = 0; v < s.V.rows(); ++v)
    REQUIRE(mf.distance[v] == Approx(me.distance[v] * std::exp(1.0)).epsilon(1e-6));
}

TEST_CASE("ag_map ti: bad input throws agmap::Error") {
  Surface s = grid_plane(4, 4);
  SpeedField f = euclidean_speed(s);
  REQUIRE_THROWS_AS(ag_map(s, f, {}), Error);
  REQUIRE_THROWS_AS(ag_map(s, f, {-1}), Error);
  REQUIRE_THROWS_AS(ag_map(s, f, {int(s.V.rows())}), Error);
  SpeedField short_field = f;
  short_field.normal.conservativeResize(3, 3);
  REQUIRE_THROWS_AS(ag_map(s, short_field, {0}), Error);
  SpeedField bad_bounds = f;
  bad_bounds.f_min = 0;
  REQUIRE_THROWS_AS(ag_map(s, bad_bounds, {0}), Error);
  // Duplicate sources are allowed; the label is the first occurrence.
  AGMap m = ag_map(s, f, {3, 3});
  CHECK(m.source_label[3] == 0);
}

TEST_CASE(
    "ag_map ti: the centre of a coarse fan cap is reached (a vertex in no row joins its "
    "neighbours' rows)") {
  // A finely divided tube (48 around, 40 rows) closed at z = 1 by a fan from one centre vertex,
  // like the CesiumMilkTruck's wheel hubs: the centre's edges (the radius, 1) are longer than the
  // rim vertices' eq. (4) radii (about 4 rim spacings, 0.5), so no accepted vertex's row held the
  // centre and it stayed at infinity (mesh/neighbourhood.cpp join_coarse_fans).
  Surface tube = cylinder(48, 40, 1.0, 1.0);
  const int rim0 = 40 * 48, centre = int(tube.V.rows());
  Surface s;
  s.V.resize(centre + 1, 3);
  s.V.topRows(centre) = tube.V;
  s.V.row(centre) << 0, 0, 1;
  s.F.resize(tube.F.rows() + 48, 3);
  s.F.topRows(tube.F.rows()) = tube.F;
  for (int k = 0; k < 48; ++k) s.F.row(tube.F.rows() + k) << rim0 + k, rim0 + (k + 1) % 48, centre;
  const AGMap m = ag_map(s, euclidean_speed(s), {0});  // vertex 0 = (1, 0, 0) on the open end
  REQUIRE(std::isfinite(m.distance[centre]));
  // Geodesic: straight up the tube (1), then across the flat cap to its centre (1).
  CHECK(m.distance[centre] == Approx(2.0).epsilon(0.02));
  for (int v = 0; v < centre; ++v) REQUIRE(std::isfinite(m.distance[v]));
}

TEST_CASE("ag_map ti: a source at the centre of a coarse fan reaches the fan and fronts cross it") {
  // A flat disc of 400 long triangles round one centre vertex (radius 1, rim spacing 0.0157):
  // the centre's eq. (4) ball holds no vertex (h = 0.886 < 1). On main 892a091 a source there
  // reached 0 of the 400 rim vertices, with no error, and from a rim vertex the euclidean map went
  // round the rim (the opposite vertex at 3.16, about pi) instead of across the disc (2).
  // Exact on the flat disc: u = 1 on the rim from the centre; from rim vertex 0 the straight chord
  // 2 sin(theta / 2) (the disc is convex), 1 at the centre.
  const int rim = 400;
  const Surface s = coarse_fan(rim);
  const SpeedField f = euclidean_speed(s);
  for (bool global_h : {false, true}) {
    INFO((global_h ? "global h" : "per-vertex h"));
    SolverOptions o;
    o.neighbourhood.per_vertex = !global_h;
    const AGMap centre = ag_map(s, f, {0}, o);
    for (int v = 1; v <= rim; ++v) {
      REQUIRE(std::isfinite(centre.distance[v]));
      REQUIRE(centre.distance[v] == Approx(1.0).epsilon(1e-9));  // the point update |v - c|
    }
    CHECK(centre.stats.fallback_accepts == 0);
    const AGMap edge = ag_map(s, f, {1}, o);
    REQUIRE(std::isfinite(edge.distance[0]));
    CHECK(edge.distance[0] == Approx(1.0).epsilon(1e-9));
    // Bounds: nothing shorter than the straight chord, nothing longer than the best path through
    // vertices (the rim polygon, or via the centre: 2), which point updates along rows always give.
    // A TI map routes through vertices and segments only, and the disc has none inside, so its
    // excess over the chord is at most max over theta of min(theta, 2) - 2 sin(theta / 2) = 0.317
    // (theta = 2); measured 0.307 (per-vertex h), 0.279 (global h). main 892a091: 1.16 at the
    // opposite vertex (round the rim).
    double worst = 0;
    for (int k = 0; k < rim; ++k) {
      const double exact = 2 * std::sin(M_PI * k / rim);
      const double polygon = std::min(k, rim - k) * 2 * std::sin(M_PI / rim);
      const double u = edge.distance[k + 1];
      REQUIRE(std::isfinite(u));
      REQUIRE(u >= exact - 1e-9);
      REQUIRE(u <= std::min(polygon, 2.0) + 1e-9);
      worst = std::max(worst, u - exact);
    }
    INFO("largest excess over the chord " << worst);
    CHECK(edge.distance[rim / 2 + 1] == Approx(2.0).epsilon(1e-6));
    CHECK(worst < 0.317);
  }
}

TEST_CASE(
    "ag_map ti: candidate sets from the band beyond the segment give the map of the whole rows") {
  // SolverOptions::candidate_reach: on meshes, for isotropic speeds, C_jk skips vertices more than
  // 2 spacings beyond the segment. They would need empty triangles several spacings tall; the map
  // must not notice, and no vertex may be left to the fallback. On these two it is bit-identical;
  // on the coarse Fox it is not (tools/bench/README.md).
  for (const Surface& s : {icosphere(4), grid_plane(50, 50)}) {
    const SpeedField f = euclidean_speed(s);
    SolverOptions whole;
    whole.detail.candidate_reach = 0;
    const AGMap band = ag_map(s, f, {0}), rows = ag_map(s, f, {0}, whole);
    double worst = 0, mean = 0;
    for (int v = 1; v < s.V.rows(); ++v) {
      REQUIRE(std::isfinite(band.distance[v]));
      const double r = std::abs(band.distance[v] - rows.distance[v]) / rows.distance[v];
      worst = std::max(worst, r);
      mean += r;
    }
    mean /= double(s.V.rows() - 1);
    INFO("mean change " << mean << ", largest " << worst << "; candidates per set "
                        << band.stats.mean_candidates << " against " << rows.stats.mean_candidates);
    CHECK(band.stats.fallback_accepts == 0);
    CHECK(band.stats.mean_candidates < rows.stats.mean_candidates);
    CHECK(mean < 1e-4);
    CHECK(worst < 5e-3);
  }
}

TEST_CASE("ag_map ti: a coarse half beside a dense half of a plane is reached across the jump") {
  // SolverTuning::coarse_pairs. Spacing 1/100 for x <= 1/2, 1/10 beyond (5151 + 55 vertices):
  // a coarse vertex's row holds the dense vertices near the jump, theirs do not hold it
  // (h about 0.04 against 0.4). Exact: the straight line (the square is flat and convex). Without
  // the coarse pairs (main f9442ca) none of the 55 coarse vertices was reached: no update from the
  // dense side arrived (the regions follow the accepted vertex's row) and no candidate set took
  // them in (the band beyond a dense segment is 2 dense spacings). The same points as a cloud
  // (plain eq. (4) balls, point_neighbourhoods; the plane's normals, so every pair passes the
  // clouds' normal test, ti.cpp build_coarse_pairs) were unreached too.
  // Measured with the pairs, sources (0.25, 0.5) / (0.45, 0.5), coarse half: mesh MRE 0.39% /
  // 1.81%, largest +2.2% / +6.4% (TS 1.06% and the paper's global h 0.23% from the second
  // source); cloud 0.25% / 1.03%, +2.2% / +5.4%. None more than 1% below the line anywhere, no
  // fallback. Bounds: MRE 3%, largest 10%, 1% below.
  const Surface s = split_density_plane(100, 10);
  REQUIRE(s.V.rows() == 5206);
  Surface cloud;
  cloud.V = s.V;
  const SpeedField f = euclidean_speed(s);
  for (bool as_cloud : {false, true})
    for (double sx : {0.25, 0.45}) {
      const int src = nearest_vertex(s, sx, 0.5);
      INFO((as_cloud ? "cloud" : "mesh") << ", source " << src << " at x " << s.V(src, 0));
      const AGMap m =
          as_cloud ? ag_map(cloud, f, point_neighbourhoods(cloud.V), {src}) : ag_map(s, f, {src});
      const JumpError e = split_plane_error(s, m, src);
      INFO("coarse half MRE " << e.mean << ", largest " << e.worst << ", lowest " << e.lowest);
      REQUIRE(e.unreached == 0);
      REQUIRE(e.coarse == 55);
      CHECK(e.mean < 0.03);
      CHECK(e.worst < 0.10);
      CHECK(e.lowest > -0.01);
      CHECK(m.stats.fallback_accepts == 0);
    }
}

TEST_CASE("ag_map ti: a region's updates on two threads give the serial map bit for bit") {
  // SolverTuning::parallel_updates runs the eq. (5) updates of a region of 64 members or more
  // on every thread (ti.cpp evaluate_region) and applies what they lowered in region order
  // afterwards. Against one thread and against the switch off: maps and counts equal bit for
  // bit, f1 and f2, on a cylinder, a torus and the irregular bumpy plane. The parallel path
  // must have run on each surface: acceptances with such regions, measured (f1 / f2) cylinder
  // 2034 / 3 of 2112, torus 0 / 32 of 4096, bumpy plane 590 / 581 of 6000 (the walk stops where
  // the normal turns, so the torus' regions stay small).
  // The same against SolverTuning::skip_repeated_charges off (serial): that switch settles an
  // upwind charge repeating one of x's last 8 with its front point at a segment end, unpriced, as
  // it cannot lower u[x] (march.h upwind_time); it must have settled some, measured (f1 / f2)
  // cylinder 2313 / 10648, torus 10959 / 7991, bumpy plane 20180 / 16278. A key of the front
  // vertex alone (a mutation) fails the comparison.
  // And with SolverTuning::stall_seconds 0, so that every parallel region counts as stalled and
  // the next 256 acceptances take the serial path (serial_after_stall): the same maps and counts,
  // and at most one parallel region per 257 acceptances. A fallback that skipped the serial
  // evaluation, or one that ignored serial_until (mutations), fails.
  const Surface cyl = cylinder(64, 32), ring = torus(128, 32, 1.0, 0.4),
                bumpy = bumpy_plane(6000, 5);
  for (const Surface* s : {&cyl, &ring, &bumpy}) {
    const Curvature k = curvature(*s);
    const SpeedField f1 = curvature_speed(*s, k), f2 = curvature_variation_speed(*s, k);
    long long parallel = 0;
    for (const SpeedField* f : {&f1, &f2}) {
      SolverOptions on, off, priced, stalling;
      // At session 10's 20-degree near front: at the default 10 degrees these surfaces' regions
      // stay below the parallel size.
      for (SolverOptions* o : {&on, &off, &priced, &stalling})
        o->detail.near_front_normal_angle = 0.35;
      on.detail.parallel_updates = true;
      stalling.detail.parallel_updates = true;
      stalling.detail.stall_seconds = 0;
      off.detail.parallel_updates = false;
      priced.detail.parallel_updates = false;
      priced.detail.skip_repeated_charges = false;
      AGMap one, two, serial, every, halting;
      {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = ag_map(*s, *f, {0}, on);
      }
      {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = ag_map(*s, *f, {0}, on);
        serial = ag_map(*s, *f, {0}, off);
        every = ag_map(*s, *f, {0}, priced);
        halting = ag_map(*s, *f, {0}, stalling);
      }
      parallel += two.stats.parallel_regions;
      CHECK(one.stats.parallel_regions == 0);
      CHECK(serial.stats.parallel_regions == 0);
      CHECK(every.stats.repeated_charges == 0);
      CHECK(serial.stats.repeated_charges > 0);
      CHECK(two.stats.repeated_charges == serial.stats.repeated_charges);
      CHECK(two.stats.stalled_regions <= two.stats.parallel_regions);
      CHECK(halting.stats.stalled_regions == halting.stats.parallel_regions);
      CHECK(halting.stats.parallel_regions <= s->V.rows() / 257 + 1);
      if (two.stats.parallel_regions > 0) CHECK(halting.stats.parallel_regions > 0);
      for (const AGMap* m : {&one, &serial, &every, &halting}) {
        REQUIRE(two.distance == m->distance);
        REQUIRE(two.source_label == m->source_label);
        CHECK(two.direction == m->direction);
        CHECK(two.stats.updates == m->stats.updates);
        CHECK(two.stats.pruned_updates == m->stats.pruned_updates);
        CHECK(two.stats.rejected_updates == m->stats.rejected_updates);
        CHECK(two.stats.mean_near_front == m->stats.mean_near_front);
      }
    }
    INFO("vertices " << s->V.rows());
    REQUIRE(parallel > 0);
  }
}
