// Turns the bake's source options (input vertices, points, the boundary, a painted attribute)
// into welded source vertices of each mesh.
#pragma once
#include <vector>

#include "agmap/io/asset.h"
#include "agmap/pipeline/gltf_clouds.h"
#include "agmap/pipeline/settings.h"

namespace agmap {

struct SourceSets {
  std::vector<std::vector<int>>
      per_mesh;  // welded source vertices, one list per asset.meshes entry
  std::vector<std::vector<int>>
      per_cloud;  // rows of GltfCloud::P, one list per cloud (when clouds are given)
};

// Throws agmap::Error naming the input when no source is given or one is out of range. With
// `clouds` (gltf_clouds of the asset's POINTS primitives), --source-vertex numbers past the
// triangle vertices are points of those clouds and --source-point takes the nearest of every mesh
// vertex (mesh-local) and every cloud point (the cloud's coordinates); without, points are refused.
// --source-per-part adds a source to every part of a mesh without one (parts.h; not with
// --as-points, whose parts are the clouds' and come from their neighbourhoods in cloud_ag_map).
SourceSets resolve_sources(const Asset& asset, const BakeSettings& settings,
                           const std::vector<GltfCloud>* clouds = nullptr);

// --path-from, by surface: welded vertices per asset.meshes entry and rows of GltfCloud::P per
// cloud. Numbers are the input numbering (triangle vertices, then points, as --source-vertex and
// inspect).
struct PathQueries {
  std::vector<std::vector<int>> per_mesh;
  std::vector<std::vector<int>> per_cloud;
};

// Throws agmap::Error naming the input for a number that is neither a vertex on a triangle nor a
// point, and for one whose mesh or cloud has no source (its map is unreached there).
PathQueries resolve_path_queries(const Asset& asset, const BakeSettings& settings,
                                 const SourceSets& sources, const std::vector<GltfCloud>& clouds);

// The mesh and welded vertex of an input vertex (the numbering --source-vertex uses).
struct WeldedVertex {
  int mesh = -1;
  int vertex = -1;  // -1 where the input vertex is referenced by no triangle
};
WeldedVertex welded_vertex(const Asset& asset, long long input_vertex);

}  // namespace agmap
