// Inside io/ only: what load_asset keeps of the input so that write_asset can give all of it back.
// For glTF the original JSON is kept as parsed (every property, extension and extra, in order) with
// the bytes of every buffer; tinygltf's model is used to read accessors. For OBJ the file's data.
#pragma once
#include <tiny_gltf.h>

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agmap/io/asset.h"

namespace agmap {

struct ObjData {
  RowMatrixX3d positions;                   // the file's `v` lines in order
  std::vector<double> normals;              // `vn`, 3 per entry
  std::vector<double> texcoords;            // `vt`, 2 per entry
  std::vector<std::array<int, 3>> corners;  // 3 per triangle: (v, vt, vn), -1 where absent
};

struct AssetDocument {
  enum class Kind { gltf, obj } kind = Kind::gltf;
  std::string path;
  std::string base_dir;  // folder of the input, for external URIs

  // glTF
  nlohmann::ordered_json json;  // the input's JSON, untouched
  tinygltf::Model model;
  std::vector<std::vector<unsigned char>> buffers;  // bytes of json["buffers"][i]
  // Accessors that the input stores Draco-compressed, decoded into the accessor's own
  // componentType and type, tightly packed.
  std::map<int, std::vector<unsigned char>> decoded_accessors;
  std::vector<std::pair<int, int>> draco_primitives;  // (mesh, primitive) pairs decoded

  // OBJ
  ObjData obj;
};

// %XX escapes of a relative URI, as glTF allows them in file names.
inline std::string url_decode(const std::string& s) {
  auto hex = [](char c) {
    return c >= '0' && c <= '9'   ? c - '0'
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                  : -1;
  };
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// Shared by the loaders: weld one mesh's input vertices and fill its stats and topology.
MeshSurface make_mesh_surface(const std::string& name, int mesh, const RowMatrixX3d& positions,
                              const RowMatrixX3i& triangles, std::vector<PrimitiveRange> primitives,
                              const LoadOptions& options);

Asset load_obj(const std::string& path, const LoadOptions& options);
Asset load_gltf(const std::string& path, const LoadOptions& options);

}  // namespace agmap
