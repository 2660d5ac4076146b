// Fuzz target: the OBJ loader (agmap's strict first pass, then tinyobjloader).
#include "agmap/io/asset.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = agmap::fuzz::input_file(data, size, "input.obj");
  return agmap::fuzz::run([&] { agmap::load_asset(path); });
}
