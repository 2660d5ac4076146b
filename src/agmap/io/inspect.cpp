// inspect_json / inspect_text: the report behind `agmap inspect`.
#include "agmap/io/inspect.h"

#include <fstream>
#include <map>
#include <sstream>

#include "agmap/io/document.h"

namespace agmap {

namespace {

const char* mode_name(int mode) {
  switch (mode) {
    case 0:
      return "POINTS";
    case 1:
      return "LINES";
    case 2:
      return "LINE_LOOP";
    case 3:
      return "LINE_STRIP";
    case 4:
      return "TRIANGLES";
    case 5:
      return "TRIANGLE_STRIP";
    case 6:
      return "TRIANGLE_FAN";
  }
  return "UNKNOWN";
}

}  // namespace

nlohmann::json inspect_json(const Asset& asset) {
  using nlohmann::json;
  json j;
  j["file"] = asset.path;
  j["input_vertices"] = asset.input_vertex_count;
  // POINTS primitives, numbered after every triangle vertex (see Asset::point_primitives).
  j["point_clouds"] = json::array();
  for (const PointPrimitive& p : asset.point_primitives)
    j["point_clouds"].push_back({{"mesh", p.mesh},
                                 {"primitive", p.primitive},
                                 {"points", p.positions.rows()},
                                 {"first_input_vertex", asset.input_vertex_count + p.first_point},
                                 {"normals", p.normals.rows() > 0}});
  const AssetDocument* doc = asset.document.get();
  const bool gltf = doc && doc->kind == AssetDocument::Kind::gltf;
  if (!doc) {
    j["format"] = "unknown";
  } else if (!gltf) {
    j["format"] = "obj";
  } else {
    const std::string ext = asset.path.size() >= 4 ? asset.path.substr(asset.path.size() - 4) : "";
    j["format"] = (ext == ".glb" || ext == ".GLB") ? "glb" : "gltf";
    const auto& m = doc->model;
    j["counts"] = {{"nodes", m.nodes.size()},         {"meshes", m.meshes.size()},
                   {"materials", m.materials.size()}, {"textures", m.textures.size()},
                   {"images", m.images.size()},       {"animations", m.animations.size()},
                   {"skins", m.skins.size()},         {"cameras", m.cameras.size()}};
    j["extensions_used"] = m.extensionsUsed;
    j["extensions_required"] = m.extensionsRequired;
  }
  json meshes = json::array();
  for (const MeshSurface& s : asset.meshes) {
    json mj;
    mj["mesh"] = s.mesh;
    mj["name"] = s.name;
    mj["input_vertices"] = s.stats.input_vertices;
    mj["input_triangles"] = s.stats.input_triangles;
    mj["welded_vertices"] = s.stats.welded_vertices;
    mj["welded_faces"] = s.surface.F.rows();
    mj["degenerate_faces"] = s.stats.degenerate_faces;
    mj["unreferenced_vertices"] = s.stats.unreferenced_vertices;
    mj["components"] = s.stats.components;
    mj["boundary_loops"] = s.stats.boundary_loops;
    mj["boundary_edges"] = s.stats.boundary_edges;
    mj["nonmanifold_edges"] = s.stats.nonmanifold_edges;
    mj["nonmanifold_vertices"] = s.stats.nonmanifold_vertices;
    mj["uv_sets"] = s.uv_sets;
    mj["weld_tolerance"] = s.stats.weld_tolerance;
    json prims = json::array();
    for (const PrimitiveRange& pr : s.primitives) {
      json pj;
      pj["primitive"] = pr.primitive;
      pj["vertices"] = pr.vertex_count;
      if (gltf) {
        const tinygltf::Primitive& p = doc->model.meshes[s.mesh].primitives[pr.primitive];
        pj["mode"] = mode_name(p.mode < 0 ? 4 : p.mode);
        pj["indexed"] = p.indices >= 0;
        json attrs = json::array();
        for (const auto& kv : p.attributes) attrs.push_back(kv.first);
        pj["attributes"] = attrs;
      } else {
        pj["mode"] = "TRIANGLES";
        pj["indexed"] = true;
        json attrs = json::array({"POSITION"});
        if (!s.uv_sets.empty()) attrs.push_back("TEXCOORD_0");
        pj["attributes"] = attrs;
      }
      prims.push_back(pj);
    }
    mj["primitives"] = prims;
    meshes.push_back(mj);
  }
  j["meshes"] = meshes;
  json other = json::array();
  if (gltf)
    for (size_t mi = 0; mi < doc->model.meshes.size(); ++mi)
      for (size_t pi = 0; pi < doc->model.meshes[mi].primitives.size(); ++pi) {
        const int mode = doc->model.meshes[mi].primitives[pi].mode;
        if (mode >= 0 && mode < 4)
          other.push_back({{"mesh", mi}, {"primitive", pi}, {"mode", mode_name(mode)}});
      }
  j["other_primitives"] = other;
  return j;
}

std::string inspect_text(const Asset& asset) {
  const nlohmann::json j = inspect_json(asset);
  std::ostringstream o;
  o << j["file"].get<std::string>() << " (" << j["format"].get<std::string>() << ")\n";
  if (j.contains("counts")) {
    const auto& c = j["counts"];
    o << "  " << c["nodes"] << " nodes, " << c["meshes"] << " meshes, " << c["materials"]
      << " materials, " << c["textures"] << " textures, " << c["images"] << " images, "
      << c["animations"] << " animations, " << c["skins"] << " skins\n";
    if (!j["extensions_used"].empty()) {
      o << "  extensions:";
      for (const auto& e : j["extensions_used"]) o << " " << e.get<std::string>();
      o << "\n";
    }
  }
  o << "  " << j["input_vertices"] << " input vertices on triangle primitives";
  if (!j["point_clouds"].empty()) {
    long long points = 0;
    for (const auto& p : j["point_clouds"]) points += p["points"].get<long long>();
    o << ", then " << points << " points";
  }
  o << "\n";
  for (const auto& m : j["meshes"]) {
    o << "  mesh " << m["mesh"];
    if (!m["name"].get<std::string>().empty()) o << " '" << m["name"].get<std::string>() << "'";
    o << ": " << m["primitives"].size() << " triangle primitive(s), " << m["input_vertices"]
      << " vertices, " << m["input_triangles"] << " triangles\n";
    o << "    welded: " << m["welded_vertices"] << " vertices, " << m["welded_faces"] << " faces ("
      << m["degenerate_faces"] << " degenerate dropped, " << m["unreferenced_vertices"]
      << " unreferenced vertices)\n";
    o << "    " << m["components"] << " component(s), " << m["boundary_loops"]
      << " boundary loop(s) (" << m["boundary_edges"] << " edges), " << m["nonmanifold_edges"]
      << " non-manifold edge(s), " << m["nonmanifold_vertices"] << " non-manifold vertex(es)\n";
    // uv_sets are the sets on every primitive (what a texture bake can use); a set only some
    // primitives have is named too, so that "none" does not read as "no UVs at all".
    std::map<std::string, int> on;
    for (const auto& p : m["primitives"])
      for (const auto& a : p["attributes"])
        if (a.get<std::string>().rfind("TEXCOORD_", 0) == 0) ++on[a.get<std::string>()];
    o << "    UV sets:";
    if (m["uv_sets"].empty()) o << " none";
    for (const auto& u : m["uv_sets"]) o << " TEXCOORD_" << u.get<int>();
    std::string some;
    for (const auto& [set, count] : on)
      if (count < static_cast<int>(m["primitives"].size()))
        some += (some.empty() ? "" : ", ") + set + " on " + std::to_string(count) + " of " +
                std::to_string(m["primitives"].size()) + " primitives";
    if (!some.empty()) o << " on every primitive (" << some << ")";
    o << "\n";
    for (const auto& p : m["primitives"])
      o << "    primitive " << p["primitive"] << ": " << p["mode"].get<std::string>() << ", "
        << p["vertices"] << " vertices"
        << (p["indexed"].get<bool>() ? ", indexed" : ", non-indexed") << "\n";
  }
  for (const auto& p : j["point_clouds"])
    o << "  mesh " << p["mesh"] << " primitive " << p["primitive"] << ": POINTS, " << p["points"]
      << " points, input vertices " << p["first_input_vertex"] << " to "
      << p["first_input_vertex"].get<long long>() + p["points"].get<long long>() - 1
      << (p["normals"].get<bool>() ? ", with normals" : ", no normals")
      << " (baked as a point cloud)\n";
  for (const auto& p : j["other_primitives"]) {
    if (p["mode"] == "POINTS" && !j["point_clouds"].empty()) continue;  // listed above
    o << "  mesh " << p["mesh"] << " primitive " << p["primitive"] << ": "
      << p["mode"].get<std::string>() << " (carried through)\n";
  }
  return o.str();
}

nlohmann::json inspect_ply_json(const PlyAsset& ply) {
  using nlohmann::json;
  json j;
  j["file"] = ply.path;
  j["format"] = "ply";
  j["encoding"] = ply.binary ? "binary" : "ascii";
  j["points"] = ply.cloud.P.rows();
  j["normals"] = ply.cloud.N.rows() > 0;
  // The header as written: "element NAME COUNT" lines, each followed by its "property ..." lines.
  json elements = json::array();
  std::ifstream in(ply.path, std::ios::binary);
  std::string line;
  while (std::getline(in, line) && line.rfind("end_header", 0) != 0) {
    std::istringstream ss(line);
    std::string word;
    ss >> word;
    if (word == "element") {
      std::string name;
      long long count = 0;
      ss >> name >> count;
      elements.push_back({{"name", name}, {"count", count}, {"properties", json::array()}});
    } else if (word == "property" && !elements.empty()) {
      std::string last, w;
      while (ss >> w) last = w;  // "property float x", "property list uchar int vertex_indices"
      elements.back()["properties"].push_back(last);
    }
  }
  j["elements"] = elements;
  return j;
}

std::string inspect_ply_text(const PlyAsset& ply) {
  const nlohmann::json j = inspect_ply_json(ply);
  std::ostringstream out;
  out << ply.path << ": PLY (" << j["encoding"].get<std::string>() << "), "
      << j["points"].get<long long>() << " points, "
      << (j["normals"].get<bool>() ? "with" : "without") << " normals\n";
  for (const auto& e : j["elements"]) {
    out << "  element " << e["name"].get<std::string>() << ": " << e["count"].get<long long>();
    std::string props;
    for (const auto& p : e["properties"])
      props += (props.empty() ? "" : " ") + p.get<std::string>();
    out << " (" << props << ")\n";
  }
  return out.str();
}

}  // namespace agmap
