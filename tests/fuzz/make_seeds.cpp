// Writes the fuzz targets' seed corpora (tests/fuzz/seeds/<target>/) from the shared assets and
// the broken-input tables of tests/io/broken_inputs.h. Run by hand after a table changes:
//   cmake --build build --target fuzz_make_seeds && build/fuzz/fuzz_make_seeds ../shared/data
//   tests/fuzz/seeds
// The deep and huge cases are kept small (300 levels, not 100,000): the fuzzer's mutations reach
// the rest, and small seeds keep its inputs short.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include "io/broken_inputs.h"
#include "io/fixtures.h"

namespace fs = std::filesystem;
using agmap::test::GltfBuilder;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot be read");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void put(const fs::path& dir, const std::string& name, const std::string& content) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << content;
}

std::string le32(uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: fuzz_make_seeds SHARED_DATA_DIR SEEDS_DIR\n";
    return 2;
  }
  const fs::path data = argv[1], seeds = argv[2];
  const fs::path gltf = seeds / "gltf", obj = seeds / "obj", ply = seeds / "ply",
                 draco = seeds / "draco", manifest = seeds / "manifest";
  for (const fs::path& d : {gltf, obj, ply, draco, manifest}) fs::remove_all(d);

  // glTF: real assets (binary, embedded, sparse, Draco), every accessor layout, the tables.
  for (const char* rel :
       {"gltf/Box/glTF-Binary/Box.glb", "gltf/BoxTextured/glTF-Binary/BoxTextured.glb",
        "gltf/BoxTextured/glTF-Embedded/BoxTextured.gltf",
        "gltf/SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf",
        "gltf/Box/glTF-Draco-Binary/Box_Draco.glb"})
    put(gltf, fs::path(rel).filename().string(), read(data / rel));
  const GltfBuilder kinds = agmap::test::many_kinds();
  put(gltf, "many_kinds.glb", kinds.glb_bytes());
  put(gltf, "many_kinds.gltf", kinds.embedded_text());
  put(gltf, "deep_300.gltf", agmap::test::triangle_gltf(agmap::test::nested_arrays(300)));
  put(gltf, "deep_300.glb", agmap::test::triangle_glb(agmap::test::nested_arrays(300)));
  std::vector<agmap::test::HostileInput> table =
      agmap::test::malformed_inputs(read(data / "gltf/Box/glTF-Binary/Box.glb"));
  for (const auto& c : agmap::test::hostile_inputs())
    if (c.content.size() < 100000) table.push_back(c);
  for (const auto& c : table) {
    const std::string ext = fs::path(c.file).extension().string();
    put(ext == ".obj" ? obj : ext == ".ply" ? ply : gltf, c.file, c.content);
  }

  // OBJ: a real mesh, and the corner forms: v/vt/vn, v//vn, relative indices, polygons, l and p.
  put(obj, "woody.obj", read(data / "meshes/woody.obj"));
  put(obj, "corners.obj",
      "# corner forms\nmtllib none.mtl\no quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 "
      "0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
      "vn 0 0 1\ng a\nusemtl m\ns 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf -4//1 -3//1 -2//1\nf 3/3 5/4 "
      "4/1\nf 1 2 3 5 4\nl 1 2 3\np 4\n");
  put(obj, "pentagon.obj", "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 1 1 0\nv 0 2 0\nf 1 2 3 4 5\n");

  // PLY: ASCII and binary (both byte orders) points with normals and colours, and faces.
  const std::string head =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  put(ply, "ascii.ply",
      "ply\nformat ascii 1.0\ncomment seed\n" + head +
          "0 0 0 0 0 1 10\n1 0 0 0 0 1 20\n0 1 0 0 0 1 30\n3 0 1 2\n");
  std::string le, be;
  for (int i = 0; i < 3; ++i) {
    const float f[6] = {float(i == 1), float(i == 2), 0, 0, 0, 1};
    for (float x : f) {
      std::string b(reinterpret_cast<const char*>(&x), 4);
      le += b;
      be += std::string(b.rbegin(), b.rend());
    }
    le += char(10 * i);
    be += char(10 * i);
  }
  le += '\3' + le32(0) + le32(1) + le32(2);
  be += '\3' + std::string("\0\0\0\0\0\0\0\1\0\0\0\2", 12);
  put(ply, "binary_le.ply", "ply\nformat binary_little_endian 1.0\n" + head + le);
  put(ply, "binary_be.ply", "ply\nformat binary_big_endian 1.0\n" + head + be);

  // Draco: Box_Draco's stream with the header fuzz_draco.cpp reads (POSITION is Draco attribute 1,
  // NORMAL 0; 24 points, 36 indices as UNSIGNED_BYTE), with and without its NORMAL.
  {
    const std::string glb = read(data / "gltf/Box/glTF-Draco-Binary/Box_Draco.glb");
    uint32_t json_len;
    std::memcpy(&json_len, glb.data() + 12, 4);
    const auto j = nlohmann::json::parse(glb.substr(20, json_len));
    const auto& bv = j["bufferViews"][0];
    const std::string stream =
        glb.substr(20 + json_len + 8 + bv.value("byteOffset", 0u), bv["byteLength"].get<size_t>());
    for (uint8_t flags : {uint8_t(0x10 | 0x04), uint8_t(0x10), uint8_t(0x10 | 0x04 | 0x01),
                          uint8_t(0x10 | 0x04 | 0x08)})
      put(draco, "box_" + std::to_string(flags) + ".bin",
          std::string(1, char(flags)) + le32(24) + le32(36) + stream);
  }
  // Manifests: the sample, every kind of option value, and broken ones.
  put(manifest, "jobs.json",
      "{\"defaults\": {\"metric\": \"curvature\", \"anisotropy\": 4, \"isocontours\": 12, "
      "\"report\": \"r.json\"},\n"
      " \"jobs\": [{\"input\": \"a.glb\", \"output\": \"out/a.glb\", \"source-vertex\": [0, 5]},\n"
      "          {\"input\": \"b.obj\", \"output\": \"out/b.glb\", \"source-point\": [0, 1, 0], "
      "\"metric\": \"euclidean\",\n"
      "           \"paths\": 8, \"texture\": \"out/b.png\", \"texture-size\": 512, "
      "\"embed-texture\": true,\n"
      "           \"levels\": [0.5, 1.5], \"solver\": \"ts\", \"sigma\": 2.5, \"unreached-value\": "
      "\"nan\"}]}\n");
  put(manifest, "every_kind.json",
      "{\"jobs\": [{\"input\": \"c.ply\", \"output\": \"c_out.ply\", \"source-point\": [[0, 0, 0], "
      "[1, 1, 1]],\n"
      " \"as-points\": true, \"neighbors\": 12, \"offsets\": 3, \"offset-distances\": [0.1, 0.2], "
      "\"ridges\": true,\n"
      " \"valleys\": true, \"medial-axis\": true, \"dump-values\": \"-\", \"weld-tolerance\": "
      "0.001,\n"
      " \"curves-json\": \"c.json\", \"frame-axis\": [0, 0, 1], \"source-attribute\": "
      "\"_SOURCE\"}]}\n");
  put(manifest, "duplicate_output.json",
      "{\"jobs\": [{\"input\": \"a.glb\", \"output\": \"o.glb\"}, {\"input\": \"b.glb\", "
      "\"output\": \"o.glb\"}]}");
  put(manifest, "unknown_field.json",
      "{\"jobs\": [{\"input\": \"a.glb\", \"output\": \"o.glb\", \"colour\": 3}]}");
  put(manifest, "bad_types.json",
      "{\"defaults\": {\"anisotropy\": \"x\", \"source-vertex\": [-1]}, \"jobs\": [{\"input\": 3, "
      "\"output\": []}]}");
  put(manifest, "deep_300.json",
      "{\"jobs\": [{\"input\": \"a.glb\", \"output\": \"o.glb\", \"levels\": " +
          agmap::test::nested_arrays(300) + "}]}");
  put(manifest, "not_object.json", "[{\"jobs\": []}]");
  std::cout << "seeds written under " << seeds.string() << "\n";
  return 0;
}
