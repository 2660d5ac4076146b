// Test helper: an OBJ read straight with tinyobjloader (io/ is written separately), as a welded
// surface (OBJ position indices) with per-corner UVs flipped to glTF's v-down convention.
// Include from exactly one translation unit per test executable: it compiles tinyobjloader.
#pragma once
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#include <stdexcept>
#include <string>

#include "agmap/mesh/surface.h"

namespace agmap::test {

struct ObjMesh {
  Surface surface;
  Eigen::MatrixX2d corner_uv;  // 3*#F x 2, (u, 1 - v_obj); empty when the file has no UVs
};

inline ObjMesh load_obj_mesh(const std::string& path) {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, path.c_str(), nullptr, true))
    throw std::runtime_error(path + ": " + err);
  ObjMesh m;
  const int nv = static_cast<int>(attrib.vertices.size() / 3);
  m.surface.V.resize(nv, 3);
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k) m.surface.V(v, k) = attrib.vertices[3 * v + k];
  size_t nf = 0;
  for (const auto& s : shapes) nf += s.mesh.indices.size() / 3;
  m.surface.F.resize(static_cast<Eigen::Index>(nf), 3);
  const bool has_uv = !attrib.texcoords.empty();
  if (has_uv) m.corner_uv.resize(3 * static_cast<Eigen::Index>(nf), 2);
  Eigen::Index f = 0;
  for (const auto& s : shapes)
    for (size_t i = 0; i + 2 < s.mesh.indices.size(); i += 3, ++f)
      for (int k = 0; k < 3; ++k) {
        const auto& idx = s.mesh.indices[i + k];
        m.surface.F(f, k) = idx.vertex_index;
        if (has_uv) {
          if (idx.texcoord_index < 0) throw std::runtime_error(path + ": a corner without UV");
          m.corner_uv(3 * f + k, 0) = attrib.texcoords[2 * idx.texcoord_index];
          m.corner_uv(3 * f + k, 1) = 1.0 - attrib.texcoords[2 * idx.texcoord_index + 1];
        }
      }
  return m;
}

}  // namespace agmap::test
