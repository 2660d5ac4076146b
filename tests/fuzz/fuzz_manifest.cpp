// Fuzz target: the batch manifest reader (JSON, then every field through the option table).
#include "agmap/pipeline/batch.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = agmap::fuzz::input_file(data, size, "jobs.json");
  return agmap::fuzz::run([&] { agmap::read_manifest(path); });
}
