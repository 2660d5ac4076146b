#include "support/gltf_json.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace agmap::test {
namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool is_glb(const std::string& bytes) {
  return bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0;
}

uint32_t json_chunk_length(const std::string& glb) {
  uint32_t n = 0;
  std::memcpy(&n, glb.data() + 12, 4);
  return n;
}

}  // namespace

nlohmann::ordered_json read_gltf_json(const std::string& path) {
  const std::string bytes = read_bytes(path);
  if (is_glb(bytes))
    return nlohmann::ordered_json::parse(bytes.substr(20, json_chunk_length(bytes)));
  return nlohmann::ordered_json::parse(bytes);
}

std::string write_glb_with_json(const std::string& glb, const nlohmann::ordered_json& doc,
                                const std::string& copy) {
  const std::string bytes = read_bytes(glb);
  if (!is_glb(bytes)) throw std::runtime_error(glb + " is not a GLB");
  std::string text = doc.dump();
  text.append((4 - text.size() % 4) % 4, ' ');
  const std::string rest = bytes.substr(20 + json_chunk_length(bytes));  // the BIN chunk
  const uint32_t total = static_cast<uint32_t>(12 + 8 + text.size() + rest.size());
  const uint32_t length = static_cast<uint32_t>(text.size()), type = 0x4E4F534Au;  // "JSON"
  std::string out = bytes.substr(0, 8);
  out.append(reinterpret_cast<const char*>(&total), 4);
  out.append(reinterpret_cast<const char*>(&length), 4);
  out.append(reinterpret_cast<const char*>(&type), 4);
  out += text + rest;
  std::ofstream(copy, std::ios::binary) << out;
  return copy;
}

}  // namespace agmap::test
