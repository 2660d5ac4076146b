// Limits the loaders check before they allocate or recurse, so that a hostile file is refused
// with one line naming the file and the field while a merely large one still loads. Each limit
// is far above what a real asset needs (see tests/io/hostile.cpp for the figures).
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace agmap {

// Nested arrays and objects in any JSON agmap reads (glTF, batch manifests, stored outputs):
// nlohmann::json and tinygltf parse recursively, and 100,000 levels overflow the stack. Real
// glTF files nest under 10; extras written by tools rarely pass 20.
constexpr int kMaxJsonDepth = 256;

// OBJ: one line, and corners per face. tinyobjloader's ear clipping is quadratic in a face's
// corners at best (timings: tools/bench/README.md, "Measurements behind code choices"). 4,096 is
// far above any exported n-gon.
constexpr size_t kMaxObjLineBytes = size_t(4) << 20;
constexpr size_t kMaxObjFaceCorners = 4096;

// glTF: an accessor without a bufferView is zeros plus sparse substitutions; no bytes of the file
// bound its count, so this does (2^24 elements, 200 MB as VEC3 doubles).
constexpr size_t kMaxZeroAccessorElements = size_t(1) << 24;

// In: the text of a JSON document, its file and what it is ("glTF JSON", "manifest").
// Throws Error("<path>: <what> nests arrays and objects deeper than 256 levels at 'a.b[0]...'")
// when some value lies deeper than kMaxJsonDepth. Linear, allocates at most kMaxJsonDepth levels;
// says nothing about other syntax errors (the parser that runs next reports those).
void check_json_depth(const std::string& path, std::string_view text, const std::string& what);

}  // namespace agmap
