// The CMake module end to end: samples/cmake_project bakes its asset as a build step, a second
// build does nothing, and touching the input rebakes it.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <thread>

#include "support/paths.h"
#include "support/run.h"
#include "support/validator.h"

using namespace agmap::test;
namespace fs = std::filesystem;

TEST_CASE("cmake/AgmapBake.cmake: a project whose build step bakes assets") {
  const std::string dir = scratch_dir("cmake_example");
  // A copy of samples/ and cmake/ so the test can touch the input without changing the repository.
  fs::copy(source_dir("samples"), dir + "/samples", fs::copy_options::recursive);
  fs::copy(source_dir("cmake"), dir + "/cmake", fs::copy_options::recursive);
  const std::string build = dir + "/build";
  RunResult conf = run({"cmake", "-S", dir + "/samples/cmake_project", "-B", build,
                        "-DAGMAP_EXECUTABLE=" + agmap_binary()});
  INFO(conf.out << conf.err);
  REQUIRE(conf.exit_code == 0);
  RunResult first = run({"cmake", "--build", build});
  INFO(first.out << first.err);
  REQUIRE(first.exit_code == 0);
  const std::string baked = build + "/assets/duck_ag.glb";
  REQUIRE(fs::exists(baked));
  REQUIRE(fs::exists(build + "/assets/duck_ag.json"));
  CHECK(validate_gltf(baked).errors == 0);
  const auto stamp = fs::last_write_time(baked);

  RunResult second = run({"cmake", "--build", build});
  REQUIRE(second.exit_code == 0);
  CHECK(second.out.find("agmap: baking") == std::string::npos);
  CHECK(fs::last_write_time(baked) == stamp);

  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  fs::last_write_time(dir + "/samples/duck/Duck.glb", fs::file_time_type::clock::now());
  RunResult third = run({"cmake", "--build", build});
  REQUIRE(third.exit_code == 0);
  CHECK(third.out.find("agmap: baking") != std::string::npos);
  CHECK(fs::last_write_time(baked) != stamp);
}
