// The POINTS primitives of a glTF as the clouds a bake solves on (paper Section 6.4), and their
// bake: per cloud cloud_ag_map (bake_points.h), the values handed back to each primitive as
// stored. Used for points-only files (bake_gltf_points) and beside the meshes of mixed files.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "agmap/io/asset.h"
#include "agmap/pipeline/parts.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/settings.h"

namespace agmap {

// One cloud: the points of one or more POINTS primitives, in one coordinate frame.
struct GltfCloud {
  std::string name;               // for messages and the report
  std::vector<int> members;       // indices into Asset::point_primitives, in order
  std::vector<int> first_row;     // row in P of each member's first point
  RowMatrixX3d P;                 // #P x 3 the members' points, stacked in member order
  RowMatrixX3d N;                 // #P x 3 unit normals when every member has NORMAL, else empty (estimated)
  bool world = false;             // P in world coordinates (node transforms applied), else mesh-local
};

// Groups asset.point_primitives by `grouping` (settings.h). scene: every primitive in one cloud,
// each point moved by the world transform of the node instancing its mesh (a mesh no scene node
// instances stays mesh-local), normals by that transform's inverse transpose; a mesh instanced by
// several nodes throws agmap::Error naming `file` (its points would be in two places: use mesh or
// primitive). mesh: one cloud per glTF mesh, mesh-local. primitive: one cloud per primitive.
std::vector<GltfCloud> gltf_clouds(const Asset& asset, PointCloudGrouping grouping, const std::string& file);

// The cloud and row of point `point` of the POINTS numbering (PointPrimitive::first_point + i);
// {-1, -1} when out of range.
struct CloudRow {
  int cloud = -1;
  int row = -1;
};
CloudRow cloud_row(const Asset& asset, const std::vector<GltfCloud>& clouds, long long point);

struct GltfCloudsBake {
  std::vector<PointOutputs> outputs;  // one per Asset::point_primitives entry
  std::vector<double> values;         // every point in the POINTS numbering; inf where unreached
  // With curves asked for (curves.h wants_curves): per cloud with a source, its curves, in the
  // cloud's frame (world: root nodes; mesh-local: under the mesh's nodes; io/asset.h PointCurves),
  // and their --curves-json entries: curve_json with "cloud" (index into the clouds, as the
  // report's "cloud"), "cloud_name", "coordinates" ("world" or "mesh-local") and "primitives"
  // ([{"mesh", "primitive"}]) instead of "mesh" and "mesh_name"; "source" and "start" are point
  // numbers in the input numbering (triangle vertices, then points).
  std::vector<PointCurves> curves;
  nlohmann::json curves_json = nlohmann::json::array();
  nlohmann::json report = nlohmann::json::array();  // one entry per cloud (as bake's "meshes" entries)
  int two_sheet_points = 0;
  StageSeconds seconds;  // summed over the clouds; clouds set
  std::vector<Coverage> coverage;  // one per cloud, for the unreached warning (parts.h)
};

// The map on every cloud with a source (sources: per cloud, rows of P), the others unreached;
// _AG_DISTANCE (FLOAT) and _AG_REACHED (UNSIGNED_BYTE) for every POINTS primitive, with
// --write-curvature _AG_KMIN/_AG_KMAX and with --direction-attribute _AG_DIRECTION (in the cloud's
// frame). Prints the two-sheet warning (one line for all clouds). Curves as GltfCloudsBake::curves
// (path_queries: per cloud, rows to trace --path-from paths from; empty: none); --ridges and
// --valleys are not made on clouds: one warning line when a cloud with a source is skipped for
// them. Throws agmap::Error naming settings.input on bad input (cloud_ag_map).
GltfCloudsBake bake_gltf_clouds(const BakeSettings& settings, const Asset& asset, const std::vector<GltfCloud>& clouds,
                                const std::vector<std::vector<int>>& sources,
                                const std::vector<std::vector<int>>& path_queries, const ProgressCallback& progress = {});

}  // namespace agmap
