// OpenImageIO writers for the texture formats; everything goes through one atomic helper.
#include "agmap/bake/texture_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <system_error>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include "agmap/error.h"

namespace agmap {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// Opens an OIIO writer for `path`'s format on a temporary file beside it, lets `write` fill it,
// then renames the temporary into place. The temporary keeps the extension so any tool that
// sniffs names sees the right format; it is removed on every failure.
void write_atomically(const std::string& path, const OIIO::ImageSpec& spec, const void* pixels, OIIO::TypeDesc type) {
  const fs::path target(path);
  if (fs::is_directory(target)) throw Error(path + ": is a directory, not an image file");
  const fs::path temp = target.parent_path() /
                        ("." + target.stem().string() + ".agmap-tmp-" + std::to_string(::getpid()) +
                         target.extension().string());
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw Error(path + ": OpenImageIO has no writer for this file type (" + OIIO::geterror() + ")");
  auto fail = [&](const std::string& what) {
    std::error_code ec;
    fs::remove(temp, ec);
    std::string msg = out->geterror();
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw Error(path + ": " + what + (msg.empty() ? "" : " (" + msg + ")"));
  };
  if (!out->open(temp.string(), spec)) fail("cannot open for writing");
  if (!out->write_image(type, pixels)) {
    out->close();
    fail("cannot write pixels");
  }
  if (!out->close()) fail("cannot finish writing");
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw Error(path + ": cannot move the written image into place (" + ec.message() + ")");
  }
}

void add_range(OIIO::ImageSpec& spec, const Texture& texture) {
  spec.attribute("agmap:value_min", static_cast<float>(texture.value_min));
  spec.attribute("agmap:value_max", static_cast<float>(texture.value_max));
}

}  // namespace

TextureRange write_texture(const Texture& texture, const std::string& path) {
  const int W = texture.width, H = texture.height;
  if (W <= 0 || H <= 0 || texture.value.size() != static_cast<size_t>(W) * H ||
      texture.state.size() != texture.value.size())
    throw Error(path + ": texture to write is empty or its arrays do not match its size");
  const std::string ext = lower_extension(path);
  if (ext == ".exr" || ext == ".tif" || ext == ".tiff") {
    OIIO::ImageSpec spec(W, H, 1, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"Y"};
    spec.attribute("compression", "zip");
    add_range(spec, texture);
    write_atomically(path, spec, texture.value.data(), OIIO::TypeDesc::FLOAT);
  } else if (ext == ".png") {
    const double lo = texture.value_min, hi = texture.value_max;
    const double span = hi > lo ? hi - lo : 0.0;
    std::vector<std::uint16_t> pixels(2 * texture.value.size(), 0);
    for (size_t i = 0; i < texture.value.size(); ++i) {
      const float v = texture.value[i];
      if (texture.state[i] == Texel::background || !std::isfinite(v)) continue;
      const double t = span > 0 ? std::clamp((v - lo) / span, 0.0, 1.0) : 0.0;
      pixels[2 * i] = static_cast<std::uint16_t>(std::lround(65535.0 * t));
      pixels[2 * i + 1] = 65535;
    }
    OIIO::ImageSpec spec(W, H, 2, OIIO::TypeDesc::UINT16);
    spec.channelnames = {"Y", "A"};
    spec.alpha_channel = 1;
    spec.attribute("oiio:UnassociatedAlpha", 1);  // grey is the value, not value * alpha
    add_range(spec, texture);
    write_atomically(path, spec, pixels.data(), OIIO::TypeDesc::UINT16);
  } else {
    throw Error(path + ": unsupported texture extension '" + ext + "' (use .exr, .png, .tif or .tiff)");
  }
  return {texture.value_min, texture.value_max};
}

void write_preview(const Texture& texture, const std::string& path, const PreviewOptions& options) {
  if (lower_extension(path) != ".png") throw Error(path + ": the preview is a PNG; give a path ending in .png");
  if (texture.width <= 0 || texture.height <= 0) throw Error(path + ": texture to preview is empty");
  const std::vector<std::uint8_t> rgba = preview_pixels(texture, options);
  OIIO::ImageSpec spec(texture.width, texture.height, 4, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  spec.attribute("oiio:UnassociatedAlpha", 1);
  add_range(spec, texture);
  write_atomically(path, spec, rgba.data(), OIIO::TypeDesc::UINT8);
}

}  // namespace agmap
