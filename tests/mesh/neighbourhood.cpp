#include "agmap/mesh/neighbourhood.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/mesh/shapes.h"

using namespace agmap;

TEST_CASE("geodesic_neighbourhoods: regular grid radius follows eq. (4)") {
  // 41 x 41 grid of spacing 1/40: the area per vertex is (1/40)^2, so pi s^2 / n = (1/40)^2 far
  // from the boundary and h = sigma * sqrt(pi s^2 / n) is about sigma / 40 (edge paths are up to
  // sqrt(2) longer than straight lines, hence the tolerance).
  Surface s = grid_plane(40, 40);
  Adjacency adj = vertex_adjacency(s);
  NeighbourhoodOptions opt;
  opt.sigma = 4;
  opt.target_count = 64;
  Neighbourhoods nb = geodesic_neighbourhoods(s, adj, opt);
  const int centre = 20 * 41 + 20;
  REQUIRE(nb.radius[centre] > 4.0 / 40 * 0.8);
  REQUIRE(nb.radius[centre] < 4.0 / 40 * 1.4);
  // Every neighbour lies within the radius and rows are sorted nearest first.
  for (int k = nb.offsets[centre]; k < nb.offsets[centre + 1]; ++k) {
    REQUIRE(nb.distance[k] <= nb.radius[centre] + 1e-9);
    if (k > nb.offsets[centre]) REQUIRE(nb.distance[k] >= nb.distance[k - 1]);
    REQUIRE(nb.index[k] != centre);
  }
  // A corner vertex sees a quarter disc, so its spacing estimate is larger, and so is its h_i.
  REQUIRE(nb.radius[0] > nb.radius[centre]);
  REQUIRE(nb.h_max >= nb.radius[0]);
  REQUIRE(nb.h_min <= nb.radius[centre]);
}

TEST_CASE("geodesic_neighbourhoods: global h gathers every row to max h_i") {
  Surface s = grid_plane(20, 20);
  Adjacency adj = vertex_adjacency(s);
  NeighbourhoodOptions opt;
  opt.per_vertex = false;
  Neighbourhoods nb = geodesic_neighbourhoods(s, adj, opt);
  for (int v = 0; v < s.V.rows(); ++v) REQUIRE(nb.radius[v] == nb.h_max);
  NeighbourhoodOptions local = opt;
  local.per_vertex = true;
  Neighbourhoods nl = geodesic_neighbourhoods(s, adj, local);
  REQUIRE(nb.index.size() > nl.index.size());
}

TEST_CASE("geodesic_neighbourhoods: isolated vertices and tiny components") {
  Surface s = grid_plane(1, 1);  // 4 vertices, fewer than n_i
  s.V.conservativeResize(5, 3);
  s.V.row(4) << 5, 5, 5;  // referenced by no face
  Adjacency adj = vertex_adjacency(s);
  Neighbourhoods nb = geodesic_neighbourhoods(s, adj);
  REQUIRE(nb.count(4) == 0);
  REQUIRE(nb.radius[4] == 0);
  REQUIRE(nb.count(0) == 3);  // the whole small component
}

TEST_CASE("geodesic_neighbourhoods: rejects bad options") {
  Surface s = grid_plane(2, 2);
  Adjacency adj = vertex_adjacency(s);
  NeighbourhoodOptions opt;
  opt.target_count = 1;
  REQUIRE_THROWS(geodesic_neighbourhoods(s, adj, opt));
}
