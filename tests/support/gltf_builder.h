// Writes small glTF files by hand (one triangle mesh, an embedded base64 buffer) so that tests
// can build exactly the broken or special input they need.
#pragma once
#include <string>
#include <vector>

namespace agmap::test {

// positions: 3 floats per vertex; indices: 3 per triangle (UNSIGNED_INT); empty indices: a
// non-indexed primitive. Returns the .gltf JSON text.
std::string gltf_with_triangles(const std::vector<float>& positions, const std::vector<unsigned>& indices);

// Standard base64 (with '=' padding) of raw bytes, for data: URIs of hand-made buffers.
std::string base64(const std::string& bytes);

}  // namespace agmap::test
