// Writes small glTF files by hand (an embedded base64 buffer) so that tests
// can build exactly the broken or special input they need.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace agmap::test {

// One primitive of GltfScene: FLOAT attributes and UNSIGNED_INT indices.
struct GltfPrimitive {
  std::vector<float> positions;   // 3 per vertex (POSITION, with min and max)
  std::vector<float> normals;     // 3 per vertex (NORMAL) or empty
  std::vector<unsigned> indices;  // triangles (mode 4) or empty
  std::vector<float> source;      // one _SOURCE (SCALAR) value per vertex, or empty
  int mode = 0;                   // 0 POINTS, 4 TRIANGLES
};

// A .gltf of meshes of primitives, the given nodes (JSON objects: mesh, matrix, translation,
// scale, children...) and `roots`, the nodes of scene 0; one embedded base64 buffer.
struct GltfScene {
  std::vector<std::vector<GltfPrimitive>> meshes;
  nlohmann::json nodes = nlohmann::json::array();
  std::vector<int> roots;
  // A root node holding `mesh`, with a column-major 4 x 4 matrix when one is given.
  void add_root(int mesh, const std::vector<double>& matrix = {});
  std::string text() const;
  void write(const std::string& path) const;
};

// positions: 3 floats per vertex; indices: 3 per triangle (UNSIGNED_INT); empty indices: a
// non-indexed primitive. Returns the .gltf JSON text.
std::string gltf_with_triangles(const std::vector<float>& positions,
                                const std::vector<unsigned>& indices);

// Standard base64 (with '=' padding) of raw bytes, for data: URIs of hand-made buffers.
std::string base64(const std::string& bytes);

}  // namespace agmap::test
