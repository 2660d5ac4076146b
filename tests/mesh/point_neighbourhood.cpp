#include "agmap/mesh/point_neighbourhood.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "agmap/mesh/shapes.h"

using namespace agmap;

TEST_CASE("point_neighbourhoods: rows are exactly the balls of eq. (4), nearest first") {
  // 41 x 41 grid of spacing 1/40: far from the border the 64 nearest points reach s = 4.5 / 40
  // or so, and h_i = sigma sqrt(pi s_i^2 / n_i) (eq. 4) about sigma / 40 as for the mesh version.
  const Surface grid = grid_plane(40, 40);
  NeighbourhoodOptions opt;
  const Neighbourhoods nb = point_neighbourhoods(grid.V, opt);
  const int np = int(grid.V.rows()), centre = 20 * 41 + 20;
  REQUIRE(int(nb.offsets.size()) == np + 1);
  REQUIRE(nb.radius[centre] > 4.0 / 40 * 0.8);
  REQUIRE(nb.radius[centre] < 4.0 / 40 * 1.4);
  for (int v : {0, 17, centre, np - 1}) {
    // Brute force: every other point within h_v.
    std::vector<int> expected;
    for (int w = 0; w < np; ++w)
      if (w != v && (grid.V.row(w) - grid.V.row(v)).norm() <= nb.radius[v]) expected.push_back(w);
    std::vector<int> row(nb.begin(v), nb.end(v));
    for (size_t k = 0; k < row.size(); ++k) {
      REQUIRE(nb.distance[nb.offsets[v] + k] ==
              Approx((grid.V.row(row[k]) - grid.V.row(v)).norm()).epsilon(1e-6));
      if (k > 0) REQUIRE(nb.distance[nb.offsets[v] + k] >= nb.distance[nb.offsets[v] + k - 1]);
    }
    std::sort(row.begin(), row.end());
    REQUIRE(row == expected);
    // s_v: the 63rd nearest other point.
    std::vector<double> d;
    for (int w = 0; w < np; ++w) d.push_back((grid.V.row(w) - grid.V.row(v)).norm());
    std::sort(d.begin(), d.end());
    REQUIRE(nb.spacing[v] == Approx(std::sqrt(3.14159265358979 * d[63] * d[63] / 64)));
  }
  REQUIRE(nb.radius[0] > nb.radius[centre]);  // a corner sees a quarter disc
  REQUIRE(nb.h_max == Approx(*std::max_element(nb.radius.begin(), nb.radius.end())));
}

TEST_CASE("point_neighbourhoods: global h, caps, small clouds and bad input") {
  const Surface grid = grid_plane(10, 10);
  NeighbourhoodOptions opt;
  opt.per_vertex = false;
  const Neighbourhoods nb = point_neighbourhoods(grid.V, opt);
  for (double r : nb.radius) REQUIRE(r == nb.h_max);
  REQUIRE(nb.h_min == nb.h_max);
  opt.max_count = 5;
  opt.keep_distance = false;
  const Neighbourhoods capped = point_neighbourhoods(grid.V, opt);
  REQUIRE(capped.distance.empty());
  for (int v = 0; v < grid.V.rows(); ++v) REQUIRE(capped.count(v) == 5);
  // Fewer points than n_i: all of them define s_i.
  RowMatrixX3d few(4, 3);
  few << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  const Neighbourhoods small = point_neighbourhoods(few, {});
  REQUIRE(small.count(0) == 3);
  RowMatrixX3d bad = few;
  bad(2, 1) = std::nan("");
  REQUIRE_THROWS_AS(point_neighbourhoods(bad, {}), Error);
  NeighbourhoodOptions low;
  low.target_count = 2;
  REQUIRE_THROWS_AS(point_neighbourhoods(few, low), Error);
}

TEST_CASE("neighbourhood_graph: symmetric k-nearest graph, nearest_points: k nearest") {
  const Surface grid = grid_plane(6, 6);
  const Neighbourhoods nb = point_neighbourhoods(grid.V, {});
  const Adjacency g = neighbourhood_graph(nb, 4);
  for (int v = 0; v < int(grid.V.rows()); ++v) {
    REQUIRE(g.count(v) >= 4);
    REQUIRE(std::is_sorted(g.begin(v), g.end(v)));
    for (const int* w = g.begin(v); w != g.end(v); ++w) {
      REQUIRE(*w != v);
      REQUIRE(std::binary_search(g.begin(*w), g.end(*w), v));
    }
  }
  const auto knn = nearest_points(grid.V, 4);
  // An interior grid point's 4 nearest are its 4 axis neighbours at 1/6.
  const int v = 3 * 7 + 3;
  REQUIRE(knn[v].size() == 4);
  for (int w : knn[v]) REQUIRE((grid.V.row(w) - grid.V.row(v)).norm() == Approx(1.0 / 6));
}
