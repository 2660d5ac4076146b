// Replays fuzz inputs without libFuzzer (the normal gcc builds, Release and ASan+UBSan): every
// file under the folders given, in name order. A crash or an exception other than agmap::Error
// ends the run with the file's name; a clean run prints how many inputs it replayed.
#include <algorithm>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    if (fs::is_regular_file(argv[i]))
      files.emplace_back(argv[i]);
    else if (fs::is_directory(argv[i]))
      for (const auto& e : fs::recursive_directory_iterator(argv[i]))
        if (e.is_regular_file() && e.path().filename().string()[0] != '.')
          files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::cerr << "replay: no input files under the folders given\n";
    return 1;
  }
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::cout << "replay: " << f.string() << std::endl;  // flushed: the last line names a crash
    try {
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::cerr << "replay: " << f.string() << ": uncaught " << e.what() << "\n";
      return 1;
    }
  }
  std::cout << "replay: " << files.size() << " inputs, none crashed\n";
  return 0;
}
