// Inside io/ only: the references between a glTF's top-level objects (a node's mesh, a
// primitive's accessors, a material's textures, ...), and the clean-up of an output before it is
// written: what agmap wrote into an earlier output is taken out again (a re-bake replaces it), and
// what only a dropped object referenced (the compressed buffer view of a decoded Draco primitive,
// the accessors of a replaced attribute) is removed, every index renumbered and the binary buffer
// repacked with the bytes of the views that stay.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace agmap {

// True when `json` is a glTF that agmap wrote (asset.extras.agmap or extras.agmap is an object).
bool written_by_agmap(const nlohmann::ordered_json& json);

// The accessor names of the TEXCOORD sets agmap makes: "AG_atlas" (a UV atlas) and
// "AG_map_texcoord" (--map-texcoord).
bool agmap_texcoord_name(const std::string& accessor_name);

// Takes agmap's earlier outputs out of `json` (a copy of an agmap output): every primitive
// attribute whose name starts with "_AG_" and agmap's TEXCOORD sets (agmap_texcoord_name), and
// (listed in `drop`, to be removed by compact_gltf) the nodes, meshes, materials, textures and
// images whose names start with "AG_" (curve nodes and meshes, the embedded texture, its preview
// mesh, node and material). A node with children of its own is kept.
struct GltfDrop {
  std::vector<int> nodes, meshes, materials, textures, images;
};
GltfDrop strip_agmap_outputs(nlohmann::ordered_json& json);

// Removes from `json` the objects listed in `drop` and every object that `input` (the document
// `json` was copied from) referenced but nothing in `json` references any more, repeated until
// nothing changes; renumbers every reference and moves the bytes of the remaining buffer views of
// buffer 0 together in `bin` (each view keeps its offset modulo 16, so every accessor stays
// aligned). Objects the input held without referencing them stay. KHR_materials_unlit leaves
// extensionsUsed when no material is unlit any more. Does nothing and returns false
// when the document uses an extension whose references it does not know (they could point at a
// renumbered object).
bool compact_gltf(nlohmann::ordered_json& json, std::vector<unsigned char>& bin,
                  const nlohmann::ordered_json& input, const GltfDrop& drop);

// Takes `name` out of extensionsUsed and extensionsRequired (each removed when it empties).
void drop_extension_name(nlohmann::ordered_json& json, const std::string& name);

}  // namespace agmap
