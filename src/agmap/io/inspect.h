// What `agmap inspect` shows of a loaded asset: its meshes and primitives, vertex and face counts,
// welded counts, components, boundary loops, non-manifold edges and vertices, UV sets.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "agmap/io/asset.h"
#include "agmap/io/point_cloud.h"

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

// A PLY file: {"file", "format": "ply", "encoding": "ascii"|"binary", "points", "normals",
//  "elements": [{"name", "count", "properties": ["x", ...]}]} (the header's elements, e.g. vertex
//  and face, with their property names) and the same as text.
nlohmann::json inspect_ply_json(const PlyAsset& ply);
std::string inspect_ply_text(const PlyAsset& ply);

}  // namespace agmap
