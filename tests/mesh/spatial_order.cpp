#include "agmap/mesh/spatial_order.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <numeric>
#include <random>

#include "agmap/mesh/shapes.h"

using namespace agmap;

namespace {

// `s` with its vertices in a random order (seed 7).
Surface shuffled(const Surface& s) {
  VertexOrder o;
  o.old_of_new.resize(s.V.rows());
  std::iota(o.old_of_new.begin(), o.old_of_new.end(), 0);
  std::shuffle(o.old_of_new.begin(), o.old_of_new.end(), std::mt19937(7));
  o.new_of_old.resize(s.V.rows());
  for (size_t i = 0; i < o.old_of_new.size(); ++i)
    o.new_of_old[o.old_of_new[i]] = static_cast<int>(i);
  return reorder(s, o);
}

}  // namespace

TEST_CASE("spatial_order: a permutation that gathers a shuffled grid again") {
  const Surface grid = grid_plane(99, 99);  // 10K vertices in scan order
  const Surface mixed = shuffled(grid);
  // Scan order: neighbours are one row (100 ids) apart at most, 0.4% of #V on average (measured
  // 0.0045); shuffled, a third of #V (measured 0.33).
  CHECK(order_scatter(grid) < 0.01);
  CHECK(order_scatter(mixed) > 0.3);
  const VertexOrder order = spatial_order(mixed.V);
  REQUIRE(order.old_of_new.size() == size_t(mixed.V.rows()));
  std::vector<int> sorted = order.old_of_new;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < static_cast<int>(sorted.size()); ++i) REQUIRE(sorted[i] == i);
  for (int i = 0; i < static_cast<int>(sorted.size()); ++i)
    REQUIRE(order.new_of_old[order.old_of_new[i]] == i);
  const Surface again = reorder(mixed, order);
  // Morton order keeps neighbours about as close as scan order (measured 0.008 here).
  CHECK(order_scatter(again) < 0.02);
  // Same triangles, renumbered: positions of each face's corners are unchanged.
  for (int f = 0; f < mixed.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) REQUIRE(again.V.row(again.F(f, k)) == mixed.V.row(mixed.F(f, k)));
  // Values in the new order come back in the input order.
  std::vector<double> x_new(again.V.rows());
  for (int i = 0; i < again.V.rows(); ++i) x_new[i] = again.V(i, 0);
  const std::vector<double> x_old = to_input_order(x_new, 1, order);
  for (int v = 0; v < mixed.V.rows(); ++v) REQUIRE(x_old[v] == mixed.V(v, 0));
}

TEST_CASE("spatial_order: empty input, one vertex and non-finite positions") {
  CHECK(spatial_order(RowMatrixX3d(0, 3)).empty());
  RowMatrixX3d V(3, 3);
  V << 1, 1, 1, NAN, 0, 0, 0, 0, 0;
  const VertexOrder o = spatial_order(V);
  REQUIRE(o.old_of_new.size() == 3);
  CHECK(o.old_of_new[2] == 1);  // the NaN vertex sorts last
  CHECK(o.old_of_new[0] == 2);  // the origin is the box's low corner
}
