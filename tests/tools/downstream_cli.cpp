// End to end: what happens to agmap's map downstream, through the real npm tools (pinned in
// tests/downstream, installed by scripts/install-deps). glTF-Transform keeps the _AG_* attributes
// and the --map-texcoord set; gltfpack 1.3 drops the attributes ("ignoring custom attribute") and
// keeps the set with -kv, exactly with -noq, to 12 bits with -vtf. Values are compared vertex by
// vertex, matched by the asset's own UVs where the tool reorders vertices. docs/outputs.md lists
// which flags keep what.
#include <tiny_gltf.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "support/paths.h"
#include "support/run.h"
#include "support/validator.h"

using namespace agmap::test;
namespace fs = std::filesystem;

namespace {

std::string tool(const std::string& name) {
  const std::string path = source_dir("tests/downstream/node_modules/.bin/" + name);
  INFO("missing " << path << ": run scripts/install-deps (npm ci in tests/downstream)");
  REQUIRE(fs::exists(path));
  return path;
}

tinygltf::Model load(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  INFO(err);
  REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, path));
  return model;
}

// An accessor's values as doubles, count x components (normalized integers mapped to [0, 1]).
std::vector<double> values(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(index);
  const tinygltf::BufferView& v = m.bufferViews.at(a.bufferView);
  const int comps = tinygltf::GetNumComponentsInType(a.type);
  const int size = tinygltf::GetComponentSizeInBytes(a.componentType);
  const size_t stride = v.byteStride ? v.byteStride : size_t(size) * comps;
  std::vector<double> out;
  const unsigned char* base = m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset;
  for (size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < comps; ++c) {
      const unsigned char* p = base + i * stride + c * size;
      double x = 0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
          float f;
          std::memcpy(&f, p, 4);
          x = f;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          x = *p / (a.normalized ? 255.0 : 1.0);
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t s;
          std::memcpy(&s, p, 2);
          x = s / (a.normalized ? 65535.0 : 1.0);
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
          int16_t s;
          std::memcpy(&s, p, 2);
          x = a.normalized ? std::max(s / 32767.0, -1.0) : s;
          break;
        }
        default:
          FAIL("component type " << a.componentType);
      }
      out.push_back(x);
    }
  return out;
}

int attribute(const tinygltf::Primitive& p, const std::string& name) {
  auto it = p.attributes.find(name);
  return it == p.attributes.end() ? -1 : it->second;
}

struct Baked {
  std::vector<double> position, distance, reached;  // per vertex of the Duck's one primitive
};

Baked baked_duck(const std::string& path) {
  const tinygltf::Model m = load(path);
  REQUIRE(m.meshes.size() >= 1);
  const tinygltf::Primitive& p = m.meshes[0].primitives.at(0);
  Baked b;
  b.position = values(m, attribute(p, "POSITION"));
  b.distance = values(m, attribute(p, "_AG_DISTANCE"));
  b.reached = values(m, attribute(p, "_AG_REACHED"));
  return b;
}

}  // namespace

TEST_CASE("agmap bake --map-texcoord: u = _AG_DISTANCE, v = _AG_REACHED, on the next free set") {
  const std::string dir = scratch_dir("downstream_texcoord");
  const std::string out = dir + "/duck.glb";
  const RunResult r =
      run_agmap({"bake", shared_data("gltf/Duck/glTF-Binary/Duck.glb"), "-o", out,
                 "--source-vertex", "0", "--metric", "euclidean", "--map-texcoord", "-q"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const ValidatorReport v = validate_gltf(out);
  INFO(v.summary());
  CHECK(v.errors == 0);
  const tinygltf::Model m = load(out);
  const tinygltf::Primitive& p = m.meshes[0].primitives[0];
  REQUIRE(attribute(p, "TEXCOORD_0") >= 0);  // the Duck's own
  const int t = attribute(p, "TEXCOORD_1");
  REQUIRE(t >= 0);
  CHECK(m.accessors[t].name == "AG_map_texcoord");
  const std::vector<double> uv = values(m, t), d = values(m, attribute(p, "_AG_DISTANCE")),
                            reached = values(m, attribute(p, "_AG_REACHED"));
  REQUIRE(uv.size() == 2 * d.size());
  double umax = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    CHECK(uv[2 * i] == d[i]);
    CHECK(uv[2 * i + 1] == reached[i]);
    umax = std::max(umax, d[i]);
  }
  CHECK(umax > 100);  // the Duck is about 160 units across: the map is far from [0, 1]
}

TEST_CASE("downstream: glTF-Transform copy keeps _AG_DISTANCE, _AG_REACHED and the map set") {
  const std::string dir = scratch_dir("downstream_gltf_transform");
  const std::string out = dir + "/duck.glb", copied = dir + "/copied.glb";
  REQUIRE(run_agmap({"bake", shared_data("gltf/Duck/glTF-Binary/Duck.glb"), "-o", out,
                     "--source-vertex", "0", "--metric", "euclidean", "--map-texcoord", "-q"})
              .exit_code == 0);
  const RunResult r = run({tool("gltf-transform"), "copy", out, copied});
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const Baked a = baked_duck(out), b = baked_duck(copied);
  CHECK(b.distance == a.distance);
  CHECK(b.reached == a.reached);
  const tinygltf::Model m = load(copied);
  const tinygltf::Primitive& p = m.meshes[0].primitives[0];
  REQUIRE(attribute(p, "TEXCOORD_1") >= 0);
  const std::vector<double> uv = values(m, attribute(p, "TEXCOORD_1"));
  for (size_t i = 0; i < a.distance.size(); ++i) CHECK(uv[2 * i] == a.distance[i]);
}

TEST_CASE(
    "downstream: gltfpack drops _AG_* attributes, -kv -noq keeps the map set exactly, -kv -vtf to "
    "12 bits") {
  const std::string dir = scratch_dir("downstream_gltfpack");
  const std::string out = dir + "/duck.glb";
  REQUIRE(run_agmap({"bake", shared_data("gltf/Duck/glTF-Binary/Duck.glb"), "-o", out,
                     "--source-vertex", "0", "--metric", "euclidean", "--map-texcoord", "-q"})
              .exit_code == 0);
  // The map by the Duck's own UV (gltfpack bakes node transforms into positions; with -noq it
  // keeps texture coordinates unquantized, so TEXCOORD_0 finds each vertex).
  const tinygltf::Model in = load(out);
  const tinygltf::Primitive& ip = in.meshes[0].primitives[0];
  const std::vector<double> in_uv = values(in, attribute(ip, "TEXCOORD_0")),
                            in_u = values(in, attribute(ip, "_AG_DISTANCE"));
  std::map<std::pair<double, double>, double> at;
  std::map<std::pair<double, double>, int> uses;
  for (size_t i = 0; i < in_u.size(); ++i) {
    const std::pair<double, double> key{in_uv[2 * i], in_uv[2 * i + 1]};
    at[key] = in_u[i];
    ++uses[key];
  }

  // Without -kv, gltfpack drops the map set too: no material reads it.
  const RunResult plain = run({tool("gltfpack"), "-i", out, "-o", dir + "/plain.glb"});
  INFO(plain.out << plain.err);
  REQUIRE(plain.exit_code == 0);
  CHECK((plain.out + plain.err).find("ignoring custom attribute _AG_DISTANCE") !=
        std::string::npos);
  CHECK(attribute(load(dir + "/plain.glb").meshes[0].primitives[0], "TEXCOORD_1") < 0);

  const std::string packed = dir + "/packed.glb";
  const RunResult r = run({tool("gltfpack"), "-kv", "-noq", "-i", out, "-o", packed});
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(validate_gltf(packed).errors == 0);
  const tinygltf::Model m = load(packed);
  size_t matched = 0, missing = 0, total = 0;
  for (const tinygltf::Mesh& mesh : m.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives) {
      CHECK(attribute(p, "_AG_DISTANCE") < 0);
      REQUIRE(attribute(p, "TEXCOORD_1") >= 0);
      const std::vector<double> uv0 = values(m, attribute(p, "TEXCOORD_0")),
                                uv = values(m, attribute(p, "TEXCOORD_1"));
      for (size_t i = 0; i < uv.size() / 2; ++i) {
        ++total;
        const std::pair<double, double> key{uv0[2 * i], uv0[2 * i + 1]};
        auto it = at.find(key);
        if (it == at.end()) {
          ++missing;
          continue;
        }
        if (uses[key] > 1) continue;  // a UV two input vertices share: ambiguous
        ++matched;
        CHECK(uv[2 * i] == it->second);
        CHECK(uv[2 * i + 1] == 1.0);
      }
    }
  // Measured: every output vertex finds its input UV exactly; 2157 of 2399 are unambiguous
  // (89.9%), the rest share their UV with another input vertex.
  CHECK(total > 0);
  CHECK(missing == 0);
  CHECK(matched >= total * 85 / 100);

  // -vtf keeps FLOAT texture coordinates but rounds them to -vt's 12 bits of mantissa (measured
  // on the Duck: 6.680930 -> 6.680664, 8.998797 -> 8.998047, relative 4e-5 and 8e-5), so each
  // distance comes back within 2^-12 of the input's, relative; reached stays exactly 1.
  const std::string rounded = dir + "/vtf.glb";
  const RunResult f = run({tool("gltfpack"), "-kv", "-vtf", "-i", out, "-o", rounded});
  INFO(f.out << f.err);
  REQUIRE(f.exit_code == 0);
  CHECK(validate_gltf(rounded).errors == 0);
  std::vector<double> sorted_u = in_u;
  std::sort(sorted_u.begin(), sorted_u.end());
  const tinygltf::Model v = load(rounded);
  size_t near = 0, checked = 0;
  for (const tinygltf::Mesh& mesh : v.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives) {
      REQUIRE(attribute(p, "TEXCOORD_1") >= 0);
      const std::vector<double> uv = values(v, attribute(p, "TEXCOORD_1"));
      for (size_t i = 0; i < uv.size() / 2; ++i) {
        ++checked;
        const double u = uv[2 * i], tolerance = std::ldexp(std::max(std::abs(u), 1.0), -12);
        auto it = std::lower_bound(sorted_u.begin(), sorted_u.end(), u - tolerance);
        near += it != sorted_u.end() && *it <= u + tolerance;
        CHECK(uv[2 * i + 1] == 1.0);
      }
    }
  CHECK(checked > 0);
  CHECK(near == checked);
}

TEST_CASE(
    "downstream: glTF-Transform optimize stops on a bake with curves, and runs with --join false "
    "or on --curve-primitive lines") {
  // Its join merges the LINE_STRIP primitives of each curve mesh (and of sibling curve nodes)
  // with primitive restart and marks KHR_mesh_primitive_restart required; its weld then refuses
  // the file. docs/outputs.md gives --join false, which this checks keeps every curve node.
  const std::string dir = scratch_dir("downstream_optimize_curves");
  const std::string out = dir + "/duck.glb";
  REQUIRE(run_agmap({"bake", shared_data("gltf/Duck/glTF-Binary/Duck.glb"), "-o", out,
                     "--source-vertex", "0", "--metric", "euclidean", "--isocontours", "8",
                     "--paths", "3", "-q"})
              .exit_code == 0);
  const tinygltf::Model in = load(out);
  std::map<std::string, size_t> strips;  // curve mesh name -> LINE_STRIP primitives
  for (const tinygltf::Mesh& mesh : in.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives)
      if (p.mode == TINYGLTF_MODE_LINE_STRIP) ++strips[mesh.name];
  REQUIRE(strips.size() == 2);
  REQUIRE(strips["AG_isocontours"] >= 2);

  const RunResult plain = run({tool("gltf-transform"), "optimize", out, dir + "/plain.glb"});
  CHECK(plain.exit_code != 0);
  CHECK((plain.out + plain.err).find("KHR_mesh_primitive_restart") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/plain.glb"));

  const std::string kept = dir + "/no_join.glb";
  const RunResult r = run({tool("gltf-transform"), "optimize", out, kept, "--join", "false"});
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(validate_gltf(kept).errors == 0);
  // The JSON chunk alone: tinygltf does not decode the EXT_meshopt_compression optimize adds.
  const std::string bytes = read_text(kept);
  REQUIRE(bytes.size() > 20);
  uint32_t json_length = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  const nlohmann::json doc = nlohmann::json::parse(bytes.substr(20, json_length));
  std::map<std::string, size_t> after;
  for (const auto& node : doc["nodes"])
    if (node.contains("mesh") && node.value("name", "").rfind("AG_", 0) == 0)
      for (const auto& p : doc["meshes"][node["mesh"].get<int>()]["primitives"])
        after[node["name"].get<std::string>()] += p.value("mode", 4) == TINYGLTF_MODE_LINE_STRIP;
  CHECK(after == strips);

  // --curve-primitive lines: one indexed LINES primitive per curve set, which join can merge
  // without primitive restart: the plain optimize runs; with --join-named false every AG_* node
  // keeps its own (a plain join puts sibling curve nodes into one mesh).
  const std::string lines = dir + "/lines.glb";
  REQUIRE(run_agmap({"bake", shared_data("gltf/Duck/glTF-Binary/Duck.glb"), "-o", lines,
                     "--source-vertex", "0", "--metric", "euclidean", "--isocontours", "8",
                     "--paths", "3", "--curve-primitive", "lines", "-q"})
              .exit_code == 0);
  for (const bool keep_named : {false, true}) {
    INFO("--join-named false: " << keep_named);
    const std::string optimized = dir + "/lines_optimized.glb";
    std::vector<std::string> args = {tool("gltf-transform"), "optimize", lines, optimized};
    if (keep_named) args.insert(args.end(), {"--join-named", "false"});
    const RunResult o = run(args);
    INFO(o.out << o.err);
    REQUIRE(o.exit_code == 0);
    CHECK(validate_gltf(optimized).errors == 0);
    const std::string b = read_text(optimized);
    uint32_t n = 0;
    std::memcpy(&n, b.data() + 12, 4);
    const nlohmann::json d = nlohmann::json::parse(b.substr(20, n));
    std::map<std::string, std::vector<int>> modes;
    for (const auto& node : d["nodes"])
      if (node.contains("mesh") && node.value("name", "").rfind("AG_", 0) == 0)
        for (const auto& p : d["meshes"][node["mesh"].get<int>()]["primitives"])
          modes[node["name"].get<std::string>()].push_back(p.value("mode", 4));
    if (keep_named)
      CHECK(modes ==
            std::map<std::string, std::vector<int>>{{"AG_isocontours", {1}}, {"AG_paths", {1}}});
    else
      CHECK(modes == std::map<std::string, std::vector<int>>{{"AG_isocontours", {1}}});
  }
}
