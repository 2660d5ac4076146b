#include "agmap/mesh/topology.h"

#include <catch2/catch.hpp>

#include "agmap/mesh/shapes.h"

using namespace agmap;

TEST_CASE("surface_topology: closed and open analytic surfaces") {
  Topology t = surface_topology(icosphere(2));
  REQUIRE(t.components == 1);
  REQUIRE(t.boundary_edges == 0);
  REQUIRE(t.boundary_loops == 0);
  REQUIRE(t.nonmanifold_edges == 0);
  REQUIRE(t.nonmanifold_vertices == 0);

  t = surface_topology(grid_plane(4, 3));
  REQUIRE(t.components == 1);
  REQUIRE(t.boundary_edges == 2 * (4 + 3));
  REQUIRE(t.boundary_loops == 1);

  t = surface_topology(cylinder(16, 4));
  REQUIRE(t.boundary_loops == 2);
  REQUIRE(t.boundary_edges == 32);
  REQUIRE(t.nonmanifold_vertices == 0);
}

TEST_CASE("surface_topology: a non-manifold fan of three faces on one edge is counted") {
  RowMatrixX3i F(3, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  const Topology t = surface_topology(F, 5);
  REQUIRE(t.nonmanifold_edges == 1);
  REQUIRE(t.components == 1);
  REQUIRE(t.boundary_edges == 6);
  REQUIRE(t.nonmanifold_vertices == 0);  // each end's faces are joined through the shared edge
}

TEST_CASE("surface_topology: a bowtie vertex is non-manifold") {
  RowMatrixX3i F(2, 3);
  F << 0, 1, 2, 0, 3, 4;
  const Topology t = surface_topology(F, 6);
  REQUIRE(t.nonmanifold_vertices == 1);
  REQUIRE(t.nonmanifold_edges == 0);
  REQUIRE(t.components == 1);
  REQUIRE(t.boundary_loops == 2);
  REQUIRE(t.isolated_vertices == 1);
  const auto loops = boundary_loops(F, 6);
  REQUIRE(loops.size() == 2);
  REQUIRE(loops[0].size() == 3);
}

TEST_CASE("surface_topology: components and empty input") {
  RowMatrixX3i F(3, 3);
  F << 0, 1, 2, 3, 4, 5, 2, 1, 6;
  int count = 0;
  const auto comp = face_components(F, 7, &count);
  REQUIRE(count == 2);
  REQUIRE(comp[0] == comp[2]);
  REQUIRE(comp[1] != comp[0]);
  const Topology t = surface_topology(RowMatrixX3i(0, 3), 0);
  REQUIRE(t.components == 0);
  REQUIRE(t.boundary_loops == 0);
}
