// Broken inputs at load level: each throws one agmap::Error line "<file>: <problem>".
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <limits>

#include "agmap/error.h"
#include "agmap/io/asset.h"
#include "io/fixtures.h"
#include "support/paths.h"

using namespace agmap;
using agmap::test::GltfBuilder;
namespace fs = std::filesystem;

namespace {

GltfBuilder triangle(const std::vector<float>& p, const std::vector<uint16_t>& idx) {
  GltfBuilder b;
  const int m = b.mesh("m");
  const int pa = b.float_positions(p);
  const int ia = idx.empty() ? -1 : b.accessor(b.view(idx, 0, 34963), 5123, idx.size(), "SCALAR");
  b.primitive(m, pa, ia);
  b.node(m, "n");
  return b;
}

std::string read_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void expect_error(const std::string& path, const std::string& problem) {
  INFO(path << " should fail with '" << problem << "'");
  try {
    load_asset(path);
    FAIL("loaded without error");
  } catch (const Error& e) {
    const std::string msg = e.what();
    INFO(msg);
    REQUIRE(msg.rfind(path + ": ", 0) == 0);
    REQUIRE(msg.find(problem) != std::string::npos);
    REQUIRE(msg.find('\n') == std::string::npos);
  }
}

}  // namespace

TEST_CASE("load_asset: a table of malformed glTF inputs") {
  const std::string dir = test::scratch_dir("io_malformed");
  const std::vector<float> tri = {0, 0, 0, 1, 0, 0, 0, 1, 0};

  // Truncated GLB: the sample cut in half, and cut inside the header.
  const std::string box = read_bytes(test::shared_data("gltf/Box/glTF-Binary/Box.glb"));
  expect_error(GltfBuilder::write_text(dir, "truncated.glb", box.substr(0, box.size() / 2)), "truncated GLB");
  expect_error(GltfBuilder::write_text(dir, "header.glb", box.substr(0, 10)), "truncated GLB");
  std::string v1 = box;
  v1[4] = 1;
  expect_error(GltfBuilder::write_text(dir, "version1.glb", v1), "GLB version 1");

  // Bad JSON, and JSON that is not glTF 2.
  expect_error(GltfBuilder::write_text(dir, "bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [ {,] }"), "bad JSON");
  expect_error(GltfBuilder::write_text(dir, "array.gltf", "[1, 2]"), "not an object");
  expect_error(GltfBuilder::write_text(dir, "noasset.gltf", "{\"meshes\": []}"), "no 'asset'");
  expect_error(GltfBuilder::write_text(dir, "v1.gltf", "{\"asset\": {\"version\": \"1.0\"}}"), "version '1.0'");
  expect_error(GltfBuilder::write_text(dir, "empty.gltf", ""), "empty file");

  // A missing .bin.
  {
    const std::string p = triangle(tri, {}).write_gltf(dir, "missingbin");
    fs::remove(fs::path(dir) / "missingbin.bin");
    expect_error(p, "buffer 0: file 'missingbin.bin' not found");
  }
  // An accessor past its buffer view, a buffer view past its buffer.
  {
    GltfBuilder b = triangle(tri, {});
    b.json["accessors"][0]["count"] = 300;
    expect_error(b.write_glb(dir, "past_view"), "reaches byte");
    GltfBuilder c = triangle(tri, {});
    c.json["bufferViews"][0]["byteLength"] = 4000;
    expect_error(c.write_embedded(dir, "past_buffer"), "past the end of buffer");
  }
  // Out-of-range indices.
  expect_error(triangle(tri, {0, 1, 7}).write_glb(dir, "range"), "index 7 (at 2) is out of range");
  // NaN and infinite positions.
  expect_error(triangle({0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 1, 0}, {}).write_glb(dir, "nan"),
               "vertex 1 is not a finite number");
  expect_error(triangle({0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::infinity(), 0}, {}).write_glb(dir, "inf"),
               "vertex 2 is not a finite number");
  // A mesh of only degenerate faces.
  expect_error(triangle({0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0}, {0, 1, 2, 3, 3, 3}).write_glb(dir, "degenerate"),
               "every face is degenerate");
  // No meshes; only lines; a triangle primitive without POSITION.
  {
    GltfBuilder b;
    expect_error(b.write_glb(dir, "nomesh"), "no meshes");
    GltfBuilder l = triangle(tri, {});
    l.json["meshes"][0]["primitives"][0]["mode"] = 1;
    expect_error(l.write_glb(dir, "lines"), "no triangle meshes");
    GltfBuilder n = triangle(tri, {});
    n.json["meshes"][0]["primitives"][0]["attributes"].erase("POSITION");
    n.json["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 0;
    expect_error(n.write_glb(dir, "noposition"), "has no POSITION");
  }
  // Sparse index out of range.
  {
    GltfBuilder b = triangle(tri, {});
    const int si = b.view(std::vector<uint16_t>{9});
    const int sv = b.view(std::vector<float>{5, 0, 0});
    b.json["accessors"][0]["sparse"] = {{"count", 1},
                                        {"indices", {{"bufferView", si}, {"componentType", 5123}}},
                                        {"values", {{"bufferView", sv}}}};
    expect_error(b.write_glb(dir, "sparse"), "sparse index 9 is out of range");
  }
  // A directory, a path that does not exist.
  expect_error(dir, "is a directory");
  expect_error((fs::path(dir) / "nothing.glb").string(), "no such file");
}

TEST_CASE("load_asset: non-manifold and open input loads and is reported, not refused") {
  const std::string dir = test::scratch_dir("io_nonmanifold");
  // Three triangles on one edge, and a fourth touching only at a vertex.
  const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 2, 0, 0, 2, 1, 0};
  GltfBuilder b;
  const int m = b.mesh("fan");
  b.primitive(m, b.float_positions(p), b.accessor(b.view(std::vector<uint16_t>{0, 1, 2, 1, 0, 3, 0, 1, 4, 1, 5, 6}, 0, 34963),
                                                  5123, 12, "SCALAR"));
  b.node(m, "fan");
  const Asset a = load_asset(b.write_glb(dir, "fan"));
  REQUIRE(a.meshes[0].stats.nonmanifold_edges == 1);
  REQUIRE(a.meshes[0].stats.nonmanifold_vertices == 1);
  REQUIRE(a.meshes[0].stats.components == 1);
}
