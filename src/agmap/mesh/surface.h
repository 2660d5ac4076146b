// The welded surface every stage after io works on: plain arrays, libigl style.
#pragma once
#include <Eigen/Core>

namespace agmap {

using RowMatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Surface {
  RowMatrixX3d V;  // #V x 3 vertex positions
  RowMatrixX3i F;  // #F x 3 triangles, indices into V, counter-clockwise seen from outside
};

}  // namespace agmap
