#include "agmap/extract/sources.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/mesh/shapes.h"

using namespace agmap;

TEST_CASE("boundary_vertices: the rim of a grid, none on a closed sphere") {
  const Surface s = grid_plane(6, 4, 3.0, 2.0);
  const std::vector<int> b = boundary_vertices(s);
  CHECK(b.size() == 2 * 6 + 2 * 4);
  for (int v : b) {
    const double x = s.V(v, 0), y = s.V(v, 1);
    CHECK((x == 0.0 || y == 0.0 || std::abs(x - 3.0) < 1e-12 || std::abs(y - 2.0) < 1e-12));
  }
  CHECK(std::is_sorted(b.begin(), b.end()));
  CHECK(boundary_vertices(icosphere(2)).empty());
  // An open cylinder has two rims of `segments` vertices.
  CHECK(boundary_vertices(cylinder(16, 5)).size() == 32);
}

TEST_CASE("vertices_above: strictly above the threshold, NaN never") {
  const std::vector<double> values{0.0, 0.5, 0.51, 1.0, std::nan(""), 0.7};
  CHECK(vertices_above(values) == std::vector<int>{2, 3, 5});
  CHECK(vertices_above(values, 0.8) == std::vector<int>{3});
  CHECK(vertices_above(values, 2.0).empty());
}
