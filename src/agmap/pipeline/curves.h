// The bake's curve stage: which curves the settings ask for, extracted from a mesh's AG map
// (and, for ridges and valleys, from f2 maps of their own), and their JSON form.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "agmap/extract/curve.h"
#include "agmap/geometry/curvature.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/settings.h"
#include "agmap/solver/ag_map.h"

namespace agmap {

bool wants_curves(const BakeSettings& settings);

// path_queries: welded vertices of this mesh to trace paths from (--path-from); sources: the
// welded sources the map was solved from; curvature: needed for ridges and valleys (else null).
// `report` receives the pieces and length per kind and the ridge/valley seeds.
std::vector<Curve> bake_curves(const BakeSettings& settings, const Surface& surface,
                               const AGMap& map, const std::vector<int>& sources,
                               const std::vector<int>& path_queries, const Curvature* curvature,
                               const SolverOptions& solver_options, CurveReport& report);

// The glTF node each kind goes into: AG_paths, AG_isocontours, AG_offsets, AG_medial_axis,
// AG_ridges, AG_valleys.
const char* curve_node_name(CurveKind kind);

// --curves-json: {"curves": [{"kind", "mesh", "mesh_name", "closed", "points", "values", "level"
// or "source" where they apply}]}
nlohmann::json curve_json(const Curve& curve, int mesh, const std::string& mesh_name);

}  // namespace agmap
