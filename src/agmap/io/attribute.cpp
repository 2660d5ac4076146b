#include "agmap/io/attribute.h"

#include <limits>

#include "agmap/error.h"
#include "agmap/io/accessor.h"
#include "agmap/io/document.h"

namespace agmap {

std::vector<std::vector<double>> vertex_attribute(const Asset& asset, const std::string& name,
                                                  bool* found_out) {
  const AssetDocument& doc = *asset.document;
  if (doc.kind != AssetDocument::Kind::gltf)
    throw Error(asset.path + ": --source-attribute " + name +
                ": OBJ files carry no vertex attributes");
  std::vector<std::vector<double>> out(asset.meshes.size());
  bool found = false;
  for (size_t m = 0; m < asset.meshes.size(); ++m) {
    const MeshSurface& mesh = asset.meshes[m];
    out[m].assign(mesh.welded_of_input.size(), std::numeric_limits<double>::quiet_NaN());
    const tinygltf::Mesh& gm = doc.model.meshes[mesh.mesh];
    for (const PrimitiveRange& range : mesh.primitives) {
      const auto& attributes = gm.primitives[range.primitive].attributes;
      const auto it = attributes.find(name);
      if (it == attributes.end()) continue;
      const int accessor = it->second;
      const int components = component_count(doc.model.accessors[accessor].type);
      const std::vector<double> values = read_accessor(doc, accessor);
      if (components <= 0 || values.size() != static_cast<size_t>(range.vertex_count) * components)
        throw Error(asset.path + ": attribute " + name + " of mesh " + std::to_string(mesh.mesh) +
                    " primitive " + std::to_string(range.primitive) +
                    " does not have one value per vertex");
      for (int v = 0; v < range.vertex_count; ++v)
        out[m][range.first_input_vertex + v] = values[static_cast<size_t>(v) * components];
      found = true;
    }
  }
  if (found_out)
    *found_out = found;
  else if (!found)
    throw Error(asset.path + ": no triangle primitive has the attribute " + name);
  return out;
}

std::vector<std::vector<double>> point_attribute(const Asset& asset, const std::string& name,
                                                 bool& found) {
  found = false;
  std::vector<std::vector<double>> out(asset.point_primitives.size());
  if (asset.point_primitives.empty()) return out;
  const AssetDocument& doc = *asset.document;
  for (size_t p = 0; p < asset.point_primitives.size(); ++p) {
    const PointPrimitive& pp = asset.point_primitives[p];
    const size_t np = static_cast<size_t>(pp.positions.rows());
    out[p].assign(np, std::numeric_limits<double>::quiet_NaN());
    const auto& attributes = doc.model.meshes[pp.mesh].primitives[pp.primitive].attributes;
    const auto it = attributes.find(name);
    if (it == attributes.end()) continue;
    const int components = component_count(doc.model.accessors[it->second].type);
    const std::vector<double> values = read_accessor(doc, it->second);
    if (components <= 0 || values.size() != np * components)
      throw Error(asset.path + ": attribute " + name + " of " + pp.name +
                  " does not have one value per point");
    for (size_t i = 0; i < np; ++i) out[p][i] = values[i * components];
    found = true;
  }
  return out;
}

}  // namespace agmap
