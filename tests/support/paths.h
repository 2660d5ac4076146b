// Where tests find the shared data, the built binaries and a scratch folder for their outputs.
#pragma once
#include <string>

namespace agmap::test {

std::string shared_data(
    const std::string& relative);                     // ../shared/data/<relative>, checked to exist
std::string source_dir(const std::string& relative);  // the repository: samples/, tests/, ...
std::string agmap_binary();
// A fresh empty folder under build/test-output/<name>, removed and re-made on each call.
std::string scratch_dir(const std::string& name);

}  // namespace agmap::test
