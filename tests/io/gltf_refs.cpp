// compact_gltf and strip_agmap_outputs on hand-made documents whose answer is known: which objects
// go, how every index is renumbered, which bytes the repacked buffer holds and where.
#include "agmap/io/gltf_refs.h"

#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

using namespace agmap;
using ojson = nlohmann::ordered_json;

namespace {

// Three nodes: 0 (the user's, mesh 0, child 2), 1 (a root, mesh 1), 2 ("AG_curves", mesh 2).
// Mesh 0: accessors 0 (POSITION) and 1 ("_AG_DISTANCE"); mesh 1: accessor 2; mesh 2 ("AG_curves"):
// accessor 3. Accessor i lives in view i, which holds 4 bytes of value 10 + i at offset 16 i;
// view 4 (bytes 14) is referenced by nothing, as an input may have it.
ojson document(std::vector<unsigned char>& bin) {
  ojson j;
  j["asset"] = {{"version", "2.0"}, {"extras", {{"agmap", {{"version", "0.1.0"}}}}}};
  j["scene"] = 0;
  j["scenes"] = ojson::array({{{"nodes", {0, 1}}}});
  j["nodes"] = ojson::array({{{"name", "user"}, {"mesh", 0}, {"children", {2}}},
                             {{"name", "other"}, {"mesh", 1}},
                             {{"name", "AG_curves"}, {"mesh", 2}}});
  j["meshes"] = ojson::array(
      {{{"primitives", ojson::array({{{"attributes", {{"POSITION", 0}, {"_AG_DISTANCE", 1}}}}})}},
       {{"primitives", ojson::array({{{"attributes", {{"POSITION", 2}}}}})}},
       {{"name", "AG_curves"},
        {"primitives", ojson::array({{{"attributes", {{"POSITION", 3}}}, {"mode", 3}}})}}});
  j["accessors"] = ojson::array();
  j["bufferViews"] = ojson::array();
  bin.clear();
  for (int i = 0; i < 5; ++i) {
    if (i < 4)
      j["accessors"].push_back(
          {{"bufferView", i}, {"componentType", 5126}, {"count", 1}, {"type", "SCALAR"}});
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 16 * i}, {"byteLength", 4}});
    bin.resize(16 * i + 4, 0);
    for (int k = 0; k < 4; ++k) bin[16 * i + k] = static_cast<unsigned char>(10 + i);
  }
  j["buffers"] = ojson::array({{{"byteLength", bin.size()}}});
  return j;
}

}  // namespace

TEST_CASE("strip_agmap_outputs: _AG_ attributes and AG_ nodes and meshes of an agmap output") {
  std::vector<unsigned char> bin;
  ojson j = document(bin);
  REQUIRE(written_by_agmap(j));
  const GltfDrop drop = strip_agmap_outputs(j);
  CHECK(drop.nodes == std::vector<int>{2});
  CHECK(drop.meshes == std::vector<int>{2});
  CHECK_FALSE(j["meshes"][0]["primitives"][0]["attributes"].contains("_AG_DISTANCE"));
  CHECK(j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] == 0);

  ojson plain;
  plain["asset"] = {{"version", "2.0"}, {"generator", "x"}};
  CHECK_FALSE(written_by_agmap(plain));
}

TEST_CASE(
    "compact_gltf: dropped objects and what only they referenced go, indices renumbered, bytes "
    "repacked") {
  std::vector<unsigned char> bin;
  ojson j = document(bin);
  const ojson input = j;
  const GltfDrop drop = strip_agmap_outputs(j);
  REQUIRE(compact_gltf(j, bin, input, drop));
  // Node 2 goes, and with it mesh 2 (only node 2 used it), accessor 3 and view 3; accessor 1 lost
  // its attribute, so it and view 1 go. View 4 was unused in the input and stays.
  REQUIRE(j["nodes"].size() == 2);
  CHECK((!j["nodes"][0].contains("children") || j["nodes"][0]["children"].empty()));
  CHECK(j["nodes"][1]["mesh"] == 1);
  REQUIRE(j["meshes"].size() == 2);
  REQUIRE(j["accessors"].size() == 2);
  CHECK(j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] == 0);
  CHECK(j["meshes"][1]["primitives"][0]["attributes"]["POSITION"] == 1);
  REQUIRE(j["bufferViews"].size() == 3);  // old views 0, 2, 4
  CHECK(j["accessors"][0]["bufferView"] == 0);
  CHECK(j["accessors"][1]["bufferView"] == 1);
  const std::vector<int> value = {10, 12, 14};
  for (int v = 0; v < 3; ++v) {
    const size_t at = j["bufferViews"][v]["byteOffset"].get<size_t>();
    CHECK(at % 16 == 0);  // each view keeps its offset modulo 16
    REQUIRE(at + 4 <= bin.size());
    for (int k = 0; k < 4; ++k) CHECK(bin[at + k] == value[v]);
  }
  CHECK(bin.size() == 36);  // 16 + 16 + 4: the two dropped views' bytes are gone
  CHECK(j["scenes"][0]["nodes"] == ojson::array({0, 1}));
}

TEST_CASE(
    "compact_gltf: a Draco-style view that only an extension referenced goes, unknown extensions "
    "stop it") {
  std::vector<unsigned char> bin;
  ojson j = document(bin);
  j["asset"].erase("extras");
  j["meshes"][1]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"] = {
      {"bufferView", 4}, {"attributes", {{"POSITION", 0}}}};
  j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  const ojson input = j;
  // What write_asset does to a decoded primitive: the extension is dropped.
  j["meshes"][1]["primitives"][0].erase("extensions");
  j.erase("extensionsUsed");
  ojson unknown = j;
  std::vector<unsigned char> unknown_bin = bin;
  REQUIRE(compact_gltf(j, bin, input, {}));
  REQUIRE(j["bufferViews"].size() == 4);
  CHECK(j["nodes"].size() == 3);
  CHECK(bin.size() == 52);

  unknown["extensionsUsed"] = {"EXT_someone_elses"};
  CHECK_FALSE(compact_gltf(unknown, unknown_bin, input, {}));
  CHECK(unknown["bufferViews"].size() == 5);
}

TEST_CASE("compact_gltf: materials, textures, images and samplers follow their users") {
  std::vector<unsigned char> bin;
  ojson j = document(bin);
  j["asset"].erase("extras");
  j["images"] = ojson::array(
      {{{"name", "user"}, {"bufferView", 4}}, {{"name", "AG_distance"}, {"uri", "x.png"}}});
  j["samplers"] = ojson::array({{{"magFilter", 9729}}, {{"magFilter", 9728}}});
  j["textures"] = ojson::array({{{"source", 0}, {"sampler", 0}}, {{"source", 1}, {"sampler", 1}}});
  j["materials"] = ojson::array(
      {{{"name", "user"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
       {{"name", "AG_distance_preview"},
        {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}}});
  j["meshes"][0]["primitives"][0]["material"] = 0;
  j["meshes"][2]["primitives"][0]["material"] = 1;
  const ojson input = j;
  GltfDrop drop;
  drop.nodes = {2};
  REQUIRE(compact_gltf(j, bin, input, drop));
  REQUIRE(j["materials"].size() == 1);
  CHECK(j["materials"][0]["name"] == "user");
  REQUIRE(j["textures"].size() == 1);
  REQUIRE(j["images"].size() == 1);
  REQUIRE(j["samplers"].size() == 1);
  CHECK(j["samplers"][0]["magFilter"] == 9729);
  CHECK(j["images"][0]["bufferView"] ==
        3);  // views 0, 1, 2, 4 stay (accessor 1 kept its attribute here)
}
