// Inside io/ only: KHR_draco_mesh_compression, decoded with libdraco into the placeholder
// accessors the primitive names (AssetDocument::decoded_accessors).
#pragma once
#include "agmap/io/document.h"

namespace agmap {

// Decodes every primitive that carries the extension; throws Error naming the file on a broken
// stream or when the decoded counts differ from the accessors'.
void decode_draco_primitives(AssetDocument& doc);

}  // namespace agmap
