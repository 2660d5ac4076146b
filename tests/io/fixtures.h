// Builds glTF files by hand for the io tests: any accessor layout (strided, sparse, quantized),
// any mode, as .gltf + .bin, .gltf with a data: URI, or .glb.
#pragma once
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace agmap::test {

class GltfBuilder {
 public:
  using ojson = nlohmann::ordered_json;
  ojson json;
  std::vector<unsigned char> bin;

  GltfBuilder() { json["asset"] = {{"version", "2.0"}, {"generator", "agmap tests"}}; }

  template <class T>
  int view(const std::vector<T>& data, int stride = 0, int target = 0) {
    return view_bytes(data.data(), data.size() * sizeof(T), stride, target);
  }
  int view_bytes(const void* data, size_t n, int stride = 0, int target = 0) {
    while (bin.size() % 4) bin.push_back(0);
    ojson v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", n}};
    if (stride) v["byteStride"] = stride;
    if (target) v["target"] = target;
    const auto* p = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), p, p + n);
    json["bufferViews"].push_back(v);
    return static_cast<int>(json["bufferViews"].size()) - 1;
  }
  int accessor(int view, int component_type, size_t count, const std::string& type,
               size_t offset = 0, bool normalized = false) {
    ojson a = {{"componentType", component_type}, {"count", count}, {"type", type}};
    if (view >= 0) a["bufferView"] = view;
    if (offset) a["byteOffset"] = offset;
    if (normalized) a["normalized"] = true;
    json["accessors"].push_back(a);
    return static_cast<int>(json["accessors"].size()) - 1;
  }
  // min/max as glTF requires on POSITION (raw component values).
  void min_max(int accessor, const std::vector<double>& mn, const std::vector<double>& mx) {
    json["accessors"][accessor]["min"] = mn;
    json["accessors"][accessor]["max"] = mx;
  }
  int float_positions(const std::vector<float>& p) {
    const int a = accessor(view(p, 0, 34962), 5126, p.size() / 3, "VEC3");
    std::vector<double> mn(3, std::numeric_limits<double>::infinity()),
        mx(3, -std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < p.size(); ++i)
      mn[i % 3] = std::min(mn[i % 3], double(p[i])), mx[i % 3] = std::max(mx[i % 3], double(p[i]));
    min_max(a, mn, mx);
    return a;
  }
  int mesh(const std::string& name) {
    json["meshes"].push_back({{"name", name}, {"primitives", ojson::array()}});
    return static_cast<int>(json["meshes"].size()) - 1;
  }
  ojson& primitive(int mesh, int position_accessor, int indices = -1, int mode = 4) {
    ojson p = {{"attributes", {{"POSITION", position_accessor}}}};
    if (indices >= 0) p["indices"] = indices;
    if (mode != 4) p["mode"] = mode;
    json["meshes"][mesh]["primitives"].push_back(p);
    return json["meshes"][mesh]["primitives"].back();
  }
  int node(int mesh, const std::string& name) {
    json["nodes"].push_back({{"name", name}, {"mesh", mesh}});
    const int n = static_cast<int>(json["nodes"].size()) - 1;
    if (!json.contains("scenes"))
      json["scenes"] = ojson::array({{{"nodes", ojson::array()}}}), json["scene"] = 0;
    json["scenes"][0]["nodes"].push_back(n);
    return n;
  }

  std::string write_gltf(const std::string& dir, const std::string& name) const {
    ojson j = json;
    j["buffers"] = ojson::array({{{"byteLength", bin.size()}, {"uri", name + ".bin"}}});
    std::ofstream(std::filesystem::path(dir) / (name + ".bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
    return write_text(dir, name + ".gltf", j.dump(2));
  }
  std::string write_embedded(const std::string& dir, const std::string& name) const {
    return write_text(dir, name + ".gltf", embedded_text());
  }
  std::string write_glb(const std::string& dir, const std::string& name) const {
    return write_text(dir, name + ".glb", glb_bytes());
  }
  // The file contents themselves: .gltf text with a data: URI buffer, and GLB bytes.
  std::string embedded_text() const {
    ojson j = json;
    j["buffers"] = ojson::array({{{"byteLength", bin.size()},
                                  {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    return j.dump(2);
  }
  std::string glb_bytes() const {
    ojson j = json;
    if (!bin.empty()) j["buffers"] = ojson::array({{{"byteLength", bin.size()}}});
    return glb(j.dump(), bin);
  }
  // A GLB of this JSON text (padded with spaces) and BIN chunk (padded with zeros; none if empty).
  static std::string glb(std::string js, std::vector<unsigned char> b) {
    while (b.size() % 4) b.push_back(0);
    while (js.size() % 4) js += ' ';
    std::string out = "glTF";
    auto put = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    put(2);
    put(static_cast<uint32_t>(12 + 8 + js.size() + (b.empty() ? 0 : 8 + b.size())));
    put(static_cast<uint32_t>(js.size()));
    put(0x4E4F534Au);
    out += js;
    if (!b.empty()) {
      put(static_cast<uint32_t>(b.size()));
      put(0x004E4942u);
      out.append(reinterpret_cast<const char*>(b.data()), b.size());
    }
    return out;
  }

  static std::string write_text(const std::string& dir, const std::string& name,
                                const std::string& text) {
    const std::string p = (std::filesystem::path(dir) / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  static std::string base64(const std::vector<unsigned char>& b) {
    static const char* c = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string s;
    size_t i = 0;
    for (; i + 2 < b.size(); i += 3) {
      const uint32_t v = b[i] << 16 | b[i + 1] << 8 | b[i + 2];
      s += c[v >> 18], s += c[(v >> 12) & 63], s += c[(v >> 6) & 63], s += c[v & 63];
    }
    if (i + 1 == b.size()) {
      const uint32_t v = b[i] << 16;
      s += c[v >> 18], s += c[(v >> 12) & 63], s += "==";
    } else if (i + 2 == b.size()) {
      const uint32_t v = b[i] << 16 | b[i + 1] << 8;
      s += c[v >> 18], s += c[(v >> 12) & 63], s += c[(v >> 6) & 63], s += '=';
    }
    return s;
  }
};

// mesh 0 "sheet": TRIANGLES (UNSIGNED_SHORT indices), TRIANGLE_STRIP (non-indexed), TRIANGLE_FAN
//   (UNSIGNED_BYTE indices) sharing edges, and a LINES primitive; 12 input vertices, welded 7.
// mesh 1 "interleaved": POSITION and NORMAL in one buffer view, byteStride 24.
// mesh 2 "quantized": normalized SHORT positions and plain UNSIGNED_BYTE positions
//   (KHR_mesh_quantization), two primitives.
// mesh 3 "sparse": a sparse POSITION accessor on zeros, and one on a buffer view.
// Nodes: mesh 0 twice, then meshes 1, 2, 3.
inline GltfBuilder many_kinds() {
  GltfBuilder b;
  const int sheet = b.mesh("sheet");
  {
    const int p0 = b.float_positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    const int i0 =
        b.accessor(b.view(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, 0, 34963), 5123, 6, "SCALAR");
    b.primitive(sheet, p0, i0);
    const int p1 = b.float_positions({1, 0, 0, 2, 0, 0, 1, 1, 0, 2, 1, 0});
    b.primitive(sheet, p1, -1, 5);
    const int p2 = b.float_positions({1, 1.5f, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0});
    const int i2 =
        b.accessor(b.view(std::vector<uint8_t>{0, 1, 2, 3}, 0, 34963), 5121, 4, "SCALAR");
    b.primitive(sheet, p2, i2, 6);
    const int p3 = b.float_positions({0, 0, 1, 1, 1, 1});
    b.primitive(sheet, p3, -1, 1);
  }
  const int inter = b.mesh("interleaved");
  {
    std::vector<float> data = {0, 0, 0, 0, 0, 1, 3, 0, 0, 0, 0, 1, 0, 3, 0, 0, 0, 1};
    const int v = b.view(data, 24, 34962);
    const int p = b.accessor(v, 5126, 3, "VEC3", 0);
    b.min_max(p, {0, 0, 0}, {3, 3, 0});
    const int n = b.accessor(v, 5126, 3, "VEC3", 12);
    b.primitive(inter, p)["attributes"]["NORMAL"] = n;
  }
  const int quant = b.mesh("quantized");
  {
    std::vector<int16_t> s = {0, 0, 0, 0, 32767, 0, 0, 0, 0, 32767, 0, 0};  // 3 x VEC3, stride 8
    const int ps = b.accessor(b.view(s, 8, 34962), 5122, 3, "VEC3", 0, true);
    b.min_max(ps, {0, 0, 0}, {32767, 32767, 0});
    b.primitive(quant, ps);
    std::vector<uint8_t> u = {0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0};  // 3 x VEC3, stride 4
    const int pu = b.accessor(b.view(u, 4, 34962), 5121, 3, "VEC3");
    b.min_max(pu, {0, 0, 0}, {2, 2, 0});
    b.primitive(quant, pu);
    b.json["extensionsUsed"] = {"KHR_mesh_quantization"};
    b.json["extensionsRequired"] = {"KHR_mesh_quantization"};
  }
  const int sparse = b.mesh("sparse");
  {
    const int si = b.view(std::vector<uint16_t>{1, 2});
    const int sv = b.view(std::vector<float>{5, 0, 0, 0, 5, 0});
    const int p = b.accessor(-1, 5126, 3, "VEC3");
    b.json["accessors"][p]["sparse"] = {{"count", 2},
                                        {"indices", {{"bufferView", si}, {"componentType", 5123}}},
                                        {"values", {{"bufferView", sv}}}};
    b.min_max(p, {0, 0, 0}, {5, 5, 0});
    b.primitive(sparse, p);
  }
  b.node(sheet, "sheet A");
  b.node(sheet, "sheet B");
  b.node(inter, "interleaved");
  b.node(quant, "quantized");
  b.node(sparse, "sparse");
  return b;
}

}  // namespace agmap::test
