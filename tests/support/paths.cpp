#include "support/paths.h"

#include <filesystem>
#include <stdexcept>

namespace agmap::test {

namespace fs = std::filesystem;

std::string shared_data(const std::string& relative) {
  fs::path p = fs::path(AGMAP_SHARED_DIR) / "data" / relative;
  if (!fs::exists(p)) throw std::runtime_error("test data missing: " + p.string());
  return p.string();
}

std::string source_dir(const std::string& relative) {
  return (fs::path(AGMAP_SOURCE_DIR) / relative).string();
}

std::string agmap_binary() { return AGMAP_BINARY; }

std::string scratch_dir(const std::string& name) {
  fs::path p = fs::path(AGMAP_TEST_OUTPUT_DIR) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

}  // namespace agmap::test
