// The speed field of a point cloud (paper Section 6.4): the cloud's own normals and tangent frames,
// and for the curvature speeds a jet fit on its Euclidean neighbourhoods. A cloud has no faces, so
// the fit walks the symmetric 12-nearest graph instead of mesh edges, and its normals are turned
// to agree with the cloud's.
#pragma once
#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/surface.h"
#include "agmap/speed/curvature_speed.h"
#include "agmap/speed/speed.h"

namespace agmap {

struct CloudSpeed {
  SpeedField field;                  // #P rows
  RowMatrixX3d curvature;            // #P x 3: k_min, k_max, 0 when fitted (curvature speeds or
                                     // fit_curvature), else empty
  RowMatrixX3d curvature_direction;  // #P x 3: the direction of k_max, with `curvature`
  CurvatureSpeedStats stats;         // curvature speeds only
};

// P: #P x 3 points; normal: #P x 3 oriented unit normals; neighbourhoods: P's rows
// (mesh/point_neighbourhood.h). frame_axis 0, 1, 2 (x, y, z) is the l1 frame; options are the
// curvature speeds' (curvature_speed.h). Throws agmap::Error from curvature_speed on bad B or
// anisotropy.
CloudSpeed cloud_speed(const RowMatrixX3d& P, const RowMatrixX3d& normal,
                       const Neighbourhoods& neighbourhoods, Metric metric, int frame_axis,
                       const CurvatureSpeedOptions& options, bool fit_curvature = false);

}  // namespace agmap
