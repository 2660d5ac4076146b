// Broken inputs at load level: each throws one agmap::Error line "<file>: <problem>".
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <limits>

#include "agmap/error.h"
#include "agmap/io/asset.h"
#include "agmap/io/point_cloud.h"
#include "io/broken_inputs.h"
#include "io/fixtures.h"
#include "support/gltf_json.h"
#include "support/paths.h"

using namespace agmap;
using agmap::test::GltfBuilder;
namespace fs = std::filesystem;

namespace {

GltfBuilder triangle(const std::vector<float>& p, const std::vector<uint16_t>& idx) {
  return test::triangle_builder(p, idx);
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

TEST_CASE("load_asset, load_ply: a table of malformed inputs") {
  const std::string dir = test::scratch_dir("io_malformed");
  const std::vector<float> tri = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (const test::HostileInput& c :
       test::malformed_inputs(read_bytes(test::shared_data("gltf/Box/glTF-Binary/Box.glb")))) {
    const std::string path = GltfBuilder::write_text(dir, c.file, c.content);
    if (fs::path(path).extension() == ".ply") {
      INFO(path << " should fail with '" << c.problem << "'");
      REQUIRE_THROWS_WITH(load_ply(path),
                          Catch::StartsWith(path + ": ") && Catch::Contains(c.problem));
    } else {
      expect_error(path, c.problem);
    }
  }

  // A missing .bin.
  {
    const std::string p = triangle(tri, {}).write_gltf(dir, "missingbin");
    fs::remove(fs::path(dir) / "missingbin.bin");
    expect_error(p, "buffer 0: file 'missingbin.bin' not found");
  }
  // Buffers compressed with EXT_meshopt_compression, as `gltf-transform optimize` writes them: a
  // fallback buffer with no bytes behind its byteLength. tinygltf's own message named the byte
  // length; the error names the extension.
  {
    const std::string box = test::shared_data("gltf/Box/glTF-Binary/Box.glb");
    nlohmann::ordered_json doc = test::read_gltf_json(box);
    doc["extensionsUsed"] = {"EXT_meshopt_compression"};
    doc["extensionsRequired"] = {"EXT_meshopt_compression"};
    doc["buffers"].push_back({{"byteLength", 4096},
                              {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    const std::string p = test::write_glb_with_json(box, doc, dir + "/meshopt.glb");
    expect_error(p, "requires EXT_meshopt_compression, which agmap cannot decode");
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
  b.primitive(
      m, b.float_positions(p),
      b.accessor(b.view(std::vector<uint16_t>{0, 1, 2, 1, 0, 3, 0, 1, 4, 1, 5, 6}, 0, 34963), 5123,
                 12, "SCALAR"));
  b.node(m, "fan");
  const Asset a = load_asset(b.write_glb(dir, "fan"));
  REQUIRE(a.meshes[0].stats.nonmanifold_edges == 1);
  REQUIRE(a.meshes[0].stats.nonmanifold_vertices == 1);
  REQUIRE(a.meshes[0].stats.components == 1);
}
