// Inside io/ only: reading glTF accessors (strided, sparse, normalized or not, Draco-decoded)
// with every offset checked against its buffer.
#pragma once
#include <string>
#include <vector>

#include "agmap/io/document.h"

namespace agmap {

int component_count(int type);           // TINYGLTF_TYPE_* -> 1..16, 0 if unknown
int component_size(int component_type);  // TINYGLTF_COMPONENT_TYPE_* -> bytes, 0 if unknown

// The accessor's elements as doubles, count x components, row-major. Normalized integers are
// mapped to [0,1] or [-1,1] as glTF says; other integers keep their value. Sparse substitutions
// are applied. Throws Error("<file>: accessor N ...") when any byte lies outside its buffer view
// or buffer, or a sparse index is out of range.
std::vector<double> read_accessor(const AssetDocument& doc, int accessor, bool apply_normalized = true);

// The raw bytes of one element as stored (after sparse substitution), for byte-exact checks.
std::vector<unsigned char> accessor_bytes(const AssetDocument& doc, int accessor);

}  // namespace agmap
