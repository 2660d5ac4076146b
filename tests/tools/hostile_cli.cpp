// End to end (issue 20): the hostile inputs of tests/io/broken_inputs.h through the binary. Each
// must exit with 1 and one stderr line naming the file and the field, write no output (nor a
// temporary file), and leave the input unchanged; none may crash (exit 139 was the deep glTF)
// or end in "internal error" (std::bad_alloc was the huge counts).
#include <catch2/catch.hpp>
#include <filesystem>

#include "io/broken_inputs.h"
#include "support/paths.h"
#include "support/run.h"

using namespace agmap::test;
namespace fs = std::filesystem;

TEST_CASE(
    "agmap bake, inspect: hostile inputs exit 1 with one line naming the file and the field, no "
    "output") {
  const std::string dir = scratch_dir("cli_hostile");
  for (const HostileInput& c : hostile_inputs()) {
    const std::string input = dir + "/" + c.file;
    write_text(input, c.content);
    const bool ply = fs::path(c.file).extension() == ".ply";
    const std::string out = dir + (ply ? "/out.ply" : "/out.glb");
    for (const char* command : {"bake", "inspect"}) {
      if (ply && std::string(command) == "inspect") continue;  // inspect reads meshes only
      INFO(c.file << " (" << command << ") should fail with '" << c.problem << "'");
      std::vector<std::string> args{command, input};
      if (std::string(command) == "bake")
        args.insert(args.end(), {"-o", out, "--source-vertex", "0", "--metric", "euclidean"});
      if (std::string(command) == "bake" && !ply)
        args.insert(args.end(), {"--texture", dir + "/out.png"});
      const RunResult r = run_agmap(args);
      INFO(r.err);
      CHECK(r.exit_code == 1);
      const auto lines = r.err_lines();
      REQUIRE(lines.size() == 1);
      CHECK(lines[0].find(input + ": ") != std::string::npos);
      CHECK(lines[0].find(c.problem) != std::string::npos);
      CHECK(lines[0].find("internal error") == std::string::npos);
      CHECK(!fs::exists(out));
      CHECK(!fs::exists(dir + "/out.png"));
      for (const auto& e : fs::directory_iterator(dir))
        CHECK(e.path().filename().string().find("tmp") == std::string::npos);
      CHECK(read_text(input) == c.content);
    }
  }
}

TEST_CASE("agmap batch: a manifest nesting 100,000 arrays exits 1 with one line, no crash") {
  const std::string dir = scratch_dir("cli_hostile_manifest");
  const std::string manifest = dir + "/jobs.json";
  write_text(manifest, "{\"jobs\": [{\"input\": \"a.glb\", \"output\": \"o.glb\", \"levels\": " +
                           nested_arrays(100000) + "}]}");
  const RunResult r = run_agmap({"batch", manifest});
  INFO(r.err);
  CHECK(r.exit_code == 1);
  const auto lines = r.err_lines();
  REQUIRE(lines.size() == 1);
  CHECK(lines[0] == "agmap: " + manifest +
                        ": the manifest nests arrays and objects deeper than 256 levels at "
                        "'jobs[0].levels[0][0][0][0][0]...'");
  CHECK(!fs::exists(dir + "/o.glb"));
}
