// End to end: `agmap bake --texture/--preview/--embed-texture` on an asset with UVs (Duck) and one
// without (Box, which gets an atlas), read back with OpenImageIO and the glTF-Validator.
#include <OpenImageIO/imageio.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "agmap/io/accessor.h"
#include "agmap/io/asset.h"
#include "agmap/io/document.h"
#include "agmap/io/uv.h"
#include "support/gltf_json.h"
#include "support/paths.h"
#include "support/run.h"
#include "support/validator.h"

using namespace agmap;
using namespace agmap::test;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// A copy of an agmap GLB output without asset.extras.agmap. The loader reads an agmap output as
// the asset was before agmap (it hides agmap's own UV atlas so that a re-bake replaces it, issue
// 15); without the marker it reads the atlas as the plain TEXCOORD set a viewer sees.
std::string without_agmap_marker(const std::string& glb, const std::string& copy) {
  nlohmann::ordered_json doc = read_gltf_json(glb);
  doc["asset"]["extras"].erase("agmap");
  return write_glb_with_json(glb, doc, copy);
}

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;  // as floats: 16-bit values come as [0, 1]
  float at(int x, int y, int c = 0) const {
    return pixels[(static_cast<size_t>(y) * width + x) * channels + c];
  }
};

Image read_image(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  REQUIRE(in);
  Image im;
  im.width = in->spec().width;
  im.height = in->spec().height;
  im.channels = in->spec().nchannels;
  im.pixels.resize(static_cast<size_t>(im.width) * im.height * im.channels);
  REQUIRE(in->read_image(0, 0, 0, im.channels, OIIO::TypeDesc::FLOAT, im.pixels.data()));
  return im;
}

std::vector<double> read_values(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> v;
  std::string line;
  while (std::getline(in, line)) v.push_back(line == "inf" ? INFINITY : std::stod(line));
  return v;
}

// Corners of triangles with a UV and a value each, in glTF UV convention.
struct Corners {
  Eigen::MatrixX2d uv;
  std::vector<double> value;
};

// The largest gradient (value per texel) of the linear interpolant over the triangles whose UV
// bounding box comes within one texel of p: how far a texel centre near p can differ from p's
// value.
double local_gradient(const Corners& c, const Eigen::Vector2d& p, int size) {
  double g = 0;
  for (Eigen::Index t = 0; t < c.uv.rows() / 3; ++t) {
    Eigen::Vector2d a = c.uv.row(3 * t) * size, b = c.uv.row(3 * t + 1) * size,
                    d = c.uv.row(3 * t + 2) * size;
    const Eigen::Vector2d lo = a.cwiseMin(b).cwiseMin(d), hi = a.cwiseMax(b).cwiseMax(d),
                          q = p * size;
    if (q.x() < lo.x() - 1 || q.x() > hi.x() + 1 || q.y() < lo.y() - 1 || q.y() > hi.y() + 1)
      continue;
    const Eigen::Vector2d e1 = b - a, e2 = d - a;
    const double det = e1.x() * e2.y() - e1.y() * e2.x();
    if (std::abs(det) < 1e-12) continue;
    const double f1 = c.value[3 * t + 1] - c.value[3 * t], f2 = c.value[3 * t + 2] - c.value[3 * t];
    const Eigen::Vector2d grad((f1 * e2.y() - f2 * e1.y()) / det,
                               (f2 * e1.x() - f1 * e2.x()) / det);
    g = std::max(g, grad.norm());
  }
  return g;
}

// Every corner's texel holds the corner's value within one texel's interpolation error (the
// texel centre is at most sqrt(2)/2 texels from the corner's UV). Returns the worst error ratio.
double check_texels_at_corners(const Image& exr, const Corners& c) {
  double worst = 0;
  int failed = 0;
  for (Eigen::Index k = 0; k < c.uv.rows(); ++k) {
    const Eigen::Vector2d p = c.uv.row(k);
    // The texel whose closed square holds the UV (on a texel border: the best of the 2 or 4 that
    // do).
    const double px = p.x() * exr.width, py = p.y() * exr.height;
    int x = std::min(exr.width - 1, static_cast<int>(std::floor(px)));
    int y = std::min(exr.height - 1, static_cast<int>(std::floor(py)));
    const double tol =
        local_gradient(c, p, exr.width) * std::sqrt(0.5) + 1e-5 * (1 + std::abs(c.value[k]));
    double err = INFINITY;
    const int x0 = x, y0 = y;
    for (int cx : {x0, px == std::floor(px) ? x0 - 1 : x0})
      for (int cy : {y0, py == std::floor(py) ? y0 - 1 : y0})
        if (cx >= 0 && cy >= 0 && std::abs(exr.at(cx, cy) - c.value[k]) < err)
          err = std::abs(exr.at(cx, cy) - c.value[k]), x = cx, y = cy;
    if (!(err <= tol) && failed++ == 0)
      WARN("corner " << k << " uv (" << p.x() << ", " << p.y() << ") texel (" << x << ", " << y
                     << ") holds " << exr.at(x, y) << ", the corner " << c.value[k]
                     << ", tolerance " << tol);
    worst = std::max(worst, err / tol);
  }
  CHECK(failed == 0);
  return worst;
}

// The texel under each triangle's UV centroid lies inside a chart: never background.
void check_chart_texels(const Image& exr, const Image& png, const Corners& c) {
  int background = 0;
  for (Eigen::Index t = 0; t < c.uv.rows() / 3; ++t) {
    const Eigen::Vector2d p = (c.uv.row(3 * t) + c.uv.row(3 * t + 1) + c.uv.row(3 * t + 2)) / 3;
    const int x = std::min(exr.width - 1, static_cast<int>(p.x() * exr.width));
    const int y = std::min(exr.height - 1, static_cast<int>(p.y() * exr.height));
    if (!(exr.at(x, y) >= 0) || png.at(x, y, 1) <= 0) ++background;  // -1: unreached or background
  }
  CHECK(background == 0);
}

// PNG grey * (max - min) + min is the EXR value within one 16-bit step; alpha 0 exactly where the
// EXR holds -1.
void check_png_matches_exr(const Image& png, const Image& exr, double lo, double hi) {
  REQUIRE(png.channels == 2);
  REQUIRE(png.width == exr.width);
  int mismatched = 0, alpha_mismatched = 0, filled = 0;
  for (int y = 0; y < exr.height; ++y)
    for (int x = 0; x < exr.width; ++x) {
      const bool finite = exr.at(x, y) >= 0;  // -1 (the default stand-in): unreached or background
      if (finite != (png.at(x, y, 1) > 0.5f)) ++alpha_mismatched;
      if (!finite) continue;
      ++filled;
      const double decoded = lo + png.at(x, y, 0) * (hi - lo);
      if (std::abs(decoded - exr.at(x, y)) > (hi - lo) / 65535.0 + 1e-5 * std::abs(hi))
        ++mismatched;
    }
  CHECK(filled > 0);
  CHECK(mismatched == 0);
  CHECK(alpha_mismatched == 0);
}

json read_json(const std::string& path) { return json::parse(read_text(path)); }

// Corners of the first mesh of an asset through set `uv_set`, with values per input vertex.
Corners corners_of(const Asset& asset, int uv_set,
                   const std::vector<double>& value_of_input_vertex) {
  const MeshUV muv = mesh_uv(asset, 0, uv_set);
  REQUIRE(muv.complete);
  Corners c;
  Eigen::Index rows = 0;
  for (const auto& p : muv.primitives) rows += p.corner_uv.rows();
  c.uv.resize(rows, 2);
  rows = 0;
  for (size_t p = 0; p < muv.primitives.size(); ++p) {
    const PrimitiveUV& pu = muv.primitives[p];
    c.uv.middleRows(rows, pu.corner_uv.rows()) = pu.corner_uv;
    rows += pu.corner_uv.rows();
    for (Eigen::Index k = 0; k < pu.corner_uv.rows(); ++k)
      c.value.push_back(value_of_input_vertex[asset.meshes[0].primitives[p].first_input_vertex +
                                              pu.triangles(k / 3, k % 3)]);
  }
  return c;
}

}  // namespace

// The bake's UVs read back from the output: the set the report names, values from _AG_DISTANCE.
Corners output_corners(const std::string& output, int uv_set) {
  const Asset out = load_asset(output);
  const auto& doc = *out.document;
  std::vector<double> d;
  for (const PrimitiveRange& pr : out.meshes[0].primitives) {
    const std::vector<double> v = read_accessor(
        doc, doc.model.meshes[0].primitives[pr.primitive].attributes.at("_AG_DISTANCE"));
    REQUIRE(static_cast<int>(v.size()) == pr.vertex_count);
    d.insert(d.end(), v.begin(), v.end());
  }
  return corners_of(out, uv_set, d);
}

TEST_CASE("bake --texture: Fox's own UVs, EXR and PNG agree, texels equal vertex values") {
  const std::string dir = scratch_dir("texture_fox");
  const std::string input = shared_data("gltf/Fox/glTF-Binary/Fox.glb");
  auto bake = [&](const std::string& texture, const std::string& tag) {
    const RunResult r =
        run_agmap({"bake", input, "-o", dir + "/fox_" + tag + ".glb", "--metric", "euclidean",
                   "--source-vertex", "0", "--texture", texture, "--texture-size", "512",
                   "--report", dir + "/report_" + tag + ".json", "--dump-values",
                   dir + "/values_" + tag + ".txt", "--quiet"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
  };
  bake(dir + "/fox.exr", "exr");
  bake(dir + "/fox.png", "png");
  const json report = read_json(dir + "/report_exr.json");
  REQUIRE(report["textures"].size() == 1);
  const json& t = report["textures"][0];
  CHECK(t["uv_source"] == "input");
  CHECK(t["uv_set"] == 0);
  CHECK(t["overlap"]["area"].get<double>() <= 1e-6);
  const double lo = t["range"][0].get<double>(), hi = t["range"][1].get<double>();
  CHECK(lo == Approx(0).margin(1e-9));
  CHECK(hi > 0);

  // Texels against --dump-values through the input's own TEXCOORD_0.
  const Asset asset = load_asset(input);
  const std::vector<double> values = read_values(dir + "/values_exr.txt");
  REQUIRE(static_cast<int>(values.size()) == asset.input_vertex_count);
  const Corners c = corners_of(asset, 0, values);
  const Image exr = read_image(dir + "/fox.exr"), png = read_image(dir + "/fox.png");
  CHECK(exr.width == 512);
  CHECK(exr.channels == 1);
  const double worst = check_texels_at_corners(exr, c);
  INFO("worst error / tolerance " << worst);
  check_chart_texels(exr, png, c);
  check_png_matches_exr(png, exr, lo, hi);
  // The output's own TEXCOORD_0 gives the same texels.
  check_texels_at_corners(exr, output_corners(dir + "/fox_exr.glb", 0));

  // The output's extras record the range and the UV set, without folders.
  const Asset out = load_asset(dir + "/fox_exr.glb");
  const auto& ex = out.document->json["asset"]["extras"]["agmap"]["textures"][0];
  CHECK(ex["uv_set"] == 0);
  CHECK(ex["uv_source"] == "input");
  CHECK(ex["file"] == "fox.exr");
  CHECK(ex["range"][1].get<double>() == Approx(hi));
}

TEST_CASE(
    "bake --texture: Duck's mirrored UVs overlap, so an atlas becomes TEXCOORD_1, embedded, "
    "validator-clean") {
  const std::string dir = scratch_dir("texture_duck");
  const std::string input = shared_data("gltf/Duck/glTF-Binary/Duck.glb");
  const std::string output = dir + "/duck.glb";
  const RunResult r =
      run_agmap({"bake", input, "-o", output, "--metric", "euclidean", "--source-vertex", "0",
                 "--texture", dir + "/duck.exr", "--texture-size", "512", "--embed-texture",
                 "--report", dir + "/report.json", "--quiet"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json t = read_json(dir + "/report.json")["textures"][0];
  CHECK(t["uv_source"] == "atlas");
  CHECK(t["uv_set"] == 1);
  CHECK(t["overlap"]["area"].get<double>() > 0.1);  // the two mirrored halves share the texture
  CHECK(t["atlas"]["stretch_l2"].get<double>() < 2.0);
  CHECK(t["atlas"]["square_use"].get<double>() > 0.2);
  // Read through a copy without agmap's marker: the loader hides agmap's own atlas otherwise.
  const std::string plain = without_agmap_marker(output, dir + "/duck_plain.glb");
  const Asset out = load_asset(plain);
  CHECK(out.meshes[0].uv_sets == std::vector<int>{0, 1});
  const Image exr = read_image(dir + "/duck.exr");
  const Corners c = output_corners(plain, 1);
  const double worst = check_texels_at_corners(exr, c);
  INFO("worst error / tolerance " << worst);
  const ValidatorReport v = validate_gltf(output);
  INFO(v.summary());
  CHECK(v.errors == 0);
  CHECK(read_gltf_json(output)["asset"]["extras"]["agmap"]["textures"][0]["uv_set"] == 1);
}

TEST_CASE(
    "bake --texture: Box without UVs gets an atlas as TEXCOORD_0, embedded and validator-clean") {
  const std::string dir = scratch_dir("texture_box");
  const std::string input = shared_data("gltf/Box/glTF-Binary/Box.glb");
  const std::string output = dir + "/box.glb";
  const RunResult r = run_agmap({"bake",
                                 input,
                                 "-o",
                                 output,
                                 "--metric",
                                 "euclidean",
                                 "--source-vertex",
                                 "0",
                                 "--texture",
                                 dir + "/box.exr",
                                 "--texture-size",
                                 "256",
                                 "--padding",
                                 "4",
                                 "--embed-texture",
                                 "--preview",
                                 dir + "/box_preview.png",
                                 "--isocontours",
                                 "4",
                                 "--report",
                                 dir + "/report.json",
                                 "--quiet"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json t = read_json(dir + "/report.json")["textures"][0];
  CHECK(t["uv_source"] == "atlas");
  CHECK(t["uv_set"] == 0);
  CHECK(t["atlas"]["charts"].get<int>() >= 1);
  CHECK(t["atlas"]["square_use"].get<double>() > 0.05);
  CHECK(t["atlas"]["square_use"].get<double>() <= 1.0);
  CHECK(t["atlas"]["stretch_l2"].get<double>() >= 1.0 - 1e-9);
  CHECK(t["atlas"]["stretch_l2"].get<double>() < 2.0);
  CHECK(t["atlas"]["flipped"] == 0);

  // The new set exists, and has exactly the vertex copies its corners need.
  const Asset in = load_asset(input),
              out = load_asset(without_agmap_marker(output, dir + "/box_plain.glb"));
  REQUIRE(out.meshes[0].uv_sets == std::vector<int>{0});
  const MeshUV before = mesh_uv(in, 0, -1), after = mesh_uv(out, 0, 0);
  REQUIRE(after.complete);
  const int v_in = in.meshes[0].primitives[0].vertex_count,
            v_out = out.meshes[0].primitives[0].vertex_count;
  const RowMatrixX3i& T0 = before.primitives[0].triangles;
  const RowMatrixX3i& T1 = after.primitives[0].triangles;
  REQUIRE(T0.rows() == T1.rows());
  std::set<std::tuple<int, double, double>> pairs;
  std::set<int> used;
  const Eigen::MatrixX2d& uv = after.primitives[0].corner_uv;
  for (Eigen::Index k = 0; k < 3 * T0.rows(); ++k) {
    const int a = T0(k / 3, k % 3), b = T1(k / 3, k % 3);
    if (b < v_in) CHECK(a == b);
    pairs.emplace(a, uv(k, 0), uv(k, 1));
    used.insert(a);
    CHECK((out.meshes[0].surface.V.row(out.meshes[0].welded_of_input[b]) -
           in.meshes[0].surface.V.row(in.meshes[0].welded_of_input[a]))
              .norm() < 1e-6);
  }
  CHECK(v_out == v_in + static_cast<int>(pairs.size() - used.size()));
  CHECK(t["atlas"]["vertex_copies"] == v_out - v_in);

  // Texels at each corner's new UV equal the output's _AG_DISTANCE there.
  const auto& doc = *out.document;
  const int acc = doc.model.meshes[0].primitives[0].attributes.at("_AG_DISTANCE");
  const std::vector<double> d = read_accessor(doc, acc);
  REQUIRE(static_cast<int>(d.size()) == v_out);
  const Image exr = read_image(dir + "/box.exr");
  const double worst = check_texels_at_corners(exr, corners_of(out, 0, d));
  INFO("worst error / tolerance " << worst);

  // Embedded image, texture and unlit preview material on a copy of the mesh.
  const auto& j = doc.json;
  REQUIRE(j.contains("images"));
  CHECK(j["images"].back()["mimeType"] == "image/png");
  CHECK(j["materials"].back()["extensions"].contains("KHR_materials_unlit"));
  CHECK(j["materials"].back()["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] == 0);
  bool preview_node = false;
  for (const auto& n : j["nodes"])
    preview_node = preview_node || n.value("name", std::string()) == "AG_distance_preview";
  CHECK(preview_node);
  const ValidatorReport v = validate_gltf(output);
  INFO(v.summary());
  CHECK(v.errors == 0);

  // The preview: 8-bit RGBA with the isolines drawn in black.
  const Image prev = read_image(dir + "/box_preview.png");
  CHECK(prev.channels == 4);
  int black = 0;
  for (int y = 0; y < prev.height; ++y)
    for (int x = 0; x < prev.width; ++x)
      black += prev.at(x, y, 3) > 0.5f && prev.at(x, y, 0) == 0 && prev.at(x, y, 1) == 0 &&
               prev.at(x, y, 2) == 0;
  CHECK(black > 0);
}

TEST_CASE("bake --texture: bad flags and failed bakes leave no file") {
  const std::string dir = scratch_dir("texture_errors");
  const std::string input = shared_data("gltf/Box/glTF-Binary/Box.glb");
  struct Case {
    std::string name;
    std::vector<std::string> args;
  };
  const std::vector<Case> cases = {
      {"size 0", {"--texture", dir + "/t.exr", "--texture-size", "0"}},
      {"unknown extension", {"--texture", dir + "/t.bmp"}},
      {"preview not PNG", {"--texture", dir + "/t.exr", "--preview", dir + "/p.jpg"}},
      {"negative padding", {"--texture", dir + "/t.exr", "--padding", "-1"}},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      std::vector<std::string> args = {
          "bake", input,    "-o", dir + "/out.glb", "--metric", "euclidean", "--source-vertex",
          "0",    "--quiet"};
      args.insert(args.end(), c.args.begin(), c.args.end());
      const RunResult r = run_agmap(args);
      CHECK(r.exit_code != 0);
      REQUIRE_FALSE(r.err_lines().empty());
      CHECK(r.err_lines()[0].find(r.exit_code == 2 ? "--" : "texture") != std::string::npos);
      CHECK(fs::is_empty(dir));
    }
  }
  SECTION("an atlas that cannot fit the texture says what gives it room") {
    // The CesiumMilkTruck's body needs an atlas of 219 charts; at 64 texels with the default
    // padding of 8 they do not fit.
    const RunResult r =
        run_agmap({"bake", shared_data("gltf/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf"), "-o",
                   dir + "/out.glb", "--metric", "euclidean", "--source-vertex", "0", "--texture",
                   dir + "/t.png", "--texture-size", "64", "--quiet"});
    CHECK(r.exit_code == 1);
    std::vector<std::string> errors;  // the unreached warning (one source, nine parts) aside
    for (const std::string& line : r.err_lines())
      if (line.find("agmap: warning: ") != 0) errors.push_back(line);
    REQUIRE(errors.size() == 1);
    CHECK_THAT(errors[0],
               Catch::StartsWith("agmap: " + shared_data("gltf/CesiumMilkTruck/glTF/")) &&
                   Catch::Contains("do not fit the square") &&
                   Catch::Contains("a larger texture size or a smaller padding makes room"));
    CHECK(fs::is_empty(dir));
  }
  SECTION("the glTF cannot be written after the texture was") {
    // A missing folder is made (issue 15), so the output's folder is one that cannot be: a file.
    write_text(dir + "/blocker", "");
    const RunResult r = run_agmap({"bake", input, "-o", dir + "/blocker/out.glb", "--metric",
                                   "euclidean", "--source-vertex", "0", "--texture", dir + "/t.exr",
                                   "--texture-size", "64", "--preview", dir + "/p.png", "--quiet"});
    CHECK(r.exit_code == 1);
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) ==
          1);  // the blocker alone
  }
}
