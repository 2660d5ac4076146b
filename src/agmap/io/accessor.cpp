// Accessor reading for the glTF loader and writer.
#include "agmap/io/accessor.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "agmap/error.h"
#include "agmap/io/limits.h"

namespace agmap {

int component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

double decode_component(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? v / 4294967295.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

namespace {

struct View {
  const unsigned char* data = nullptr;
  size_t size = 0;
  size_t stride = 0;
};

// The bytes of buffer view `index`, checked to lie inside its buffer.
View buffer_view(const AssetDocument& doc, int index, const std::string& who) {
  const auto& m = doc.model;
  if (index < 0 || index >= static_cast<int>(m.bufferViews.size()))
    throw Error(doc.path + ": " + who + " names buffer view " + std::to_string(index) +
                ", which does not exist");
  const tinygltf::BufferView& bv = m.bufferViews[index];
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(doc.buffers.size()))
    throw Error(doc.path + ": buffer view " + std::to_string(index) + " names buffer " +
                std::to_string(bv.buffer) + ", which does not exist");
  const auto& buf = doc.buffers[bv.buffer];
  if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset)
    throw Error(doc.path + ": buffer view " + std::to_string(index) + " (bytes " +
                std::to_string(bv.byteOffset) + ".." +
                std::to_string(bv.byteOffset + bv.byteLength) + ") lies past the end of buffer " +
                std::to_string(bv.buffer) + " (" + std::to_string(buf.size()) + " bytes)");
  return View{buf.data() + bv.byteOffset, bv.byteLength, bv.byteStride};
}

}  // namespace

std::vector<unsigned char> accessor_bytes(const AssetDocument& doc, int index) {
  const auto& m = doc.model;
  const std::string who = "accessor " + std::to_string(index);
  if (index < 0 || index >= static_cast<int>(m.accessors.size()))
    throw Error(doc.path + ": accessor " + std::to_string(index) + " does not exist");
  const tinygltf::Accessor& a = m.accessors[index];
  const int nc = component_count(a.type), cs = component_size(a.componentType);
  if (nc == 0 || cs == 0)
    throw Error(doc.path + ": " + who + " has an unknown type or componentType");
  const size_t elem = static_cast<size_t>(nc) * cs;

  auto decoded = doc.decoded_accessors.find(index);
  if (decoded != doc.decoded_accessors.end()) {
    if (a.count > decoded->second.size() / elem || decoded->second.size() != a.count * elem)
      throw Error(doc.path + ": " + who + ": decoded size mismatch");
    return decoded->second;
  }
  // The count is checked against the bytes that hold the elements before anything is allocated:
  // a count of 2^31 over a 36-byte buffer is refused here, not by std::bad_alloc.
  View v;
  size_t stride = elem;
  if (a.bufferView >= 0) {
    v = buffer_view(doc, a.bufferView, who);
    if (v.stride) stride = v.stride;
    if (v.stride && v.stride < elem)
      throw Error(doc.path + ": " + who + " has elements of " + std::to_string(elem) +
                  " bytes but byteStride " + std::to_string(v.stride));
    if (a.count > 0 && (a.byteOffset > v.size || v.size - a.byteOffset < elem ||
                        a.count - 1 > (v.size - a.byteOffset - elem) / stride)) {
      // The last byte the accessor would read, as a double: the exact figure can overflow size_t.
      const double last =
          static_cast<double>(a.byteOffset) + static_cast<double>(a.count - 1) * stride + elem;
      throw Error(doc.path + ": " + who + " (count " + std::to_string(a.count) + ") reaches byte " +
                  std::to_string(static_cast<unsigned long long>(std::min(last, 1.8e19))) +
                  " of buffer view " + std::to_string(a.bufferView) + ", which has " +
                  std::to_string(v.size) + " bytes");
    }
  } else if (a.count > kMaxZeroAccessorElements) {
    // No bytes hold a bufferView-less accessor (zeros plus sparse substitutions), so its count is
    // bounded by a plain limit instead.
    throw Error(doc.path + ": " + who + " (count " + std::to_string(a.count) +
                ") has no bufferView and more elements than the " +
                std::to_string(kMaxZeroAccessorElements) + " agmap reads as zeros");
  }
  std::vector<unsigned char> out(a.count * elem, 0);
  if (a.bufferView >= 0)
    for (size_t i = 0; i < a.count; ++i)
      std::memcpy(&out[i * elem], v.data + a.byteOffset + i * stride, elem);
  if (a.sparse.isSparse) {
    const int n = a.sparse.count;
    const int ict = a.sparse.indices.componentType;
    const int ics = component_size(ict);
    if (n < 0 || (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                  ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                  ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
      throw Error(doc.path + ": " + who +
                  " has a bad sparse section (count or indices componentType)");
    if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
      throw Error(doc.path + ": " + who + " sparse byteOffset is negative");
    const View iv = buffer_view(doc, a.sparse.indices.bufferView, who + " sparse indices");
    const View vv = buffer_view(doc, a.sparse.values.bufferView, who + " sparse values");
    const size_t ioff = static_cast<size_t>(a.sparse.indices.byteOffset),
                 voff = static_cast<size_t>(a.sparse.values.byteOffset);
    if (ioff > iv.size || static_cast<size_t>(n) > (iv.size - ioff) / ics || voff > vv.size ||
        static_cast<size_t>(n) > (vv.size - voff) / elem)
      throw Error(doc.path + ": " + who + " sparse count " + std::to_string(n) +
                  " lies past the end of its buffer views");
    for (int k = 0; k < n; ++k) {
      const double di = decode_component(iv.data + ioff + static_cast<size_t>(k) * ics,
                                         a.sparse.indices.componentType, false);
      if (!(di >= 0 && di < static_cast<double>(a.count)))
        throw Error(doc.path + ": " + who + " sparse index " +
                    std::to_string(static_cast<long long>(di)) + " is out of range (count " +
                    std::to_string(a.count) + ")");
      std::memcpy(&out[static_cast<size_t>(di) * elem],
                  vv.data + voff + static_cast<size_t>(k) * elem, elem);
    }
  }
  return out;
}

std::vector<double> read_accessor(const AssetDocument& doc, int index, bool apply_normalized) {
  const std::vector<unsigned char> bytes = accessor_bytes(doc, index);
  const tinygltf::Accessor& a = doc.model.accessors[index];
  const int nc = component_count(a.type), cs = component_size(a.componentType);
  std::vector<double> out(a.count * nc);
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = decode_component(&bytes[i * cs], a.componentType, apply_normalized && a.normalized);
  return out;
}

}  // namespace agmap
