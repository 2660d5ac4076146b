// The bake's curve stage: which curves the settings ask for, extracted from a mesh's AG map
// (and, for ridges and valleys, from f2 maps of their own), and their JSON form.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "agmap/extract/curve.h"
#include "agmap/geometry/curvature.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/settings.h"
#include "agmap/solver/ag_map.h"

namespace agmap {

bool wants_curves(const BakeSettings& settings);

// What a mesh bake has computed already that the ridge and valley f2 maps can take instead of
// computing it again (each may be null): the vertex normals the speeds are built with
// (vertex_normals(surface), #V x 3), and the TI solver's rows (the bake's main map solved on them;
// the one f2 solver that ridges and valleys share takes them over: moved from). Outputs do not
// depend on whether they are given.
struct FeatureInputs {
  const RowMatrixX3d* normals = nullptr;
  Neighbourhoods* rows = nullptr;
};

// path_queries: welded vertices of this mesh to trace paths from (--path-from); sources: the
// welded sources the map was solved from; curvature: needed for ridges and valleys (else null).
// `report` receives the pieces and length per kind and the ridge/valley seeds. Ridges and valleys
// solve one f2 map each on one shared AGMapSolver.
std::vector<Curve> bake_curves(const BakeSettings& settings, const Surface& surface,
                               const AGMap& map, const std::vector<int>& sources,
                               const std::vector<int>& path_queries, const Curvature* curvature,
                               const SolverOptions& solver_options, CurveReport& report,
                               FeatureInputs reuse = {});

// The glTF node each kind goes into: AG_paths, AG_isocontours, AG_offsets, AG_medial_axis,
// AG_ridges, AG_valleys.
const char* curve_node_name(CurveKind kind);

// --curves-json: {"curves": [{"kind", "mesh", "mesh_name", "closed", "points", "values", "level"
// or "source" where they apply}]}
nlohmann::json curve_json(const Curve& curve, int mesh, const std::string& mesh_name);

}  // namespace agmap
