// Normals of a point cloud that has none (paper Section 6.4): CGAL's jet or PCA normal estimation
// on the k nearest points, then one consistent orientation per connected part by agmap's minimum
// spanning tree propagation (Hoppe et al. 1992, on the graph CGAL's mst_orient_normals builds, in
// compact arrays), seeded at the part's highest point with its normal up, so a closed surface's
// normals all point outward (or, for odd shapes, all inward).
#pragma once
#include "agmap/geometry/curvature.h"
#include "agmap/mesh/surface.h"

namespace agmap {

enum class NormalEstimator { jet, pca };

struct PointNormalOptions {
  NormalEstimator estimator = NormalEstimator::jet;
  int neighbors = 18;    // k of the estimation and of the orientation's Riemannian graph (>= 3)
  bool orient = true;    // false: keep the estimation's arbitrary signs (tests of the orientation)
  bool parallel = true;  // estimation on TBB's threads (the same normals as sequential, any thread
                         // count); the orientation is sequential either way
};

struct PointNormals {
  RowMatrixX3d normal;  // #P x 3 unit normals
  int parts = 0;        // orientation passes: one per part the k-nearest graph splits into
  int unoriented =
      0;  // points in parts too small to orient (fewer than k + 1 points): kept as estimated
};

// points: #P x 3 (finite; at least 3 points). Throws agmap::Error on fewer points or k < 3.
PointNormals point_normals(const RowMatrixX3d& points, const PointNormalOptions& options = {});

// Turns a curvature estimate round, vertex by vertex, to agree with `normal` (#V x 3): where
// curvature.normal . normal < 0 the normal is negated and N, C, e1, e2, k_min, k_max follow (k
// changes sign, so k_min and k_max and their directions swap). The curvature fit's own orientation
// relies on faces; a cloud's comes from point_normals. Returns the number of vertices turned.
int align_curvature(Curvature& curvature, const RowMatrixX3d& normal);

}  // namespace agmap
