// The solve of a point cloud (paper Section 6.4), the cloud branch of bake_part (part.h): a PLY
// file's points, a glTF POINTS cloud, or with --as-points a mesh's welded vertices -> Euclidean
// neighbourhoods -> normals (the file's, or estimated and oriented) -> speed on those normals and
// frames -> the TI solver on the points alone.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agmap/mesh/surface.h"
#include "agmap/pipeline/bake.h"
#include "agmap/pipeline/parts.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/settings.h"
#include "agmap/solver/ag_map.h"
#include "agmap/solver/cloud_ag_map.h"

namespace agmap {

bool is_ply_path(const std::string& path);             // ends in .ply, any case
std::string lower_extension(const std::string& path);  // "a/B.GLB" -> ".glb"

struct CloudMap {
  AGMap map;            // distance etc. per point
  RowMatrixX3d normal;  // #P x 3: the normals the speed and the solver used
  bool normals_estimated = false;
  int two_sheet_points = 0;  // points whose neighbourhood spans two sheets (geometry/sheets.h)
  RowMatrixX3d curvature;    // #P x 3 k_min, k_max, 0 when the speed needed curvature (else empty)
  RowMatrixX3d curvature_direction;  // #P x 3 the direction of k_max, with `curvature`
  PartReport report;     // speed, solve, cloud (normals, sheets), reached_vertices, max_distance
  StageSeconds seconds;  // neighbourhoods, normals, speed, preprocess, solve (clouds set)
  std::vector<int> sources;  // the sources solved from: the given ones, and with --source-per-part
                             // one on every part without
  Parts parts;               // the cloud's parts (parts.h cloud_parts)
};

// Eq. (4)'s neighbourhoods as a bake's settings ask for them, meshes' and clouds': sigma,
// neighbors, global_h.
NeighbourhoodOptions neighbourhood_options(const BakeSettings& settings);

// The cloud solve's options from a bake's settings: metric, frame_axis, B, anisotropy,
// write_curvature, sigma, neighbors, global_h, front_chords, near_front.
CloudSolveOptions cloud_solve_options(const BakeSettings& settings);

// The AG map of a cloud of #P points (P #P x 3; N #P x 3 oriented unit normals or empty to
// estimate them) from `sources` (point ids) by solver/cloud_ag_map.h under
// cloud_solve_options(settings); with settings.source_per_part a source on every part without one.
// solve_progress gets the accepted fraction as the solve runs (SolverOptions::progress). Throws
// agmap::Error naming `name` on bad input (too few points, --solver ts, a source out of range).
CloudMap cloud_ag_map(const RowMatrixX3d& P, const RowMatrixX3d& N, const std::vector<int>& sources,
                      const BakeSettings& settings, const std::string& name,
                      const std::function<void(double)>& solve_progress = {});

}  // namespace agmap
