// The JSON of a glTF file as tests read it: a .gltf's text or a GLB's JSON chunk, in key order.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace agmap::test {

// The glTF JSON of `path` (.glb: its first chunk; anything else: the whole file), parsed with
// keys in file order. Throws std::runtime_error when the file cannot be read.
nlohmann::ordered_json read_gltf_json(const std::string& path);

// Writes to `copy` the GLB `glb` with its JSON chunk replaced by `doc` (padded with spaces to 4
// bytes) and its BIN chunk as it was. Returns `copy`.
std::string write_glb_with_json(const std::string& glb, const nlohmann::ordered_json& doc,
                                const std::string& copy);

}  // namespace agmap::test
