#include "agmap/extract/path.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "agmap/mesh/shapes.h"
#include "analytic.h"

using namespace agmap;
using namespace agmap::test;

namespace {

int nearest_vertex(const Surface& s, const Eigen::Vector3d& p) {
  int best = 0;
  for (int v = 1; v < s.V.rows(); ++v)
    if ((s.V.row(v).transpose() - p).norm() < (s.V.row(best).transpose() - p).norm()) best = v;
  return best;
}

// Checks the invariants every finished path has, and returns its largest distance from the
// straight segment between its ends.
double check_path(const Surface& s, const Curve& c, int query, int source) {
  REQUIRE(c.points.size() == c.values.size());
  REQUIRE(c.points.size() >= 2);
  CHECK(c.start == query);
  CHECK(c.source == source);
  CHECK(c.points.front() == Eigen::Vector3d(s.V.row(query)));
  CHECK(c.points.back() == Eigen::Vector3d(s.V.row(source)));  // ends on the source vertex itself
  CHECK(c.values.back() == 0.0);
  for (size_t i = 1; i < c.values.size(); ++i) CHECK(c.values[i] < c.values[i - 1]);
  double worst = 0;
  for (const Eigen::Vector3d& p : c.points)
    worst = std::max(worst, segment_distance(p, c.points.front(), c.points.back()));
  return worst;
}

}  // namespace

TEST_CASE("ag_paths: straight on a plane under the euclidean metric") {
  const Surface s = grid_plane(40, 40);
  const double h = 1.0 / 40;
  const int source = nearest_vertex(s, {0.5, 0.5, 0});
  const AnalyticMap m = nearest_source_map(s, {source});
  const std::vector<int> queries = spread_query_vertices(s, m.distance, 12);
  REQUIRE(queries.size() == 12);
  for (auto interpolation :
       {DirectionInterpolation::barycentric, DirectionInterpolation::neighbour_average}) {
    PathOptions options;
    options.interpolation = interpolation;
    const std::vector<Curve> paths = ag_paths(s, {&m.distance, &m.direction}, queries, options);
    REQUIRE(paths.size() == queries.size());
    double worst = 0;
    for (size_t k = 0; k < paths.size(); ++k)
      worst = std::max(worst, check_path(s, paths[k], queries[k], source));
    INFO("largest deviation from the straight line, in edge lengths: " << worst / h);
    // Measured: 0.010 h barycentric, 0.108 h for the neighbour average, which blends directions
    // of vertices up to two edges away and so bends near the source, where they fan out.
    CHECK(worst < (interpolation == DirectionInterpolation::barycentric ? 0.02 : 0.15) * h);
  }
}

TEST_CASE("ag_paths: great circles on a sphere") {
  const Surface s = icosphere(4);
  const int pole = 0;
  const AnalyticMap m = sphere_map(s, pole, 1.0);
  const std::vector<int> queries = spread_query_vertices(s, m.distance, 10);
  const PathTracer tracer(s, {&m.distance, &m.direction});
  for (int q : queries) {
    const Curve c = tracer.trace(q);
    check_path(s, c, q, pole);
    // Every point stays on the plane through the centre, the pole and the query.
    const Eigen::Vector3d n =
        Eigen::Vector3d(s.V.row(pole)).cross(Eigen::Vector3d(s.V.row(q))).normalized();
    double worst = 0;
    for (const Eigen::Vector3d& p : c.points) worst = std::max(worst, std::abs(n.dot(p)));
    CHECK(worst < 0.01);  // edges are about 0.08 long
    // And the path is about as long as the great-circle arc it follows.
    CHECK(curve_length(c) == Approx(m.distance[q]).epsilon(0.01));
  }
}

TEST_CASE("ag_paths: a path ends on the nearest of several sources") {
  const Surface s = grid_plane(30, 10, 3.0, 1.0);
  const int a = nearest_vertex(s, {0.5, 0.5, 0}), b = nearest_vertex(s, {2.5, 0.5, 0});
  const AnalyticMap m = nearest_source_map(s, {a, b});
  const PathTracer tracer(s, {&m.distance, &m.direction});
  check_path(s, tracer.trace(nearest_vertex(s, {1.2, 0.9, 0})), nearest_vertex(s, {1.2, 0.9, 0}),
             a);
  check_path(s, tracer.trace(nearest_vertex(s, {1.8, 0.1, 0})), nearest_vertex(s, {1.8, 0.1, 0}),
             b);
}

TEST_CASE("ag_paths: wrong directions still descend and end on the source") {
  // Directions that point sideways (along the level sets) make every slide fail to lower u: the
  // tracer must fall back to the gradient and still end on the source with u decreasing.
  const Surface s = grid_plane(20, 20);
  const int source = nearest_vertex(s, {0.5, 0.5, 0});
  AnalyticMap m = nearest_source_map(s, {source});
  for (int v = 0; v < s.V.rows(); ++v) {
    const Eigen::Vector3d d = m.direction.row(v);
    m.direction.row(v) = Eigen::Vector3d(-d.y(), d.x(), 0);
  }
  const int q = nearest_vertex(s, {0.9, 0.2, 0});
  check_path(s, PathTracer(s, {&m.distance, &m.direction}).trace(q), q, source);
}

TEST_CASE("ag_paths: sources, unreached queries and bad input") {
  const Surface s = grid_plane(4, 4);
  AnalyticMap m = nearest_source_map(s, {0});
  m.distance[24] = std::numeric_limits<double>::infinity();
  const PathTracer tracer(s, {&m.distance, &m.direction});
  const Curve at_source = tracer.trace(0);
  CHECK(at_source.points.size() == 1);
  CHECK(at_source.source == 0);
  const Curve unreached = tracer.trace(24);
  CHECK(unreached.points.empty());
  CHECK(unreached.source == -1);
  CHECK_THROWS_AS(tracer.trace(25), Error);
  const std::vector<double> short_u(3, 0.0);
  CHECK_THROWS_AS(PathTracer(s, {&short_u, &m.direction}), Error);
  PathOptions bad;
  bad.sources = {99};
  CHECK_THROWS_AS(PathTracer(s, {&m.distance, &m.direction}, bad), Error);
}

TEST_CASE("spread_query_vertices: farthest points first") {
  // From the centre of a square the farthest vertex is a corner, the farthest from it the opposite
  // corner, then the two others.
  const Surface s = grid_plane(10, 10);
  const int centre = nearest_vertex(s, {0.5, 0.5, 0});
  const AnalyticMap m = nearest_source_map(s, {centre});
  const std::vector<int> q = spread_query_vertices(s, m.distance, 4);
  REQUIRE(q.size() == 4);
  std::vector<int> corners{0, 10, 110, 120};
  std::vector<int> sorted = q;
  std::sort(sorted.begin(), sorted.end());
  CHECK(sorted == corners);
  CHECK((s.V.row(q[0]) - s.V.row(q[1])).norm() == Approx(std::sqrt(2.0)));
  // Never a source, never more than there are candidates.
  CHECK(spread_query_vertices(s, m.distance, 1000).size() == 120);
}
