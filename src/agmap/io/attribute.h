// Reading a vertex attribute of the input by name (e.g. a painted `_SOURCE` mask), so that the
// pipeline can take sources from it.
#pragma once
#include <string>
#include <vector>

#include "agmap/io/asset.h"

namespace agmap {

// For every asset.meshes entry, the attribute's first component at each input vertex of that
// mesh (MeshSurface::welded_of_input order), NaN on primitives that lack it; normalized integer
// attributes are mapped to [0, 1] (or [-1, 1]). Throws agmap::Error naming the file when no
// triangle primitive has the attribute (OBJ files have none).
std::vector<std::vector<double>> vertex_attribute(const Asset& asset, const std::string& name);

}  // namespace agmap
