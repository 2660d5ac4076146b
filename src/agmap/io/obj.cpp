// OBJ through tinyobjloader: polygons triangulated as fans, every `v` line one input vertex in file
// order (0-based). The file is checked first for numbers tinyobjloader would read silently as 0.
#include <tiny_obj_loader.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "agmap/error.h"
#include "agmap/io/document.h"

namespace agmap {

namespace {

// Parses the numbers after a `v`, `vn` or `vt` keyword; false on anything that is not a number.
bool parse_numbers(const char* s, std::vector<double>& out) {
  out.clear();
  while (true) {
    while (*s == ' ' || *s == '\t' || *s == '\r') ++s;
    if (*s == '\0' || *s == '#') return true;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || errno == ERANGE) return false;
    if (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r' && *end != '#') return false;
    out.push_back(v);
    s = end;
  }
}

std::string line_problem(int line, const std::string& what) { return "line " + std::to_string(line) + ": " + what; }

}  // namespace

Asset load_obj(const std::string& path, const LoadOptions& options) {
  auto fail = [&](const std::string& problem) { return Error(path + ": " + problem); };

  // Pass 1: our own strict read of the vertex data, in double precision.
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail("cannot be opened for reading");
  auto doc = std::make_shared<AssetDocument>();
  doc->kind = AssetDocument::Kind::obj;
  doc->path = path;
  doc->base_dir = std::filesystem::path(path).parent_path().string();
  ObjData& obj = doc->obj;
  std::vector<double> positions, nums;
  std::string line;
  int line_no = 0, face_lines = 0;
  while (std::getline(in, line)) {
    ++line_no;
    size_t p = line.find_first_not_of(" \t");
    if (p == std::string::npos) continue;
    const char* s = line.c_str() + p;
    auto keyword = [&](const char* k) {
      const size_t n = std::strlen(k);
      return std::strncmp(s, k, n) == 0 && (s[n] == ' ' || s[n] == '\t');
    };
    if (keyword("v")) {
      if (!parse_numbers(s + 1, nums) || nums.size() < 3 || nums.size() > 7)
        throw fail(line_problem(line_no, "bad vertex '" + line + "'"));
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(nums[k])) throw fail(line_problem(line_no, "non-finite vertex position"));
        positions.push_back(nums[k]);
      }
    } else if (keyword("vn")) {
      if (!parse_numbers(s + 2, nums) || nums.size() != 3) throw fail(line_problem(line_no, "bad normal '" + line + "'"));
      obj.normals.insert(obj.normals.end(), nums.begin(), nums.end());
    } else if (keyword("vt")) {
      if (!parse_numbers(s + 2, nums) || nums.empty() || nums.size() > 3)
        throw fail(line_problem(line_no, "bad texture coordinate '" + line + "'"));
      obj.texcoords.push_back(nums[0]);
      obj.texcoords.push_back(nums.size() > 1 ? nums[1] : 0.0);
    } else if (keyword("f")) {
      ++face_lines;
    }
  }
  if (in.bad()) throw fail("read error");
  if (positions.empty()) throw fail("no vertices");
  if (face_lines == 0) throw fail("no faces");

  // Pass 2: faces, triangulated, through tinyobjloader.
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    std::string e = reader.Error();
    while (!e.empty() && (e.back() == '\n' || e.back() == '\r')) e.pop_back();
    for (char& c : e)
      if (c == '\n') c = ';';
    throw fail(e.empty() ? "not a readable OBJ file" : e);
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const int nv = static_cast<int>(positions.size() / 3);
  if (static_cast<int>(attrib.vertices.size() / 3) != nv)
    throw fail("vertex count differs between readers (" + std::to_string(nv) + " vs " +
               std::to_string(attrib.vertices.size() / 3) + ")");
  const int nvt = static_cast<int>(obj.texcoords.size() / 2), nvn = static_cast<int>(obj.normals.size() / 3);

  obj.positions.resize(nv, 3);
  for (int i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) obj.positions(i, k) = positions[3 * i + k];

  bool all_uv = true;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    size_t idx = 0;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const int n = shape.mesh.num_face_vertices[f];
      if (n != 3) {
        // Lines or points inside a face list, or a polygon tinyobjloader did not split: skip.
        idx += n;
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t& c = shape.mesh.indices[idx + k];
        if (c.vertex_index < 0 || c.vertex_index >= nv)
          throw fail("face " + std::to_string(f + 1) + " of '" + shape.name + "' uses vertex " +
                     std::to_string(c.vertex_index + 1) + " of " + std::to_string(nv));
        if (c.texcoord_index >= nvt || c.normal_index >= nvn)
          throw fail("face " + std::to_string(f + 1) + " of '" + shape.name +
                     "' uses a texture coordinate or normal that does not exist");
        if (c.texcoord_index < 0) all_uv = false;
        obj.corners.push_back({c.vertex_index, c.texcoord_index, c.normal_index});
      }
      idx += 3;
    }
  }
  const int nt = static_cast<int>(obj.corners.size() / 3);
  if (nt == 0) throw fail("no triangle faces");
  RowMatrixX3i F(nt, 3);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) F(t, k) = obj.corners[3 * t + k][0];

  Asset asset;
  MeshSurface m = make_mesh_surface(std::filesystem::path(path).stem().string(), 0, obj.positions, F,
                                    {PrimitiveRange{0, 0, nv}}, options);
  if (m.surface.F.rows() == 0) throw fail("every face is degenerate (zero area or repeated vertices)");
  if (all_uv && nvt > 0) m.uv_sets.push_back(0);
  asset.meshes.push_back(std::move(m));
  asset.document = std::move(doc);
  return asset;
}

}  // namespace agmap
