// The bake of a point cloud (paper Section 6.4): a PLY file (or, with --as-points, any mesh's
// welded vertices) -> Euclidean neighbourhoods -> normals (the file's, or estimated and oriented)
// -> speed -> the TI solver on the points alone -> the cloud with `ag_distance` and `ag_reached`
// (PLY) or the asset with _AG_DISTANCE and _AG_REACHED (glTF), --dump-values and --report.
#pragma once
#include <vector>

#include <nlohmann/json.hpp>

#include "agmap/mesh/surface.h"
#include "agmap/pipeline/bake.h"
#include "agmap/pipeline/parts.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/settings.h"
#include "agmap/solver/ag_map.h"

namespace agmap {

bool is_ply_path(const std::string& path);  // ends in .ply, any case

struct CloudMap {
  AGMap map;                  // distance etc. per point
  RowMatrixX3d normal;        // #P x 3: the normals the speed and the solver used
  bool normals_estimated = false;
  int two_sheet_points = 0;   // points whose neighbourhood spans two sheets (geometry/sheets.h)
  RowMatrixX3d curvature;     // #P x 3 k_min, k_max, 0 when the speed needed curvature (else empty)
  nlohmann::json report;      // the per-mesh report fields (as bake's "meshes" entries)
  StageSeconds seconds;       // neighbourhoods, normals, speed, preprocess, solve (clouds set)
  std::vector<int> sources;   // the sources solved from: the given ones, and with --source-per-part
                              // one on every part without
  Parts parts;                // the cloud's parts (parts.h cloud_parts)
};

// The AG map of a cloud of #P points (P #P x 3; N #P x 3 oriented unit normals or empty to
// estimate them) from `sources` (point ids) under settings.metric, frame_axis, B, anisotropy,
// sigma, neighbors and global_h; with settings.source_per_part a source on every part without one.
// Throws agmap::Error naming `name` on bad input (too few points,
// --solver ts, a source out of range).
CloudMap cloud_ag_map(const RowMatrixX3d& P, const RowMatrixX3d& N, const std::vector<int>& sources,
                      const BakeSettings& settings, const std::string& name);

// The whole bake; bake() dispatches here for a .ply input or settings.as_points. A PLY input
// writes a PLY (same encoding and properties, plus ag_distance, ag_reached and, with
// --write-curvature, ag_kmin and ag_kmax); --as-points on a mesh writes the glTF as bake does.
// Sources: --source-vertex (point index in file order; for meshes the input numbering),
// --source-point (nearest point); --source-boundary and --source-attribute only for meshes.
// Curves (isocontours, offsets, paths, the medial axis; pipeline/cloud_curves.h) go to
// --curves-json (PLY) or AG_* line nodes (glTF); ridges, valleys and textures throw agmap::Error.
// When some neighbourhoods span two sheets, one line "agmap: warning: ..." goes to stderr and the
// report's "two_sheet_points" counts them. Failures leave no output behind.
BakeResult bake_points(const BakeSettings& settings, const ProgressCallback& progress = {});

struct Asset;

// The bake of a glTF whose meshes hold POINTS primitives but no triangle primitive (bake()
// dispatches here after loading): the clouds of gltf_clouds.h grouped by --point-clouds (the
// NORMAL attribute when every member has it, else estimated). Sources:
// --source-vertex in the asset's numbering (io/asset.h: points after every triangle vertex),
// --source-point (nearest point of any primitive); a primitive without a source is unreached.
// Writes the glTF with _AG_DISTANCE (FLOAT; NaN, or --unreached-value, where unreached) and
// _AG_REACHED (UNSIGNED_BYTE) on each POINTS primitive, and --write-curvature / --direction-attribute
// as for --as-points; --dump-values lists the points in their numbering. Curves as bake_gltf_clouds
// makes them (gltf_clouds.h: AG_* nodes in the cloud's frame, --curves-json entries with "cloud"),
// --path-from in the point numbering; ridges and valleys throw agmap::Error.
BakeResult bake_gltf_points(const BakeSettings& settings, const Asset& asset, double load_seconds,
                            const ProgressCallback& progress = {});

}  // namespace agmap
