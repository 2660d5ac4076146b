#include "agmap/extract/medial_axis.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "agmap/extract/sources.h"
#include "analytic.h"

using namespace agmap;
using namespace agmap::test;

namespace {

// The medial axis of [0,2] x [0,1]: the mid-line y = 0.5 for x in [0.5, 1.5] and the four corner
// bisectors meeting it.
const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> kSkeleton{
    {{0.5, 0.5, 0}, {1.5, 0.5, 0}},
    {{0, 0, 0}, {0.5, 0.5, 0}},
    {{0, 1, 0}, {0.5, 0.5, 0}},
    {{2, 0, 0}, {1.5, 0.5, 0}},
    {{2, 1, 0}, {1.5, 0.5, 0}}};

double skeleton_distance(const Eigen::Vector3d& p, size_t first = 0, size_t last = 5) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t k = first; k < last; ++k)
    d = std::min(d, segment_distance(p, kSkeleton[k].first, kSkeleton[k].second));
  return d;
}

double curves_distance(const Eigen::Vector3d& p, const std::vector<Curve>& curves) {
  double d = std::numeric_limits<double>::infinity();
  for (const Curve& c : curves)
    for (size_t i = 0; i + 1 < c.points.size(); ++i)
      d = std::min(d, segment_distance(p, c.points[i], c.points[i + 1]));
  return d;
}

}  // namespace

TEST_CASE("medial_axis: a rectangle's boundary gives its mid-line and corner branches") {
  const double h = 0.05;
  const Surface s = grid_plane(40, 20, 2.0, 1.0);
  const std::vector<int> rim = boundary_vertices(s);
  const AnalyticMap m = nearest_source_map(s, rim);
  for (MedialCriterion criterion :
       {MedialCriterion::source_separation, MedialCriterion::direction_angle}) {
    MedialAxisOptions options;
    options.criterion = criterion;
    const std::vector<Curve> axis = medial_axis(s, m.distance, m.direction, m.label, rim, options);
    REQUIRE(!axis.empty());
    double worst = 0;
    for (const Curve& c : axis) {
      CHECK(c.kind == CurveKind::medial_axis);
      for (size_t i = 0; i < c.points.size(); ++i) {
        worst = std::max(worst, skeleton_distance(c.points[i]));
        // The value is the distance to the boundary there (the map is exact at the vertices).
        const Eigen::Vector3d& p = c.points[i];
        const double to_rim = std::min({p.x(), 2 - p.x(), p.y(), 1 - p.y()});
        CHECK(c.values[i] == Approx(to_rim).margin(h));
      }
    }
    INFO("criterion " << static_cast<int>(criterion)
                      << ", farthest axis point from the skeleton: " << worst / h << " edges");
    CHECK(worst < 0.75 * h);
    // Every part of the skeleton away from the corners (where the rim's sampling decides) is found.
    for (size_t k = 0; k < kSkeleton.size(); ++k)
      for (double t = 0; t <= 1.0; t += 0.05) {
        const Eigen::Vector3d p = (1 - t) * kSkeleton[k].first + t * kSkeleton[k].second;
        if (std::min({p.x(), 2 - p.x()}) < 0.15) continue;
        INFO("skeleton point " << p.transpose());
        CHECK(curves_distance(p, axis) < 0.75 * h);
      }
  }
}

TEST_CASE("medial_axis: the prune threshold removes the corner branches") {
  const Surface s = grid_plane(40, 20, 2.0, 1.0);
  const std::vector<int> rim = boundary_vertices(s);
  const AnalyticMap m = nearest_source_map(s, rim);
  MedialAxisOptions options;
  options.prune_length =
      0.9;  // longer than a corner branch (0.71), shorter than the mid-line (1.0)
  const std::vector<Curve> axis = medial_axis(s, m.distance, m.direction, m.label, rim, options);
  REQUIRE(axis.size() == 1);
  for (const Eigen::Vector3d& p : axis[0].points) CHECK(skeleton_distance(p, 0, 1) < 0.04);
  CHECK(curve_length(axis[0]) == Approx(1.0).margin(0.15));
}

TEST_CASE("medial_axis: a single source has no axis, bad labels are errors") {
  const Surface s = grid_plane(10, 10);
  const AnalyticMap m = nearest_source_map(s, {60});
  CHECK(medial_axis(s, m.distance, m.direction, m.label, {60}).empty());
  std::vector<int> bad = m.label;
  bad[3] = 7;
  CHECK_THROWS_AS(medial_axis(s, m.distance, m.direction, bad, {60}), Error);
}

TEST_CASE("medial_axis: the rectangle's axis comes as three polylines of the skeleton's length") {
  // The skeleton graph has two junctions of degree 3 and four free ends: six odd nodes, so three
  // polylines at least (corner-mid-line-corner and two corner branches). Its length is
  // 1 + 4 sqrt(2) / 2 = 3.83; the corner tips, where the rim's sampling decides, are shorter.
  const Surface s = grid_plane(40, 20, 2.0, 1.0);
  const std::vector<int> rim = boundary_vertices(s);
  const AnalyticMap m = nearest_source_map(s, rim);
  const std::vector<Curve> axis = medial_axis(s, m.distance, m.direction, m.label, rim);
  double length = 0, longest = 0;
  for (const Curve& c : axis)
    length += curve_length(c), longest = std::max(longest, curve_length(c));
  INFO("pieces " << axis.size() << ", length " << length << ", longest " << longest);
  CHECK(axis.size() == 3);
  CHECK(length == Approx(3.83).margin(0.2));
  CHECK(longest ==
        Approx(1 + std::sqrt(2.0)).margin(0.15));  // the mid-line with a corner branch at each end
}
