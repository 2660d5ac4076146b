#include "support/gltf_builder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

namespace agmap::test {

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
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
    const unsigned n = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += table[(n >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string gltf_with_triangles(const std::vector<float>& positions, const std::vector<unsigned>& indices) {
  using nlohmann::json;
  std::string bytes(positions.size() * 4 + indices.size() * 4, '\0');
  std::memcpy(bytes.data(), positions.data(), positions.size() * 4);
  if (!indices.empty()) std::memcpy(bytes.data() + positions.size() * 4, indices.data(), indices.size() * 4);
  const size_t nv = positions.size() / 3;
  std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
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
  doc["buffers"] = json::array({{{"byteLength", bytes.size()}, {"uri", "data:application/octet-stream;base64," + base64(bytes)}}});
  doc["bufferViews"] = json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", positions.size() * 4}, {"target", 34962}}});
  doc["accessors"] = json::array({{{"bufferView", 0}, {"componentType", 5126}, {"count", nv}, {"type", "VEC3"}, {"min", lo}, {"max", hi}}});
  if (!indices.empty()) {
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", positions.size() * 4}, {"byteLength", indices.size() * 4}, {"target", 34963}});
    doc["accessors"].push_back({{"bufferView", 1}, {"componentType", 5125}, {"count", indices.size()}, {"type", "SCALAR"}});
  }
  return doc.dump(1);
}

}  // namespace agmap::test
