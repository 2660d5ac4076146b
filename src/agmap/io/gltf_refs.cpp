#include "agmap/io/gltf_refs.h"

#include <array>
#include <cstring>
#include <functional>

namespace agmap {

using ojson = nlohmann::ordered_json;

namespace {

// The object kinds that reference one another by index; the first eight can be removed.
enum Kind {
  accessor,
  buffer_view,
  image,
  sampler,
  texture,
  material,
  mesh,
  node,
  scene,
  skin,
  animation,
  kind_count
};
constexpr int kPrunable = node + 1;
const std::array<const char*, kind_count> kArrays = {
    "accessors", "bufferViews", "images", "samplers", "textures",  "materials",
    "meshes",    "nodes",       "scenes", "skins",    "animations"};

// Gets each reference's target and index and returns its new index, or -1 to remove the reference.
using Remap = std::function<int(Kind target, int index)>;

bool is_index(const ojson& v) { return v.is_number_integer() && v.get<long long>() >= 0; }

// The reference at obj[key]: rewritten, or erased when it goes.
void ref(ojson& obj, const char* key, Kind target, const Remap& f) {
  if (!obj.is_object() || !obj.contains(key) || !is_index(obj[key])) return;
  const int now = f(target, obj[key].get<int>());
  if (now < 0)
    obj.erase(key);
  else
    obj[key] = now;
}

// Every value of obj (an attributes object): rewritten, or the key erased.
void ref_values(ojson& obj, Kind target, const Remap& f) {
  if (!obj.is_object()) return;
  std::vector<std::string> gone;
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!is_index(it.value())) continue;
    const int now = f(target, it.value().get<int>());
    if (now < 0)
      gone.push_back(it.key());
    else
      it.value() = now;
  }
  for (const std::string& k : gone) obj.erase(k);
}

// obj[key], an array of indices: rewritten, removed entries left out.
void ref_array(ojson& obj, const char* key, Kind target, const Remap& f) {
  if (!obj.is_object() || !obj.contains(key) || !obj[key].is_array()) return;
  ojson kept = ojson::array();
  for (const ojson& v : obj[key]) {
    if (!is_index(v)) {
      kept.push_back(v);
      continue;
    }
    const int now = f(target, v.get<int>());
    if (now >= 0) kept.push_back(now);
  }
  // glTF allows no empty children or scene node list: a node whose children all went has none.
  if (kept.empty() && obj[key].size() > 0 &&
      (std::string(key) == "children" || std::string(key) == "nodes"))
    obj.erase(key);
  else
    obj[key] = std::move(kept);
}

// Texture references in a material: every {"index": n} under a key ending in "Texture", in the
// material and its extensions (KHR_materials_*), extras left alone.
void material_textures(ojson& obj, const Remap& f) {
  if (!obj.is_object()) return;
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (it.key() == "extras" || !it.value().is_object()) continue;
    const std::string& k = it.key();
    if (k.size() >= 7 && k.compare(k.size() - 7, 7, "Texture") == 0)
      ref(it.value(), "index", texture, f);
    else
      material_textures(it.value(), f);
  }
}

ojson* member(ojson& obj, const char* key) {
  return obj.is_object() && obj.contains(key) ? &obj[key] : nullptr;
}

// Every reference held by object `o` of kind `kind`.
void object_refs(ojson& o, Kind kind, const Remap& f) {
  if (!o.is_object()) return;
  ojson* ext = member(o, "extensions");
  switch (kind) {
    case accessor:
      ref(o, "bufferView", buffer_view, f);
      if (ojson* sparse = member(o, "sparse"))
        for (const char* part : {"indices", "values"})
          if (ojson* p = member(*sparse, part)) ref(*p, "bufferView", buffer_view, f);
      break;
    case image:
      ref(o, "bufferView", buffer_view, f);
      break;
    case texture:
      ref(o, "source", image, f);
      ref(o, "sampler", sampler, f);
      if (ext && ext->is_object())
        for (auto it = ext->begin(); it != ext->end(); ++it)
          ref(it.value(), "source", image, f);  // basisu, webp, avif
      break;
    case material:
      material_textures(o, f);
      break;
    case mesh:
      if (ojson* prims = member(o, "primitives"))
        if (prims->is_array())
          for (ojson& p : *prims) {
            if (ojson* a = member(p, "attributes")) ref_values(*a, accessor, f);
            ref(p, "indices", accessor, f);
            ref(p, "material", material, f);
            if (ojson* targets = member(p, "targets"))
              if (targets->is_array())
                for (ojson& t : *targets) ref_values(t, accessor, f);
            if (ojson* pext = member(p, "extensions")) {
              if (ojson* draco = member(*pext, "KHR_draco_mesh_compression"))
                ref(*draco, "bufferView", buffer_view, f);
              if (ojson* variants = member(*pext, "KHR_materials_variants"))
                if (ojson* mappings = member(*variants, "mappings"))
                  if (mappings->is_array())
                    for (ojson& m : *mappings) ref(m, "material", material, f);
            }
          }
      break;
    case node:
      ref_array(o, "children", node, f);
      ref(o, "mesh", mesh, f);
      if (ext)
        if (ojson* inst = member(*ext, "EXT_mesh_gpu_instancing"))
          if (ojson* a = member(*inst, "attributes")) ref_values(*a, accessor, f);
      break;
    case scene:
      ref_array(o, "nodes", node, f);
      break;
    case skin:
      ref(o, "inverseBindMatrices", accessor, f);
      ref_array(o, "joints", node, f);
      ref(o, "skeleton", node, f);
      break;
    case animation:
      if (ojson* samplers = member(o, "samplers"))
        if (samplers->is_array())
          for (ojson& s : *samplers) ref(s, "input", accessor, f), ref(s, "output", accessor, f);
      if (ojson* channels = member(o, "channels"))
        if (channels->is_array())
          for (ojson& c : *channels)
            if (ojson* t = member(c, "target")) ref(*t, "node", node, f);
      break;
    default:
      break;
  }
}

// Extensions whose index references object_refs knows, or that hold none into the arrays above.
bool known_extension(const std::string& e) {
  static const char* known[] = {
      "KHR_draco_mesh_compression", "KHR_mesh_quantization",   "KHR_texture_transform",
      "KHR_texture_basisu",         "EXT_texture_webp",        "EXT_texture_avif",
      "KHR_lights_punctual",        "EXT_mesh_gpu_instancing", "KHR_xmp_json_ld"};
  for (const char* k : known)
    if (e == k) return true;
  return e.rfind("KHR_materials_", 0) == 0;
}

size_t count_of(const ojson& j, Kind k) {
  return j.contains(kArrays[k]) && j[kArrays[k]].is_array() ? j[kArrays[k]].size() : 0;
}

using Flags = std::array<std::vector<char>, kind_count>;

// Which objects the live objects of `j` reference (read only: the remap returns what it gets).
Flags referenced(ojson j, const Flags* live) {
  Flags out;
  for (int k = 0; k < kind_count; ++k) out[k].assign(count_of(j, static_cast<Kind>(k)), 0);
  const Remap mark = [&](Kind t, int i) {
    if (i < static_cast<int>(out[t].size())) out[t][i] = 1;
    return i;
  };
  for (int k = 0; k < kind_count; ++k)
    for (size_t i = 0; i < out[k].size(); ++i)
      if (!live || (*live)[k][i]) object_refs(j[kArrays[k]][i], static_cast<Kind>(k), mark);
  return out;
}

bool named_agmap(const ojson& o) {
  return o.is_object() && o.contains("name") && o["name"].is_string() &&
         o["name"].get<std::string>().rfind("AG_", 0) == 0;
}

}  // namespace

bool written_by_agmap(const ojson& json) {
  for (const ojson* holder : {json.contains("asset") ? &json["asset"] : nullptr, &json}) {
    if (holder == nullptr || !holder->is_object() || !holder->contains("extras")) continue;
    const ojson& extras = (*holder)["extras"];
    if (extras.is_object() && extras.contains("agmap") && extras["agmap"].is_object()) return true;
  }
  return false;
}

bool agmap_texcoord_name(const std::string& name) {
  return name == "AG_atlas" || name == "AG_map_texcoord";
}

GltfDrop strip_agmap_outputs(ojson& j) {
  GltfDrop drop;
  if (j.contains("meshes") && j["meshes"].is_array())
    for (ojson& m : j["meshes"]) {
      if (!m.is_object() || !m.contains("primitives") || !m["primitives"].is_array()) continue;
      for (ojson& p : m["primitives"]) {
        if (!p.is_object() || !p.contains("attributes") || !p["attributes"].is_object()) continue;
        std::vector<std::string> ours;
        for (auto it = p["attributes"].begin(); it != p["attributes"].end(); ++it) {
          const bool map_texcoord =
              it.key().rfind("TEXCOORD_", 0) == 0 && is_index(it.value()) &&
              j.contains("accessors") && it.value().get<size_t>() < j["accessors"].size() &&
              agmap_texcoord_name(
                  j["accessors"][it.value().get<size_t>()].value("name", std::string()));
          if (it.key().rfind("_AG_", 0) == 0 || map_texcoord) ours.push_back(it.key());
        }
        for (const std::string& k : ours) p["attributes"].erase(k);
      }
    }
  auto collect = [&](const char* key, std::vector<int>& into, bool leaf_only) {
    if (!j.contains(key) || !j[key].is_array()) return;
    for (size_t i = 0; i < j[key].size(); ++i) {
      const ojson& o = j[key][i];
      if (!named_agmap(o)) continue;
      if (leaf_only && o.contains("children") && o["children"].is_array() && !o["children"].empty())
        continue;
      into.push_back(static_cast<int>(i));
    }
  };
  collect("nodes", drop.nodes, true);
  collect("meshes", drop.meshes, false);
  collect("materials", drop.materials, false);
  collect("textures", drop.textures, false);
  collect("images", drop.images, false);
  return drop;
}

bool compact_gltf(ojson& j, std::vector<unsigned char>& bin, const ojson& input,
                  const GltfDrop& drop) {
  for (const char* key : {"extensionsUsed", "extensionsRequired"})
    if (j.contains(key) && j[key].is_array())
      for (const ojson& e : j[key])
        if (!e.is_string() || !known_extension(e.get<std::string>())) return false;

  Flags live;
  for (int k = 0; k < kind_count; ++k) live[k].assign(count_of(j, static_cast<Kind>(k)), 1);
  const Flags before = referenced(input, nullptr);
  auto drop_listed = [&](Kind k, const std::vector<int>& list) {
    for (int i : list)
      if (i >= 0 && i < static_cast<int>(live[k].size())) live[k][i] = 0;
  };
  drop_listed(node, drop.nodes);
  drop_listed(mesh, drop.meshes);
  drop_listed(material, drop.materials);
  drop_listed(texture, drop.textures);
  drop_listed(image, drop.images);
  // What only dropped objects referenced goes too, until nothing changes (a node's mesh, then its
  // accessors, then their buffer views).
  for (bool changed = true; changed;) {
    changed = false;
    const Flags now = referenced(j, &live);
    for (int k = 0; k < kPrunable; ++k)
      for (size_t i = 0; i < live[k].size() && i < before[k].size(); ++i)
        if (live[k][i] && before[k][i] && !now[k][i]) live[k][i] = 0, changed = true;
  }
  bool any = false;
  std::array<std::vector<int>, kind_count> new_index;
  for (int k = 0; k < kind_count; ++k) {
    int next = 0;
    for (char alive : live[k]) {
      new_index[k].push_back(alive ? next++ : -1);
      any = any || !alive;
    }
  }
  if (!any) return true;

  // The views that stay, packed in their order; each keeps its offset modulo 16.
  if (j.contains("bufferViews") && j["bufferViews"].is_array()) {
    ojson& views = j["bufferViews"];
    for (const ojson& v : views)
      if (!v.is_object() || v.value("buffer", 0) != 0 ||
          v.value("byteOffset", size_t(0)) + v.value("byteLength", size_t(0)) > bin.size())
        return false;  // a view outside our one buffer: leave everything as it is
    std::vector<unsigned char> packed;
    for (size_t i = 0; i < views.size(); ++i) {
      ojson& v = views[i];
      if (!live[buffer_view][i]) continue;
      const size_t offset = v.value("byteOffset", size_t(0)),
                   length = v.value("byteLength", size_t(0));
      while (packed.size() % 16 != offset % 16) packed.push_back(0);
      v["byteOffset"] = packed.size();
      packed.insert(packed.end(), bin.begin() + static_cast<std::ptrdiff_t>(offset),
                    bin.begin() + static_cast<std::ptrdiff_t>(offset + length));
    }
    bin = std::move(packed);
  }
  const Remap renumber = [&](Kind t, int i) {
    return i < static_cast<int>(new_index[t].size()) ? new_index[t][i] : i;
  };
  for (int k = 0; k < kind_count; ++k)
    for (size_t i = 0; i < live[k].size(); ++i)
      if (live[k][i]) object_refs(j[kArrays[k]][i], static_cast<Kind>(k), renumber);
  for (int k = 0; k < kPrunable; ++k) {
    if (!j.contains(kArrays[k]) || !j[kArrays[k]].is_array()) continue;
    ojson kept = ojson::array();
    for (size_t i = 0; i < live[k].size(); ++i)
      if (live[k][i]) kept.push_back(std::move(j[kArrays[k]][i]));
    if (kept.empty())
      j.erase(kArrays[k]);
    else
      j[kArrays[k]] = std::move(kept);
  }
  // The preview material's extension, once no material is unlit any more.
  bool unlit = false;
  if (j.contains("materials"))
    for (const ojson& m : j["materials"])
      unlit = unlit || (m.contains("extensions") && m["extensions"].is_object() &&
                        m["extensions"].contains("KHR_materials_unlit"));
  if (!unlit) drop_extension_name(j, "KHR_materials_unlit");
  return true;
}

void drop_extension_name(ojson& j, const std::string& name) {
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    if (!j.contains(key) || !j[key].is_array()) continue;
    ojson kept = ojson::array();
    for (const ojson& e : j[key])
      if (e != name) kept.push_back(e);
    if (kept.empty())
      j.erase(key);
    else
      j[key] = std::move(kept);
  }
}

}  // namespace agmap
