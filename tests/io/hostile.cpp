// Hostile inputs at load level (issue 20): deep, huge-count and overflowing files are refused with
// one line "<file>: <field>: <problem>" before anything is allocated; inputs that are merely
// large or unusual (a 2,000-corner polygon, 200 nested extras, brackets inside strings) load.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "agmap/error.h"
#include "agmap/io/asset.h"
#include "agmap/io/point_cloud.h"
#include "io/broken_inputs.h"
#include "support/paths.h"

using namespace agmap;
namespace fs = std::filesystem;

namespace {

std::string write_file(const std::string& dir, const std::string& name,
                       const std::string& content) {
  const std::string p = (fs::path(dir) / name).string();
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

void load_any(const std::string& path) {
  if (fs::path(path).extension() == ".ply")
    load_ply(path);
  else
    load_asset(path);
}

}  // namespace

TEST_CASE(
    "load_asset, load_ply: the table of hostile inputs is refused with one line naming the field") {
  const std::string dir = test::scratch_dir("io_hostile");
  for (const test::HostileInput& c : test::hostile_inputs()) {
    const std::string path = write_file(dir, c.file, c.content);
    INFO(c.file << " should fail with '" << c.problem << "'");
    const auto t0 = std::chrono::steady_clock::now();
    try {
      load_any(path);
      FAIL("loaded without error");
    } catch (const Error& e) {
      const std::string msg = e.what();
      INFO(msg);
      CHECK(msg.rfind(path + ": ", 0) == 0);
      CHECK(msg.find(c.problem) != std::string::npos);
      CHECK(msg.find('\n') == std::string::npos);
    }
    // Not a timing test: a refusal that takes a minute means the limit is checked too late (the
    // 2,000,000-corner face ran for over 20 s before); each takes under 0.1 s here.
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 30);
  }
}

TEST_CASE("load_asset: JSON nesting up to the limit loads, brackets inside strings do not count") {
  const std::string dir = test::scratch_dir("io_hostile_json");
  // 254 levels of extras below the root object, the mesh array and the mesh: 257 in all would fail.
  const Asset deep =
      load_asset(write_file(dir, "deep_ok.gltf", test::triangle_gltf(test::nested_arrays(253))));
  CHECK(deep.meshes.size() == 1);
  CHECK_THROWS_WITH(
      load_asset(write_file(dir, "deep_over.gltf", test::triangle_gltf(test::nested_arrays(254)))),
      Catch::Contains("deeper than 256 levels"));
  const std::string brackets = "\"" + std::string(1000, '[') + "\\\"{{{\"";
  CHECK(
      load_asset(write_file(dir, "strings.gltf", test::triangle_gltf("{\"s\": " + brackets + "}")))
          .meshes.size() == 1);
  CHECK(load_asset(write_file(dir, "strings.glb", test::triangle_glb("[" + brackets + "]")))
            .meshes.size() == 1);
}

TEST_CASE("load_asset: OBJ polygons, relative indices and mtllib lines within the limits load") {
  const std::string dir = test::scratch_dir("io_hostile_obj");
  // A convex 2,000-gon (a circle): 1,998 triangles from tinyobjloader's ear clipping.
  std::string text;
  const int n = 2000;
  for (int i = 0; i < n; ++i)
    text += "v " + std::to_string(std::cos(2 * M_PI * i / n)) + " " +
            std::to_string(std::sin(2 * M_PI * i / n)) + " 0\n";
  text += "f";
  for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
  text += "\n";
  const Asset circle = load_asset(write_file(dir, "circle.obj", text));
  CHECK(circle.meshes.at(0).stats.input_triangles == n - 2);
  // Relative indices, v//vn corners, and a material library agmap does not read (/dev/zero
  // would never end).
  const Asset rel = load_asset(write_file(
      dir, "relative.obj",
      "mtllib /dev/zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nusemtl x\nf -3//1 -2//1 -1//1\n"));
  CHECK(rel.meshes.at(0).stats.input_triangles == 1);
}

TEST_CASE("load_ply: faces in ASCII and binary, and 200,000 binary points, load") {
  const std::string dir = test::scratch_dir("io_hostile_ply");
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const PlyAsset ascii =
      load_ply(write_file(dir, "faces.ply",
                          "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
                              "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  CHECK(ascii.cloud.P.rows() == 3);
  std::string body;
  const int n = 200000;
  body.reserve(12 * n + 13);
  for (int i = 0; i < n; ++i)
    body += test::lef(float(i % 500)) + test::lef(float(i / 500)) + test::lef(0);
  body += "\x03" + test::le32(0) + test::le32(1) + test::le32(2);
  const PlyAsset big = load_ply(write_file(
      dir, "big.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) + "\n" + xyz +
          "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + body));
  REQUIRE(big.cloud.P.rows() == n);
  CHECK(big.cloud.P(n - 1, 1) == 399);
}
