// Fuzz target: KHR_draco_mesh_compression streams. The input is
//   byte 0      bits 0-1: indices componentType (UNSIGNED_BYTE, SHORT, INT); bit 2: a NORMAL,
//               bit 3: a TEXCOORD_0 (Draco attribute 2); bits 4-5, 6-7: the Draco attribute ids
//               of POSITION and NORMAL
//   bytes 1-4   the attribute accessors' count, bytes 5-8 the indices accessor's count (LE)
//   the rest    the Draco stream,
// wrapped in a GLB with one Draco primitive, so that the fuzzer mutates the stream itself and the
// counts the JSON claims for it (seeds: tests/fuzz/seeds/draco, from Box_Draco.glb).
#include <cstring>

#include "agmap/io/asset.h"
#include "fuzz/fuzz_input.h"

namespace {

uint32_t le32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

std::string glb(const std::string& json, const uint8_t* bin, size_t bin_size) {
  std::string js = json;
  while (js.size() % 4) js += ' ';
  const size_t padded = (bin_size + 3) / 4 * 4;
  std::string out = "glTF";
  auto put = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  put(2);
  put(static_cast<uint32_t>(12 + 8 + js.size() + 8 + padded));
  put(static_cast<uint32_t>(js.size()));
  put(0x4E4F534Au);
  out += js;
  put(static_cast<uint32_t>(padded));
  put(0x004E4942u);
  out.append(reinterpret_cast<const char*>(bin), bin_size);
  out.append(padded - bin_size, '\0');
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 9) return 0;
  const int index_types[4] = {5121, 5123, 5125, 5125};
  const int index_type = index_types[data[0] & 3];
  const bool normal = data[0] & 4, uv = data[0] & 8;
  const uint32_t count = le32(data + 1), index_count = le32(data + 5);
  const uint8_t* stream = data + 9;
  const size_t stream_size = size - 9;
  const std::string n = std::to_string(count);
  const std::string position_id = std::to_string((data[0] >> 4) & 3),
                    normal_id = std::to_string(data[0] >> 6);
  std::string attributes = "\"POSITION\":1", draco_attributes = "\"POSITION\":" + position_id,
              accessors = "{\"componentType\":" + std::to_string(index_type) +
                          ",\"count\":" + std::to_string(index_count) +
                          ",\"type\":\"SCALAR\"},{\"componentType\":5126,\"count\":" + n +
                          ",\"type\":\"VEC3\",\"min\":[-1,-1,-1],\"max\":[1,1,1]}";
  int next = 2;
  if (normal) {
    attributes += ",\"NORMAL\":" + std::to_string(next++);
    draco_attributes += ",\"NORMAL\":" + normal_id;
    accessors += ",{\"componentType\":5126,\"count\":" + n + ",\"type\":\"VEC3\"}";
  }
  if (uv) {
    attributes += ",\"TEXCOORD_0\":" + std::to_string(next++);
    draco_attributes += ",\"TEXCOORD_0\":2";
    accessors += ",{\"componentType\":5126,\"count\":" + n + ",\"type\":\"VEC2\"}";
  }
  const std::string json =
      "{\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"KHR_draco_mesh_compression\"],"
      "\"extensionsRequired\":[\"KHR_draco_mesh_compression\"],"
      "\"buffers\":[{\"byteLength\":" +
      std::to_string(stream_size) +
      "}],"
      "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" +
      std::to_string(stream_size) +
      "}],"
      "\"accessors\":[" +
      accessors +
      "],"
      "\"meshes\":[{\"primitives\":[{\"attributes\":{" +
      attributes +
      "},\"indices\":0,\"mode\":4,"
      "\"extensions\":{\"KHR_draco_mesh_compression\":{\"bufferView\":0,\"attributes\":{" +
      draco_attributes +
      "}}}}]}],"
      "\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],\"scene\":0}";
  const std::string file = glb(json, stream, stream_size);
  const std::string path = agmap::fuzz::input_file(reinterpret_cast<const uint8_t*>(file.data()),
                                                   file.size(), "input.glb");
  return agmap::fuzz::run([&] { agmap::load_asset(path); });
}
