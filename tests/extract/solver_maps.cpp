// The extractors on maps from the real solver (TI, euclidean speed) rather than analytic ones:
// the same known answers, with tolerances for the solver's own error.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "agmap/extract/isocontour.h"
#include "agmap/extract/medial_axis.h"
#include "agmap/extract/path.h"
#include "agmap/extract/sources.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "analytic.h"
#include "support/obj_positions.h"
#include "support/paths.h"

using namespace agmap;
using namespace agmap::test;

TEST_CASE("ag_paths: on the TI solver's euclidean map of a plane, straight to the source") {
  const Surface s = grid_plane(30, 30);
  const double h = 1.0 / 30;
  const int source = 15 * 31 + 15;
  REQUIRE(s.V.row(source).isApprox(Eigen::RowVector3d(0.5, 0.5, 0)));
  const AGMap map = ag_map(s, euclidean_speed(s), {source});
  const std::vector<int> queries = spread_query_vertices(s, map.distance, 10);
  REQUIRE(queries.size() == 10);
  double worst = 0;
  for (const Curve& c : ag_paths(s, {&map.distance, &map.direction}, queries)) {
    CHECK(c.source == source);
    REQUIRE(c.points.size() >= 2);
    CHECK(c.points.back() == Eigen::Vector3d(s.V.row(source)));
    for (size_t i = 1; i < c.values.size(); ++i) CHECK(c.values[i] < c.values[i - 1]);
    for (const Eigen::Vector3d& p : c.points)
      worst = std::max(worst, segment_distance(p, c.points.front(), c.points.back()));
  }
  INFO("largest deviation from the straight line: " << worst / h << " edges");
  CHECK(worst < 0.5 * h);
}

TEST_CASE("isocontours: on the TI solver's map of a sphere, circles around the pole") {
  const Surface s = icosphere(3);
  const AGMap map = ag_map(s, euclidean_speed(s), {0});
  const Eigen::Vector3d pole = s.V.row(0).normalized();
  // The contours can be no better than the map at the vertices: measure the solver's error first.
  double vertex_error = 0;
  for (int v = 0; v < s.V.rows(); ++v)
    vertex_error =
        std::max(vertex_error,
                 std::abs(map.distance[v] -
                          std::acos(std::clamp(s.V.row(v).normalized().dot(pole), -1.0, 1.0))));
  INFO("solver's largest vertex error: " << vertex_error);
  IsocontourOptions options;
  options.levels = {0.5, 1.2, 2.0};
  const std::vector<Curve> curves = isocontours(s, map.distance, options);
  REQUIRE(curves.size() == 3);
  for (const Curve& c : curves) {
    CHECK(c.closed);
    double worst = 0;
    for (const Eigen::Vector3d& p : c.points)
      worst = std::max(worst, std::abs(std::acos(p.normalized().dot(pole)) - c.level));
    INFO("level " << c.level << ": largest angular error " << worst);
    CHECK(worst < vertex_error + 0.01);  // plus the chord error of edges about 0.15 long
    CHECK(curve_length(c) == Approx(2 * kPi * std::sin(c.level)).epsilon(0.03));
  }
}

TEST_CASE("medial_axis: on the TI solver's labels of a rectangle's boundary, the mid-line") {
  const Surface s = grid_plane(40, 20, 2.0, 1.0);
  const double h = 0.05;
  const std::vector<int> rim = boundary_vertices(s);
  const AGMap map = ag_map(s, euclidean_speed(s), rim);
  const std::vector<Curve> axis =
      medial_axis(s, map.distance, map.direction, map.source_label, rim);  // direction_angle
  REQUIRE(!axis.empty());
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> skeleton{
      {{0.5, 0.5, 0}, {1.5, 0.5, 0}},
      {{0, 0, 0}, {0.5, 0.5, 0}},
      {{0, 1, 0}, {0.5, 0.5, 0}},
      {{2, 0, 0}, {1.5, 0.5, 0}},
      {{2, 1, 0}, {1.5, 0.5, 0}}};
  double worst = 0, midline = std::numeric_limits<double>::infinity();
  for (const Curve& c : axis)
    for (const Eigen::Vector3d& p : c.points) {
      double d = std::numeric_limits<double>::infinity();
      for (const auto& seg : skeleton) d = std::min(d, segment_distance(p, seg.first, seg.second));
      worst = std::max(worst, d);
      midline = std::min(midline, std::abs(p.x() - 1.0) + std::abs(p.y() - 0.5));
    }
  INFO("farthest axis point from the skeleton: " << worst / h << " edges");
  // Measured 2.0 edges: the solver's directions near the axis are less clean than exact ones
  // (0.71 edges on the exact map), and the axis comes out in several pieces.
  CHECK(worst < 2.5 * h);
  CHECK(midline < h);  // the centre of the rectangle is on the axis
}

namespace {

// The Hamilton-Jacobi skeleton of the rectangle [0,4] x [0,1]: the mid-line y = 0.5 from x = 0.5
// to 3.5 and the four corner bisectors meeting its ends, 3 + 4 * sqrt(0.5) = 5.828 long.
const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> kStripSkeleton{
    {{0.5, 0.5, 0}, {3.5, 0.5, 0}},
    {{0, 0, 0}, {0.5, 0.5, 0}},
    {{0, 1, 0}, {0.5, 0.5, 0}},
    {{4, 0, 0}, {3.5, 0.5, 0}},
    {{4, 1, 0}, {3.5, 0.5, 0}}};

double strip_skeleton_distance(const Eigen::Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& seg : kStripSkeleton)
    d = std::min(d, segment_distance(p, seg.first, seg.second));
  return d;
}

struct AxisMeasure {
  size_t pieces = 0;
  double length = 0;
  double farthest = 0;  // from an axis point to the skeleton (one side of the Hausdorff distance)
  double worst_missed =
      0;  // from a skeleton point to the axis (the other side), corner tips left out
  int near_rim_off_corner = 0;  // axis points within 2 edges of the rim and 4 edges from a corner
};

AxisMeasure measure_strip_axis(const std::vector<Curve>& axis, double h) {
  AxisMeasure m;
  m.pieces = axis.size();
  for (const Curve& c : axis) {
    m.length += curve_length(c);
    for (size_t i = 0; i < c.points.size(); ++i) {
      const Eigen::Vector3d& p = c.points[i];
      m.farthest = std::max(m.farthest, strip_skeleton_distance(p));
      const double corner = std::min(
          {Eigen::Vector2d(p.x(), p.y()).norm(), Eigen::Vector2d(p.x(), 1 - p.y()).norm(),
           Eigen::Vector2d(4 - p.x(), p.y()).norm(), Eigen::Vector2d(4 - p.x(), 1 - p.y()).norm()});
      m.near_rim_off_corner += c.values[i] < 2 * h && corner > 4 * h;
    }
  }
  for (const auto& seg : kStripSkeleton)
    for (int k = 0; k <= 100; ++k) {
      const Eigen::Vector3d p = seg.first + (seg.second - seg.first) * (k / 100.0);
      if (std::min(p.x(), 4 - p.x()) < 3 * h)
        continue;  // the tips, where the rim's sampling decides
      double d = std::numeric_limits<double>::infinity();
      for (const Curve& c : axis)
        for (size_t i = 0; i + 1 < c.points.size(); ++i)
          d = std::min(d, segment_distance(p, c.points[i], c.points[i + 1]));
      m.worst_missed = std::max(m.worst_missed, d);
    }
  return m;
}

// A 160 x 40 grid of [0,4] x [0,1], interior vertices moved by up to +-jitter/2 edges (seed 3).
Surface jittered_strip(double jitter) {
  Surface s = grid_plane(160, 40, 4.0, 1.0);
  const double h = 4.0 / 160;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  for (int v = 0; v < s.V.rows(); ++v) {
    const double x = s.V(v, 0), y = s.V(v, 1);
    if (x > 1e-9 && x < 4 - 1e-9) s.V(v, 0) += jitter * h * offset(rng);
    if (y > 1e-9 && y < 1 - 1e-9) s.V(v, 1) += jitter * h * offset(rng);
  }
  return s;
}

}  // namespace

TEST_CASE("medial_axis: the TI map of a 4x1 rectangle's boundary gives its whole skeleton") {
  // The TI solver gives about a fifth of the vertices on a corner's bisector a direction between
  // the two fronts' (measured 29 of 134 on this grid at 25-45 degrees from both), so no edge at
  // them jumps; before shock vertices and the contraction of junction tangles the axis came in 7
  // pieces, 4.38 of 5.83 long, with 32% of the skeleton more than 1.5 edges from it.
  const double h = 4.0 / 160;
  for (double jitter : {0.0, 0.9}) {
    const Surface s = jittered_strip(jitter);
    const std::vector<int> rim = boundary_vertices(s);
    const AGMap map = ag_map(s, euclidean_speed(s), rim);
    const AxisMeasure m =
        measure_strip_axis(medial_axis(s, map.distance, map.direction, map.source_label, rim), h);
    INFO("jitter " << jitter << ": " << m.pieces << " pieces, length " << m.length
                   << ", farthest point " << m.farthest / h << " edges, worst missed "
                   << m.worst_missed / h << " edges");
    // Two junctions of degree 3 and four free ends: three polylines at least (measured 3 on the
    // grid; 4 on the jittered mesh, where one corner branch stops short of the junction).
    CHECK(m.pieces <= (jitter == 0 ? 3u : 4u));
    // Measured 5.712 and 5.746; the tips within an edge or two of the corners are not detected
    // (an edge at a source vertex never jumps).
    CHECK(m.length == Approx(3 + 4 * std::sqrt(0.5)).margin(0.15));
    // Measured 0.71 and 1.28 edges.
    CHECK(m.farthest < 1.5 * h);
    // Measured 0.40 edges on the grid, 1.65 on the jittered mesh (one corner branch stops short
    // of the junction).
    CHECK(m.worst_missed < 2.5 * h);
    // The jittered mesh's TI directions near the long sides deviate by up to 74 degrees from the
    // normal of the side: the detector finds 11 pieces of 0.5-2.6 edges standing on the sides
    // (measured with no pruning); none is left.
    CHECK(m.near_rim_off_corner == 0);
  }
}

TEST_CASE("medial_axis: the TI map of a disc's boundary has no axis but its centre") {
  // The unit square's grid mapped onto the unit disc (x sqrt(1 - y^2 / 2), y sqrt(1 - x^2 / 2)):
  // the boundary's skeleton is the centre alone.
  Surface s = grid_plane(60, 60, 2.0, 2.0);
  for (int v = 0; v < s.V.rows(); ++v) {
    const double x = s.V(v, 0) - 1, y = s.V(v, 1) - 1;
    s.V(v, 0) = x * std::sqrt(1 - y * y / 2);
    s.V(v, 1) = y * std::sqrt(1 - x * x / 2);
  }
  const double h = 2.0 / 60;
  const std::vector<int> rim = boundary_vertices(s);
  const AGMap map = ag_map(s, euclidean_speed(s), rim);
  MedialAxisOptions raw;  // nothing pruned: what the detector sees
  raw.prune_length = 0;
  raw.prune_radius_ratio = 0;
  for (const MedialAxisOptions& options : {MedialAxisOptions{}, raw}) {
    const std::vector<Curve> axis =
        medial_axis(s, map.distance, map.direction, map.source_label, rim, options);
    double farthest = 0, length = 0;
    for (const Curve& c : axis) {
      length += curve_length(c);
      for (const Eigen::Vector3d& p : c.points) farthest = std::max(farthest, p.norm());
    }
    INFO((options.prune_length == 0 ? "raw: " : "pruned: ")
         << axis.size() << " pieces, length " << length << ", farthest from the centre "
         << farthest / h << " edges");
    if (options.prune_length == 0) {
      // Measured: 8 pieces, 1.49 long, all within 3.2 edges of the centre, where the directions
      // of neighbouring vertices differ by more than 60 degrees.
      CHECK(!axis.empty());
      CHECK(farthest < 4 * h);
    } else {
      // Measured: nothing left (the tangle is shorter than three edges once contracted).
      CHECK(farthest < 3 * h);
      CHECK(length < 6 * h);
    }
  }
}

TEST_CASE("medial_axis: one source on a closed surface has no axis on the TI map either") {
  // One label everywhere: no edge jumps, and neither may a vertex between two neighbours whose
  // directions differ (they do across the cut locus opposite the source). Before shock vertices
  // took the labels into account, spot from vertex 0 gave 5 pieces this way (measured).
  const Surface s = read_obj_positions(shared_data("meshes/spot/spot.obj"));
  const AGMap map = ag_map(s, euclidean_speed(s), {0});
  CHECK(medial_axis(s, map.distance, map.direction, map.source_label, {0}).empty());
}
