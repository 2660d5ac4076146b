// write_asset beyond the round trip: attributes only on triangle primitives, curves as LINE_STRIP
// or LINES under every instancing node, Draco stored decoded, non-finite values, extras, atomic
// writes that leave nothing on failure and never touch the input.
#include <sys/resource.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "agmap/error.h"
#include "agmap/io/accessor.h"
#include "agmap/io/asset.h"
#include "agmap/io/document.h"
#include "io/fixtures.h"
#include "support/gltf_builder.h"
#include "support/gltf_json.h"
#include "support/paths.h"
#include "support/validator.h"

using namespace agmap;
using agmap::test::GltfBuilder;
using agmap::test::read_gltf_json;
namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

MeshOutputs ramp(const MeshSurface& m, int curves, bool closed) {
  MeshOutputs o;
  VertexAttribute d{"_AG_DISTANCE", 1, false, {}};
  VertexAttribute dir{"_AG_DIRECTION", 3, false, {}};
  for (int v = 0; v < m.surface.V.rows(); ++v) {
    d.values.push_back(v);
    for (int k = 0; k < 3; ++k) dir.values.push_back(k == 0 ? 1.0 : 0.0);
  }
  o.attributes = {d, dir};
  CurveSet cs{"AG_isocontours", {}};
  for (int c = 0; c < curves; ++c) {
    Polyline pl;
    pl.closed = closed;
    for (int k = 0; k < 3; ++k) {
      pl.points.emplace_back(c * 0.1, k * 0.1, 0.5);
      pl.values.push_back(c + k);
    }
    cs.curves.push_back(pl);
  }
  o.curves.push_back(cs);
  return o;
}

// Writes `outs` of `a` to `out` and requires the Khronos validator to find no error there.
void write_validated(const Asset& a, const std::vector<MeshOutputs>& outs, const std::string& out) {
  INFO(out);
  write_asset(a, {outs}, out);
  const test::ValidatorReport r = test::validate_gltf(out);
  INFO(r.summary());
  REQUIRE(r.errors == 0);
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> f;
  for (const auto& e : fs::directory_iterator(dir)) f.push_back(e.path().filename().string());
  std::sort(f.begin(), f.end());
  return f;
}

}  // namespace

TEST_CASE(
    "write_asset: attributes on triangle primitives only, curves under every instancing node") {
  const std::string dir = test::scratch_dir("io_write_kinds");
  const std::string input = test::many_kinds().write_gltf(dir, "kinds");
  const Asset a = load_asset(input);
  std::vector<MeshOutputs> outs;
  for (size_t i = 0; i < a.meshes.size(); ++i)
    outs.push_back(ramp(a.meshes[i], i == 0 ? 40 : 2, i == 1));
  for (const char* name : {"out.glb", "out.gltf"}) {
    const std::string out = (fs::path(dir) / name).string();
    INFO(out);
    write_validated(a, outs, out);

    const ojson j = read_gltf_json(out);
    const ojson& sheet = j["meshes"][0]["primitives"];
    for (int p = 0; p < 3; ++p) {
      REQUIRE(sheet[p]["attributes"].contains("_AG_DISTANCE"));
      REQUIRE(sheet[p]["attributes"].contains("_AG_DIRECTION"));
      REQUIRE(j["accessors"][sheet[p]["attributes"]["_AG_DIRECTION"].get<int>()]["type"] == "VEC3");
    }
    // The LINES primitive is carried through untouched.
    const ojson in = read_gltf_json(input);
    REQUIRE(sheet[3] == in["meshes"][0]["primitives"][3]);
    // Mesh 0 had 40 curves: one LINES primitive; mesh 1 two closed ones: LINE_STRIPs, closed by
    // repeating the first point.
    const size_t first_new = in["meshes"].size();
    REQUIRE(j["meshes"].size() == first_new + 4);
    REQUIRE(j["meshes"][first_new]["name"] == "AG_isocontours");
    REQUIRE(j["meshes"][first_new]["primitives"].size() == 1);
    REQUIRE(j["meshes"][first_new]["primitives"][0]["mode"] == 1);
    REQUIRE(j["meshes"][first_new + 1]["primitives"].size() == 2);
    REQUIRE(j["meshes"][first_new + 1]["primitives"][0]["mode"] == 3);
    const int pos = j["meshes"][first_new + 1]["primitives"][0]["attributes"]["POSITION"];
    REQUIRE(j["accessors"][pos]["count"] == 4);
    REQUIRE(j["accessors"][pos]["min"] == ojson::array({0.0, 0.0, 0.5}));
    // Both nodes that instance mesh 0 get the child.
    int children = 0;
    for (const ojson& n : j["nodes"])
      if (n.contains("mesh") && n["mesh"] == 0) {
        REQUIRE(n["children"].size() == 1);
        REQUIRE(j["nodes"][n["children"][0].get<int>()]["name"] == "AG_isocontours");
        REQUIRE(j["nodes"][n["children"][0].get<int>()]["mesh"] == first_new);
        ++children;
      }
    REQUIRE(children == 2);
    REQUIRE(j["extensionsRequired"] == ojson::array({"KHR_mesh_quantization"}));

    // Values go back to every input vertex through the weld: the strip's first vertex is the
    // square's second one.
    const Asset back = load_asset(out);
    const std::vector<double> d0 =
        read_accessor(*back.document, sheet[0]["attributes"]["_AG_DISTANCE"]);
    const std::vector<double> d1 =
        read_accessor(*back.document, sheet[1]["attributes"]["_AG_DISTANCE"]);
    REQUIRE(d1[0] == d0[1]);
    REQUIRE(d0[1] == a.meshes[0].welded_of_input[1]);
  }
  REQUIRE(files_in(dir) ==
          std::vector<std::string>{"kinds.bin", "kinds.gltf", "out.bin", "out.glb", "out.gltf"});
}

TEST_CASE("write_asset: curve_lines writes each curve set as one indexed LINES primitive") {
  // `--curve-primitive lines`: two closed polylines of three points, which by default are two
  // LINE_STRIPs closed by repeating their first point, become one LINES primitive: six points,
  // six segments (each closed by the segment back to its first point).
  const std::string dir = test::scratch_dir("io_write_curve_lines");
  const Asset a = load_asset(test::many_kinds().write_gltf(dir, "kinds"));
  std::vector<MeshOutputs> outs;
  for (size_t i = 0; i < a.meshes.size(); ++i) outs.push_back(ramp(a.meshes[i], 2, true));
  const std::string out = (fs::path(dir) / "out.glb").string();
  WriteOptions options;
  options.curve_lines = true;
  write_asset(a, AssetOutputs{outs}, out, options);
  const test::ValidatorReport r = test::validate_gltf(out);
  INFO(r.summary());
  REQUIRE(r.errors == 0);
  const ojson j = read_gltf_json(out);
  size_t curve_meshes = 0;
  for (const ojson& mesh : j["meshes"]) {
    if (mesh.value("name", "") != "AG_isocontours") continue;
    ++curve_meshes;
    REQUIRE(mesh["primitives"].size() == 1);
    const ojson& prim = mesh["primitives"][0];
    CHECK(prim["mode"] == 1);
    CHECK(j["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"] == 6);
    CHECK(j["accessors"][prim["attributes"]["_AG_DISTANCE"].get<int>()]["count"] == 6);
    CHECK(j["accessors"][prim["indices"].get<int>()]["count"] == 12);
  }
  CHECK(curve_meshes == a.meshes.size());
}

TEST_CASE("write_asset: Draco input is written decoded and validates") {
  const std::string dir = test::scratch_dir("io_write_draco");
  const Asset a = load_asset(test::shared_data("gltf/Box/glTF-Draco-Binary/Box_Draco.glb"));
  const std::string out = (fs::path(dir) / "box.glb").string();
  write_asset(a, {{ramp(a.meshes[0], 1, false)}}, out);
  const ojson j = read_gltf_json(out);
  REQUIRE_FALSE(j.contains("extensionsRequired"));
  REQUIRE_FALSE(j.contains("extensionsUsed"));
  REQUIRE_FALSE(j["meshes"][0]["primitives"][0].contains("extensions"));
  REQUIRE(
      j["accessors"][j["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()].contains(
          "bufferView"));
  const test::ValidatorReport r = test::validate_gltf(out);
  INFO(r.summary());
  REQUIRE(r.errors == 0);
  const Asset b = load_asset(out);
  REQUIRE(b.meshes[0].surface.V == a.meshes[0].surface.V);
  REQUIRE(b.meshes[0].surface.F == a.meshes[0].surface.F);
}

TEST_CASE("write_asset: a decoded Draco accessor's min and max are its decoded values' bounds") {
  // A lossy Draco encoder declares the bounds of the values before its quantisation (glTF-
  // Transform's `optimize --compress draco` on the Duck: POSITION max y 163.97, decoded 163.974);
  // the output holds the decoded values, so the validator then reported ACCESSOR_MAX_MISMATCH
  // and ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND. The Box's declared bounds are moved off its values here.
  const std::string dir = test::scratch_dir("io_write_draco_bounds");
  const std::string in = test::shared_data("gltf/Box/glTF-Draco-Binary/Box_Draco.glb");
  ojson doc = read_gltf_json(in);
  const int position = doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>();
  const ojson declared_min = doc["accessors"][position]["min"];
  for (int k = 0; k < 3; ++k) {
    doc["accessors"][position]["min"][k] = declared_min[k].get<double>() + 0.01;
    doc["accessors"][position]["max"][k] =
        doc["accessors"][position]["max"][k].get<double>() - 0.01;
  }
  const std::string shifted = test::write_glb_with_json(in, doc, dir + "/shifted.glb");
  const Asset a = load_asset(shifted);
  const std::string out = (fs::path(dir) / "box.glb").string();
  write_asset(a, {{ramp(a.meshes[0], 1, false)}}, out);
  const ojson j = read_gltf_json(out);
  const int written = j["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>();
  const Eigen::RowVector3d lo = a.meshes[0].surface.V.colwise().minCoeff(),
                           hi = a.meshes[0].surface.V.colwise().maxCoeff();
  for (int k = 0; k < 3; ++k) {
    CHECK(j["accessors"][written]["min"][k].get<double>() == lo[k]);
    CHECK(j["accessors"][written]["max"][k].get<double>() == hi[k]);
  }
  const test::ValidatorReport r = test::validate_gltf(out);
  INFO(r.summary());
  CHECK(r.errors == 0);
}

TEST_CASE("write_asset: non-finite values are -1 by default, or the value asked for (NaN)") {
  const std::string dir = test::scratch_dir("io_write_nan");
  const Asset a = load_asset(test::shared_data("gltf/Box/glTF/Box.gltf"));
  MeshOutputs o;
  VertexAttribute d{"_AG_DISTANCE", 1, false, std::vector<double>(8, 1.0)};
  d.values[3] = std::numeric_limits<double>::infinity();
  VertexAttribute reached{"_AG_REACHED", 1, true, std::vector<double>(8, 1.0)};
  reached.values[3] = std::numeric_limits<double>::quiet_NaN();
  o.attributes = {d, reached};
  // The default stand-in is -1: finite, so the file is validator-clean, and _AG_REACHED marks it.
  const std::string clean_out = (fs::path(dir) / "clean.glb").string();
  write_asset(a, {{o}}, clean_out);
  {
    const Asset c = load_asset(clean_out);
    const ojson j = read_gltf_json(clean_out);
    const std::vector<double> v =
        read_accessor(*c.document, j["meshes"][0]["primitives"][0]["attributes"]["_AG_DISTANCE"]);
    int minus_one = 0;
    for (size_t k = 0; k < v.size(); ++k) {
      const bool at_3 = a.meshes[0].welded_of_input[k] == 3;
      minus_one += v[k] == -1.0;
      REQUIRE(v[k] == (at_3 ? -1.0 : 1.0));
    }
    REQUIRE(minus_one == 3);  // a cube corner is in 3 faces' vertices
  }
  REQUIRE(test::validate_gltf(clean_out).errors == 0);
  // NaN when asked for: glTF-Validator calls each one an error.
  WriteOptions wo;
  wo.non_finite_value = std::numeric_limits<double>::quiet_NaN();
  const std::string nan_out = (fs::path(dir) / "nan.glb").string();
  write_asset(a, {{o}}, nan_out, wo);
  const Asset b = load_asset(nan_out);
  const ojson j = read_gltf_json(nan_out);
  const std::vector<double> v =
      read_accessor(*b.document, j["meshes"][0]["primitives"][0]["attributes"]["_AG_DISTANCE"]);
  const std::vector<double> u =
      read_accessor(*b.document, j["meshes"][0]["primitives"][0]["attributes"]["_AG_REACHED"]);
  int nans = 0;
  for (size_t k = 0; k < v.size(); ++k) {
    const bool at_3 = a.meshes[0].welded_of_input[k] == 3;
    nans += std::isnan(v[k]);
    REQUIRE(std::isnan(v[k]) == at_3);
    REQUIRE(u[k] == (at_3 ? 0.0 : 1.0));
  }
  REQUIRE(nans == 3);
  REQUIRE(test::validate_gltf(nan_out).error_codes() ==
          std::vector<std::pair<std::string, int>>{{"ACCESSOR_INVALID_FLOAT", 3}});
}

TEST_CASE("write_asset: extras go under asset.extras.agmap, the input's extras stay") {
  const std::string dir = test::scratch_dir("io_write_extras");
  GltfBuilder b = test::many_kinds();
  b.json["asset"]["extras"] = {{"author", "someone"}};
  b.json["extras"] = {{"root", true}};
  b.json["nodes"][0]["extras"] = {{"tag", 7}};
  b.json["nodes"][0]["extensions"] = {{"EXT_unknown_thing", {{"x", 1}}}};
  const Asset a = load_asset(b.write_glb(dir, "in"));
  WriteOptions wo;
  wo.extras = {{"solver", "ti"}, {"seconds", 1.5}};
  const std::string out = (fs::path(dir) / "out.gltf").string();
  write_asset(a, {}, out, wo);
  const ojson j = read_gltf_json(out);
  REQUIRE(j["asset"]["extras"]["author"] == "someone");
  REQUIRE(j["asset"]["extras"]["agmap"]["solver"] == "ti");
  REQUIRE(j["asset"]["extras"]["agmap"]["seconds"] == 1.5);
  REQUIRE(j["extras"]["root"] == true);
  REQUIRE(j["nodes"][0]["extras"]["tag"] == 7);
  REQUIRE(j["nodes"][0]["extensions"]["EXT_unknown_thing"]["x"] == 1);
  REQUIRE(j["asset"]["generator"] == "agmap tests");
}

TEST_CASE("write_asset: failures leave nothing behind and the input is never written") {
  const std::string dir = test::scratch_dir("io_write_fail");
  for (const char* f : {"Box.gltf", "Box0.bin"})
    fs::copy_file(test::shared_data(std::string("gltf/Box/glTF/") + f), fs::path(dir) / f);
  const std::string input = (fs::path(dir) / "Box.gltf").string();
  const Asset a = load_asset(input);
  const auto before = files_in(dir);

  REQUIRE_THROWS_WITH(write_asset(a, {}, input), Catch::Contains("would overwrite the input"));
  REQUIRE_THROWS_WITH(write_asset(a, {}, (fs::path(dir) / "Box0.gltf").string()),
                      Catch::Contains("would overwrite the input"));
  REQUIRE_THROWS_WITH(write_asset(a, {}, (fs::path(dir) / "out.obj").string()),
                      Catch::Contains("must end in .glb or .gltf"));
  REQUIRE_THROWS_WITH(write_asset(a, {}, (fs::path(dir) / "no" / "out.glb").string()),
                      Catch::Contains("does not exist"));
  MeshOutputs wrong;
  wrong.attributes.push_back(
      VertexAttribute{"_AG_DISTANCE", 1, false, std::vector<double>(7, 0.0)});
  REQUIRE_THROWS_WITH(write_asset(a, {{wrong}}, (fs::path(dir) / "out.glb").string()),
                      Catch::Contains("7 values for 8 welded"));
  wrong.attributes[0] = VertexAttribute{"AG_DISTANCE", 1, false, std::vector<double>(8, 0.0)};
  REQUIRE_THROWS_WITH(write_asset(a, {{wrong}}, (fs::path(dir) / "out.gltf").string()),
                      Catch::Contains("must start with '_'"));
  REQUIRE_THROWS_WITH(write_asset(a, {{wrong, wrong}}, (fs::path(dir) / "out.gltf").string()),
                      Catch::Contains("2 mesh outputs for 1 meshes"));
  REQUIRE(files_in(dir) == before);
  REQUIRE(load_asset(input).meshes[0].stats.welded_vertices == 8);

  // A write into a read-only folder fails cleanly too (root writes anywhere: not checked then).
  if (geteuid() != 0) {
    const std::string ro = test::scratch_dir("io_write_readonly");
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    REQUIRE_THROWS_AS(write_asset(a, {}, (fs::path(ro) / "out.glb").string()), Error);
    fs::permissions(ro, fs::perms::owner_all);
    REQUIRE(files_in(ro).empty());
  }

  // The same failures for every user, root included (CI runs as root). The temporary cannot be
  // created: its name is taken by a folder that is not empty.
  {
    const std::string busy = test::scratch_dir("io_write_busy");
    fs::create_directories(fs::path(busy) / ".out.glb.agmap-tmp" / "keep");
    REQUIRE_THROWS_WITH(write_asset(a, {}, (fs::path(busy) / "out.glb").string()),
                        Catch::Contains("cannot create a file in"));
    REQUIRE(files_in(busy) == std::vector<std::string>{".out.glb.agmap-tmp"});
  }
  // The disk fills up part way through the file: a file size limit of 64 bytes (RLIMIT_FSIZE
  // binds root too; SIGXFSZ ignored, so write() fails with EFBIG). The Box GLB is 1.6 KB.
  {
    const std::string full = test::scratch_dir("io_write_full");
    for (const char* name : {"out.glb", "out.gltf"}) {
      INFO(name);
      rlimit before_limit{};
      REQUIRE(getrlimit(RLIMIT_FSIZE, &before_limit) == 0);
      rlimit small = before_limit;
      small.rlim_cur = 64;
      const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
      REQUIRE(setrlimit(RLIMIT_FSIZE, &small) == 0);
      std::string message;
      try {
        write_asset(a, {}, (fs::path(full) / name).string());
      } catch (const Error& e) {
        message = e.what();
      }
      setrlimit(RLIMIT_FSIZE, &before_limit);
      std::signal(SIGXFSZ, old_handler);
      CHECK_THAT(message, Catch::Contains("write failed (disk full?)"));
      CHECK(files_in(full).empty());
    }
  }
  // The finished .bin cannot be moved into place (a folder that is not empty holds its name):
  // neither the .gltf nor a temporary is left.
  {
    const std::string blocked = test::scratch_dir("io_write_blocked");
    fs::create_directories(fs::path(blocked) / "out.bin" / "keep");
    REQUIRE_THROWS_WITH(write_asset(a, {}, (fs::path(blocked) / "out.gltf").string()),
                        Catch::Contains("cannot move the finished files into place"));
    REQUIRE(files_in(blocked) == std::vector<std::string>{"out.bin"});
  }

  // Rewriting an existing output replaces it whole.
  const std::string out = (fs::path(dir) / "out.glb").string();
  write_asset(a, {}, out);
  const auto size1 = fs::file_size(out);
  MeshOutputs ok;
  ok.attributes.push_back(VertexAttribute{"_AG_DISTANCE", 1, false, std::vector<double>(8, 2.0)});
  write_asset(a, {{ok}}, out);
  REQUIRE(fs::file_size(out) > size1);
  REQUIRE(test::validate_gltf(out).errors == 0);
}

TEST_CASE("write_asset: OBJ input becomes a glTF with positions, normals and UVs") {
  const std::string dir = test::scratch_dir("io_write_obj");
  const std::string p =
      GltfBuilder::write_text(dir, "quad.obj",
                              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                              "vn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
  const Asset a = load_asset(p);
  const std::string out = (fs::path(dir) / "quad.glb").string();
  MeshOutputs o;
  o.attributes.push_back(VertexAttribute{"_AG_DISTANCE", 1, false, {0, 1, 2, 3}});
  write_asset(a, {{o}}, out);
  REQUIRE(test::validate_gltf(out).errors == 0);
  const ojson j = read_gltf_json(out);
  const ojson& attrs = j["meshes"][0]["primitives"][0]["attributes"];
  REQUIRE(attrs.contains("NORMAL"));
  REQUIRE(attrs.contains("TEXCOORD_0"));
  const Asset b = load_asset(out);
  REQUIRE(b.meshes[0].surface.F.rows() == 2);
  const std::vector<double> uv = read_accessor(*b.document, attrs["TEXCOORD_0"]);
  const std::vector<double> d = read_accessor(*b.document, attrs["_AG_DISTANCE"]);
  const std::vector<double> pos = read_accessor(*b.document, attrs["POSITION"]);
  for (int k = 0; k < 4; ++k) {
    REQUIRE(uv[2 * k] == pos[3 * k]);                // u = x
    REQUIRE(uv[2 * k + 1] == 1.0 - pos[3 * k + 1]);  // v flipped: glTF's origin is top-left
    int w = -1;  // the welded vertex at this output vertex's position
    for (int v = 0; v < a.meshes[0].surface.V.rows(); ++v)
      if (a.meshes[0].surface.V(v, 0) == pos[3 * k] &&
          a.meshes[0].surface.V(v, 1) == pos[3 * k + 1])
        w = v;
    REQUIRE(d[k] == w);
  }
}

// The Khronos sample Fox.gltf puts byteStride on its inverse bind matrices' and animation
// samplers' views, which glTF forbids: 127 validator errors in the input, as measured. The output
// drops the stride where every accessor on the view is packed at it, and reads the same values.
TEST_CASE("write_asset: strides glTF forbids (Fox.gltf's animation and skin views) are dropped") {
  const std::string input = test::shared_data("gltf/Fox/glTF/Fox.gltf");
  const test::ValidatorReport vin = test::validate_gltf(input);
  REQUIRE(vin.errors == 127);  // so the test keeps meaning what it says
  const Asset a = load_asset(input);
  std::vector<MeshOutputs> outs;
  for (const MeshSurface& m : a.meshes) outs.push_back(ramp(m, 2, false));
  const std::string dir = test::scratch_dir("io_write_strides");
  for (const char* name : {"fox.glb", "fox.gltf"}) {
    const std::string out = (fs::path(dir) / name).string();
    INFO(out);
    write_validated(a, outs, out);
    const Asset back = load_asset(out);
    const ojson j = read_gltf_json(out);
    const ojson in = read_gltf_json(input);
    std::vector<int> checked;
    for (const ojson& anim : in["animations"])
      for (const ojson& s : anim["samplers"])
        checked.push_back(s["input"]), checked.push_back(s["output"]);
    checked.push_back(in["skins"][0]["inverseBindMatrices"]);
    REQUIRE(checked.size() == 127);  // 63 samplers, one skin
    for (int acc : checked) {
      REQUIRE_FALSE(
          j["bufferViews"][j["accessors"][acc]["bufferView"].get<int>()].contains("byteStride"));
      REQUIRE(read_accessor(*back.document, acc) == read_accessor(*a.document, acc));
    }
  }
}

// A view that is strided and not packed (a VEC3 sampler output every 16 bytes) cannot just lose
// its stride: that accessor's elements move into a packed view of their own.
TEST_CASE("write_asset: an animation sampler on an interleaved view is repacked") {
  const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  ojson doc = ojson::parse(test::gltf_with_triangles(pos, {0, 1, 2}));
  // times 0, 1; translations (1,2,3), (4,5,6) every 16 bytes with a float of padding
  const std::vector<float> data = {0, 1, 1, 2, 3, -7, 4, 5, 6, -7};
  doc["buffers"].push_back(
      {{"byteLength", data.size() * 4},
       {"uri", "data:application/octet-stream;base64," +
                   test::base64(
                       std::string(reinterpret_cast<const char*>(data.data()), data.size() * 4))}});
  const int b = int(doc["buffers"].size()) - 1, v0 = int(doc["bufferViews"].size());
  doc["bufferViews"].push_back(
      {{"buffer", b}, {"byteOffset", 0}, {"byteLength", 8}, {"byteStride", 4}});
  doc["bufferViews"].push_back(
      {{"buffer", b}, {"byteOffset", 8}, {"byteLength", 28}, {"byteStride", 16}});
  const int a0 = int(doc["accessors"].size());
  doc["accessors"].push_back({{"bufferView", v0},
                              {"componentType", 5126},
                              {"count", 2},
                              {"type", "SCALAR"},
                              {"min", {0.0}},
                              {"max", {1.0}}});
  doc["accessors"].push_back(
      {{"bufferView", v0 + 1}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}});
  doc["animations"] = ojson::array(
      {{{"samplers", ojson::array({{{"input", a0}, {"output", a0 + 1}}})},
        {"channels",
         ojson::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}})}}});
  const std::string dir = test::scratch_dir("io_write_interleaved");
  const std::string input = (fs::path(dir) / "in.gltf").string();
  std::ofstream(input) << doc.dump();
  REQUIRE(test::validate_gltf(input).errors == 2);  // ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE
  const Asset a = load_asset(input);
  REQUIRE(read_accessor(*a.document, a0 + 1) == std::vector<double>{1, 2, 3, 4, 5, 6});
  const std::string out = (fs::path(dir) / "out.glb").string();
  write_validated(a, {ramp(a.meshes[0], 0, false)}, out);
  const ojson j = read_gltf_json(out);
  const Asset back = load_asset(out);
  for (int acc : {a0, a0 + 1}) {
    REQUIRE_FALSE(
        j["bufferViews"][j["accessors"][acc]["bufferView"].get<int>()].contains("byteStride"));
    REQUIRE(read_accessor(*back.document, acc) == read_accessor(*a.document, acc));
  }
  // The time view was packed at its stride and only lost it; the interleaved one (28 bytes) was
  // replaced by a packed one.
  const auto view_of = [&](int acc) {
    return j["bufferViews"][j["accessors"][acc]["bufferView"].get<int>()];
  };
  REQUIRE(view_of(a0)["byteLength"] == 8);
  REQUIRE(view_of(a0 + 1)["byteLength"] == 24);
}
