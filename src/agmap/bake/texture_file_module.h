// The C interface between agmap_bake and the agmap_oiio module (texture_file_oiio.cpp), which
// alone links OpenImageIO. texture_file.cpp opens the module with dlopen the first time an image is
// written, so a bake without textures never maps libOpenImageIO and its ~250 libraries (what
// they cost every start-up: tools/bench/README.md, "Measurements behind code choices").
#pragma once
#include <cstddef>

extern "C" {

// Bumped whenever AgmapImage or the functions below change: a module of another version is
// refused with a clear error instead of being called with the wrong layout.
enum { AGMAP_OIIO_ABI_VERSION = 1 };

enum AgmapPixelType { AGMAP_PIXEL_UINT8 = 0, AGMAP_PIXEL_UINT16 = 1, AGMAP_PIXEL_FLOAT = 2 };

// One image to write: width x height pixels of `channels` interleaved values of `type`.
struct AgmapImage {
  int width;
  int height;
  int channels;
  int type;  // an AgmapPixelType
  const void* pixels;
  const char* const* channel_names;  // `channels` names, or null for OpenImageIO's defaults
  int alpha_channel;                 // -1: none
  int unassociated_alpha;            // 1: colour is not premultiplied by alpha
  const char* compression;           // the "compression" attribute, or null
  float value_min, value_max;        // written as "agmap:value_min" / "agmap:value_max"
};

// What failed, so that the caller can name it: the writer for the format of `format_path`
// could not be created, `temp_path` not opened, the pixels not written, or the file not closed.
enum AgmapWriteStatus {
  AGMAP_WRITE_OK = 0,
  AGMAP_WRITE_NO_WRITER = 1,
  AGMAP_WRITE_CANNOT_OPEN = 2,
  AGMAP_WRITE_CANNOT_WRITE = 3,
  AGMAP_WRITE_CANNOT_CLOSE = 4,
};

// int agmap_oiio_abi_version(void): AGMAP_OIIO_ABI_VERSION of the module.
typedef int (*AgmapOiioAbiVersion)(void);
// int agmap_oiio_write_image(format_path, temp_path, image, message, message_size): writes `image`
// to temp_path in the format that format_path's extension names. On failure returns the status and
// puts OpenImageIO's message (newlines replaced by spaces, possibly empty) into `message`.
typedef int (*AgmapOiioWriteImage)(const char* format_path, const char* temp_path,
                                   const AgmapImage* image, char* message,
                                   std::size_t message_size);
}
