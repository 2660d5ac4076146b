// Inside io/ only: reading glTF accessors (strided, sparse, normalized or not, Draco-decoded)
// with every offset checked against its buffer.
#pragma once
#include <string>
#include <vector>

#include "agmap/io/document.h"

namespace agmap {

int component_count(int type);           // TINYGLTF_TYPE_* -> 1..16, 0 if unknown
int component_size(int component_type);  // TINYGLTF_COMPONENT_TYPE_* -> bytes, 0 if unknown
// One component as stored at p, as a double: normalized integers mapped to [0,1] or [-1,1] as
// glTF says, other integers keep their value; NaN for an unknown component type.
double decode_component(const unsigned char* p, int component_type, bool normalized);

// The accessor's elements as doubles, count x components, row-major. Normalized integers are
// mapped to [0,1] or [-1,1] as glTF says; other integers keep their value. Sparse substitutions
// are applied. Throws Error("<file>: accessor N ...") when any byte lies outside its buffer view
// or buffer, or a sparse index is out of range.
std::vector<double> read_accessor(const AssetDocument& doc, int accessor,
                                  bool apply_normalized = true);

// The raw bytes of one element as stored (after sparse substitution), for byte-exact checks.
std::vector<unsigned char> accessor_bytes(const AssetDocument& doc, int accessor);

// The triangles of a TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN index sequence, three indices
// each (a strip's every other triangle swaps its first two corners to keep the winding).
template <typename Index>
std::vector<Index> unroll_triangles(const std::vector<Index>& idx, int mode) {
  std::vector<Index> tri;
  auto add = [&](size_t a, size_t b, size_t c) {
    tri.push_back(idx[a]);
    tri.push_back(idx[b]);
    tri.push_back(idx[c]);
  };
  const size_t n = idx.size();
  if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t k = 0; k + 2 < n; ++k) k % 2 == 0 ? add(k, k + 1, k + 2) : add(k + 1, k, k + 2);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t k = 1; k + 1 < n; ++k) add(0, k, k + 1);
  } else {
    for (size_t k = 0; k + 2 < n; k += 3) add(k, k + 1, k + 2);
  }
  return tri;
}

}  // namespace agmap
