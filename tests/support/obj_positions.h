// A minimal reader of an OBJ's `v` and `f` lines for tests of stages that cannot use io/ (and of
// the public API): f as v, v/vt or v/vt/vn, polygons as fans, numbered as the CLI numbers them.
#pragma once
#include <string>

#include "agmap/mesh/surface.h"

namespace agmap::test {

Surface read_obj_positions(const std::string& path);  // not welded; REQUIREs that the file opens

}  // namespace agmap::test
