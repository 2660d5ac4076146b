// The agmap_oiio module: the only code that links OpenImageIO. CMake builds it as a shared module
// (not into agmap_bake); texture_file.cpp loads it on the first image written.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "agmap/bake/texture_file_module.h"

namespace {

void put_message(std::string msg, char* out, std::size_t size) {
  if (size == 0) return;
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  while (!msg.empty() && msg.back() == ' ') msg.pop_back();
  const std::size_t n = std::min(msg.size(), size - 1);
  std::memcpy(out, msg.data(), n);
  out[n] = '\0';
}

OIIO::TypeDesc pixel_type(int type) {
  switch (type) {
    case AGMAP_PIXEL_UINT8:
      return OIIO::TypeDesc::UINT8;
    case AGMAP_PIXEL_UINT16:
      return OIIO::TypeDesc::UINT16;
    default:
      return OIIO::TypeDesc::FLOAT;
  }
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int agmap_oiio_abi_version(void) {
  return AGMAP_OIIO_ABI_VERSION;
}

extern "C" __attribute__((visibility("default"))) int agmap_oiio_write_image(
    const char* format_path, const char* temp_path, const AgmapImage* image, char* message,
    std::size_t message_size) {
  put_message("", message, message_size);
  try {
    const OIIO::TypeDesc type = pixel_type(image->type);
    OIIO::ImageSpec spec(image->width, image->height, image->channels, type);
    if (image->channel_names) {
      spec.channelnames.clear();
      for (int c = 0; c < image->channels; ++c)
        spec.channelnames.emplace_back(image->channel_names[c]);
    }
    if (image->alpha_channel >= 0) spec.alpha_channel = image->alpha_channel;
    // The attributes in the order the writer always set them, so that files stay byte for byte.
    if (image->compression) spec.attribute("compression", image->compression);
    if (image->unassociated_alpha) spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("agmap:value_min", image->value_min);
    spec.attribute("agmap:value_max", image->value_max);
    auto out = OIIO::ImageOutput::create(format_path);
    if (!out) {
      put_message(OIIO::geterror(), message, message_size);
      return AGMAP_WRITE_NO_WRITER;
    }
    // OpenEXR and TIFF files otherwise record the time of writing (capDate, DateTime), so that two
    // bakes of the same job differed (tests/tools/batch_interrupt.cpp); a map has no capture date.
    if (std::string(out->format_name()) != "png") spec.attribute("DateTime", "1970:01:01 00:00:00");
    if (!out->open(temp_path, spec)) {
      put_message(out->geterror(), message, message_size);
      return AGMAP_WRITE_CANNOT_OPEN;
    }
    if (!out->write_image(type, image->pixels)) {
      out->close();
      put_message(out->geterror(), message, message_size);
      return AGMAP_WRITE_CANNOT_WRITE;
    }
    if (!out->close()) {
      put_message(out->geterror(), message, message_size);
      return AGMAP_WRITE_CANNOT_CLOSE;
    }
    return AGMAP_WRITE_OK;
  } catch (const std::exception& e) {  // no exception crosses the C interface
    put_message(e.what(), message, message_size);
    return AGMAP_WRITE_CANNOT_WRITE;
  }
}
