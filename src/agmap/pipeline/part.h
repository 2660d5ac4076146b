// A part: what one solve runs on, a mesh (welded triangles) or a cloud (points, with or without
// normals), and the one function that bakes it: speed, solve, curves, attributes, report entry.
// Every input kind becomes parts (pipeline/bake.cpp): a glTF or OBJ mesh, a glTF POINTS cloud,
// a PLY cloud, a mesh's welded vertices with --as-points. The mesh/cloud branch is in the
// neighbourhood and normal step only (bake_part: ag_map on the triangles, or cloud_ag_map).
#pragma once
#include <string>
#include <vector>

#include "agmap/extract/curve.h"
#include "agmap/io/asset.h"
#include "agmap/mesh/surface.h"
#include "agmap/pipeline/parts.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/settings.h"

namespace agmap {

enum class PartKind { mesh, cloud };

struct Part {
  PartKind kind = PartKind::mesh;
  std::string name;     // the report's "name" and the curves' "mesh_name" ("Duck", "scene POINTS")
  std::string label;    // in messages: "mesh 'Duck'", "cloud 'scene POINTS'"
  std::string context;  // prefix of error messages: the input, or "input (name)" for a cloud
  Surface surface;      // V: #V x 3 welded vertices or points; F: a mesh's #F x 3 triangles (a
                        // cloud's are empty: its faces, if any, are not solved on)
  RowMatrixX3d N;       // cloud: #V x 3 unit normals of the input, or empty to estimate them
};

// What a part's bake gives back, per row of Part::surface.V.
struct PartBake {
  bool solved = false;               // false: no source, every value unreached
  std::vector<double> distance;      // +inf where unreached
  RowMatrixX3d direction;            // #V x 3 (--direction-attribute), else empty
  RowMatrixX3d curvature;            // #V x 3 k_min, k_max, 0 (--write-curvature), else empty
  RowMatrixX3d curvature_direction;  // #V x 3 the direction of k_max (--write-curvature)
  std::vector<int> sources;          // the sources solved from (with --source-per-part's)
  std::vector<Curve> curves;         // in the coordinates of V
  PartReport report;  // the report entry (bake() adds the identity; report.coverage is Coverage)
  StageSeconds seconds;
  int two_sheet_points = 0;  // clouds: geometry/sheets.h
  double h_max = 0;          // clouds: for the two-sheet warning
};

// Bakes one part from `sources` (rows of V) with `path_queries` (rows of V to trace --path-from
// paths from); progress runs from progress_from to progress_to of the whole bake. A part without a
// source (and without --source-per-part) is returned unreached. Ridges and valleys are made on
// meshes only. Throws agmap::Error naming part.context on bad input.
PartBake bake_part(const BakeSettings& settings, const Part& part, const std::vector<int>& sources,
                   const std::vector<int>& path_queries, const ProgressCallback& progress,
                   double progress_from, double progress_to);

// The vertex attributes of a baked part, per row of V, in the order every output has them:
// _AG_DISTANCE, _AG_REACHED, with --write-curvature _AG_KMIN, _AG_KMAX, _AG_KDIR_MAX, with
// --direction-attribute _AG_DIRECTION.
std::vector<VertexAttribute> part_attributes(const PartBake& baked);

}  // namespace agmap
