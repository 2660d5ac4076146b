// The POINTS primitives of a glTF as the clouds a bake solves on (paper Section 6.4): each cloud
// becomes a part (part.h) of its own, in points-only files and beside the meshes of mixed files.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agmap/io/asset.h"
#include "agmap/pipeline/parts.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/settings.h"

namespace agmap {

// One cloud: the points of one or more POINTS primitives, in one coordinate frame.
struct GltfCloud {
  std::string name;            // for messages and the report
  std::vector<int> members;    // indices into Asset::point_primitives, in order
  std::vector<int> first_row;  // row in P of each member's first point
  RowMatrixX3d P;              // #P x 3 the members' points, stacked in member order
  RowMatrixX3d N;      // #P x 3 unit normals when every member has NORMAL, else empty (estimated)
  bool world = false;  // P in world coordinates (node transforms applied), else mesh-local
};

// Groups asset.point_primitives by `grouping` (settings.h). scene: every primitive in one cloud,
// each point moved by the world transform of the node instancing its mesh (a mesh no scene node
// instances stays mesh-local), normals by that transform's inverse transpose; a mesh instanced by
// several nodes throws agmap::Error naming `file` (its points would be in two places: use mesh or
// primitive). mesh: one cloud per glTF mesh, mesh-local. primitive: one cloud per primitive.
std::vector<GltfCloud> gltf_clouds(const Asset& asset, PointCloudGrouping grouping,
                                   const std::string& file);

// The cloud and row of point `point` of the POINTS numbering (PointPrimitive::first_point + i);
// {-1, -1} when out of range.
struct CloudRow {
  int cloud = -1;
  int row = -1;
};
CloudRow cloud_row(const Asset& asset, const std::vector<GltfCloud>& clouds, long long point);

}  // namespace agmap
