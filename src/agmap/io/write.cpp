// write_asset: the input's glTF JSON as it was, every buffer merged into one (the bytes of every
// buffer view copied verbatim, only their offsets move), external images embedded as buffer views,
// Draco primitives stored decoded, and the new attributes, curve meshes and extras appended. OBJ
// input is written as a new glTF. The file appears at its path only once complete (temporary file
// in the same folder, then rename).
//
// KHR_draco_mesh_compression: the output carries the decoded indices and attributes as plain
// accessors and the extension is dropped from those primitives (and from extensionsUsed and
// extensionsRequired when no primitive uses it any more); the compressed buffer view is dropped
// (gltf_refs.h), as is everything agmap wrote into an input that is an earlier agmap output.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "agmap/error.h"
#include "agmap/io/accessor.h"
#include "agmap/io/document.h"
#include "agmap/io/file.h"
#include "agmap/io/gltf_refs.h"
#include "agmap/io/uv.h"

namespace agmap {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
// More polylines than this in one CurveSet go into a single LINES primitive instead of one
// LINE_STRIP primitive each.
constexpr size_t kMaxLineStrips = 32;

struct Bin {
  std::vector<unsigned char> bytes;
  size_t append(const void* data, size_t n, size_t align = 4) {
    while (bytes.size() % align) bytes.push_back(0);
    const size_t at = bytes.size();
    const auto* p = static_cast<const unsigned char*>(data);
    bytes.insert(bytes.end(), p, p + n);
    return at;
  }
};

struct Out {
  ojson json;
  Bin bin;
  int add_view(const void* data, size_t n, int target = 0, size_t stride = 0) {
    ojson v = ojson::object();
    v["buffer"] = 0;
    v["byteOffset"] = bin.append(data, n, 4);
    v["byteLength"] = n;
    if (stride) v["byteStride"] = stride;
    if (target) v["target"] = target;
    if (!json.contains("bufferViews")) json["bufferViews"] = ojson::array();
    json["bufferViews"].push_back(v);
    return static_cast<int>(json["bufferViews"].size()) - 1;
  }
  int add_accessor(ojson a) {
    if (!json.contains("accessors")) json["accessors"] = ojson::array();
    json["accessors"].push_back(std::move(a));
    return static_cast<int>(json["accessors"].size()) - 1;
  }
  // FLOAT vertex data, count x nc; min/max when asked (glTF requires them on POSITION).
  int add_float_accessor(const std::vector<float>& v, int nc, bool min_max,
                         int target = kArrayBuffer) {
    static const char* types[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    const size_t count = v.size() / nc;
    ojson a = ojson::object();
    a["bufferView"] = add_view(v.data(), v.size() * sizeof(float), target);
    a["componentType"] = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a["count"] = count;
    a["type"] = types[nc];
    if (min_max && count > 0) {
      ojson mn = ojson::array(), mx = ojson::array();
      for (int k = 0; k < nc; ++k) {
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (size_t i = 0; i < count; ++i)
          lo = std::min(lo, v[i * nc + k]), hi = std::max(hi, v[i * nc + k]);
        mn.push_back(static_cast<double>(lo));
        mx.push_back(static_cast<double>(hi));
      }
      a["min"] = mn;
      a["max"] = mx;
    }
    return add_accessor(std::move(a));
  }
  // Vertex attribute of unsigned bytes; each element padded to 4 bytes as glTF requires.
  int add_ubyte_accessor(const std::vector<uint8_t>& v, int nc) {
    static const char* types[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    const size_t count = v.size() / nc, stride = (nc + 3) / 4 * 4;
    std::vector<uint8_t> padded(count * stride, 0);
    for (size_t i = 0; i < count; ++i) std::memcpy(&padded[i * stride], &v[i * nc], nc);
    ojson a = ojson::object();
    a["bufferView"] = add_view(padded.data(), padded.size(), kArrayBuffer,
                               stride == static_cast<size_t>(nc) ? 0 : stride);
    a["componentType"] = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    a["count"] = count;
    a["type"] = types[nc];
    return add_accessor(std::move(a));
  }
  int add_index_accessor(const std::vector<uint32_t>& idx, uint32_t max_index) {
    ojson a = ojson::object();
    if (max_index < 65535) {
      std::vector<uint16_t> s(idx.begin(), idx.end());
      a["bufferView"] = add_view(s.data(), s.size() * 2, kElementArrayBuffer);
      a["componentType"] = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    } else {
      a["bufferView"] = add_view(idx.data(), idx.size() * 4, kElementArrayBuffer);
      a["componentType"] = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    }
    a["count"] = idx.size();
    a["type"] = "SCALAR";
    return add_accessor(std::move(a));
  }
};

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string image_mime(const std::vector<unsigned char>& b, const std::string& uri) {
  auto starts = [&](const char* m, size_t n, size_t at = 0) {
    return b.size() >= at + n && std::memcmp(&b[at], m, n) == 0;
  };
  if (starts("\x89PNG", 4)) return "image/png";
  if (starts("\xFF\xD8\xFF", 3)) return "image/jpeg";
  if (starts("RIFF", 4) && starts("WEBP", 4, 8)) return "image/webp";
  if (starts("\xABKTX 20\xBB", 8)) return "image/ktx2";
  const std::string e = lower_ext(uri);
  if (e == ".png") return "image/png";
  if (e == ".jpg" || e == ".jpeg") return "image/jpeg";
  if (e == ".webp") return "image/webp";
  if (e == ".ktx2") return "image/ktx2";
  return "application/octet-stream";
}

// data:[<mime>][;base64],<data>
bool decode_data_uri(const std::string& uri, std::vector<unsigned char>& out, std::string& mime) {
  const size_t comma = uri.find(',');
  if (comma == std::string::npos) return false;
  const std::string head = uri.substr(5, comma - 5);
  const size_t semi = head.find(';');
  mime = head.substr(0, semi);
  if (head.size() < 7 || head.compare(head.size() - 7, 7, ";base64") != 0) return false;
  static const std::string chars =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  out.clear();
  uint32_t acc = 0;
  int bits = 0;
  for (size_t i = comma + 1; i < uri.size(); ++i) {
    const char c = uri[i];
    if (c == '=') break;
    const size_t v = chars.find(c);
    if (v == std::string::npos) return false;
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xFF));
    }
  }
  return true;
}

// One value per input vertex of a primitive from per-welded-vertex results.
void attribute_values(const VertexAttribute& attr, const MeshSurface& m, const PrimitiveRange& pr,
                      float missing, std::vector<float>* f, std::vector<uint8_t>* u) {
  const int nc = attr.components;
  for (int k = 0; k < pr.vertex_count; ++k) {
    const int w = m.welded_of_input[pr.first_input_vertex + k];
    for (int j = 0; j < nc; ++j) {
      const double v = w >= 0 ? attr.values[static_cast<size_t>(w) * nc + j]
                              : std::numeric_limits<double>::quiet_NaN();
      if (f) f->push_back(std::isfinite(v) ? static_cast<float>(v) : missing);
      if (u)
        u->push_back(std::isfinite(v) ? static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)))
                                      : 0);
    }
  }
}

// A curve set written as a node: it needs a name, and a polyline's values (if any) one per point.
void check_curve_set(const std::string& path, const CurveSet& cs) {
  if (cs.node_name.empty()) throw Error(path + ": a curve set needs a node name");
  for (const Polyline& pl : cs.curves)
    if (!pl.values.empty() && pl.values.size() != pl.points.size())
      throw Error(path + ": a polyline of " + cs.node_name + " has " +
                  std::to_string(pl.values.size()) + " values for " +
                  std::to_string(pl.points.size()) + " points");
}

void check_outputs(const Asset& asset, const std::vector<MeshOutputs>& outputs,
                   const std::string& path) {
  if (!outputs.empty() && outputs.size() != asset.meshes.size())
    throw Error(path + ": " + std::to_string(outputs.size()) + " mesh outputs for " +
                std::to_string(asset.meshes.size()) + " meshes");
  for (size_t i = 0; i < outputs.size(); ++i) {
    const size_t welded = static_cast<size_t>(asset.meshes[i].surface.V.rows());
    for (const VertexAttribute& a : outputs[i].attributes) {
      if (a.name.empty() || a.name[0] != '_')
        throw Error(path + ": attribute '" + a.name +
                    "' must start with '_' (application-specific glTF attribute)");
      if (a.components < 1 || a.components > 4)
        throw Error(path + ": attribute " + a.name + " must have 1 to 4 components");
      if (a.values.size() != welded * a.components)
        throw Error(path + ": attribute " + a.name + " has " + std::to_string(a.values.size()) +
                    " values for " + std::to_string(welded) + " welded vertices x " +
                    std::to_string(a.components));
    }
    for (const CurveSet& cs : outputs[i].curves) check_curve_set(path, cs);
  }
}

// A new mesh of line primitives for one curve set; returns its index, or -1 if it has no curve.
int add_curve_mesh(Out& out, const CurveSet& cs, float missing, bool lines_only) {
  std::vector<const Polyline*> lines;
  bool with_values = true;
  for (const Polyline& pl : cs.curves)
    if (pl.points.size() >= 2) {
      lines.push_back(&pl);
      with_values = with_values && pl.values.size() == pl.points.size();
    }
  if (lines.empty()) return -1;
  ojson prims = ojson::array();
  auto push_point = [&](const Polyline& pl, size_t i, std::vector<float>& p,
                        std::vector<float>& d) {
    for (int k = 0; k < 3; ++k) p.push_back(static_cast<float>(pl.points[i][k]));
    if (with_values)
      d.push_back(std::isfinite(pl.values[i]) ? static_cast<float>(pl.values[i]) : missing);
  };
  if (!lines_only && lines.size() <= kMaxLineStrips) {
    for (const Polyline* pl : lines) {
      std::vector<float> p, d;
      for (size_t i = 0; i < pl->points.size(); ++i) push_point(*pl, i, p, d);
      if (pl->closed) push_point(*pl, 0, p, d);
      ojson prim = ojson::object();
      prim["attributes"]["POSITION"] = out.add_float_accessor(p, 3, true);
      if (with_values) prim["attributes"]["_AG_DISTANCE"] = out.add_float_accessor(d, 1, false);
      prim["mode"] = TINYGLTF_MODE_LINE_STRIP;
      prims.push_back(prim);
    }
  } else {
    std::vector<float> p, d;
    std::vector<uint32_t> idx;
    for (const Polyline* pl : lines) {
      const uint32_t base = static_cast<uint32_t>(p.size() / 3),
                     n = static_cast<uint32_t>(pl->points.size());
      for (size_t i = 0; i < n; ++i) push_point(*pl, i, p, d);
      for (uint32_t i = 0; i + 1 < n; ++i) idx.push_back(base + i), idx.push_back(base + i + 1);
      if (pl->closed && n > 2) idx.push_back(base + n - 1), idx.push_back(base);
    }
    ojson prim = ojson::object();
    prim["attributes"]["POSITION"] = out.add_float_accessor(p, 3, true);
    if (with_values) prim["attributes"]["_AG_DISTANCE"] = out.add_float_accessor(d, 1, false);
    prim["indices"] = out.add_index_accessor(idx, static_cast<uint32_t>(p.size() / 3));
    prim["mode"] = TINYGLTF_MODE_LINE;
    prims.push_back(prim);
  }
  ojson mesh = ojson::object();
  mesh["name"] = cs.node_name;
  mesh["primitives"] = prims;
  if (!out.json.contains("meshes")) out.json["meshes"] = ojson::array();
  out.json["meshes"].push_back(mesh);
  return static_cast<int>(out.json["meshes"].size()) - 1;
}

// A child node named after the curve set under every node that instances `mesh`.
void attach_curves(Out& out, int mesh, int curve_mesh, const std::string& name,
                   const ojson& extras = ojson()) {
  if (!out.json.contains("nodes")) return;
  const size_t n = out.json["nodes"].size();
  for (size_t i = 0; i < n; ++i) {
    ojson& node = out.json["nodes"][i];
    if (!node.contains("mesh") || !node["mesh"].is_number_integer() ||
        node["mesh"].get<int>() != mesh)
      continue;
    ojson child = ojson::object();
    child["name"] = name;
    child["mesh"] = curve_mesh;
    if (!extras.is_null()) child["extras"] = extras;
    out.json["nodes"].push_back(child);
    ojson& parent = out.json["nodes"][i];
    if (!parent.contains("children")) parent["children"] = ojson::array();
    parent["children"].push_back(out.json["nodes"].size() - 1);
  }
}

void put_extras(ojson& json, const WriteOptions& options) {
  ojson& asset = json["asset"];
  ojson extras = options.extras.is_null() ? ojson() : ojson::parse(options.extras.dump());
  if (!options.generator.empty()) {
    // A re-bake keeps the first tool's name, not agmap's own earlier one.
    const ojson* earlier = asset.contains("extras") && asset["extras"].is_object() &&
                                   asset["extras"].contains("agmap") &&
                                   asset["extras"]["agmap"].is_object() &&
                                   asset["extras"]["agmap"].contains("input_generator")
                               ? &asset["extras"]["agmap"]["input_generator"]
                               : nullptr;
    if (earlier)
      extras["input_generator"] = *earlier;
    else if (asset.contains("generator") && asset["generator"].is_string() &&
             asset["generator"] != options.generator &&
             asset["generator"].get<std::string>().rfind("agmap", 0) != 0)
      extras["input_generator"] = asset["generator"];
    asset["generator"] = options.generator;
  }
  if (extras.is_null()) return;
  if (!asset.contains("extras") || asset["extras"].is_object()) {
    asset["extras"]["agmap"] = extras;
  } else if (!json.contains("extras") || json["extras"].is_object()) {
    json["extras"]["agmap"] = extras;
  }
}

// The per-component min and max of `count` decoded elements of `nc` components each, in the
// accessor's own component values (glTF's min/max are not normalised).
void decoded_bounds(const std::vector<unsigned char>& bytes, size_t count, int nc,
                    int component_type, ojson& lo, ojson& hi) {
  const int size = component_size(component_type);
  std::vector<double> mn(nc, std::numeric_limits<double>::infinity()), mx(nc, -mn[0]);
  for (size_t i = 0; i < count; ++i)
    for (int k = 0; k < nc; ++k) {
      const double x = decode_component(&bytes[(i * nc + k) * size], component_type, false);
      mn[k] = std::min(mn[k], x), mx[k] = std::max(mx[k], x);
    }
  lo = ojson::array(), hi = ojson::array();
  for (int k = 0; k < nc; ++k) lo.push_back(mn[k]), hi.push_back(mx[k]);
}

// glTF allows byteStride only on the buffer views of vertex attributes (3.6.2.4), yet exporters
// put it on the views of indices, inverse bind matrices and animation samplers too: the Khronos
// sample Fox.gltf has 127 validator errors (SKIN_IBM_ACCESSOR_WITH_BYTESTRIDE,
// ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE), which a copy of its JSON would carry into every
// output. Such a view loses its byteStride when it is the element size of every accessor on the
// view, none of them a vertex attribute: the same bytes are read. An accessor on any other strided
// view gets its elements packed into a view of its own (the old view goes in compact_gltf when
// nothing else uses it).
void drop_forbidden_strides(const AssetDocument& doc, Out& out) {
  ojson& j = out.json;
  if (!j.contains("bufferViews") || !j.contains("accessors")) return;
  const ojson& views = j["bufferViews"];
  const ojson& accessors = j["accessors"];
  // The accessors that must not be strided, and whether each is an index accessor.
  std::map<int, bool> unstrided;
  auto mark = [&](const ojson& holder, const char* key, bool is_index) {
    if (holder.is_object() && holder.contains(key) && holder[key].is_number_integer())
      unstrided[holder[key].get<int>()] = is_index;
  };
  if (j.contains("meshes"))
    for (const ojson& mesh : j["meshes"])
      if (mesh.contains("primitives"))
        for (const ojson& prim : mesh["primitives"]) mark(prim, "indices", true);
  if (j.contains("skins"))
    for (const ojson& skin : j["skins"]) mark(skin, "inverseBindMatrices", false);
  if (j.contains("animations"))
    for (const ojson& anim : j["animations"])
      if (anim.contains("samplers"))
        for (const ojson& sampler : anim["samplers"]) {
          mark(sampler, "input", false);
          mark(sampler, "output", false);
        }
  // packed[v]: view v holds no vertex attribute (it may need its stride) and every accessor on
  // it has the view's stride as its element size.
  std::vector<char> packed(views.size(), 1);
  for (size_t ai = 0; ai < accessors.size(); ++ai) {
    const int view = accessors[ai].value("bufferView", -1);
    if (view < 0 || size_t(view) >= views.size()) continue;
    const tinygltf::Accessor& a = doc.model.accessors.at(ai);
    const size_t elem =
        static_cast<size_t>(component_count(a.type)) * component_size(a.componentType);
    if (elem != views[size_t(view)].value("byteStride", size_t(0))) packed[size_t(view)] = 0;
  }
  auto vertex_data = [&](const ojson& attributes) {  // a primitive's or a morph target's
    if (!attributes.is_object()) return;
    for (const auto& [name, acc] : attributes.items())
      if (acc.is_number_integer() && acc.get<int>() >= 0 && acc.get<size_t>() < accessors.size()) {
        const int view = accessors[acc.get<size_t>()].value("bufferView", -1);
        if (view >= 0 && size_t(view) < views.size()) packed[size_t(view)] = 0;
      }
  };
  if (j.contains("meshes"))
    for (const ojson& mesh : j["meshes"])
      if (mesh.contains("primitives"))
        for (const ojson& prim : mesh["primitives"]) {
          if (prim.contains("attributes")) vertex_data(prim["attributes"]);
          if (prim.contains("targets") && prim["targets"].is_array())
            for (const ojson& target : prim["targets"]) vertex_data(target);
        }
  std::vector<std::pair<int, bool>> repack;
  for (const auto& [ai, is_index] : unstrided) {
    if (ai < 0 || size_t(ai) >= accessors.size() || doc.decoded_accessors.count(ai)) continue;
    const int view = accessors[size_t(ai)].value("bufferView", -1);
    if (view < 0 || size_t(view) >= views.size() || !views[size_t(view)].contains("byteStride"))
      continue;
    if (packed[size_t(view)])
      j["bufferViews"][size_t(view)].erase("byteStride");
    else
      repack.emplace_back(ai, is_index);
  }
  for (const auto& [ai, is_index] : repack) {
    const std::vector<unsigned char> bytes = accessor_bytes(doc, ai);  // sparse applied
    ojson& acc = j["accessors"][size_t(ai)];
    acc["bufferView"] =
        out.add_view(bytes.data(), bytes.size(), is_index ? kElementArrayBuffer : 0);
    acc.erase("byteOffset");
    acc.erase("sparse");
  }
}

// The input's glTF with every buffer merged into out.bin and its images embedded; of an earlier
// agmap output, without agmap's attributes, and the objects to drop (gltf_refs.h).
GltfDrop copy_gltf(const AssetDocument& doc, Out& out, bool glb) {
  out.json = doc.json;
  ojson& j = out.json;
  const GltfDrop drop = written_by_agmap(j) ? strip_agmap_outputs(j) : GltfDrop{};
  std::vector<size_t> base(doc.buffers.size());
  for (size_t b = 0; b < doc.buffers.size(); ++b)
    base[b] = out.bin.append(doc.buffers[b].data(), doc.buffers[b].size(), 16);
  ojson merged = ojson::object();
  if (j.contains("buffers") && j["buffers"].size() == 1 && j["buffers"][0].is_object())
    for (auto it = j["buffers"][0].begin(); it != j["buffers"][0].end(); ++it)
      if (it.key() != "uri" && it.key() != "byteLength") merged[it.key()] = it.value();
  j["buffers"] = ojson::array({merged});
  if (j.contains("bufferViews"))
    for (ojson& v : j["bufferViews"]) {
      const int b = v.value("buffer", 0);
      v["buffer"] = 0;
      v["byteOffset"] = v.value("byteOffset", size_t(0)) + base.at(static_cast<size_t>(b));
    }

  // Images that were files beside the input travel inside the output.
  if (j.contains("images"))
    for (ojson& img : j["images"]) {
      if (!img.contains("uri") || !img["uri"].is_string()) continue;
      const std::string uri = img["uri"].get<std::string>();
      std::vector<unsigned char> data;
      std::string mime;
      if (uri.rfind("data:", 0) == 0) {
        // A data: URI stays as it is in a .gltf; a .glb stores the bytes in its BIN chunk.
        if (!glb || !decode_data_uri(uri, data, mime)) continue;
      } else if (!read_whole_file((fs::path(doc.base_dir) / url_decode(uri)).string(), data)) {
        continue;  // missing in the input too: the URI is kept as it was
      }
      if (img.contains("mimeType") && img["mimeType"].is_string())
        mime = img["mimeType"].get<std::string>();
      if (mime.empty()) mime = image_mime(data, uri);
      img.erase("uri");
      img["bufferView"] = out.add_view(data.data(), data.size());
      img["mimeType"] = mime;
    }

  // Draco primitives: decoded accessors become plain ones.
  for (const auto& [ai, bytes] : doc.decoded_accessors) {
    ojson& acc = j["accessors"][ai];
    const tinygltf::Accessor& a = doc.model.accessors[ai];
    const size_t elem =
        static_cast<size_t>(component_count(a.type)) * component_size(a.componentType);
    bool is_index = false;
    for (const auto& [mi, pi] : doc.draco_primitives)
      if (doc.model.meshes[mi].primitives[pi].indices == ai) is_index = true;
    if (is_index || elem % 4 == 0) {
      acc["bufferView"] =
          out.add_view(bytes.data(), bytes.size(), is_index ? kElementArrayBuffer : kArrayBuffer);
    } else {
      const size_t stride = (elem + 3) / 4 * 4;
      std::vector<unsigned char> padded(a.count * stride, 0);
      for (size_t i = 0; i < a.count; ++i) std::memcpy(&padded[i * stride], &bytes[i * elem], elem);
      acc["bufferView"] = out.add_view(padded.data(), padded.size(), kArrayBuffer, stride);
    }
    acc.erase("byteOffset");
    // The placeholder's min/max are the encoder's bounds of the values before its quantisation
    // (glTF-Transform's Draco Duck: POSITION max 163.97 declared, 163.974 decoded); the decoded
    // values are what the output holds, and the validator checks them against min/max.
    if (a.count > 0 && (acc.contains("min") || acc.contains("max")))
      decoded_bounds(bytes, a.count, component_count(a.type), a.componentType, acc["min"],
                     acc["max"]);
  }
  for (const auto& [mi, pi] : doc.draco_primitives) {
    ojson& prim = j["meshes"][mi]["primitives"][pi];
    prim["extensions"].erase("KHR_draco_mesh_compression");
    if (prim["extensions"].empty()) prim.erase("extensions");
  }
  if (!doc.draco_primitives.empty()) {
    bool still_used = false;
    for (const ojson& mesh : j["meshes"])
      if (mesh.contains("primitives"))
        for (const ojson& prim : mesh["primitives"])
          if (prim.contains("extensions") &&
              prim["extensions"].contains("KHR_draco_mesh_compression"))
            still_used = true;
    if (!still_used) drop_extension_name(j, "KHR_draco_mesh_compression");
  }
  drop_forbidden_strides(doc, out);
  return drop;
}

// The OBJ as a new glTF: one vertex per distinct (v, vt, vn) corner, one primitive, one node.
// Returns, for each output vertex, its input vertex (the OBJ `v`).
// With `new_uv` (3*#corners x 2), corners with different new UVs are different vertices too, and
// the new UVs become TEXCOORD_<new_set>.
std::vector<int> build_obj_gltf(const AssetDocument& doc, Out& out,
                                const Eigen::MatrixX2d* new_uv = nullptr, int new_set = -1) {
  const ObjData& obj = doc.obj;
  bool uv = true, nrm = true;
  for (const auto& c : obj.corners) uv = uv && c[1] >= 0, nrm = nrm && c[2] >= 0;
  std::map<std::tuple<int, int, int, float, float>, uint32_t> vertex_of;
  std::vector<int> input_of;
  std::vector<uint32_t> idx;
  std::vector<float> p, n, t, t_new;
  for (size_t ci = 0; ci < obj.corners.size(); ++ci) {
    const auto& c0 = obj.corners[ci];
    const std::array<int, 3> c{c0[0], uv ? c0[1] : -1, nrm ? c0[2] : -1};
    const float nu = new_uv ? static_cast<float>((*new_uv)(ci, 0)) : 0.f,
                nv = new_uv ? static_cast<float>((*new_uv)(ci, 1)) : 0.f;
    auto it = vertex_of.emplace(std::make_tuple(c[0], c[1], c[2], nu, nv),
                                static_cast<uint32_t>(input_of.size()));
    if (it.second) {
      if (new_uv) t_new.push_back(nu), t_new.push_back(nv);
      input_of.push_back(c[0]);
      for (int k = 0; k < 3; ++k) p.push_back(static_cast<float>(obj.positions(c[0], k)));
      if (nrm)
        for (int k = 0; k < 3; ++k) n.push_back(static_cast<float>(obj.normals[3 * c[2] + k]));
      if (uv) {
        t.push_back(static_cast<float>(obj.texcoords[2 * c[1]]));
        t.push_back(static_cast<float>(
            1.0 - obj.texcoords[2 * c[1] + 1]));  // OBJ's v points up, glTF's down
      }
    }
    idx.push_back(it.first->second);
  }
  ojson& j = out.json;
  j = ojson::object();
  j["asset"] = {{"version", "2.0"}, {"generator", "agmap"}};
  j["scene"] = 0;
  j["scenes"] = ojson::array({{{"nodes", ojson::array({0})}}});
  const std::string name = fs::path(doc.path).stem().string();
  j["nodes"] = ojson::array({{{"name", name}, {"mesh", 0}}});
  ojson prim = ojson::object();
  prim["attributes"]["POSITION"] = out.add_float_accessor(p, 3, true);
  if (nrm) prim["attributes"]["NORMAL"] = out.add_float_accessor(n, 3, false);
  if (uv) prim["attributes"]["TEXCOORD_0"] = out.add_float_accessor(t, 2, false);
  if (new_uv) {
    const int acc = out.add_float_accessor(t_new, 2, false);
    out.json["accessors"][acc]["name"] = "AG_atlas";  // gltf_refs.h: a re-bake makes it again
    prim["attributes"]["TEXCOORD_" + std::to_string(new_set)] = acc;
  }
  prim["indices"] = out.add_index_accessor(idx, static_cast<uint32_t>(input_of.size()));
  prim["mode"] = TINYGLTF_MODE_TRIANGLES;
  j["meshes"] = ojson::array({{{"name", name}, {"primitives", ojson::array({prim})}}});
  return input_of;
}

// A copy of accessor `acc` with element i taken from element original[i] (vertex copies for a new
// UV set). Every original vertex comes first, so min/max stay those of the input.
int gather_accessor(const AssetDocument& doc, Out& out, int acc, const std::vector<int>& original) {
  const std::vector<unsigned char> bytes = accessor_bytes(doc, acc);
  const tinygltf::Accessor& a = doc.model.accessors[acc];
  const size_t elem =
      static_cast<size_t>(component_count(a.type)) * component_size(a.componentType);
  const size_t stride = (elem + 3) / 4 * 4;
  std::vector<unsigned char> data(original.size() * stride, 0);
  for (size_t i = 0; i < original.size(); ++i)
    std::memcpy(&data[i * stride], &bytes[original[i] * elem], elem);
  const ojson& in = out.json["accessors"][acc];
  ojson g = ojson::object();
  g["bufferView"] =
      out.add_view(data.data(), data.size(), kArrayBuffer, stride == elem ? 0 : stride);
  for (const char* key : {"componentType", "normalized", "type", "min", "max", "name"})
    if (in.contains(key)) g[key] = in[key];
  g["count"] = original.size();
  return out.add_accessor(std::move(g));
}

// --map-texcoord: u = distance, v = reached, as the next free TEXCOORD set of `prim`.
void add_map_texcoord(Out& out, ojson& prim, const std::vector<float>& distance,
                      const std::vector<uint8_t>& reached, float missing) {
  if (distance.empty() || distance.size() != reached.size()) return;
  std::vector<float> t;
  t.reserve(2 * distance.size());
  for (size_t k = 0; k < distance.size(); ++k) {
    const float u = reached[k] ? distance[k] : missing;
    t.push_back(std::isfinite(u) ? u : 0.f);
    t.push_back(reached[k] ? 1.f : 0.f);
  }
  int set = 0;
  while (prim["attributes"].contains("TEXCOORD_" + std::to_string(set))) ++set;
  const int acc = out.add_float_accessor(t, 2, false);
  out.json["accessors"][acc]["name"] = "AG_map_texcoord";
  prim["attributes"]["TEXCOORD_" + std::to_string(set)] = acc;
}

int push_to(ojson& json, const char* key, ojson value) {
  if (!json.contains(key) || !json[key].is_array()) json[key] = ojson::array();
  json[key].push_back(std::move(value));
  return static_cast<int>(json[key].size()) - 1;
}

// A root node without transform for curves in world coordinates, in the scene whose node
// transforms made those coordinates (io/gltf.cpp: `scene`, else scene 0).
void add_root_curves(Out& out, int curve_mesh, const std::string& name, const ojson& extras) {
  ojson node = {{"name", name}, {"mesh", curve_mesh}};
  if (!extras.is_null()) node["extras"] = extras;
  const int n = push_to(out.json, "nodes", node);
  ojson& j = out.json;
  if (!j.contains("scenes") || !j["scenes"].is_array() || j["scenes"].empty()) return;
  int scene = j.contains("scene") && j["scene"].is_number_integer() ? j["scene"].get<int>() : 0;
  if (scene < 0 || scene >= static_cast<int>(j["scenes"].size())) scene = 0;
  ojson& sc = j["scenes"][scene];
  if (!sc.contains("nodes") || !sc["nodes"].is_array()) sc["nodes"] = ojson::array();
  sc["nodes"].push_back(n);
}

// The image, a sampler, a texture and an unlit material showing it on a copy of the mesh.
void embed_texture(Out& out, const Asset& asset, const EmbeddedTexture& et) {
  if (et.mesh < 0 || et.mesh >= static_cast<int>(asset.meshes.size()))
    throw Error(asset.path + ": embedded texture '" + et.name + "' names mesh " +
                std::to_string(et.mesh));
  const MeshSurface& m = asset.meshes[et.mesh];
  ojson& j = out.json;
  ojson img = ojson::object();
  img["name"] = et.name;
  img["mimeType"] = "image/png";
  img["bufferView"] = out.add_view(et.png.data(), et.png.size());
  const int image = push_to(j, "images", img);
  // Linear filtering, clamped: the gutters hold chart values for bilinear reads across seams.
  const int sampler =
      push_to(j, "samplers",
              {{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}});
  const int texture =
      push_to(j, "textures", {{"name", et.name}, {"source", image}, {"sampler", sampler}});
  if (!et.preview_copy) return;
  ojson mat = ojson::object();
  mat["name"] = et.name + "_preview";
  mat["pbrMetallicRoughness"] = {
      {"baseColorTexture", {{"index", texture}, {"texCoord", et.uv_set}}},
      {"metallicFactor", 0.0},
      {"roughnessFactor", 1.0}};
  mat["doubleSided"] = true;
  mat["extensions"]["KHR_materials_unlit"] = ojson::object();
  const int material = push_to(j, "materials", mat);
  bool used = false;
  if (j.contains("extensionsUsed"))
    for (const ojson& e : j["extensionsUsed"]) used = used || e == "KHR_materials_unlit";
  if (!used) push_to(j, "extensionsUsed", "KHR_materials_unlit");
  ojson prims = ojson::array();
  const std::string uv_name = "TEXCOORD_" + std::to_string(et.uv_set);
  for (const PrimitiveRange& pr : m.primitives) {
    const ojson& src = j["meshes"][m.mesh]["primitives"][pr.primitive];
    if (!src["attributes"].contains(uv_name))
      throw Error(asset.path + ": embedded texture: a primitive has no " + uv_name);
    ojson p = ojson::object();
    for (const char* a : {"POSITION", "NORMAL"})
      if (src["attributes"].contains(a)) p["attributes"][a] = src["attributes"][a];
    // TEXCOORD sets must run 0, 1, ... without a gap: the copy carries every set up to the one
    // shown.
    for (int k = 0; k <= et.uv_set; ++k) {
      const std::string name = "TEXCOORD_" + std::to_string(k);
      if (src["attributes"].contains(name)) p["attributes"][name] = src["attributes"][name];
    }
    if (src.contains("indices")) p["indices"] = src["indices"];
    if (src.contains("mode")) p["mode"] = src["mode"];
    p["material"] = material;
    prims.push_back(p);
  }
  const int mesh = push_to(j, "meshes", {{"name", et.name + "_preview"}, {"primitives", prims}});
  const double dx =
      m.surface.V.rows() ? m.surface.V.col(0).maxCoeff() - m.surface.V.col(0).minCoeff() : 0.0;
  if (!j.contains("nodes")) return;
  const size_t n = j["nodes"].size();
  for (size_t i = 0; i < n; ++i) {
    const ojson& node = j["nodes"][i];
    if (!node.contains("mesh") || !node["mesh"].is_number_integer() ||
        node["mesh"].get<int>() != m.mesh)
      continue;
    const int child = push_to(
        j, "nodes",
        {{"name", et.name + "_preview"}, {"mesh", mesh}, {"translation", {1.25 * dx, 0.0, 0.0}}});
    ojson& parent = j["nodes"][i];
    if (!parent.contains("children")) parent["children"] = ojson::array();
    parent["children"].push_back(child);
  }
}

std::string serialize_glb(const ojson& json, const std::vector<unsigned char>& bin) {
  std::string js = json.dump();
  while (js.size() % 4) js += ' ';
  const size_t bin_len = (bin.size() + 3) / 4 * 4;
  const uint32_t total =
      static_cast<uint32_t>(12 + 8 + js.size() + (bin.empty() ? 0 : 8 + bin_len));
  std::string out;
  auto put = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  out += "glTF";
  put(2);
  put(total);
  put(static_cast<uint32_t>(js.size()));
  put(0x4E4F534Au);
  out += js;
  if (!bin.empty()) {
    put(static_cast<uint32_t>(bin_len));
    put(0x004E4942u);
    out.append(reinterpret_cast<const char*>(bin.data()), bin.size());
    out.append(bin_len - bin.size(), '\0');
  }
  return out;
}

// Writes `data` to a temporary file beside `target`; returns its path. The name is the same on
// every run, so that a rerun after a killed one replaces and renames the temporary it left.
fs::path write_temp(const fs::path& target, const std::string& data,
                    const std::string& report_path) {
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".agmap-tmp");
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw Error(report_path + ": cannot create a file in " + target.parent_path().string());
    f.write(data.data(), static_cast<std::streamsize>(data.size()));
    f.flush();
    if (!f) {
      f.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(report_path + ": write failed (disk full?)");
    }
  }
  return tmp;
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec1, ec2;
  return fs::weakly_canonical(a, ec1) == fs::weakly_canonical(b, ec2) && !ec1 && !ec2;
}

// The output path's checks: a .glb or .gltf in an existing folder, not a folder, never a file the
// input is read from. Returns the absolute target; `bin_path` is a .gltf's buffer beside it.
fs::path check_target(const Asset& asset, const std::vector<MeshOutputs>& outputs,
                      const std::string& path, const std::string& ext, fs::path& bin_path) {
  const AssetDocument& doc = *asset.document;
  if (ext != ".glb" && ext != ".gltf") throw Error(path + ": the output must end in .glb or .gltf");
  fs::path target = fs::absolute(path);
  std::error_code ec;
  if (!fs::is_directory(target.parent_path(), ec))
    throw Error(path + ": folder " + target.parent_path().string() + " does not exist");
  if (fs::is_directory(target, ec)) throw Error(path + ": is a directory");
  check_outputs(asset, outputs, path);
  bin_path = target.parent_path() / (target.stem().string() + ".bin");

  // Never overwrite what the input is read from.
  std::vector<fs::path> inputs{doc.path};
  if (doc.kind == AssetDocument::Kind::gltf) {
    for (const char* key : {"buffers", "images"})
      if (doc.json.contains(key))
        for (const ojson& o : doc.json[key])
          if (o.contains("uri") && o["uri"].is_string() &&
              o["uri"].get<std::string>().rfind("data:", 0) != 0)
            inputs.push_back(fs::path(doc.base_dir) / url_decode(o["uri"].get<std::string>()));
  }
  for (const fs::path& in : inputs) {
    if (same_file(in, target)) throw Error(path + ": would overwrite the input " + in.string());
    if (ext == ".gltf" && same_file(in, bin_path))
      throw Error(path + ": its buffer " + bin_path.string() + " would overwrite the input " +
                  in.string());
  }

  return target;
}

// A new UV set on mesh i's glTF primitives (its TEXCOORD_<set>, accessor "AG_atlas"), with vertex
// copies where the corners of one vertex differ. Returns, per primitive, the original vertex of
// each output vertex (empty when the set is not written).
std::vector<std::vector<int>> add_new_uv_set(const Asset& asset, size_t i, const NewUVSet& nuv,
                                             Out& out, const std::string& path) {
  const AssetDocument& doc = *asset.document;
  const MeshSurface& m = asset.meshes[i];
  std::vector<std::vector<int>> copies(
      m.primitives.size());  // per primitive: original vertex of each output vertex
  if (nuv.set >= 0 && doc.kind == AssetDocument::Kind::gltf) {
    if (nuv.corner_uv.size() != m.primitives.size())
      throw Error(path + ": new UV set: " + std::to_string(nuv.corner_uv.size()) +
                  " primitives of UVs for " + std::to_string(m.primitives.size()));
    const MeshUV tris = mesh_uv(asset, static_cast<int>(i), -1);
    for (size_t p = 0; p < m.primitives.size(); ++p) {
      const PrimitiveRange& pr = m.primitives[p];
      const UVCopySplit split =
          uv_copy_split(tris.primitives[p].triangles, nuv.corner_uv[p], pr.vertex_count);
      ojson& prim = out.json["meshes"][m.mesh]["primitives"][pr.primitive];
      if (split.added > 0) {
        for (auto it = prim["attributes"].begin(); it != prim["attributes"].end(); ++it)
          it.value() = gather_accessor(doc, out, it.value().get<int>(), split.original_vertex);
        if (prim.contains("targets"))
          for (ojson& target : prim["targets"])
            for (auto it = target.begin(); it != target.end(); ++it)
              it.value() = gather_accessor(doc, out, it.value().get<int>(), split.original_vertex);
        std::vector<uint32_t> idx(split.vertex_of_corner.begin(), split.vertex_of_corner.end());
        prim["indices"] =
            out.add_index_accessor(idx, static_cast<uint32_t>(split.original_vertex.size()));
        prim["mode"] = TINYGLTF_MODE_TRIANGLES;
      }
      std::vector<float> t;
      for (Eigen::Index v = 0; v < split.vertex_uv.rows(); ++v)
        t.push_back(static_cast<float>(split.vertex_uv(v, 0))),
            t.push_back(static_cast<float>(split.vertex_uv(v, 1)));
      const int atlas = out.add_float_accessor(t, 2, false);
      out.json["accessors"][atlas]["name"] = "AG_atlas";  // gltf_refs.h: a re-bake makes it again
      prim["attributes"]["TEXCOORD_" + std::to_string(nuv.set)] = atlas;
      copies[p] = split.original_vertex;
    }
  }
  return copies;
}

// Mesh m's attributes as new accessors on each of its primitives (through the vertex copies of a
// new UV set, or an OBJ's corners), and --map-texcoord's set from _AG_DISTANCE and _AG_REACHED.
void add_mesh_attributes(const AssetDocument& doc, const MeshSurface& m,
                         const std::vector<VertexAttribute>& attributes,
                         const std::vector<std::vector<int>>& copies,
                         const std::vector<int>& obj_input_of, float missing, bool map_texcoord,
                         Out& out) {
  std::vector<std::vector<float>> map_distance(m.primitives.size());  // --map-texcoord's u and v
  std::vector<std::vector<uint8_t>> map_reached(m.primitives.size());
  for (const VertexAttribute& attr : attributes) {
    for (size_t p = 0; p < m.primitives.size(); ++p) {
      const PrimitiveRange& pr = m.primitives[p];
      std::vector<float> f;
      std::vector<uint8_t> u;
      if (doc.kind == AssetDocument::Kind::gltf && !copies[p].empty()) {
        for (int v : copies[p]) {
          PrimitiveRange one{0, pr.first_input_vertex + v, 1};
          attribute_values(attr, m, one, missing, attr.unsigned_byte ? nullptr : &f,
                           attr.unsigned_byte ? &u : nullptr);
        }
      } else if (doc.kind == AssetDocument::Kind::gltf) {
        attribute_values(attr, m, pr, missing, attr.unsigned_byte ? nullptr : &f,
                         attr.unsigned_byte ? &u : nullptr);
      } else {
        // OBJ: the output vertices are the distinct corners; each maps back to its `v`.
        for (int v : obj_input_of) {
          PrimitiveRange one{0, v, 1};
          attribute_values(attr, m, one, missing, attr.unsigned_byte ? nullptr : &f,
                           attr.unsigned_byte ? &u : nullptr);
        }
      }
      const int acc = attr.unsigned_byte ? out.add_ubyte_accessor(u, attr.components)
                                         : out.add_float_accessor(f, attr.components, false);
      out.json["meshes"][m.mesh]["primitives"][pr.primitive]["attributes"][attr.name] = acc;
      if (map_texcoord && attr.name == "_AG_DISTANCE" && attr.components == 1) map_distance[p] = f;
      if (map_texcoord && attr.name == "_AG_REACHED" && attr.components == 1) map_reached[p] = u;
    }
  }
  if (map_texcoord)
    for (size_t p = 0; p < m.primitives.size(); ++p)
      add_map_texcoord(out, out.json["meshes"][m.mesh]["primitives"][m.primitives[p].primitive],
                       map_distance[p], map_reached[p], missing);
}

// Per-point attributes on a POINTS primitive: new accessors, the primitive's others kept.
void add_point_attributes(const Asset& asset, const PointOutputs& po, float missing,
                          bool map_texcoord, Out& out, const std::string& path) {
  const AssetDocument& doc = *asset.document;
  if (doc.kind != AssetDocument::Kind::gltf)
    throw Error(path + ": point attributes need a glTF input");
  if (po.point_primitive < 0 ||
      po.point_primitive >= static_cast<int>(asset.point_primitives.size()))
    throw Error(path + ": point outputs for primitive " + std::to_string(po.point_primitive) +
                ", which does not exist");
  const PointPrimitive& pp = asset.point_primitives[po.point_primitive];
  const size_t np = static_cast<size_t>(pp.positions.rows());
  std::vector<float> map_distance;
  std::vector<uint8_t> map_reached;
  for (const VertexAttribute& attr : po.attributes) {
    if (attr.components < 1 || attr.components > 4 || attr.values.size() != np * attr.components)
      throw Error(path + ": attribute " + attr.name + " has " + std::to_string(attr.values.size()) +
                  " values for " + std::to_string(np) + " points of " + pp.name);
    int acc;
    if (attr.unsigned_byte) {
      std::vector<uint8_t> u(attr.values.size());
      for (size_t k = 0; k < u.size(); ++k) {
        const double x = attr.values[k];
        u[k] = std::isfinite(x) ? static_cast<uint8_t>(std::lround(std::clamp(x, 0.0, 255.0))) : 0;
      }
      acc = out.add_ubyte_accessor(u, attr.components);
      if (attr.name == "_AG_REACHED" && attr.components == 1) map_reached = u;
    } else {
      std::vector<float> f(attr.values.size());
      for (size_t k = 0; k < f.size(); ++k)
        f[k] = std::isfinite(attr.values[k]) ? static_cast<float>(attr.values[k]) : missing;
      acc = out.add_float_accessor(f, attr.components, false);
      if (attr.name == "_AG_DISTANCE" && attr.components == 1) map_distance = f;
    }
    out.json["meshes"][pp.mesh]["primitives"][pp.primitive]["attributes"][attr.name] = acc;
  }
  if (map_texcoord)
    add_map_texcoord(out, out.json["meshes"][pp.mesh]["primitives"][pp.primitive], map_distance,
                     map_reached, missing);
}

// Curves of a POINTS cloud: in its mesh's frame under the mesh's nodes, or world curves at the
// root.
void add_point_curves(const AssetDocument& doc, const PointCurves& pc, float missing,
                      bool lines_only, Out& out, const std::string& path) {
  if (doc.kind != AssetDocument::Kind::gltf)
    throw Error(path + ": point-cloud curves need a glTF input");
  const int meshes = static_cast<int>(doc.model.meshes.size());
  if (pc.mesh < -1 || pc.mesh >= meshes)
    throw Error(path + ": point-cloud curves for mesh " + std::to_string(pc.mesh) +
                ", which does not exist");
  const ojson extras = pc.node_extras.is_null() ? ojson() : ojson::parse(pc.node_extras.dump());
  for (const CurveSet& cs : pc.curves) {
    check_curve_set(path, cs);
    const int cm = add_curve_mesh(out, cs, missing, lines_only);
    if (cm < 0) continue;
    if (pc.mesh >= 0)
      attach_curves(out, pc.mesh, cm, cs.node_name, extras);
    else
      add_root_curves(out, cm, cs.node_name, extras);
  }
}

// The finished document into place: a .glb alone, or a .gltf with its buffer as <name>.bin beside
// it. The .bin goes into place first so that a .gltf that exists is always complete; on failure
// neither is left.
void commit_file(Out& out, const fs::path& target, const fs::path& bin_path, const std::string& ext,
                 const std::string& path) {
  std::error_code ec;
  while (out.bin.bytes.size() % 4) out.bin.bytes.push_back(0);
  ojson& buffer = out.json["buffers"];
  if (!buffer.is_array() || buffer.empty()) buffer = ojson::array({ojson::object()});
  buffer[0]["byteLength"] = out.bin.bytes.size();
  if (ext == ".glb") {
    buffer[0].erase("uri");
    const fs::path tmp = write_temp(target, serialize_glb(out.json, out.bin.bytes), path);
    fs::rename(tmp, target, ec);
    if (ec) {
      fs::remove(tmp, ec);
      throw Error(path + ": cannot move the finished file into place");
    }
    return;
  }
  buffer[0]["uri"] = bin_path.filename().string();
  const std::string bin(out.bin.bytes.begin(), out.bin.bytes.end());
  const fs::path tmp_bin = write_temp(bin_path, bin, path);
  fs::path tmp_json;
  try {
    tmp_json = write_temp(target, out.json.dump(2) + "\n", path);
  } catch (...) {
    fs::remove(tmp_bin, ec);
    throw;
  }
  fs::rename(tmp_bin, bin_path, ec);
  if (!ec) fs::rename(tmp_json, target, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp_bin, ignore);
    fs::remove(tmp_json, ignore);
    fs::remove(bin_path, ignore);
    throw Error(path + ": cannot move the finished files into place");
  }
}

}  // namespace

void write_asset(const Asset& asset, const AssetOutputs& all, const std::string& path,
                 const WriteOptions& options) {
  const std::vector<MeshOutputs>& outputs = all.meshes;
  if (!asset.document) throw Error(path + ": the asset has no loaded document");
  const AssetDocument& doc = *asset.document;
  const std::string ext = lower_ext(path);
  fs::path bin_path;
  const fs::path target = check_target(asset, outputs, path, ext, bin_path);

  Out out;
  GltfDrop drop;
  std::vector<int> obj_input_of;
  const NewUVSet* obj_uv =
      !outputs.empty() && outputs[0].new_uv_set.set >= 0 ? &outputs[0].new_uv_set : nullptr;
  if (doc.kind == AssetDocument::Kind::gltf)
    drop = copy_gltf(doc, out, ext == ".glb");
  else
    obj_input_of = obj_uv ? build_obj_gltf(doc, out, &obj_uv->corner_uv.at(0), obj_uv->set)
                          : build_obj_gltf(doc, out);

  const float missing = static_cast<float>(options.non_finite_value);
  for (size_t i = 0; i < outputs.size(); ++i) {
    const MeshSurface& m = asset.meshes[i];
    const std::vector<std::vector<int>> copies =
        add_new_uv_set(asset, i, outputs[i].new_uv_set, out, path);
    add_mesh_attributes(doc, m, outputs[i].attributes, copies, obj_input_of, missing,
                        options.map_texcoord, out);
    for (const CurveSet& cs : outputs[i].curves) {
      const int cm = add_curve_mesh(out, cs, missing, options.curve_lines);
      if (cm >= 0) attach_curves(out, m.mesh, cm, cs.node_name);
    }
  }
  for (const PointOutputs& po : all.points)
    add_point_attributes(asset, po, missing, options.map_texcoord, out, path);
  for (const PointCurves& pc : all.point_curves)
    add_point_curves(doc, pc, missing, options.curve_lines, out, path);
  for (const EmbeddedTexture& et : all.textures) embed_texture(out, asset, et);
  put_extras(out.json, options);
  // A re-bake replaces agmap's earlier outputs; a decoded Draco primitive's compressed view goes.
  if (doc.kind == AssetDocument::Kind::gltf) compact_gltf(out.json, out.bin.bytes, doc.json, drop);
  commit_file(out, target, bin_path, ext, path);
}

}  // namespace agmap
