// What `agmap inspect` shows of a loaded asset: its meshes and primitives, vertex and face counts,
// welded counts, components, boundary loops, non-manifold edges and vertices, UV sets.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "agmap/io/asset.h"

namespace agmap {

// {"file", "format": "gltf"|"glb"|"obj", "input_vertices", "counts": {nodes, meshes, materials,
//  textures, images, animations, skins, cameras}, "extensions_used", "extensions_required",
//  "meshes": [{"mesh", "name", "input_vertices", "input_triangles", "welded_vertices",
//   "welded_faces", "degenerate_faces", "unreferenced_vertices", "components", "boundary_loops",
//   "boundary_edges", "nonmanifold_edges", "nonmanifold_vertices", "uv_sets", "weld_tolerance",
//   "primitives": [{"primitive", "mode", "vertices", "indexed", "attributes"}]}],
//  "other_primitives": [{"mesh", "primitive", "mode"}]}   (points and lines, carried through)
nlohmann::json inspect_json(const Asset& asset);

// The same as a few human-readable lines.
std::string inspect_text(const Asset& asset);

}  // namespace agmap
