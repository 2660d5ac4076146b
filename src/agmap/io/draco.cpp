// KHR_draco_mesh_compression through libdraco. Each compressed primitive's indices and attribute
// accessors are placeholders (count, type, min/max, no bufferView); the decoded values are stored
// per accessor in the accessor's declared componentType, so read_accessor and the writer treat
// them like any other data. The writer then stores them as plain buffer views and removes the
// extension from the primitive (and from extensionsUsed/Required when nothing else uses it).
#include "agmap/io/draco.h"

#include <draco/compression/decode.h>

#include <cstdint>
#include <cstring>

#include "agmap/error.h"
#include "agmap/io/accessor.h"

namespace agmap {

namespace {

template <class T>
bool convert_into(const draco::PointAttribute& att, draco::PointIndex p, int nc,
                  unsigned char* out) {
  T tmp[16];
  if (!att.ConvertValue<T>(att.mapped_index(p), static_cast<int8_t>(nc), tmp)) return false;
  std::memcpy(out, tmp, sizeof(T) * nc);
  return true;
}

bool convert_point(const draco::PointAttribute& att, draco::PointIndex p, int component_type,
                   int nc, unsigned char* out) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return convert_into<float>(att, p, nc, out);
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return convert_into<int8_t>(att, p, nc, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return convert_into<uint8_t>(att, p, nc, out);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return convert_into<int16_t>(att, p, nc, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return convert_into<uint16_t>(att, p, nc, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return convert_into<uint32_t>(att, p, nc, out);
  }
  return false;
}

}  // namespace

void decode_draco_primitives(AssetDocument& doc) {
  auto fail = [&](const std::string& problem) { return Error(doc.path + ": " + problem); };
  const nlohmann::ordered_json none = nlohmann::ordered_json::array();
  const auto& json_meshes =
      doc.json.contains("meshes") && doc.json["meshes"].is_array() ? doc.json["meshes"] : none;
  for (int mi = 0; mi < static_cast<int>(json_meshes.size()); ++mi) {
    const auto& jm = json_meshes[mi];
    const auto& prims = jm.is_object() && jm.contains("primitives") && jm["primitives"].is_array()
                            ? jm["primitives"]
                            : none;
    for (int pi = 0; pi < static_cast<int>(prims.size()); ++pi) {
      const auto& prim = prims[pi];
      if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object() ||
          !prim["extensions"].contains("KHR_draco_mesh_compression"))
        continue;
      const std::string who =
          "mesh " + std::to_string(mi) + " primitive " + std::to_string(pi) + " (Draco)";
      const auto& ext = prim["extensions"]["KHR_draco_mesh_compression"];
      if (!ext.is_object() || !ext.contains("bufferView") ||
          !ext["bufferView"].is_number_integer() || !ext.contains("attributes") ||
          !ext["attributes"].is_object())
        throw fail(who + ": the extension needs bufferView and attributes");
      const int bvi = ext["bufferView"].get<int>();
      if (bvi < 0 || bvi >= static_cast<int>(doc.model.bufferViews.size()))
        throw fail(who + ": bad bufferView");
      const tinygltf::BufferView& bv = doc.model.bufferViews[bvi];
      if (bv.buffer < 0 || bv.buffer >= static_cast<int>(doc.buffers.size()) ||
          bv.byteOffset > doc.buffers[bv.buffer].size() ||
          bv.byteLength > doc.buffers[bv.buffer].size() - bv.byteOffset)
        throw fail(who + ": its buffer view lies past the end of its buffer");

      draco::DecoderBuffer stream;
      stream.Init(reinterpret_cast<const char*>(doc.buffers[bv.buffer].data() + bv.byteOffset),
                  bv.byteLength);
      draco::Decoder decoder;
      auto decoded = decoder.DecodeMeshFromBuffer(&stream);
      if (!decoded.ok())
        throw fail(who + ": Draco could not decode it: " + decoded.status().error_msg_string());
      std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
      const uint32_t np = mesh->num_points(), nf = mesh->num_faces();

      // Indices.
      if (prim.contains("indices")) {
        if (!prim["indices"].is_number_integer())
          throw fail(who + ": indices is not an accessor number");
        const int ai = prim["indices"].get<int>();
        if (ai < 0 || ai >= static_cast<int>(doc.model.accessors.size()))
          throw fail(who + ": bad indices accessor");
        const tinygltf::Accessor& a = doc.model.accessors[ai];
        const int cs = component_size(a.componentType);
        if (a.type != TINYGLTF_TYPE_SCALAR ||
            (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
             a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
             a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
          throw fail(who + ": indices accessor " + std::to_string(ai) +
                     " is not unsigned integer scalars");
        if (a.count != static_cast<size_t>(nf) * 3)
          throw fail(who + ": indices accessor has " + std::to_string(a.count) +
                     " entries, Draco decoded " + std::to_string(nf) + " triangles");
        std::vector<unsigned char> out(a.count * cs);
        for (uint32_t f = 0; f < nf; ++f)
          for (int k = 0; k < 3; ++k) {
            const uint32_t v = mesh->face(draco::FaceIndex(f))[k].value();
            unsigned char* dst = &out[(3 * f + k) * cs];
            if (cs == 1) {
              const uint8_t x = static_cast<uint8_t>(v);
              std::memcpy(dst, &x, 1);
            } else if (cs == 2) {
              const uint16_t x = static_cast<uint16_t>(v);
              std::memcpy(dst, &x, 2);
            } else {
              std::memcpy(dst, &v, 4);
            }
          }
        doc.decoded_accessors[ai] = std::move(out);
      }
      // Attributes named in the extension; others on the primitive are plain accessors.
      for (auto it = ext["attributes"].begin(); it != ext["attributes"].end(); ++it) {
        if (!prim.contains("attributes") || !prim["attributes"].is_object() ||
            !prim["attributes"].contains(it.key()))
          throw fail(who + ": attribute " + it.key() +
                     " is in the extension but not on the primitive");
        if (!prim["attributes"][it.key()].is_number_integer() || !it.value().is_number_unsigned())
          throw fail(who + ": attribute " + it.key() +
                     " is not an accessor number and a Draco attribute id");
        const int ai = prim["attributes"][it.key()].get<int>();
        if (ai < 0 || ai >= static_cast<int>(doc.model.accessors.size()))
          throw fail(who + ": bad accessor for " + it.key());
        const tinygltf::Accessor& a = doc.model.accessors[ai];
        const draco::PointAttribute* att = mesh->GetAttributeByUniqueId(it.value().get<uint32_t>());
        if (!att)
          throw fail(who + ": Draco stream has no attribute id " + it.value().dump() + " for " +
                     it.key());
        if (a.count != np)
          throw fail(who + ": accessor for " + it.key() + " has " + std::to_string(a.count) +
                     " elements, Draco decoded " + std::to_string(np) + " points");
        const int nc = component_count(a.type), cs = component_size(a.componentType);
        if (nc == 0 || nc > 16 || cs == 0)
          throw fail(who + ": accessor for " + it.key() + " has an unknown type");
        std::vector<unsigned char> out(static_cast<size_t>(np) * nc * cs);
        for (uint32_t p = 0; p < np; ++p)
          if (!convert_point(*att, draco::PointIndex(p), a.componentType, nc,
                             &out[static_cast<size_t>(p) * nc * cs]))
            throw fail(who + ": Draco attribute " + it.key() +
                       " cannot be converted to its accessor's type");
        doc.decoded_accessors[ai] = std::move(out);
      }
      doc.draco_primitives.emplace_back(mi, pi);
    }
  }
}

}  // namespace agmap
