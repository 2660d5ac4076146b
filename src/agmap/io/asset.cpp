// load_asset: checks the path, picks the loader by content and extension, and welds each mesh.
#include "agmap/io/asset.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "agmap/error.h"
#include "agmap/io/document.h"
#include "agmap/mesh/topology.h"
#include "agmap/mesh/weld.h"

namespace agmap {

namespace fs = std::filesystem;

MeshSurface make_mesh_surface(const std::string& name, int mesh, const RowMatrixX3d& positions,
                              const RowMatrixX3i& triangles, std::vector<PrimitiveRange> primitives,
                              const LoadOptions& options) {
  MeshSurface s;
  s.name = name;
  s.mesh = mesh;
  s.primitives = std::move(primitives);
  WeldOptions wo;
  wo.relative_tolerance = options.weld_tolerance;
  WeldResult w = weld_vertices(positions, triangles, wo);
  s.surface = std::move(w.surface);
  s.welded_of_input = std::move(w.welded_of_input);
  const Topology t = surface_topology(s.surface);
  s.stats.input_vertices = static_cast<int>(positions.rows());
  s.stats.input_triangles = static_cast<int>(triangles.rows());
  s.stats.welded_vertices = static_cast<int>(s.surface.V.rows());
  s.stats.degenerate_faces = w.degenerate_faces;
  s.stats.unreferenced_vertices = w.unreferenced_vertices;
  s.stats.components = t.components;
  s.stats.boundary_loops = t.boundary_loops;
  s.stats.boundary_edges = t.boundary_edges;
  s.stats.nonmanifold_edges = t.nonmanifold_edges;
  s.stats.nonmanifold_vertices = t.nonmanifold_vertices;
  s.stats.weld_tolerance = w.tolerance;
  return s;
}

Asset load_asset(const std::string& path, const LoadOptions& options) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw Error(path + ": no such file");
  if (fs::is_directory(st)) throw Error(path + ": is a directory, not an asset file");
  if (!fs::is_regular_file(st)) throw Error(path + ": not a regular file");
  if (!(options.weld_tolerance >= 0)) throw Error(path + ": weld tolerance must be >= 0");

  char magic[4] = {0, 0, 0, 0};
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot be opened for reading");
    in.read(magic, 4);
  }
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  const bool glb_magic = std::string(magic, 4) == "glTF";
  Asset asset;
  if (glb_magic || ext == ".glb" || ext == ".gltf")
    asset = load_gltf(path, options);
  else if (ext == ".obj")
    asset = load_obj(path, options);
  else
    throw Error(path + ": unsupported file type '" + ext + "' (expected .gltf, .glb or .obj)");

  int offset = 0;
  for (MeshSurface& m : asset.meshes) {
    m.first_input_vertex = offset;
    offset += static_cast<int>(m.welded_of_input.size());
  }
  asset.input_vertex_count = offset;
  asset.path = path;
  return asset;
}

}  // namespace agmap
