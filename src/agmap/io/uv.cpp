// mesh_uv: the triangles and TEXCOORD_k of each triangle primitive, read again from the document
// in the order load_gltf unrolled them (so triangle t here is triangle t of the loader), and
// uv_copy_split: the vertex copies a new per-corner UV set needs.
#include "agmap/io/uv.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <tuple>

#include "agmap/error.h"
#include "agmap/io/accessor.h"
#include "agmap/io/document.h"

namespace agmap {

namespace {

PrimitiveUV gltf_primitive_uv(const AssetDocument& doc, const MeshSurface& m,
                              const PrimitiveRange& pr, int uv_set, bool& has_set) {
  const tinygltf::Primitive& prim = doc.model.meshes[m.mesh].primitives[pr.primitive];
  const std::string who =
      doc.path + ": mesh " + std::to_string(m.mesh) + " primitive " + std::to_string(pr.primitive);
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  std::vector<int> idx;
  if (prim.indices >= 0) {
    for (double x : read_accessor(doc, prim.indices, false)) idx.push_back(static_cast<int>(x));
  } else {
    for (int i = 0; i < pr.vertex_count; ++i) idx.push_back(i);
  }
  for (int i : idx)
    if (i < 0 || i >= pr.vertex_count)
      throw Error(who + ": index " + std::to_string(i) + " is out of range");
  const std::vector<int> tri = unroll_triangles(idx, mode);
  PrimitiveUV out;
  out.primitive = pr.primitive;
  const int nt = static_cast<int>(tri.size() / 3);
  out.triangles.resize(nt, 3);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) out.triangles(t, k) = tri[3 * t + k];
  has_set = false;
  if (uv_set < 0) return out;
  auto it = prim.attributes.find("TEXCOORD_" + std::to_string(uv_set));
  if (it == prim.attributes.end()) return out;
  const int acc = it->second;
  if (acc < 0 || acc >= static_cast<int>(doc.model.accessors.size()) ||
      doc.model.accessors[acc].type != TINYGLTF_TYPE_VEC2 ||
      static_cast<int>(doc.model.accessors[acc].count) != pr.vertex_count)
    throw Error(who + ": TEXCOORD_" + std::to_string(uv_set) +
                " is not a VEC2 accessor with one element per vertex");
  const std::vector<double> uv = read_accessor(doc, acc);
  out.corner_uv.resize(3 * nt, 2);
  for (int c = 0; c < 3 * nt; ++c) {
    out.corner_uv(c, 0) = uv[2 * tri[c]];
    out.corner_uv(c, 1) = uv[2 * tri[c] + 1];
  }
  has_set = true;
  return out;
}

}  // namespace

MeshUV mesh_uv(const Asset& asset, int mesh, int uv_set) {
  if (!asset.document) throw Error(asset.path + ": the asset has no loaded document");
  if (mesh < 0 || mesh >= static_cast<int>(asset.meshes.size()))
    throw Error(asset.path + ": mesh " + std::to_string(mesh) + " does not exist");
  const AssetDocument& doc = *asset.document;
  const MeshSurface& m = asset.meshes[mesh];
  MeshUV out;
  if (doc.kind == AssetDocument::Kind::obj) {
    const ObjData& obj = doc.obj;
    PrimitiveUV p;
    const int nt = static_cast<int>(obj.corners.size() / 3);
    p.triangles.resize(nt, 3);
    bool all = uv_set == 0 && nt > 0;
    for (int c = 0; c < 3 * nt; ++c) {
      p.triangles(c / 3, c % 3) = obj.corners[c][0];
      all = all && obj.corners[c][1] >= 0;
    }
    if (all) {
      p.corner_uv.resize(3 * nt, 2);
      for (int c = 0; c < 3 * nt; ++c) {
        p.corner_uv(c, 0) = obj.texcoords[2 * obj.corners[c][1]];
        p.corner_uv(c, 1) =
            1.0 - obj.texcoords[2 * obj.corners[c][1] + 1];  // OBJ's v points up, glTF's down
      }
    }
    out.complete = all;
    out.primitives.push_back(std::move(p));
    return out;
  }
  out.complete = uv_set >= 0;
  for (const PrimitiveRange& pr : m.primitives) {
    bool has = false;
    out.primitives.push_back(gltf_primitive_uv(doc, m, pr, uv_set, has));
    out.complete = out.complete && has;
  }
  return out;
}

UVCopySplit uv_copy_split(const RowMatrixX3i& triangles, const Eigen::MatrixX2d& corner_uv,
                          int vertex_count) {
  const int nc = static_cast<int>(triangles.rows()) * 3;
  if (corner_uv.rows() != nc || corner_uv.cols() != 2)
    throw Error("uv_copy_split: " + std::to_string(corner_uv.rows()) + " corner UVs for " +
                std::to_string(nc) + " corners");
  UVCopySplit s;
  s.vertex_of_corner.resize(nc);
  s.original_vertex.resize(vertex_count);
  for (int v = 0; v < vertex_count; ++v) s.original_vertex[v] = v;
  std::vector<std::array<double, 2>> uv(vertex_count, {0.0, 0.0});
  std::vector<char> used(vertex_count, 0);
  std::map<std::tuple<int, std::uint64_t, std::uint64_t>, int>
      copy_of;  // (vertex, u bits, v bits) -> output vertex
  auto bits = [](double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, 8);
    return b;
  };
  for (int c = 0; c < nc; ++c) {
    const int v = triangles(c / 3, c % 3);
    if (v < 0 || v >= vertex_count)
      throw Error("uv_copy_split: vertex " + std::to_string(v) + " is out of range");
    const double cu = corner_uv(c, 0), cv = corner_uv(c, 1);
    const auto key = std::make_tuple(v, bits(cu), bits(cv));
    auto it = copy_of.find(key);
    if (it != copy_of.end()) {
      s.vertex_of_corner[c] = it->second;
      continue;
    }
    int out_vertex;
    if (!used[v]) {
      used[v] = 1;
      out_vertex = v;
      uv[v] = {cu, cv};
    } else {
      out_vertex = static_cast<int>(s.original_vertex.size());
      s.original_vertex.push_back(v);
      uv.push_back({cu, cv});
    }
    copy_of.emplace(key, out_vertex);
    s.vertex_of_corner[c] = out_vertex;
  }
  s.added = static_cast<int>(s.original_vertex.size()) - vertex_count;
  s.vertex_uv.resize(static_cast<Eigen::Index>(uv.size()), 2);
  for (size_t i = 0; i < uv.size(); ++i) s.vertex_uv(i, 0) = uv[i][0], s.vertex_uv(i, 1) = uv[i][1];
  return s;
}

}  // namespace agmap
