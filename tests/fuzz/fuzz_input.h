// Shared by the fuzz targets: the loaders take paths, so each input is written to a file in a
// folder of this process's own, and every exception other than agmap::Error is a finding (it
// would reach the CLI as "internal error": std::bad_alloc, nlohmann's type errors, ...).
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "agmap/error.h"

namespace agmap::fuzz {

// <TMPDIR>/agmap-fuzz-<pid>/<name> holding the bytes.
inline std::string input_file(const uint8_t* data, size_t size, const std::string& name) {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                              ("agmap-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs one load; agmap::Error (a clean refusal) is the expected way to fail.
template <class Load>
int run(Load&& load) {
  try {
    load();
  } catch (const agmap::Error&) {
  }
  return 0;
}

}  // namespace agmap::fuzz
