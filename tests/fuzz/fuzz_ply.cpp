// Fuzz target: the PLY point-cloud loader (agmap's header and layout checks, then CGAL's reader).
#include "agmap/io/point_cloud.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = agmap::fuzz::input_file(data, size, "input.ply");
  return agmap::fuzz::run([&] { agmap::load_ply(path); });
}
