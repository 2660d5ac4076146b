// End to end, through the dynamic loader (LD_DEBUG=files prints every object it maps): agmap maps
// libOpenImageIO only when it writes an image, through the agmap_oiio module; a module that
// cannot be loaded is one error line, exit 1 and no output.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "support/paths.h"
#include "support/run.h"

using namespace agmap::test;
namespace fs = std::filesystem;

namespace {

// agmap with the loader's file trace on; stderr holds the trace and agmap's own lines.
RunResult run_traced(const std::vector<std::string>& args, const std::string& env = "") {
  std::vector<std::string> full{"env", "LD_DEBUG=files"};
  if (!env.empty()) full.push_back(env);
  full.push_back(agmap_binary());
  full.insert(full.end(), args.begin(), args.end());
  return run(full);
}

bool mapped(const RunResult& r, const std::string& library) {
  return r.err.find("file=") != std::string::npos && r.err.find(library) != std::string::npos;
}

}  // namespace

TEST_CASE("image module: --version and a bake without textures never map libOpenImageIO") {
  const RunResult version = run_traced({"--version"});
  CHECK(version.exit_code == 0);
  // The trace is there (libc is always mapped), and names no OpenImageIO library.
  REQUIRE(mapped(version, "libc.so"));
  CHECK_FALSE(mapped(version, "libOpenImageIO"));
  CHECK_FALSE(mapped(version, "libagmap_oiio"));

  const std::string dir = scratch_dir("image_module_plain");
  const RunResult bake =
      run_traced({"bake", shared_data("gltf/Box/glTF-Binary/Box.glb"), "-o", dir + "/out.glb",
                  "--metric", "euclidean", "--source-vertex", "0", "--quiet"});
  CHECK(bake.exit_code == 0);
  CHECK(fs::exists(dir + "/out.glb"));
  REQUIRE(mapped(bake, "libc.so"));
  CHECK_FALSE(mapped(bake, "libOpenImageIO"));
}

TEST_CASE("image module: a texture bake maps it and writes the images") {
  const std::string dir = scratch_dir("image_module_texture");
  const RunResult r =
      run_traced({"bake", shared_data("gltf/Box/glTF-Binary/Box.glb"), "-o", dir + "/out.glb",
                  "--metric", "euclidean", "--source-vertex", "0", "--texture", dir + "/t.exr",
                  "--texture-size", "64", "--preview", dir + "/p.png", "--quiet"});
  CHECK(r.exit_code == 0);
  CHECK(mapped(r, "libagmap_oiio.so"));
  CHECK(mapped(r, "libOpenImageIO"));
  CHECK(fs::exists(dir + "/out.glb"));
  REQUIRE(fs::exists(dir + "/p.png"));
  REQUIRE(fs::exists(dir + "/t.exr"));
  std::ifstream png(dir + "/p.png", std::ios::binary), exr(dir + "/t.exr", std::ios::binary);
  char p[4] = {}, e[4] = {};
  png.read(p, 4);
  exr.read(e, 4);
  CHECK(std::string(p + 1, 3) == "PNG");
  CHECK(static_cast<unsigned char>(e[0]) == 0x76);  // OpenEXR's magic number 20000630
  CHECK(static_cast<unsigned char>(e[1]) == 0x2f);
}

TEST_CASE("image module: when it cannot be loaded, one line, exit 1, no output") {
  const std::string dir = scratch_dir("image_module_missing");
  const std::string not_a_library = dir + "/../image_module_not_a_library.so";
  write_text(not_a_library, "not an ELF file\n");
  for (const std::string& module : {dir + "/nowhere/libagmap_oiio.so", not_a_library}) {
    const RunResult r = run({"env", "AGMAP_OIIO_MODULE=" + module, agmap_binary(), "bake",
                             shared_data("gltf/Box/glTF-Binary/Box.glb"), "-o", dir + "/out.glb",
                             "--metric", "euclidean", "--source-vertex", "0", "--texture",
                             dir + "/t.png", "--texture-size", "64", "--quiet"});
    CHECK(r.exit_code == 1);
    REQUIRE(r.err_lines().size() == 1);
    const std::string line = r.err_lines()[0];
    CHECK(line.find(dir + "/t.png") != std::string::npos);  // names the file it could not write
    CHECK(line.find("OpenImageIO module") != std::string::npos);
    CHECK(line.find(module) != std::string::npos);
    CHECK(fs::is_empty(dir));
  }
}
