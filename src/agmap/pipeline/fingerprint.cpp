#include "agmap/pipeline/fingerprint.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "agmap/build_id.h"
#include "agmap/error.h"
#include "agmap/io/file.h"
#include "agmap/pipeline/options.h"
#include "agmap/pipeline/texture.h"
#include "agmap/version.h"

namespace agmap {
namespace {

namespace fs = std::filesystem;

// Two independent 64-bit FNV-1a streams: a change detector, not a cryptographic hash.
struct Hasher {
  uint64_t a = 0xcbf29ce484222325ull, b = 0x84222325cbf29ce4ull;
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      a = (a ^ p[i]) * 0x100000001b3ull;
      b = (b ^ p[i] ^ 0x5a) * 0x100000001b3ull;
    }
  }
  void add(const std::string& s) {
    const uint64_t n = s.size();
    add(&n, sizeof n);
    add(s.data(), s.size());
  }
  std::string hex() const {
    char buf[33];
    std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(a),
                  static_cast<unsigned long long>(b));
    return buf;
  }
};

std::string read_file(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) throw Error(p.string() + ": no such file");
  if (!fs::is_regular_file(p, ec)) throw Error(p.string() + ": not a file");
  std::string text;
  if (!read_whole_file(p.string(), text)) throw Error(p.string() + ": cannot be read");
  return text;
}

// The file a glTF URI that is not a data: URI names, percent-decoded as glTF URIs are.
fs::path uri_file(const fs::path& gltf, const std::string& uri) {
  std::string decoded;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size()) {
      decoded += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      decoded += uri[i];
    }
  }
  return gltf.parent_path() / decoded;
}

// The external files a .gltf names (buffers and images that are not data: URIs), percent-decoded
// as glTF URIs are.
// A glTF document's external files (buffers and images that are not data: URIs), each with
// the byteLength its entry declares (0 where none: images).
std::vector<std::pair<fs::path, unsigned long long>> external_files(const fs::path& gltf,
                                                                    const nlohmann::json& doc) {
  std::vector<std::pair<fs::path, unsigned long long>> out;
  if (!doc.is_object()) return out;
  for (const char* key : {"buffers", "images"}) {
    const auto list = doc.find(key);
    if (list == doc.end() || !list->is_array()) continue;
    for (const auto& item : *list) {
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
      const std::string uri = item["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue;
      const auto length = item.find("byteLength");
      out.emplace_back(uri_file(gltf, uri), length != item.end() && length->is_number_unsigned()
                                                ? length->get<uint64_t>()
                                                : 0);
    }
  }
  return out;
}

std::vector<fs::path> referenced_files(const fs::path& gltf, const std::string& text) {
  std::vector<fs::path> out;
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded()) return out;
  for (const auto& file : external_files(gltf, doc)) out.push_back(file.first);
  return out;
}

nlohmann::json gltf_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return nullptr;
  char magic[4] = {};
  in.read(magic, 4);
  if (in && std::memcmp(magic, "glTF", 4) == 0) {
    uint32_t header[2], chunk[2];
    in.read(reinterpret_cast<char*>(header), sizeof header);
    in.read(reinterpret_cast<char*>(chunk), sizeof chunk);
    if (!in || chunk[1] != 0x4E4F534Au || chunk[0] > (1u << 30)) return nullptr;
    std::string text(chunk[0], '\0');
    in.read(text.data(), chunk[0]);
    if (!in) return nullptr;
    return nlohmann::json::parse(text, nullptr, false);
  }
  in.close();
  std::string text;
  if (!read_whole_file(path, text)) return nullptr;
  return nlohmann::json::parse(text, nullptr, false);
}

}  // namespace

nlohmann::json location_free_settings(const BakeSettings& settings) {
  nlohmann::json s = settings_to_json(settings);
  s.erase("report");  // where the report goes does not change the output
  const fs::path output = fs::absolute(settings.output).lexically_normal();
  const fs::path folder = output.parent_path();
  s["input"] = fs::path(settings.input).filename().string();  // outputs record the input's name
  s["output"] = output.filename().string();
  for (const OptionSpec& spec : bake_options())
    if (spec.kind == OptionKind::path && s.contains(spec.name) && s[spec.name].is_string()) {
      const std::string p = s[spec.name].get<std::string>();
      if (p != "-")
        s[spec.name] =
            fs::absolute(p).lexically_normal().lexically_relative(folder).generic_string();
    }
  return s;
}

const char* build_id() { return AGMAP_BUILD_ID; }

std::string version_line() {
  return std::string("agmap ") + AGMAP_VERSION + " (" + AGMAP_BUILD_ID + ")";
}

std::string bake_fingerprint(const BakeSettings& settings) {
  Hasher h;
  h.add(std::string(AGMAP_VERSION));
  h.add(std::string(AGMAP_BUILD_ID));  // another build may make other outputs from the same input
  h.add(location_free_settings(settings).dump());
  const fs::path input(settings.input);
  const std::string text = read_file(input);
  h.add(text);
  if (input.extension() == ".gltf")
    for (const fs::path& p : referenced_files(input, text)) {
      h.add(p.filename().string());
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) h.add(read_file(p));
    }
  return h.hex();
}

std::vector<std::string> gltf_external_files(const std::string& gltf_path) {
  std::vector<std::string> out;
  std::error_code ec;
  if (fs::path(gltf_path).extension() != ".gltf" || !fs::is_regular_file(gltf_path, ec)) return out;
  for (const fs::path& p : referenced_files(gltf_path, read_file(gltf_path)))
    if (fs::is_regular_file(p, ec)) out.push_back(p.lexically_normal().string());
  return out;
}

std::string stored_fingerprint(const std::string& gltf_path) {
  std::error_code ec;
  if (!fs::is_regular_file(gltf_path, ec)) return "";
  const nlohmann::json doc = gltf_json(gltf_path);
  if (!doc.is_object()) return "";
  for (const nlohmann::json* holder : {&doc, doc.contains("asset") ? &doc["asset"] : nullptr}) {
    if (holder == nullptr || !holder->is_object()) continue;
    const auto extras = holder->find("extras");
    if (extras == holder->end() || !extras->is_object()) continue;
    const auto agmap = extras->find("agmap");
    if (agmap == extras->end() || !agmap->is_object()) continue;
    const auto fp = agmap->find("fingerprint");
    if (fp != agmap->end() && fp->is_string()) return fp->get<std::string>();
  }
  return "";
}

namespace {

// The length a GLB's header declares, or -1 for a file that is not a GLB.
long long glb_declared_length(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  uint32_t header[2] = {};
  in.read(magic, 4);
  in.read(reinterpret_cast<char*>(header), sizeof header);
  if (!in || std::memcmp(magic, "glTF", 4) != 0) return -1;
  return header[1];
}

bool file_has(const fs::path& p, unsigned long long bytes) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return false;
  const auto size = fs::file_size(p, ec);
  return !ec && size >= bytes;
}

}  // namespace

std::string missing_output_file(const BakeSettings& s) {
  for (const std::string* p : {&s.dump_values, &s.report, &s.curves_json})
    if (!p->empty() && *p != "-" && !file_has(*p, 0)) return *p;
  const nlohmann::json doc = gltf_json(s.output);
  if (!doc.is_object()) return s.output;
  const long long glb = glb_declared_length(s.output);
  if (glb >= 0 && !file_has(s.output, static_cast<unsigned long long>(glb))) return s.output;
  // A .gltf's own files, as the loader will want them (a buffer as long as its byteLength).
  for (const auto& [file, bytes] : external_files(s.output, doc))
    if (!file_has(file, bytes)) return file.string();
  // Every mesh's texture and preview: mesh 0 writes the path itself, mesh m its "_m" file.
  const nlohmann::json* textures = nullptr;
  if (doc.contains("asset") && doc["asset"].is_object()) {
    const nlohmann::json& asset = doc["asset"];
    if (asset.contains("extras") && asset["extras"].is_object() &&
        asset["extras"].contains("agmap") && asset["extras"]["agmap"].is_object() &&
        asset["extras"]["agmap"].contains("textures"))
      textures = &asset["extras"]["agmap"]["textures"];
  }
  std::vector<int> meshes = {0};  // mesh 0's files even when the output lists no textures
  if (textures && textures->is_array())
    for (const auto& t : *textures)
      if (t.is_object() && t.contains("mesh") && t["mesh"].is_number_integer())
        meshes.push_back(t["mesh"].get<int>());
  for (const std::string* p : {&s.texture, &s.preview})
    for (int m : meshes)
      if (!p->empty() && m >= 0 && !file_has(texture_path(*p, m), 0)) return texture_path(*p, m);
  return "";
}

}  // namespace agmap
