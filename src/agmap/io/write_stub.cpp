#include "agmap/error.h"
#include "agmap/io/document.h"

namespace agmap {
void write_asset(const Asset& asset, const std::vector<MeshOutputs>&, const std::string& path, const WriteOptions&) {
  throw Error(path + ": writing is not implemented yet (input " + asset.path + ")");
}
}  // namespace agmap
