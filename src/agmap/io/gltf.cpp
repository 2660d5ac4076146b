// glTF 2.0 loading through tinygltf. The JSON is also kept as parsed (nlohmann, key order kept) so
// the writer can give back every property it does not touch; tinygltf supplies the buffers (.bin,
// data: URIs, the GLB BIN chunk) and the parsed accessors. Images are not decoded.
//
// Input-vertex numbering: every mesh in order, then each of its triangle primitives (TRIANGLES,
// TRIANGLE_STRIP, TRIANGLE_FAN) in order, its POSITION accessor's vertices as stored. Other
// primitives (points, lines) are carried through untouched and take no numbers there; POINTS
// primitives are also read into Asset::point_primitives, numbered after every triangle vertex.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <limits>
#include <tuple>

#include "agmap/error.h"
#include "agmap/io/accessor.h"
#include "agmap/io/document.h"
#include "agmap/io/draco.h"
#include "agmap/io/file.h"
#include "agmap/io/gltf_refs.h"
#include "agmap/io/limits.h"

namespace agmap {

namespace fs = std::filesystem;

namespace {

std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  std::string out;
  for (char c : s) {
    if (c == '\n' || c == '\r') {
      if (!out.empty() && out.back() != ' ') out += "; ";
    } else {
      out += c;
    }
  }
  return out;
}

// tinygltf decodes no image: the bytes stay where they are (file, data: URI, buffer view) and
// the writer copies them as they are.
bool keep_image_undecoded(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                          const unsigned char*, int, void*) {
  return true;
}

// A node's own transform (glTF: `matrix`, column-major, or T * R * S).
Eigen::Matrix4d node_matrix(const tinygltf::Node& node) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[4 * c + r];
    return m;
  }
  if (node.scale.size() == 3)
    m.topLeftCorner<3, 3>() =
        Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]).asDiagonal();
  if (node.rotation.size() == 4) {
    const Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1],
                               node.rotation[2]);
    m.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix() * m.topLeftCorner<3, 3>();
  }
  if (node.translation.size() == 3)
    m.topRightCorner<3, 1>() << node.translation[0], node.translation[1], node.translation[2];
  return m;
}

// For every POINTS primitive: how many nodes of the scene instance its mesh, and the world
// transform of the first (depth-first from the scene's roots, in order). A cycle or a node reached
// twice is not walked again.
void place_point_primitives(const tinygltf::Model& model, std::vector<PointPrimitive>& points) {
  if (points.empty() || model.scenes.empty()) return;
  const int scene =
      model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size())
          ? model.defaultScene
          : 0;
  const int nn = static_cast<int>(model.nodes.size());
  std::vector<int> instances(model.meshes.size(), 0);
  std::vector<Eigen::Matrix4d> world(model.meshes.size(), Eigen::Matrix4d::Identity());
  std::vector<char> seen(nn, 0);
  std::vector<std::pair<int, Eigen::Matrix4d>> stack;
  const auto& roots = model.scenes[scene].nodes;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it)
    stack.emplace_back(*it, Eigen::Matrix4d::Identity());
  while (!stack.empty()) {
    auto [n, parent] = stack.back();
    stack.pop_back();
    if (n < 0 || n >= nn || seen[n]) continue;
    seen[n] = 1;
    const tinygltf::Node& node = model.nodes[n];
    const Eigen::Matrix4d m = parent * node_matrix(node);
    if (node.mesh >= 0 && node.mesh < static_cast<int>(model.meshes.size()) &&
        instances[node.mesh]++ == 0)
      world[node.mesh] = m;
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, m);
  }
  for (PointPrimitive& pp : points) {
    pp.instances = instances[pp.mesh];
    pp.world = world[pp.mesh];
  }
}

uint32_t read_u32(const unsigned char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// Checks the GLB container before tinygltf sees it, for messages that say what is wrong.
std::string glb_json_chunk(const std::string& path, const std::vector<unsigned char>& bytes) {
  auto fail = [&](const std::string& problem) { return Error(path + ": " + problem); };
  if (bytes.size() < 20)
    throw fail("truncated GLB: " + std::to_string(bytes.size()) + " bytes, too short for a header");
  const uint32_t version = read_u32(&bytes[4]), length = read_u32(&bytes[8]);
  if (version != 2)
    throw fail("GLB version " + std::to_string(version) + ", only glTF 2.0 is supported");
  if (length > bytes.size())
    throw fail("truncated GLB: the header says " + std::to_string(length) +
               " bytes, the file has " + std::to_string(bytes.size()));
  const uint32_t json_len = read_u32(&bytes[12]), json_type = read_u32(&bytes[16]);
  if (json_type != 0x4E4F534Au) throw fail("bad GLB: the first chunk is not JSON");
  if (static_cast<uint64_t>(json_len) + 20 > length)
    throw fail("truncated GLB: the JSON chunk runs past the end of the file");
  uint64_t pos = 20 + static_cast<uint64_t>(json_len);
  if (pos + 8 <= length) {
    const uint32_t bin_len = read_u32(&bytes[pos]);
    if (pos + 8 + bin_len > length)
      throw fail("truncated GLB: the BIN chunk runs past the end of the file");
  }
  return std::string(reinterpret_cast<const char*>(&bytes[20]), json_len);
}

// The same GLB with another JSON chunk (padded with spaces to 4 bytes).
std::vector<unsigned char> rebuild_glb(const std::vector<unsigned char>& glb, std::string json) {
  while (json.size() % 4) json += ' ';
  const uint32_t old_json_len = read_u32(&glb[12]);
  const uint32_t length = read_u32(&glb[8]);
  const size_t rest = 20 + static_cast<size_t>(old_json_len);
  std::vector<unsigned char> out(glb.begin(), glb.begin() + 12);
  auto put = [&](uint32_t v) {
    unsigned char b[4];
    std::memcpy(b, &v, 4);
    out.insert(out.end(), b, b + 4);
  };
  put(static_cast<uint32_t>(json.size()));
  put(0x4E4F534Au);
  out.insert(out.end(), json.begin(), json.end());
  if (rest < length) out.insert(out.end(), glb.begin() + rest, glb.begin() + length);
  const uint32_t total = static_cast<uint32_t>(out.size());
  std::memcpy(&out[8], &total, 4);
  return out;
}

bool is_triangle_mode(int mode) {
  return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
         mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

}  // namespace

Asset load_gltf(const std::string& path, const LoadOptions& options) {
  auto fail = [&](const std::string& problem) { return Error(path + ": " + problem); };
  std::vector<unsigned char> bytes;
  if (!read_whole_file(path, bytes)) throw fail("cannot be opened for reading");
  if (bytes.empty()) throw fail("empty file");
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  const std::string json_text =
      binary ? glb_json_chunk(path, bytes)
             : std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());

  auto doc = std::make_shared<AssetDocument>();
  doc->kind = AssetDocument::Kind::gltf;
  doc->path = path;
  doc->base_dir = fs::path(path).parent_path().string();
  check_json_depth(path, json_text, "the glTF JSON");
  try {
    doc->json = nlohmann::ordered_json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    std::string what = one_line(e.what());
    if (what.rfind("[json.exception.", 0) == 0 && what.find("] ") != std::string::npos)
      what = what.substr(what.find("] ") + 2);
    throw fail("bad JSON: " + what);
  }
  if (!doc->json.is_object()) throw fail("bad JSON: the top level is not an object");
  if (!doc->json.contains("asset") || !doc->json["asset"].is_object())
    throw fail("not glTF: no 'asset' object");
  const auto& ver = doc->json["asset"].value("version", std::string());
  if (ver.rfind("2.", 0) != 0) throw fail("glTF version '" + ver + "' is not supported (only 2.x)");
  // Buffers compressed with meshopt have no plain bytes for tinygltf to read (it would report a
  // buffer's byteLength beyond the file); say what the file needs instead.
  if (doc->json.contains("extensionsRequired") && doc->json["extensionsRequired"].is_array())
    for (const auto& ext : doc->json["extensionsRequired"])
      if (ext == "EXT_meshopt_compression" || ext == "KHR_meshopt_compression")
        throw fail("requires " + ext.get<std::string>() +
                   ", which agmap cannot decode (decode it first, for example with "
                   "`gltf-transform copy IN OUT`)");

  // External buffers are looked for here so that a missing one is named plainly.
  if (doc->json.contains("buffers") && doc->json["buffers"].is_array()) {
    for (size_t b = 0; b < doc->json["buffers"].size(); ++b) {
      const auto& buf = doc->json["buffers"][b];
      if (!buf.is_object() || !buf.contains("uri") || !buf["uri"].is_string()) continue;
      const std::string uri = buf["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue;
      std::error_code ec;
      const fs::path file = fs::path(doc->base_dir) / url_decode(uri);
      if (!fs::is_regular_file(file, ec))
        throw fail("buffer " + std::to_string(b) + ": file '" + uri + "' not found");
    }
  }

  // tinygltf 2.7 refuses an indices accessor without a bufferView, which is what a Draco
  // primitive has: it gets a copy without those indices, and they are put back afterwards.
  std::vector<std::tuple<int, int, int>> draco_indices;  // (mesh, primitive, accessor)
  std::string tiny_json = json_text;
  std::vector<unsigned char> tiny_bytes;
  if (doc->json.contains("meshes") && doc->json["meshes"].is_array()) {
    nlohmann::ordered_json patched = doc->json;
    for (size_t mi = 0; mi < patched["meshes"].size(); ++mi) {
      auto& mesh = patched["meshes"][mi];
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
        continue;
      for (size_t pi = 0; pi < mesh["primitives"].size(); ++pi) {
        auto& prim = mesh["primitives"][pi];
        if (prim.is_object() && prim.contains("extensions") && prim["extensions"].is_object() &&
            prim["extensions"].contains("KHR_draco_mesh_compression") && prim.contains("indices") &&
            prim["indices"].is_number_integer()) {
          draco_indices.emplace_back(static_cast<int>(mi), static_cast<int>(pi),
                                     prim["indices"].get<int>());
          prim.erase("indices");
        }
      }
    }
    if (!draco_indices.empty()) {
      tiny_json = patched.dump();
      if (binary) tiny_bytes = rebuild_glb(bytes, tiny_json);
    }
  }

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image_undecoded, nullptr);
  std::string err, warn;
  const std::string base = doc->base_dir.empty() ? "." : doc->base_dir;
  bool ok;
  if (binary) {
    const std::vector<unsigned char>& b = tiny_bytes.empty() ? bytes : tiny_bytes;
    ok = loader.LoadBinaryFromMemory(&doc->model, &err, &warn, b.data(),
                                     static_cast<unsigned>(b.size()), base);
  } else {
    ok = loader.LoadASCIIFromString(&doc->model, &err, &warn, tiny_json.data(),
                                    static_cast<unsigned>(tiny_json.size()), base);
  }
  if (!ok) throw fail(one_line(err.empty() ? "tinygltf could not load it" : err));
  for (const auto& [mi, pi, ai] : draco_indices) doc->model.meshes[mi].primitives[pi].indices = ai;
  // An earlier agmap output: its UV atlas and --map-texcoord sets and its AG_* meshes (curves, the
  // texture preview) are agmap's own, not the asset's; the re-bake makes them again (gltf_refs.h),
  // so the loader reads the asset as it was before.
  const bool agmap_output = written_by_agmap(doc->json);
  if (agmap_output) {
    for (tinygltf::Mesh& mesh : doc->model.meshes)
      for (tinygltf::Primitive& prim : mesh.primitives)
        for (auto it = prim.attributes.begin(); it != prim.attributes.end();) {
          const bool ours = it->first.rfind("TEXCOORD_", 0) == 0 && it->second >= 0 &&
                            it->second < static_cast<int>(doc->model.accessors.size()) &&
                            agmap_texcoord_name(doc->model.accessors[it->second].name);
          it = ours ? prim.attributes.erase(it) : std::next(it);
        }
  }
  const tinygltf::Model& model = doc->model;
  if (model.buffers.size() != (doc->json.contains("buffers") ? doc->json["buffers"].size() : 0))
    throw fail("buffer count differs between parsers");
  for (size_t b = 0; b < model.buffers.size(); ++b) {
    const size_t declared = doc->json["buffers"][b].value("byteLength", size_t(0));
    if (model.buffers[b].data.size() < declared)
      throw fail("buffer " + std::to_string(b) + " has " +
                 std::to_string(model.buffers[b].data.size()) +
                 " bytes, fewer than its byteLength " + std::to_string(declared));
    doc->buffers.push_back(model.buffers[b].data);
  }
  if (model.meshes.empty()) throw fail("no meshes");

  decode_draco_primitives(*doc);

  Asset asset;
  int point_count = 0;
  for (int mi = 0; mi < static_cast<int>(model.meshes.size()); ++mi) {
    const tinygltf::Mesh& mesh = model.meshes[mi];
    if (agmap_output && mesh.name.rfind("AG_", 0) == 0) continue;
    const std::string mesh_name =
        mesh.name.empty() ? "mesh " + std::to_string(mi) : "mesh '" + mesh.name + "'";
    std::vector<double> pos;
    std::vector<int> tri;
    std::vector<PrimitiveRange> ranges;
    std::vector<int> uv_sets;
    bool first = true;
    for (int pi = 0; pi < static_cast<int>(mesh.primitives.size()); ++pi) {
      const tinygltf::Primitive& prim = mesh.primitives[pi];
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      const std::string who = mesh_name + " primitive " + std::to_string(pi);
      if (mode == TINYGLTF_MODE_POINTS) {
        PointPrimitive pp;
        pp.name = who;
        pp.mesh = mi;
        pp.primitive = pi;
        pp.first_point = point_count;
        auto it = prim.attributes.find("POSITION");
        if (it == prim.attributes.end()) throw fail(who + " (POINTS) has no POSITION");
        const int pa = it->second;
        if (pa < 0 || pa >= static_cast<int>(model.accessors.size()))
          throw fail(who + " POSITION names accessor " + std::to_string(pa) +
                     ", which does not exist");
        if (model.accessors[pa].type != TINYGLTF_TYPE_VEC3)
          throw fail(who + " POSITION is not VEC3");
        const std::vector<double> p = read_accessor(*doc, pa);
        if (p.size() / 3 > static_cast<size_t>(std::numeric_limits<int>::max() - point_count))
          throw fail(who + " POSITION count: more than 2^31 - 1 points in the file");
        const int np = static_cast<int>(p.size() / 3);
        pp.positions.resize(np, 3);
        for (int i = 0; i < np; ++i)
          for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(p[3 * i + k]))
              throw fail(who + " POSITION point " + std::to_string(i) + " is not a finite number");
            pp.positions(i, k) = p[3 * i + k];
          }
        auto nt = prim.attributes.find("NORMAL");
        if (nt != prim.attributes.end() && nt->second >= 0 &&
            nt->second < static_cast<int>(model.accessors.size()) &&
            model.accessors[nt->second].type == TINYGLTF_TYPE_VEC3) {
          const std::vector<double> n = read_accessor(*doc, nt->second);
          if (n.size() == p.size()) {
            pp.normals.resize(np, 3);
            bool ok_normals = true;
            for (int i = 0; i < np && ok_normals; ++i) {
              const Eigen::RowVector3d v(n[3 * i], n[3 * i + 1], n[3 * i + 2]);
              const double len = v.norm();
              if (!(std::isfinite(len) && len > 0))
                ok_normals = false;
              else
                pp.normals.row(i) = v / len;
            }
            if (!ok_normals) pp.normals.resize(0, 3);  // estimated instead
          }
        }
        point_count += np;
        asset.point_primitives.push_back(std::move(pp));
        continue;
      }
      if (!is_triangle_mode(mode)) continue;
      auto it = prim.attributes.find("POSITION");
      if (it == prim.attributes.end()) throw fail(who + " has no POSITION");
      const int pa = it->second;
      if (pa < 0 || pa >= static_cast<int>(model.accessors.size()))
        throw fail(who + " POSITION names accessor " + std::to_string(pa) +
                   ", which does not exist");
      if (model.accessors[pa].type != TINYGLTF_TYPE_VEC3) throw fail(who + " POSITION is not VEC3");
      const std::vector<double> p = read_accessor(*doc, pa);
      if (p.size() / 3 > static_cast<size_t>(std::numeric_limits<int>::max()) - pos.size() / 3)
        throw fail(who + " POSITION count: more than 2^31 - 1 vertices in " + mesh_name);
      const int nv = static_cast<int>(p.size() / 3);
      for (int i = 0; i < nv; ++i)
        for (int k = 0; k < 3; ++k)
          if (!std::isfinite(p[3 * i + k]))
            throw fail(who + " POSITION vertex " + std::to_string(i) + " is not a finite number");

      std::vector<double> idx;
      if (prim.indices >= 0) {
        if (prim.indices >= static_cast<int>(model.accessors.size()))
          throw fail(who + " indices name accessor " + std::to_string(prim.indices) +
                     ", which does not exist");
        const tinygltf::Accessor& ia = model.accessors[prim.indices];
        if (ia.type != TINYGLTF_TYPE_SCALAR ||
            (ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
             ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
             ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
          throw fail(who + " indices are not unsigned integer scalars");
        idx = read_accessor(*doc, prim.indices, false);
        for (size_t k = 0; k < idx.size(); ++k)
          if (!(idx[k] >= 0 && idx[k] < nv))
            throw fail(who + " index " + std::to_string(static_cast<long long>(idx[k])) + " (at " +
                       std::to_string(k) + ") is out of range: POSITION has " + std::to_string(nv) +
                       " vertices");
      } else {
        idx.resize(nv);
        for (int i = 0; i < nv; ++i) idx[i] = i;
      }
      const int base_vertex = static_cast<int>(pos.size() / 3);
      for (double i : unroll_triangles(idx, mode)) tri.push_back(base_vertex + static_cast<int>(i));
      pos.insert(pos.end(), p.begin(), p.end());
      ranges.push_back(PrimitiveRange{pi, base_vertex, nv});

      std::vector<int> sets;
      for (const auto& kv : prim.attributes)
        if (kv.first.rfind("TEXCOORD_", 0) == 0) sets.push_back(std::atoi(kv.first.c_str() + 9));
      std::sort(sets.begin(), sets.end());
      if (first) {
        uv_sets = sets;
      } else {
        std::vector<int> common;
        std::set_intersection(uv_sets.begin(), uv_sets.end(), sets.begin(), sets.end(),
                              std::back_inserter(common));
        uv_sets = common;
      }
      first = false;
    }
    if (ranges.empty()) continue;  // only points or lines: nothing to weld
    const int nv = static_cast<int>(pos.size() / 3);
    RowMatrixX3d V(nv, 3);
    for (int i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k) V(i, k) = pos[3 * i + k];
    const int nt = static_cast<int>(tri.size() / 3);
    RowMatrixX3i F(nt, 3);
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) F(t, k) = tri[3 * t + k];
    if (nt == 0) throw fail(mesh_name + " has no triangles");
    MeshSurface m = make_mesh_surface(mesh.name, mi, V, F, std::move(ranges), options);
    if (m.surface.F.rows() == 0)
      throw fail(mesh_name + ": every face is degenerate (zero area or repeated vertices)");
    m.uv_sets = uv_sets;
    asset.meshes.push_back(std::move(m));
  }
  if (asset.meshes.empty() && asset.point_primitives.empty())
    throw fail("no triangle meshes (only lines)");
  place_point_primitives(model, asset.point_primitives);
  asset.document = std::move(doc);
  return asset;
}

}  // namespace agmap
