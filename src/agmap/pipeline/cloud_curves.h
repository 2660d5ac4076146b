// The curve stage of a point-cloud bake (issue 9): the cloud's extraction triangulation
// (extract/cloud_triangulation.h), then the mesh curve stage (pipeline/curves.h) on it, so that
// isocontours, offsets, AG paths and the medial axis of a cloud come out as the same polylines a
// mesh gives. Ridges and valleys are not made on clouds (check_cloud_curves refuses them).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agmap/extract/curve.h"
#include "agmap/io/asset.h"
#include "agmap/pipeline/bake_points.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/settings.h"

namespace agmap {

// Throws agmap::Error (one line naming the input) for the curve kinds clouds do not have, and for
// curves asked of a PLY output without --curves-json (a PLY holds no polylines).
void check_cloud_curves(const BakeSettings& settings);

// points: #P x 3 (the cloud `cloud` was solved on); sources and path_queries: point ids. Returns
// the curves in the points' coordinates; `report` gets the counts per kind (as bake_curves) and
// the extraction triangulation's counts.
std::vector<Curve> cloud_curves(const BakeSettings& settings, const RowMatrixX3d& points,
                                const CloudMap& cloud, const std::vector<int>& sources,
                                const std::vector<int>& path_queries, CurveReport& report);

// Appends `curves` to `sets` (one CurveSet per kind, named as curves.h's curve_node_name) and to
// the --curves-json document `doc` ({"curves": [...]}) under mesh index `mesh` and `mesh_name`.
void collect_curves(const std::vector<Curve>& curves, int mesh, const std::string& mesh_name,
                    std::vector<CurveSet>& sets, nlohmann::json& doc);

}  // namespace agmap
