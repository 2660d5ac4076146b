// Texture and preview writers; everything goes through one atomic helper, and the pixels are
// written by OpenImageIO in the agmap_oiio module, loaded here on the first image (see
// texture_file_module.h for why).
#include "agmap/bake/texture_file.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <system_error>
#include <vector>

#include "agmap/bake/texture_file_module.h"
#include "agmap/error.h"

namespace agmap {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// The agmap_oiio module, loaded once per process. Where it is looked for, in order:
//   $AGMAP_OIIO_MODULE when set (then only there: for packagers and tests);
//   beside the binary (or shared object) that holds this code, and in ../lib/agmap/ from there:
//     the installed layout, <prefix>/bin/agmap and <prefix>/lib/agmap/libagmap_oiio.so;
//   the build tree's module (AGMAP_OIIO_MODULE_PATH, set by CMake).
// It is never unloaded: OpenImageIO keeps global state for the life of the process.
struct OiioModule {
  AgmapOiioWriteImage write = nullptr;
  std::string error;  // why it could not be loaded, one line
};

const char kModuleName[] = "libagmap_oiio.so";

OiioModule load_module() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("AGMAP_OIIO_MODULE"); env && *env) {
    candidates.push_back(env);
  } else {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&load_module), &info) && info.dli_fname && *info.dli_fname) {
      std::error_code ec;
      fs::path self = fs::canonical(info.dli_fname, ec);
      if (ec) self = info.dli_fname;
      candidates.push_back((self.parent_path() / kModuleName).string());
      candidates.push_back(
          (self.parent_path().parent_path() / "lib" / "agmap" / kModuleName).string());
    }
#ifdef AGMAP_OIIO_MODULE_PATH
    candidates.push_back(AGMAP_OIIO_MODULE_PATH);
#endif
  }
  OiioModule m;
  std::string tried;
  for (const std::string& path : candidates) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = ::dlerror();
      m.error = "cannot load the OpenImageIO module " + path + " (" +
                (why ? why : "unknown dlopen error") + ")";
      return m;
    }
    auto version = reinterpret_cast<AgmapOiioAbiVersion>(::dlsym(handle, "agmap_oiio_abi_version"));
    auto write = reinterpret_cast<AgmapOiioWriteImage>(::dlsym(handle, "agmap_oiio_write_image"));
    if (!version || !write || version() != AGMAP_OIIO_ABI_VERSION) {
      m.error =
          "the OpenImageIO module " + path + " is not one this agmap can use (another version?)";
      return m;
    }
    m.write = write;
    return m;
  }
  m.error = std::string("the OpenImageIO module ") + kModuleName + " was not found (looked in " +
            (tried.empty() ? std::string("no place") : tried) + ")";
  return m;
}

const OiioModule& oiio_module() {
  static const OiioModule module = load_module();  // thread-safe, once
  return module;
}

// Writes `image` to a temporary file beside `path` in `path`'s format, then renames the
// temporary into place. The temporary keeps the extension so any tool that sniffs names sees the
// right format; it is removed on every failure. Its name is the same on every run: a run killed
// while writing leaves it behind, and the rerun writes over it and renames it (a per-process name
// stayed as a stray file in the output folder, tests/tools/batch_interrupt.cpp).
void write_atomically(const std::string& path, AgmapImage image) {
  const fs::path target(path);
  if (fs::is_directory(target)) throw Error(path + ": is a directory, not an image file");
  const OiioModule& module = oiio_module();
  if (!module.write) throw Error(path + ": cannot write images: " + module.error);
  const fs::path temp = target.parent_path() /
                        ("." + target.stem().string() + ".agmap-tmp" + target.extension().string());
  char message[1024];
  const int status =
      module.write(path.c_str(), temp.string().c_str(), &image, message, sizeof message);
  if (status != AGMAP_WRITE_OK) {
    std::error_code ec;
    fs::remove(temp, ec);
    const std::string msg = message;
    if (status == AGMAP_WRITE_NO_WRITER)
      throw Error(path + ": OpenImageIO has no writer for this file type (" + msg + ")");
    const char* what = status == AGMAP_WRITE_CANNOT_OPEN    ? "cannot open for writing"
                       : status == AGMAP_WRITE_CANNOT_CLOSE ? "cannot finish writing"
                                                            : "cannot write pixels";
    throw Error(path + ": " + what + (msg.empty() ? "" : " (" + msg + ")"));
  }
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw Error(path + ": cannot move the written image into place (" + ec.message() + ")");
  }
}

AgmapImage image_of(const Texture& texture, int channels, int type, const void* pixels) {
  AgmapImage image{};
  image.width = texture.width;
  image.height = texture.height;
  image.channels = channels;
  image.type = type;
  image.pixels = pixels;
  image.alpha_channel = -1;
  image.value_min = static_cast<float>(texture.value_min);
  image.value_max = static_cast<float>(texture.value_max);
  return image;
}

}  // namespace

TextureRange write_texture(const Texture& texture, const std::string& path, float unreached) {
  const int W = texture.width, H = texture.height;
  if (W <= 0 || H <= 0 || texture.value.size() != static_cast<size_t>(W) * H ||
      texture.state.size() != texture.value.size())
    throw Error(path + ": texture to write is empty or its arrays do not match its size");
  const std::string ext = lower_extension(path);
  if (ext == ".exr" || ext == ".tif" || ext == ".tiff") {
    static const char* const names[] = {"Y"};
    std::vector<float> values(texture.value);
    for (float& v : values)
      if (!std::isfinite(v)) v = unreached;
    AgmapImage image = image_of(texture, 1, AGMAP_PIXEL_FLOAT, values.data());
    image.channel_names = names;
    image.compression = "zip";
    write_atomically(path, image);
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
    static const char* const names[] = {"Y", "A"};
    AgmapImage image = image_of(texture, 2, AGMAP_PIXEL_UINT16, pixels.data());
    image.channel_names = names;
    image.alpha_channel = 1;
    image.unassociated_alpha = 1;  // grey is the value, not value * alpha
    write_atomically(path, image);
  } else {
    throw Error(path + ": unsupported texture extension '" + ext +
                "' (use .exr, .png, .tif or .tiff)");
  }
  return {texture.value_min, texture.value_max};
}

void write_preview(const Texture& texture, const std::string& path, const PreviewOptions& options) {
  if (lower_extension(path) != ".png")
    throw Error(path + ": the preview is a PNG; give a path ending in .png");
  if (texture.width <= 0 || texture.height <= 0)
    throw Error(path + ": texture to preview is empty");
  const std::vector<std::uint8_t> rgba = preview_pixels(texture, options);
  AgmapImage image = image_of(texture, 4, AGMAP_PIXEL_UINT8, rgba.data());
  image.alpha_channel = 3;
  image.unassociated_alpha = 1;
  write_atomically(path, image);
}

}  // namespace agmap
