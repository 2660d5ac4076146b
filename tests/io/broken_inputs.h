// Tables of broken input files, each a file name, its content and a part of the one-line error
// it must give. malformed_inputs(): broken structure (truncated GLB, bad JSON, indices out of
// range, NaN). hostile_inputs() (issue 20): files that look well-formed but are deep or
// expensive, refused before anything is allocated with a message naming the field. Shared by
// tests/io/malformed.cpp and hostile.cpp (load level), tests/tools/hostile_cli.cpp (the binary:
// exit code, no output) and the fuzz seed corpora (tests/fuzz/make_seeds.cpp).
#pragma once
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "io/fixtures.h"

namespace agmap::test {

struct HostileInput {
  std::string file;  // file name, its extension picks the loader
  std::string content;
  std::string problem;  // a part of the one-line message (after "<file>: ")
};

inline std::string nested_arrays(size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

// A valid one-triangle glTF whose mesh extras is `extras` (JSON text, spliced in so that no
// nlohmann recursion ever sees it).
inline std::string triangle_gltf(const std::string& extras, size_t count = 3) {
  GltfBuilder b;
  const int m = b.mesh("m");
  const int pa = b.float_positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.json["accessors"][pa]["count"] = count;
  b.primitive(m, pa);
  b.node(m, "n");
  b.json["meshes"][m]["extras"] = "@EXTRAS@";
  GltfBuilder::ojson j = b.json;
  j["buffers"] = GltfBuilder::ojson::array(
      {{{"byteLength", b.bin.size()},
        {"uri", "data:application/octet-stream;base64," + GltfBuilder::base64(b.bin)}}});
  std::string text = j.dump();
  text.replace(text.find("\"@EXTRAS@\""), 10, extras);
  return text;
}

// The same as a GLB (the 36-byte BIN chunk).
inline std::string triangle_glb(const std::string& extras) {
  GltfBuilder b;
  const int m = b.mesh("m");
  b.primitive(m, b.float_positions({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  b.node(m, "n");
  b.json["meshes"][m]["extras"] = "@EXTRAS@";
  GltfBuilder::ojson j = b.json;
  j["buffers"] = GltfBuilder::ojson::array({{{"byteLength", b.bin.size()}}});
  std::string js = j.dump();
  js.replace(js.find("\"@EXTRAS@\""), 10, extras);
  return GltfBuilder::glb(js, b.bin);
}

inline std::string le32(uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
inline std::string lef(float v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

// One triangle (or the given positions) with UNSIGNED_SHORT indices when `idx` is not empty.
inline GltfBuilder triangle_builder(const std::vector<float>& p, const std::vector<uint16_t>& idx) {
  GltfBuilder b;
  const int m = b.mesh("m");
  const int pa = b.float_positions(p);
  const int ia = idx.empty() ? -1 : b.accessor(b.view(idx, 0, 34963), 5123, idx.size(), "SCALAR");
  b.primitive(m, pa, ia);
  b.node(m, "n");
  return b;
}

// Broken structure; `box_glb` is the bytes of the shared Box.glb.
inline std::vector<HostileInput> malformed_inputs(const std::string& box_glb) {
  const std::vector<float> tri = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<HostileInput> cases;
  // Truncated GLB: the sample cut in half, and cut inside the header.
  cases.push_back({"truncated.glb", box_glb.substr(0, box_glb.size() / 2), "truncated GLB"});
  cases.push_back({"header.glb", box_glb.substr(0, 10), "truncated GLB"});
  std::string v1 = box_glb;
  v1[4] = 1;
  cases.push_back({"version1.glb", v1, "GLB version 1"});
  // Bad JSON, and JSON that is not glTF 2.
  cases.push_back(
      {"bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [ {,] }", "bad JSON"});
  cases.push_back({"array.gltf", "[1, 2]", "not an object"});
  cases.push_back({"noasset.gltf", "{\"meshes\": []}", "no 'asset'"});
  cases.push_back({"v1.gltf", "{\"asset\": {\"version\": \"1.0\"}}", "version '1.0'"});
  cases.push_back({"empty.gltf", "", "empty file"});
  // An accessor past its buffer view, a buffer view past its buffer.
  {
    GltfBuilder b = triangle_builder(tri, {});
    b.json["accessors"][0]["count"] = 300;
    cases.push_back({"past_view.glb", b.glb_bytes(), "reaches byte"});
    GltfBuilder c = triangle_builder(tri, {});
    c.json["bufferViews"][0]["byteLength"] = 4000;
    cases.push_back({"past_buffer.gltf", c.embedded_text(), "past the end of buffer"});
  }
  // Out-of-range indices; NaN and infinite positions; only degenerate faces.
  cases.push_back({"range.glb", triangle_builder(tri, {0, 1, 7}).glb_bytes(),
                   "index 7 (at 2) is out of range"});
  cases.push_back(
      {"nan.glb",
       triangle_builder({0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 1, 0}, {})
           .glb_bytes(),
       "vertex 1 is not a finite number"});
  cases.push_back(
      {"inf.glb",
       triangle_builder({0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::infinity(), 0}, {})
           .glb_bytes(),
       "vertex 2 is not a finite number"});
  cases.push_back(
      {"degenerate.glb",
       triangle_builder({0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0}, {0, 1, 2, 3, 3, 3}).glb_bytes(),
       "every face is degenerate"});
  // No meshes; only lines; a triangle primitive without POSITION.
  cases.push_back({"nomesh.glb", GltfBuilder().glb_bytes(), "no meshes"});
  {
    GltfBuilder l = triangle_builder(tri, {});
    l.json["meshes"][0]["primitives"][0]["mode"] = 1;
    cases.push_back({"lines.glb", l.glb_bytes(), "no triangle meshes"});
    GltfBuilder n = triangle_builder(tri, {});
    n.json["meshes"][0]["primitives"][0]["attributes"].erase("POSITION");
    n.json["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 0;
    cases.push_back({"noposition.glb", n.glb_bytes(), "has no POSITION"});
  }
  // Sparse index out of range.
  {
    GltfBuilder b = triangle_builder(tri, {});
    const int si = b.view(std::vector<uint16_t>{9});
    const int sv = b.view(std::vector<float>{5, 0, 0});
    b.json["accessors"][0]["sparse"] = {{"count", 1},
                                        {"indices", {{"bufferView", si}, {"componentType", 5123}}},
                                        {"values", {{"bufferView", sv}}}};
    cases.push_back({"sparse.glb", b.glb_bytes(), "sparse index 9 is out of range"});
  }
  // OBJ: no faces, a word where a number belongs.
  cases.push_back({"no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"});
  cases.push_back(
      {"bad_numbers.obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n", "line 2: bad vertex"});
  // PLY: no header, no vertices.
  cases.push_back({"not.ply", "solid x\n", "not a PLY file"});
  cases.push_back({"novertex.ply",
                   "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                   "property float z\nend_header\n",
                   "no vertices"});
  return cases;
}

inline std::vector<HostileInput> hostile_inputs() {
  std::vector<HostileInput> cases;
  // glTF: 100,000 nested arrays in extras (a stack overflow, exit 139, before the check).
  cases.push_back(
      {"deep_extras.gltf", triangle_gltf(nested_arrays(100000)),
       "the glTF JSON nests arrays and objects deeper than 256 levels at 'meshes[0].extras[0][0]"});
  cases.push_back(
      {"deep_extras.glb", triangle_glb(nested_arrays(100000)),
       "the glTF JSON nests arrays and objects deeper than 256 levels at 'meshes[0].extras[0][0]"});
  cases.push_back({"deep_objects.gltf", triangle_gltf([] {
                     std::string s;
                     for (int i = 0; i < 5000; ++i) s += "{\"a\":";
                     return s + "1" + std::string(5000, '}');
                   }()),
                   "deeper than 256 levels at 'meshes[0].extras.a.a.a.a.a..."});
  // A count of 2^31 - 1 over a 36-byte buffer (std::bad_alloc before the check).
  cases.push_back({"huge_count.gltf", triangle_gltf("{}", 2147483647),
                   "accessor 0 (count 2147483647) reaches byte 25769803764 of buffer view 0, which "
                   "has 36 bytes"});
  {
    // No bufferView: zeros plus one sparse substitution, 2^30 elements.
    GltfBuilder b;
    const int m = b.mesh("m");
    const int si = b.view(std::vector<uint16_t>{1});
    const int sv = b.view(std::vector<float>{5, 0, 0});
    const int p = b.accessor(-1, 5126, size_t(1) << 30, "VEC3");
    b.json["accessors"][p]["sparse"] = {{"count", 1},
                                        {"indices", {{"bufferView", si}, {"componentType", 5123}}},
                                        {"values", {{"bufferView", sv}}}};
    b.min_max(p, {0, 0, 0}, {5, 0, 0});
    b.primitive(m, p);
    b.node(m, "n");
    GltfBuilder::ojson j = b.json;
    j["buffers"] = GltfBuilder::ojson::array(
        {{{"byteLength", b.bin.size()},
          {"uri", "data:application/octet-stream;base64," + GltfBuilder::base64(b.bin)}}});
    cases.push_back({"zeros_count.gltf", j.dump(),
                     "accessor 0 (count 1073741824) has no bufferView and more elements than the "
                     "16777216 agmap reads as zeros"});
  }

  // PLY headers promising 10^12 vertices (ASCII) and 4 * 10^9 vertices and faces (binary).
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  cases.push_back(
      {"huge_ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 1000000000000\n" + xyz + "end_header\n0 0 0\n",
       "element 'vertex' count 1000000000000 needs at least 6000000000000 bytes, the file has 6 "
       "left after its header"});
  cases.push_back(
      {"huge_binary.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n" + xyz +
           "element face 4000000000\nproperty list uchar int vertex_indices\nend_header\n" +
           lef(0) + lef(0) + lef(0),
       "element 'vertex' count 4000000000 needs at least 48000000000 bytes, the file has 12 left "
       "after its header"});
  {
    std::string body;
    for (int i = 0; i < 3; ++i) body += lef(float(i == 1)) + lef(float(i == 2)) + lef(0);
    const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + xyz +
                               "element face 1\nproperty list int int vertex_indices\nend_header\n";
    cases.push_back({"huge_list.ply",
                     header + body + le32(2147483647) + le32(0) + le32(1) + le32(2),
                     "element 'face' entry 0: list 'vertex_indices' count 2147483647 needs more "
                     "bytes than the 12 left in the file"});
    cases.push_back({"negative_list.ply", header + body + le32(0xffffffffu) + le32(0),
                     "element 'face' entry 0: list 'vertex_indices' count -1 is negative"});
    const std::string two_faces =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + xyz +
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n" + body + "\x03" +
        le32(0) + le32(1) + le32(2);
    cases.push_back({"truncated_count.ply", two_faces,
                     "truncated PLY: element 'face' entry 1: list 'vertex_indices' count runs past "
                     "the end of the file"});
    cases.push_back({"short_list.ply", two_faces + "\x03" + le32(0),
                     "element 'face' entry 1: list 'vertex_indices' count 3 needs more bytes than "
                     "the 4 left in the file"});
  }
  cases.push_back({"ascii_list.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 "
                       "0\n1 0 0\n0 1 0\n"
                       "99999999999999999999 0 1 2\n",
                   "element 'face' entry 0: list 'vertex_indices' count 18000000000000000000 needs "
                   "more bytes than the 7 left in the file"});
  cases.push_back(
      {"float_count.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\n" + xyz +
           "element face 1\nproperty list float int vertex_indices\nend_header\n0 0 0\n1e30 0 1 "
           "2\n",
       "PLY header line 8: list 'vertex_indices' count type 'float' is not an integer type"});

  // OBJ: a face of 2,000,000 corners (ear clipping ran for more than 20 s), an index that
  // overflowed into vertex -727379965, a 5 MB line.
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  {
    std::string f = "f";
    f.reserve(4000002);
    for (int i = 0; i < 2000000; ++i) f += i % 2 ? " 2" : " 1";
    cases.push_back(
        {"big_face.obj", tri + f + "\n",
         "line 4: face has 2000000 corners, more than the 4096 agmap reads in one polygon"});
  }
  cases.push_back({"huge_index.obj", tri + "f 1 2 999999999999\n",
                   "line 4: vertex index 999999999999 is out of range: the file has 3 vertices"});
  cases.push_back({"longer_index.obj", tri + "f 1 2 99999999999999999999\n",
                   "line 4: face vertex index in '99999999999999999999' is out of range"});
  cases.push_back({"zero_index.obj", tri + "f 0 1 2\n",
                   "line 4: face vertex index 0 (OBJ indices start at 1)"});
  cases.push_back(
      {"relative_index.obj", tri + "f -1 -2 -4\n",
       "line 4: face vertex index -4 reaches before the first of the 3 vertices read so far"});
  cases.push_back(
      {"uv_index.obj", tri + "vt 0 0\nf 1/1 2/1 3/7\n",
       "line 5: texture coordinate index 7 is out of range: the file has 1 texture coordinates"});
  cases.push_back({"polyline_index.obj", tri + "f 1 2 3\nl 1 4294967298\n",
                   "line 5: vertex index 4294967298 is out of range: the file has 3 vertices"});
  cases.push_back({"long_line.obj", "# " + std::string(5000000, 'x') + "\n" + tri + "f 1 2 3\n",
                   "line 1: 5000002 bytes long, more than the 4194304 agmap reads in one line"});
  return cases;
}

}  // namespace agmap::test
