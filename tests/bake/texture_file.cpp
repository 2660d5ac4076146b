#include "agmap/bake/texture_file.h"

#include <OpenImageIO/imageio.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "agmap/bake/gutter.h"
#include "agmap/bake/rasterise.h"
#include "agmap/error.h"
#include "agmap/mesh/shapes.h"
#include "support/paths.h"

using namespace agmap;
namespace fs = std::filesystem;

namespace {

struct ReadImage {
  OIIO::ImageSpec spec;
  std::vector<float> f;            // for float files
  std::vector<std::uint16_t> u16;  // for 16-bit files
  std::vector<std::uint8_t> u8;    // for 8-bit files
};

ReadImage read_back(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // as stored: no premultiplication on read
  auto in = OIIO::ImageInput::open(path, &config);
  REQUIRE(in);
  ReadImage r;
  r.spec = in->spec();
  const size_t n = static_cast<size_t>(r.spec.width) * r.spec.height * r.spec.nchannels;
  bool ok = false;
  if (r.spec.format == OIIO::TypeDesc::FLOAT) {
    r.f.resize(n);
    ok = in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::FLOAT, r.f.data());
  } else if (r.spec.format == OIIO::TypeDesc::UINT16) {
    r.u16.resize(n);
    ok = in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::UINT16, r.u16.data());
  } else {
    r.u8.resize(n);
    ok = in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::UINT8, r.u8.data());
  }
  REQUIRE(ok);
  return r;
}

// A disc-like chart (the grid plane squeezed into a circle) with distance from a corner and an
// unreached patch, so the files carry chart, gutter, NaN and background texels.
Texture sample_texture() {
  const Surface s = grid_plane(10, 10);
  UVTriangles t;
  t.uv.resize(3 * s.F.rows(), 2);
  for (int f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = s.V.row(s.F(f, k));
      t.uv.row(3 * f + k) << 0.1 + 0.6 * p.x(), 0.2 + 0.5 * p.y();
      t.value.push_back(p.x() > 0.75 && p.y() > 0.75 ? std::numeric_limits<double>::quiet_NaN()
                                                     : 2.0 + p.norm());
    }
  Texture tex = rasterise(t, {128, 96});
  add_gutters(tex, 4);
  return tex;
}

bool no_temporaries(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find("agmap-tmp") != std::string::npos) return false;
  return true;
}

}  // namespace

TEST_CASE("write_texture: EXR and TIFF hold the raw values, PNG the normalised range") {
  const std::string dir = test::scratch_dir("bake_texture_file");
  const Texture tex = sample_texture();
  const TextureRange range = write_texture(tex, dir + "/map.exr");
  REQUIRE(range.min == Approx(2.0));
  REQUIRE(range.max ==
          Approx(2.0 + std::sqrt(1.0 + 0.7 * 0.7)));  // (1, 0.7): the farthest reached vertex
  REQUIRE(write_texture(tex, dir + "/map.TIF").max == range.max);
  REQUIRE(write_texture(tex, dir + "/map.png").min == range.min);
  REQUIRE(no_temporaries(dir));

  const ReadImage exr = read_back(dir + "/map.exr");
  const ReadImage tif = read_back(dir + "/map.TIF");
  const ReadImage png = read_back(dir + "/map.png");
  REQUIRE(exr.spec.width == 128);
  REQUIRE(exr.spec.height == 96);
  REQUIRE(exr.spec.nchannels == 1);
  REQUIRE(png.spec.nchannels == 2);
  REQUIRE(png.spec.format == OIIO::TypeDesc::UINT16);
  REQUIRE(exr.spec.get_float_attribute("agmap:value_max") == Approx(range.max));
  int nan = 0, finite = 0;
  for (size_t i = 0; i < tex.value.size(); ++i) {
    const float v = exr.f[i];
    if (std::isnan(tex.value[i])) {
      REQUIRE(v == -1.0f);  // the default stand-in, finite for every reader
      REQUIRE(tif.f[i] == -1.0f);
      REQUIRE(png.u16[2 * i + 1] == 0);  // alpha 0: background or unreached
      ++nan;
      continue;
    }
    ++finite;
    REQUIRE(v == tex.value[i]);
    REQUIRE(tif.f[i] == tex.value[i]);
    REQUIRE(png.u16[2 * i + 1] == 65535);
    // PNG grey back to distance agrees with the EXR within one 16-bit step.
    const double from_png = range.min + png.u16[2 * i] / 65535.0 * (range.max - range.min);
    REQUIRE(from_png == Approx(v).margin((range.max - range.min) / 65535.0));
  }
  REQUIRE(nan > 1000);
  REQUIRE(finite > 1000);
  // Reached minimum maps to 0 and (near) maximum to 65535 somewhere in the PNG.
  std::uint16_t lo = 65535, hi = 0;
  for (size_t i = 0; i < tex.value.size(); ++i)
    if (png.u16[2 * i + 1]) lo = std::min(lo, png.u16[2 * i]), hi = std::max(hi, png.u16[2 * i]);
  REQUIRE(lo < 700);
  REQUIRE(hi > 50000);
}

TEST_CASE("write_texture: bad paths throw, name the file and leave nothing behind") {
  const std::string dir = test::scratch_dir("bake_texture_file_bad");
  const Texture tex = sample_texture();
  try {
    write_texture(tex, dir + "/map.bmpx");
    FAIL("no throw");
  } catch (const Error& e) {
    REQUIRE(std::string(e.what()).find("map.bmpx") != std::string::npos);
  }
  REQUIRE_THROWS_AS(write_texture(tex, dir + "/missing/map.exr"), Error);
  REQUIRE_THROWS_AS(write_texture(tex, dir + "/missing/map.png"), Error);
  REQUIRE_THROWS_AS(write_preview(tex, dir + "/preview.exr"), Error);
  REQUIRE(fs::is_empty(dir));
}

TEST_CASE("write_preview: an 8-bit RGBA PNG equal to preview_pixels") {
  const std::string dir = test::scratch_dir("bake_preview");
  const Texture tex = sample_texture();
  PreviewOptions opt;
  opt.map = ColourMap::turbo;
  opt.isolines = {2.5, 2.9};
  write_preview(tex, dir + "/preview.png", opt);
  REQUIRE(no_temporaries(dir));
  const ReadImage png = read_back(dir + "/preview.png");
  REQUIRE(png.spec.nchannels == 4);
  REQUIRE(png.spec.format == OIIO::TypeDesc::UINT8);
  REQUIRE(png.u8 == preview_pixels(tex, opt));
}
