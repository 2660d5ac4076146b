// Reading a vertex attribute of the input by name (e.g. a painted `_SOURCE` mask), so that the
// pipeline can take sources from it.
#pragma once
#include <string>
#include <vector>

#include "agmap/io/asset.h"

namespace agmap {

// For every asset.meshes entry, the attribute's first component at each input vertex of that
// mesh (MeshSurface::welded_of_input order), NaN on primitives that lack it; normalized integer
// attributes are mapped to [0, 1] (or [-1, 1]). Throws agmap::Error naming the file for an OBJ
// (no vertex attributes) and, unless `found` is given (then set), when no triangle primitive has
// the attribute.
std::vector<std::vector<double>> vertex_attribute(const Asset& asset, const std::string& name,
                                                  bool* found = nullptr);

// The same for every Asset::point_primitives entry: the first component at each of its points,
// NaN where the primitive lacks the attribute; `found` says whether any has it.
std::vector<std::vector<double>> point_attribute(const Asset& asset, const std::string& name,
                                                 bool& found);

}  // namespace agmap
