// vertex_normals, reversed_faces: known normals of analytic shapes, and orientation repair.
#include "agmap/mesh/normals.h"

#include <catch2/catch.hpp>

#include "agmap/error.h"
#include "agmap/mesh/shapes.h"

using namespace agmap;

TEST_CASE("vertex_normals: a sphere's normals are its radial directions") {
  Surface s = icosphere(3, 2.0);
  RowMatrixX3d N = vertex_normals(s);
  for (int v = 0; v < s.V.rows(); ++v) REQUIRE(N.row(v).dot(s.V.row(v).normalized()) > 0.999);
}

TEST_CASE("vertex_normals: inconsistent and inverted windings are repaired per component") {
  Surface s = icosphere(2);
  // Reverse every other face and then the whole closed surface's majority: outward still wins,
  // because a closed component is oriented by its signed volume.
  Surface bad = s;
  for (int f = 0; f < bad.F.rows(); f += 2) std::swap(bad.F(f, 1), bad.F(f, 2));
  RowMatrixX3d N = vertex_normals(bad);
  for (int v = 0; v < s.V.rows(); ++v) REQUIRE(N.row(v).dot(s.V.row(v).normalized()) > 0.99);
  Surface inverted = s;
  for (int f = 0; f < inverted.F.rows(); ++f) std::swap(inverted.F(f, 1), inverted.F(f, 2));
  N = vertex_normals(inverted);
  for (int v = 0; v < s.V.rows(); ++v) REQUIRE(N.row(v).dot(s.V.row(v).normalized()) > 0.99);
}

TEST_CASE("vertex_normals: an open sheet keeps its majority winding, unused vertices get +z") {
  Surface g = grid_plane(6, 6);
  // Flip three faces of an open grid: the 69 others decide, so every normal is +z.
  for (int f : {0, 7, 30}) std::swap(g.F(f, 1), g.F(f, 2));
  g.V.conservativeResize(g.V.rows() + 1, 3);
  g.V.row(g.V.rows() - 1) << 9, 9, 9;
  RowMatrixX3d N = vertex_normals(g);
  for (int v = 0; v < g.V.rows(); ++v)
    REQUIRE((N.row(v) - Eigen::RowVector3d(0, 0, 1)).norm() < 1e-12);
}

TEST_CASE("reversed_faces: exactly the faces wound against their closed component") {
  const Surface s = icosphere(2);
  REQUIRE(reversed_faces(s) == std::vector<signed char>(s.F.rows(), 0));
  // Every third face wound the other way, as (a, c, b) or (c, b, a): those and no others.
  Surface mixed = s;
  std::vector<signed char> expected(s.F.rows(), 0);
  for (int f = 0; f < s.F.rows(); f += 3) {
    std::swap(mixed.F(f, f % 2 ? 0 : 1), mixed.F(f, 2));
    expected[f] = 1;
  }
  REQUIRE(reversed_faces(mixed) == expected);
  // And the normals are the consistent sphere's bit for bit (winding_free_normal).
  REQUIRE(vertex_normals(mixed) == vertex_normals(s));
  // All of them: the signed volume turns the whole sphere round.
  Surface inverted = s;
  for (int f = 0; f < s.F.rows(); ++f) std::swap(inverted.F(f, 1), inverted.F(f, 2));
  REQUIRE(reversed_faces(inverted) == std::vector<signed char>(s.F.rows(), 1));
}

TEST_CASE("vertex_normals: an index outside V throws") {
  Surface g = grid_plane(1, 1);
  g.F(0, 0) = 10;
  REQUIRE_THROWS_AS(vertex_normals(g), Error);
  REQUIRE_THROWS_AS(reversed_faces(g), Error);
}
