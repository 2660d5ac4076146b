// The AG map of a point cloud (paper Section 6.4): Euclidean neighbourhoods (eq. 4 by
// straight-line distance), normals (the cloud's own, or estimated and oriented), the speed on
// those normals and frames (speed/cloud_speed.h), then the TI solver on the points alone. In two
// steps, so that a caller can look at the neighbourhoods (parts, sources) before it solves:
//   CloudGeometry g = cloud_geometry(P, N, options);   // rows, normals, sheets, speed
//   AGMap map = cloud_ag_map(std::move(g), sources, options);
#pragma once
#include <functional>
#include <vector>

#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/surface.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/cloud_speed.h"
#include "agmap/speed/curvature_speed.h"
#include "agmap/speed/speed.h"

namespace agmap {

struct CloudSolveOptions {
  Metric metric = Metric::euclidean;
  int frame_axis = 0;                        // l1: the frame's axis, 0, 1, 2 = x, y, z
  CurvatureSpeedOptions curvature;           // B or anisotropy of the curvature speeds
  bool fit_curvature = false;                // fit curvature also when the metric needs none
  NeighbourhoodOptions neighbourhood;        // sigma, target_count, per_vertex (distances not kept)
  bool front_chords = true;                  // false: the paper's near front (front_chords.h)
  NearFront near_front = NearFront::global;  // as SolverOptions::near_front
  // As SolverOptions::progress: the fraction of the points accepted so far (empty: none).
  std::function<void(double accepted_fraction)> progress;
};

// What the solve needs besides the sources, and what a bake reports of it.
struct CloudGeometry {
  RowMatrixX3d points;            // #P x 3
  Neighbourhoods neighbourhoods;  // #P rows (mesh/point_neighbourhood.h)
  RowMatrixX3d normal;            // #P x 3 the normals the speed and the solver use
  bool normals_estimated = false;
  int normal_parts = 0;        // estimated normals: orientation passes (geometry/point_normals.h)
  int unoriented_normals = 0;  // estimated normals: points left as estimated
  int two_sheet_points = 0;    // rows spanning two sheets (geometry/sheets.h)
  CloudSpeed speed;            // the field, and the fitted curvature when it was fitted
  double neighbourhood_seconds = 0, normal_seconds = 0, speed_seconds = 0;
};

// P: #P x 3 finite points (at least 3); N: #P x 3 oriented unit normals, or empty to estimate and
// orient them. Throws agmap::Error (without a file name: the caller adds it) on fewer than 3
// points, a normal count other than #P or 0, and bad neighbourhood or curvature speed options.
CloudGeometry cloud_geometry(const RowMatrixX3d& P, const RowMatrixX3d& N,
                             const CloudSolveOptions& options);

// The TI map of the cloud from `sources` (point ids; duplicates allowed). Takes the geometry's
// neighbourhoods over (the rest is left as it was). Throws agmap::Error on no source or one out
// of range ("source point 7 is out of range (the cloud has 5 points)").
AGMap cloud_ag_map(CloudGeometry& geometry, const std::vector<int>& sources,
                   const CloudSolveOptions& options);

}  // namespace agmap
