#include "agmap/mesh/spatial_order.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

namespace agmap {
namespace {

// The 21 low bits of x spread to every third bit.
std::uint64_t spread(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

VertexOrder spatial_order(const RowMatrixX3d& V) {
  const int n = static_cast<int>(V.rows());
  VertexOrder order;
  if (n == 0) return order;
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity()),
                     hi = -lo;
  for (int v = 0; v < n; ++v)
    if (V.row(v).allFinite()) lo = lo.cwiseMin(V.row(v)), hi = hi.cwiseMax(V.row(v));
  const double extent = (hi - lo).maxCoeff();
  const double scale = extent > 0 ? double((1 << 21) - 1) / extent : 0.0;
  std::vector<std::pair<std::uint64_t, int>> keys(n);
  for (int v = 0; v < n; ++v) {
    std::uint64_t key = std::numeric_limits<std::uint64_t>::max();
    if (V.row(v).allFinite()) {
      const auto q = [&](int c) {
        return static_cast<std::uint64_t>(std::lround((V(v, c) - lo[c]) * scale));
      };
      key = spread(q(0)) | spread(q(1)) << 1 | spread(q(2)) << 2;
    }
    keys[v] = {key, v};
  }
  tbb::parallel_sort(keys.begin(),
                     keys.end());  // (key, input index): a total order, so deterministic
  order.old_of_new.resize(n);
  order.new_of_old.resize(n);
  for (int i = 0; i < n; ++i) {
    order.old_of_new[i] = keys[i].second;
    order.new_of_old[keys[i].second] = i;
  }
  return order;
}

double order_scatter(const Surface& surface) {
  const double n = static_cast<double>(surface.V.rows());
  if (surface.F.rows() == 0 || n == 0) return 0;
  double sum = 0;
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) sum += std::abs(surface.F(f, k) - surface.F(f, (k + 1) % 3));
  return sum / (3.0 * double(surface.F.rows()) * n);
}

Surface reorder(const Surface& surface, const VertexOrder& order) {
  Surface out;
  out.V.resize(surface.V.rows(), 3);
  for (Eigen::Index i = 0; i < surface.V.rows(); ++i)
    out.V.row(i) = surface.V.row(order.old_of_new[i]);
  out.F.resize(surface.F.rows(), 3);
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) out.F(f, k) = order.new_of_old[surface.F(f, k)];
  return out;
}

}  // namespace agmap
