// Fuzz target: the glTF / GLB loader (agmap's checks, tinygltf, the Draco decoder behind it).
#include "agmap/io/asset.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb =
      size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F';
  const std::string path = agmap::fuzz::input_file(data, size, glb ? "input.glb" : "input.gltf");
  return agmap::fuzz::run([&] { agmap::load_asset(path); });
}
