#include "support/gltf_builder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

namespace agmap::test {

void GltfScene::add_root(int mesh, const std::vector<double>& matrix) {
  nlohmann::json n = {{"mesh", mesh}};
  if (!matrix.empty()) n["matrix"] = matrix;
  nodes.push_back(n);
  roots.push_back(static_cast<int>(nodes.size()) - 1);
}

std::string GltfScene::text() const {
  using nlohmann::json;
  std::string bytes;
  json accessors = json::array(), views = json::array(), jmeshes = json::array();
  auto add = [&](const void* data, size_t size, size_t count, int component, const char* type,
                 int target, const std::vector<float>* minmax) {
    while (bytes.size() % 4) bytes.push_back('\0');
    views.push_back(
        {{"buffer", 0}, {"byteOffset", bytes.size()}, {"byteLength", size}, {"target", target}});
    bytes.append(static_cast<const char*>(data), size);
    json a = {{"bufferView", views.size() - 1},
              {"componentType", component},
              {"count", count},
              {"type", type}};
    if (minmax) {
      std::vector<float> lo(3, 1e30f), hi(3, -1e30f);
      for (size_t i = 0; i < count; ++i)
        for (int k = 0; k < 3; ++k)
          lo[k] = std::min(lo[k], (*minmax)[3 * i + k]),
          hi[k] = std::max(hi[k], (*minmax)[3 * i + k]);
      a["min"] = lo, a["max"] = hi;
    }
    accessors.push_back(a);
    return static_cast<int>(accessors.size() - 1);
  };
  for (const auto& mesh : meshes) {
    json prims = json::array();
    for (const GltfPrimitive& p : mesh) {
      json attrs;
      attrs["POSITION"] = add(p.positions.data(), p.positions.size() * 4, p.positions.size() / 3,
                              5126, "VEC3", 34962, &p.positions);
      if (!p.normals.empty())
        attrs["NORMAL"] = add(p.normals.data(), p.normals.size() * 4, p.normals.size() / 3, 5126,
                              "VEC3", 34962, nullptr);
      if (!p.source.empty())
        attrs["_SOURCE"] = add(p.source.data(), p.source.size() * 4, p.source.size(), 5126,
                               "SCALAR", 34962, nullptr);
      json jp = {{"attributes", attrs}, {"mode", p.mode}};
      if (!p.indices.empty())
        jp["indices"] = add(p.indices.data(), p.indices.size() * 4, p.indices.size(), 5125,
                            "SCALAR", 34963, nullptr);
      prims.push_back(jp);
    }
    jmeshes.push_back({{"primitives", prims}});
  }
  json doc;
  doc["asset"] = {{"version", "2.0"}};
  doc["scene"] = 0;
  doc["scenes"] = json::array({{{"nodes", roots}}});
  doc["nodes"] = nodes;
  doc["meshes"] = jmeshes;
  doc["buffers"] =
      json::array({{{"byteLength", bytes.size()},
                    {"uri", "data:application/octet-stream;base64," + base64(bytes)}}});
  doc["bufferViews"] = views;
  doc["accessors"] = accessors;
  return doc.dump(1);
}

void GltfScene::write(const std::string& path) const { std::ofstream(path) << text(); }

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += table[(n >> 6) & 63];
    out += table[n & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned n = static_cast<unsigned char>(bytes[i]) << 16;
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned n = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += table[(n >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string gltf_with_triangles(const std::vector<float>& positions,
                                const std::vector<unsigned>& indices) {
  using nlohmann::json;
  std::string bytes(positions.size() * 4 + indices.size() * 4, '\0');
  std::memcpy(bytes.data(), positions.data(), positions.size() * 4);
  if (!indices.empty())
    std::memcpy(bytes.data() + positions.size() * 4, indices.data(), indices.size() * 4);
  const size_t nv = positions.size() / 3;
  std::vector<double> lo(3, std::numeric_limits<double>::infinity()),
      hi(3, -std::numeric_limits<double>::infinity());
  for (size_t v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) {
      const double x = positions[3 * v + c];
      if (std::isnan(x)) continue;
      lo[c] = std::min(lo[c], x);
      hi[c] = std::max(hi[c], x);
    }
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(lo[c])) lo[c] = hi[c] = 0;
  json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "agmap tests"}};
  doc["scene"] = 0;
  doc["scenes"] = json::array({{{"nodes", {0}}}});
  doc["nodes"] = json::array({{{"mesh", 0}, {"name", "test"}}});
  json prim = {{"attributes", {{"POSITION", 0}}}, {"mode", 4}};
  if (!indices.empty()) prim["indices"] = 1;
  doc["meshes"] = json::array({{{"primitives", json::array({prim})}}});
  doc["buffers"] =
      json::array({{{"byteLength", bytes.size()},
                    {"uri", "data:application/octet-stream;base64," + base64(bytes)}}});
  doc["bufferViews"] = json::array({{{"buffer", 0},
                                     {"byteOffset", 0},
                                     {"byteLength", positions.size() * 4},
                                     {"target", 34962}}});
  doc["accessors"] = json::array({{{"bufferView", 0},
                                   {"componentType", 5126},
                                   {"count", nv},
                                   {"type", "VEC3"},
                                   {"min", lo},
                                   {"max", hi}}});
  if (!indices.empty()) {
    doc["bufferViews"].push_back({{"buffer", 0},
                                  {"byteOffset", positions.size() * 4},
                                  {"byteLength", indices.size() * 4},
                                  {"target", 34963}});
    doc["accessors"].push_back({{"bufferView", 1},
                                {"componentType", 5125},
                                {"count", indices.size()},
                                {"type", "SCALAR"}});
  }
  return doc.dump(1);
}

}  // namespace agmap::test
