// Turns the bake's source options (input vertices, points, the boundary, a painted attribute)
// into welded source vertices of each mesh.
#pragma once
#include <vector>

#include "agmap/io/asset.h"
#include "agmap/pipeline/settings.h"

namespace agmap {

struct SourceSets {
  std::vector<std::vector<int>> per_mesh;  // welded source vertices, one list per asset.meshes entry
};

// Throws agmap::Error naming the input when no source is given or one is out of range.
SourceSets resolve_sources(const Asset& asset, const BakeSettings& settings);

// The mesh and welded vertex of an input vertex (the numbering --source-vertex uses).
struct WeldedVertex {
  int mesh = -1;
  int vertex = -1;  // -1 where the input vertex is referenced by no triangle
};
WeldedVertex welded_vertex(const Asset& asset, long long input_vertex);

}  // namespace agmap
