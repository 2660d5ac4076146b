// End to end: what a bake says about itself (the build identity in --version, asset.generator and
// asset.extras.agmap) and re-bakes of agmap's own outputs, which replace what the earlier bake
// wrote: bake(bake(x)) has the structure of bake(x). Every output goes through the validator.
#include <catch2/catch.hpp>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "support/gltf_json.h"
#include "support/paths.h"
#include "support/run.h"
#include "support/validator.h"

using namespace agmap::test;
using ojson = nlohmann::ordered_json;

namespace {

// What "the same structure" means: the count of every top-level array, every node's, mesh's,
// material's, texture's and image's name in order, every primitive's attribute names, mode and
// material, and the extensions used.
ojson structure(const ojson& j) {
  ojson s;
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.value().is_array()) s["count"][it.key()] = it.value().size();
  for (const char* key : {"nodes", "meshes", "materials", "textures", "images"})
    if (j.contains(key))
      for (const ojson& o : j[key]) s["names"][key].push_back(o.value("name", std::string()));
  if (j.contains("nodes"))
    for (const ojson& n : j["nodes"]) s["children"].push_back(n.value("children", ojson::array()));
  if (j.contains("meshes"))
    for (const ojson& m : j["meshes"])
      for (const ojson& p : m["primitives"]) {
        ojson names = ojson::array();
        for (auto it = p["attributes"].begin(); it != p["attributes"].end(); ++it)
          names.push_back(it.key());
        s["primitives"].push_back({names, p.value("mode", 4), p.value("material", -1)});
      }
  s["extensionsUsed"] = j.value("extensionsUsed", ojson::array());
  return s;
}

// Every buffer view is referenced by an accessor or an image.
int unreferenced_views(const ojson& j) {
  std::vector<int> used(j.value("bufferViews", ojson::array()).size(), 0);
  for (const char* key : {"accessors", "images"})
    if (j.contains(key))
      for (const ojson& o : j[key])
        if (o.contains("bufferView")) used.at(o["bufferView"].get<size_t>()) = 1;
  int n = 0;
  for (int u : used) n += u == 0;
  return n;
}

std::string build_id_of_version(const std::string& version_out) {
  const size_t open = version_out.find('('), close = version_out.find(')');
  REQUIRE(open != std::string::npos);
  REQUIRE(close != std::string::npos);
  return version_out.substr(open + 1, close - open - 1);
}

}  // namespace

TEST_CASE("agmap --version: the version and the build's identity, the git commit of the sources") {
  const RunResult v = run_agmap({"--version"});
  REQUIRE(v.exit_code == 0);
  REQUIRE(v.out.rfind("agmap 0.1.0 (", 0) == 0);
  const std::string id = build_id_of_version(v.out);
  const RunResult git = run({"git", "-C", source_dir("."), "rev-parse", "HEAD"});
  if (git.exit_code == 0) {
    const std::string commit = git.out.substr(0, git.out.find('\n'));
    REQUIRE(commit.size() == 40);
    // The test binary and agmap are built from the same tree; only a commit made after the build
    // would tell them apart.
    CHECK(id.rfind("git:" + commit, 0) == 0);
  } else {
    CHECK(id.rfind("src:", 0) == 0);
    CHECK(id.size() == 4 + 64);
  }
}

TEST_CASE("agmap bake: asset.generator is agmap's, the input's goes to extras with the build") {
  const std::string dir = scratch_dir("provenance_generator");
  const std::string in = shared_data("gltf/Duck/glTF-Binary/Duck.glb");
  const RunResult r = run_agmap(
      {"bake", in, "-o", dir + "/a.glb", "--source-vertex", "0", "--metric", "euclidean", "-q"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const ojson j = read_gltf_json(dir + "/a.glb");
  const std::string version = run_agmap({"--version"}).out;
  CHECK(j["asset"]["generator"] == version.substr(0, version.find('\n')));
  CHECK(j["asset"]["extras"]["agmap"]["input_generator"] ==
        read_gltf_json(in)["asset"]["generator"]);
  CHECK(j["asset"]["extras"]["agmap"]["build"] == build_id_of_version(version));
  CHECK(validate_gltf(dir + "/a.glb").errors == 0);

  // A re-bake keeps the first tool's name.
  REQUIRE(run_agmap({"bake", dir + "/a.glb", "-o", dir + "/b.glb", "--source-vertex", "0",
                     "--metric", "euclidean", "-q"})
              .exit_code == 0);
  CHECK(read_gltf_json(dir + "/b.glb")["asset"]["extras"]["agmap"]["input_generator"] ==
        "COLLADA2GLTF");
}

TEST_CASE(
    "agmap bake: a re-bake of an agmap output replaces its attributes, nodes, materials and "
    "images") {
  const std::string dir = scratch_dir("provenance_rebake");
  const std::string in = shared_data("gltf/Duck/glTF-Binary/Duck.glb");
  const std::vector<std::string> full = {"--source-vertex",
                                         "0",
                                         "--metric",
                                         "euclidean",
                                         "--isocontours",
                                         "5",
                                         "--paths",
                                         "3",
                                         "--direction-attribute",
                                         "--embed-texture",
                                         "--texture-size",
                                         "256",
                                         "-q"};
  auto bake = [&](const std::string& from, const std::string& to,
                  const std::vector<std::string>& flags) {
    std::vector<std::string> args = {"bake", from, "-o", to};
    args.insert(args.end(), flags.begin(), flags.end());
    const RunResult r = run_agmap(args);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const ValidatorReport v = validate_gltf(to);
    INFO(v.summary());
    CHECK(v.errors == 0);
    CHECK(unreferenced_views(read_gltf_json(to)) == 0);
    return v;
  };
  const ValidatorReport once = bake(in, dir + "/once.glb", full);
  const ValidatorReport twice = bake(dir + "/once.glb", dir + "/twice.glb", full);
  const ojson a = read_gltf_json(dir + "/once.glb"), b = read_gltf_json(dir + "/twice.glb");
  CHECK(structure(b).dump() == structure(a).dump());
  CHECK(twice.infos == once.infos);  // no unused object left behind
  CHECK(twice.warnings == once.warnings);

  // A re-bake with fewer outputs has the structure of that bake of the original. (Not after a
  // texture bake: its UV atlas copied vertices along the chart seams, and those copies stay.)
  const std::vector<std::string> curves = {"--source-vertex",
                                           "0",
                                           "--metric",
                                           "euclidean",
                                           "--isocontours",
                                           "5",
                                           "--direction-attribute",
                                           "--map-texcoord",
                                           "-q"};
  const std::vector<std::string> plain = {"--source-vertex", "0", "--metric", "euclidean", "-q"};
  bake(in, dir + "/curves.glb", curves);
  bake(in, dir + "/plain.glb", plain);
  bake(dir + "/curves.glb", dir + "/plain_again.glb", plain);
  CHECK(structure(read_gltf_json(dir + "/plain_again.glb")).dump() ==
        structure(read_gltf_json(dir + "/plain.glb")).dump());
  // And the same bake again, from an output that has the map set: the same structure.
  bake(dir + "/curves.glb", dir + "/curves_again.glb", curves);
  CHECK(structure(read_gltf_json(dir + "/curves_again.glb")).dump() ==
        structure(read_gltf_json(dir + "/curves.glb")).dump());
}

TEST_CASE("agmap bake: Draco input leaves no unused compressed buffer view") {
  const std::string dir = scratch_dir("provenance_draco");
  const std::string in = shared_data("gltf/Box/glTF-Draco-Binary/Box_Draco.glb");
  const ojson input = read_gltf_json(in);
  REQUIRE(input["extensionsUsed"] == ojson::array({"KHR_draco_mesh_compression"}));
  const RunResult r = run_agmap(
      {"bake", in, "-o", dir + "/box.glb", "--source-vertex", "0", "--metric", "euclidean", "-q"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const ojson j = read_gltf_json(dir + "/box.glb");
  CHECK(unreferenced_views(j) == 0);
  // The input's one view was the compressed data; the output's are the decoded indices and
  // POSITION, NORMAL and the two new attributes.
  CHECK(j["bufferViews"].size() == 5);
  const ValidatorReport v = validate_gltf(dir + "/box.glb");
  INFO(v.summary());
  CHECK(v.errors == 0);
  CHECK(v.warnings == 0);
}
