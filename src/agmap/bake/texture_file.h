// Writing baked textures and previews to image files with OpenImageIO, atomically.
#pragma once
#include <string>

#include "agmap/bake/colour_map.h"
#include "agmap/bake/texture.h"

namespace agmap {

// The range the distance was normalised over (the texture's value_min/value_max), for the
// report and the glTF extras. NaN, NaN when nothing was reached.
struct TextureRange {
  double min = 0;
  double max = 0;
};

// Writes `texture` to `path`, the format chosen by extension (case-insensitive):
//   .exr         1 channel "Y", 32-bit float, the raw map; `unreached` (default -1, finite so that
//                every reader accepts it; NaN for those who want it) where unreached or background.
//   .tif, .tiff  the same, 32-bit float TIFF.
//   .png         2 channels grey + alpha, 16-bit: grey = (value - min) / (max - min) over the
//                reached range (0 when the range is a single value, 0 where unreached); alpha
//                65535 on chart and gutter texels that carry a reached value, 0 elsewhere
//                (background and unreached), unassociated (grey is not premultiplied).
// Every file carries the attributes "agmap:value_min" and "agmap:value_max" (float).
// Atomic: written to a temporary file beside `path`, then renamed; on failure nothing is left.
// Throws agmap::Error naming the file on an unknown extension or any write failure.
TextureRange write_texture(const Texture& texture, const std::string& path,
                           float unreached = -1.0f);

// Writes preview_pixels(texture, options) as an 8-bit RGBA PNG (`path` must end in .png),
// atomically as above. Throws agmap::Error naming the file on failure.
void write_preview(const Texture& texture, const std::string& path,
                   const PreviewOptions& options = {});

}  // namespace agmap
