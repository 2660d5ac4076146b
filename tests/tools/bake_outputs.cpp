// End to end: `agmap bake` on real assets with curves and side files; everything it writes is
// read back by independent clients (tinygltf, the Khronos validator, a JSON parser).
#include <tiny_gltf.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/obj_positions.h"
#include "support/paths.h"
#include "support/run.h"
#include "support/validator.h"

using namespace agmap::test;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

tinygltf::Model load_glb(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  REQUIRE(loader.LoadBinaryFromFile(&model, &err, &warn, path));
  return model;
}

std::vector<float> float_accessor(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors[index];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  const int comps = tinygltf::GetNumComponentsInType(a.type);
  const size_t stride = v.byteStride ? v.byteStride : 4 * comps;
  std::vector<float> out(a.count * comps);
  const unsigned char* base = m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset;
  for (size_t i = 0; i < a.count; ++i) std::memcpy(&out[i * comps], base + i * stride, 4 * comps);
  return out;
}

std::vector<double> read_dump(const std::string& path) {
  std::vector<double> out;
  std::stringstream ss(read_text(path));
  std::string line;
  while (std::getline(ss, line)) out.push_back(std::stod(line));
  return out;
}

}  // namespace

TEST_CASE("agmap bake: Duck with curves, dump, report and curve JSON") {
  const std::string dir = scratch_dir("bake_outputs_duck");
  const std::string in = shared_data("gltf/Duck/glTF-Binary/Duck.glb");
  const std::string out = dir + "/duck.glb";
  const RunResult r = run_agmap({"bake",
                                 in,
                                 "-o",
                                 out,
                                 "--source-vertex",
                                 "0",
                                 "--source-vertex",
                                 "1500",
                                 "--metric",
                                 "euclidean",
                                 "--isocontours",
                                 "8",
                                 "--paths",
                                 "4",
                                 "--dump-values",
                                 dir + "/d.txt",
                                 "--report",
                                 dir + "/r.json",
                                 "--curves-json",
                                 dir + "/c.json",
                                 "--direction-attribute",
                                 "--quiet"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.empty());  // --quiet
  CHECK(validate_gltf(out).errors == 0);

  const tinygltf::Model model = load_glb(out);
  const tinygltf::Model input = load_glb(in);
  CHECK(model.nodes.size() ==
        input.nodes.size() + 2);  // AG_isocontours and AG_paths under the mesh's node
  const auto& prim = model.meshes[0].primitives[0];
  REQUIRE(prim.attributes.count("_AG_DISTANCE") == 1);
  REQUIRE(prim.attributes.count("_AG_REACHED") == 1);
  REQUIRE(prim.attributes.count("_AG_DIRECTION") == 1);
  const std::vector<float> u = float_accessor(model, prim.attributes.at("_AG_DISTANCE"));
  const std::vector<double> dump = read_dump(dir + "/d.txt");
  REQUIRE(dump.size() == u.size());  // one line per input vertex
  int sources = 0;
  for (size_t i = 0; i < u.size(); ++i) {
    CHECK(std::abs(u[i] - dump[i]) <= 1e-5 * std::max(1.0, std::abs(dump[i])));
    sources += dump[i] == 0;
  }
  CHECK(sources >= 2);
  CHECK(dump[0] == 0);
  CHECK(dump[1500] == 0);

  // The curve nodes are children of the node that instances the mesh, holding line primitives.
  int curve_nodes = 0;
  for (const auto& node : model.nodes) {
    if (node.mesh < 0 || model.meshes[node.mesh].primitives.empty()) continue;
    for (int child : node.children) {
      const std::string& name = model.nodes[child].name;
      if (name != "AG_isocontours" && name != "AG_paths") continue;
      ++curve_nodes;
      for (const auto& p : model.meshes[model.nodes[child].mesh].primitives) {
        CHECK((p.mode == TINYGLTF_MODE_LINE_STRIP || p.mode == TINYGLTF_MODE_LINE));
        CHECK(p.attributes.count("POSITION") == 1);
        CHECK(p.attributes.count("_AG_DISTANCE") == 1);
      }
    }
  }
  CHECK(curve_nodes == 2);

  const json report = json::parse(read_text(dir + "/r.json"));
  CHECK(report["meshes"][0]["welded_vertices"] == 2108);
  CHECK(report["meshes"][0]["reached_vertices"] == 2108);
  CHECK(report["meshes"][0]["mean_neighbours"].get<double>() > 10);
  CHECK(report["seconds"]["solve"].get<double>() > 0);
  const json curves = json::parse(read_text(dir + "/c.json"));
  const std::vector<float> position = float_accessor(model, prim.attributes.at("POSITION"));
  auto distance_to_vertex = [&](const json& p, int v) {
    return std::hypot(p[0].get<double>() - position[3 * v],
                      p[1].get<double>() - position[3 * v + 1],
                      p[2].get<double>() - position[3 * v + 2]);
  };
  int paths = 0, contours = 0;
  for (const auto& c : curves["curves"]) {
    REQUIRE(c["points"].size() == c["values"].size());
    if (c["kind"] == "path") {
      ++paths;
      // A path ends on a source (vertex 0 or 1500, exactly: measured 0), its last value is 0 and
      // its values never increase along it (measured: no step up on any of the 4 paths).
      const json& p = c["points"];
      const json& values = c["values"];
      CHECK(std::min(distance_to_vertex(p.back(), 0), distance_to_vertex(p.back(), 1500)) < 1e-4);
      CHECK(values.back().get<double>() == Approx(0).margin(1e-9));
      double length = 0;
      for (size_t i = 0; i + 1 < values.size(); ++i) {
        CHECK(values[i + 1].get<double>() <= values[i].get<double>() + 1e-9);
        length += std::hypot(p[i + 1][0].get<double>() - p[i][0].get<double>(),
                             p[i + 1][1].get<double>() - p[i][1].get<double>(),
                             p[i + 1][2].get<double>() - p[i][2].get<double>());
      }
      // A Euclidean AG path is a geodesic: its length is the distance it starts at. Measured
      // length / start value 0.971, 0.997, 1.002 and 1.252 (the 5-point path of 8.5 units).
      CHECK(length >= 0.9 * values.front().get<double>());
      CHECK(length <= 1.35 * values.front().get<double>());
    } else if (c["kind"] == "isocontour") {
      ++contours;
      for (const auto& v : c["values"])
        CHECK(v.get<double>() == Approx(c["level"].get<double>()).epsilon(1e-6));
    }
  }
  CHECK(paths == 4);
  CHECK(contours >= 8);
}

TEST_CASE("agmap bake: OBJ input to .gltf output, boundary sources and the medial axis") {
  const std::string dir = scratch_dir("bake_outputs_woody");
  const std::string out = dir + "/woody.gltf";
  const RunResult r = run_agmap({"bake", shared_data("meshes/woody.obj"), "-o", out,
                                 "--source-boundary", "--metric", "euclidean", "--medial-axis",
                                 "--offsets", "3", "--quiet", "--curves-json", dir + "/c.json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(dir + "/woody.bin"));
  CHECK(validate_gltf(out).errors == 0);
  const json curves = json::parse(read_text(dir + "/c.json"));
  int medial = 0, offsets = 0;
  for (const auto& c : curves["curves"]) {
    medial += c["kind"] == "medial_axis";
    offsets += c["kind"] == "offset";
  }
  CHECK(medial >= 1);
  CHECK(offsets >= 3);

  // The axis is the boundary's Hamilton-Jacobi skeleton. woody is flat (z = 0), so a point's
  // geodesic distance to the sources is its distance d to the boundary polygon, and a skeleton
  // point has its nearest boundary points in two places: those within d + tol of it spread over
  // at least d / 2 (a corner the 60-degree detector finds, at most 120 degrees, spreads them over
  // d or more). A spur standing on the boundary has one such place.
  const agmap::Surface s = read_obj_positions(shared_data("meshes/woody.obj"));
  std::map<std::pair<int, int>, int> edge_faces;
  for (int f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = s.F(f, k), b = s.F(f, (k + 1) % 3);
      ++edge_faces[{std::min(a, b), std::max(a, b)}];
    }
  double edge = 0;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> rim;
  for (const auto& [e, faces] : edge_faces) {
    edge += (s.V.row(e.first) - s.V.row(e.second)).norm() / edge_faces.size();
    if (faces == 1) rim.push_back({s.V.row(e.first), s.V.row(e.second)});
  }
  int points = 0, single = 0;
  double worst_error = 0, length = 0;
  for (const auto& c : curves["curves"]) {
    if (c["kind"] != "medial_axis") continue;
    for (size_t i = 0; i < c["points"].size(); ++i) {
      const Eigen::Vector3d p(c["points"][i][0].get<double>(), c["points"][i][1].get<double>(),
                              c["points"][i][2].get<double>());
      if (i > 0)
        length += (p - Eigen::Vector3d(c["points"][i - 1][0].get<double>(),
                                       c["points"][i - 1][1].get<double>(),
                                       c["points"][i - 1][2].get<double>()))
                      .norm();
      std::vector<std::pair<double, Eigen::Vector3d>> feet;
      double d = INFINITY;
      for (const auto& [a, b] : rim) {
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        const Eigen::Vector3d q = a + t * (b - a);
        feet.push_back({(p - q).norm(), q});
        d = std::min(d, (p - q).norm());
      }
      double spread = 0;
      for (const auto& f : feet)
        for (const auto& g : feet)
          if (f.first <= 1.05 * d + 0.25 * edge && g.first <= 1.05 * d + 0.25 * edge)
            spread = std::max(spread, (f.second - g.second).norm());
      const double u = c["values"][i].get<double>();
      ++points;
      worst_error = std::max(worst_error, std::abs(u - d) / std::max(d, edge));
      // Within one mean edge of the boundary (the tips) the rim's sampling decides.
      single += spread < 0.5 * d && u > edge;
    }
  }
  INFO(medial << " pieces, " << points << " points, length " << length << ", mean edge " << edge
              << ", worst |u - d| / d " << worst_error);
  // Measured (main before the shock vertices and junction contraction: 3 pieces, 803 long, no
  // single-place points): 3 pieces, 894 long, 2 points with one place, both within an edge of the
  // boundary; |u - d| at most 0.18 d.
  CHECK(medial <= 4);
  CHECK(single == 0);
  CHECK(worst_error < 0.3);
  CHECK(length > 850);
}

TEST_CASE("agmap bake: a multi-mesh asset with unreached meshes stays honest") {
  const std::string dir = scratch_dir("bake_outputs_truck");
  const std::string in = shared_data("gltf/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf");
  const std::string out = dir + "/truck.glb";
  const RunResult r = run_agmap({"bake", in, "-o", out, "--source-vertex", "0", "--metric",
                                 "euclidean", "--dump-values", dir + "/d.txt", "--quiet"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::vector<double> dump = read_dump(dir + "/d.txt");
  int unreached = 0;
  for (double v : dump) {
    REQUIRE((v == -1.0 || v >= 0));  // -1, the default stand-in, or a distance
    unreached += v == -1.0;
  }
  CHECK(unreached > 0);  // the wheels carry no source
  CHECK(unreached < static_cast<int>(dump.size()));
  // By default the file is validator-clean: -1 where unreached, _AG_REACHED 0 exactly there.
  const ValidatorReport v = validate_gltf(out);
  INFO(v.summary());
  CHECK(v.errors == 0);
  const tinygltf::Model m = load_glb(out);
  int marked = 0, minus_one = 0, attributes = 0;
  for (const auto& mesh : m.meshes)
    for (const auto& p : mesh.primitives) {
      if (!p.attributes.count("_AG_DISTANCE")) continue;
      ++attributes;
      REQUIRE(p.attributes.count("_AG_REACHED"));
      const std::vector<float> u = float_accessor(m, p.attributes.at("_AG_DISTANCE"));
      const tinygltf::Accessor& ra = m.accessors[p.attributes.at("_AG_REACHED")];
      REQUIRE(ra.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
      const tinygltf::BufferView& rv = m.bufferViews[ra.bufferView];
      const size_t stride = rv.byteStride ? rv.byteStride : 1;
      for (size_t i = 0; i < ra.count; ++i) {
        const unsigned char reached =
            m.buffers[rv.buffer].data[rv.byteOffset + ra.byteOffset + i * stride];
        REQUIRE((reached == 0) == (u[i] == -1.0f));
        marked += reached == 0;
        minus_one += u[i] == -1.0f;
      }
    }
  CHECK(attributes > 1);
  CHECK(marked > 0);
  CHECK(minus_one == marked);
  // --unreached-value nan: the only errors are exactly those NaNs, one per unreached vertex stored.
  const RunResult r2 = run_agmap({"bake", in, "-o", dir + "/truck_nan.glb", "--source-vertex", "0",
                                  "--metric", "euclidean", "--unreached-value", "nan", "--quiet"});
  INFO(r2.err);
  REQUIRE(r2.exit_code == 0);
  const ValidatorReport vn = validate_gltf(dir + "/truck_nan.glb");
  CHECK(vn.error_codes() ==
        std::vector<std::pair<std::string, int>>{{"ACCESSOR_INVALID_FLOAT", minus_one}});
}

TEST_CASE(
    "agmap bake: --no-front-chords solves with the paper's near front, and the report says so") {
  // spot against exact polyhedral geodesics (tools/bench/README.md): 0.56% with chords, 0.74%
  // without; here only that the flag reaches the solver and changes the map, not the accuracy.
  const std::string dir = scratch_dir("bake_outputs_chords");
  const std::string in = shared_data("meshes/spot/spot.obj");
  std::vector<double> maps[2];
  double chords[2] = {-1, -1};
  for (int k = 0; k < 2; ++k) {
    const std::string tag = k == 0 ? "on" : "off";
    std::vector<std::string> args = {"bake",
                                     in,
                                     "-o",
                                     dir + "/" + tag + ".glb",
                                     "--source-vertex",
                                     "0",
                                     "--dump-values",
                                     dir + "/" + tag + ".txt",
                                     "--report",
                                     dir + "/" + tag + ".json",
                                     "--quiet"};
    if (k == 1) args.push_back("--no-front-chords");
    const RunResult r = run_agmap(args);
    REQUIRE(r.exit_code == 0);
    maps[k] = read_dump(dir + "/" + tag + ".txt");
    chords[k] = json::parse(read_text(dir + "/" + tag + ".json"))["meshes"][0]["mean_front_chords"]
                    .get<double>();
  }
  CHECK(chords[0] > 0.1);
  CHECK(chords[1] == 0);
  REQUIRE(maps[0].size() == maps[1].size());
  int differ = 0;
  for (size_t v = 0; v < maps[0].size(); ++v) {
    REQUIRE(std::isfinite(maps[0][v]));
    REQUIRE(std::isfinite(maps[1][v]));
    differ += maps[0][v] != maps[1][v];
  }
  CHECK(differ > int(maps[0].size()) / 10);
}
