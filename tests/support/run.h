// Runs a command line (the built agmap, node, blender) and captures its exit code and output.
#pragma once
#include <string>
#include <vector>

namespace agmap::test {

struct RunResult {
  int exit_code = -1;
  std::string out, err;
  std::vector<std::string> err_lines() const;  // stderr split into non-empty lines
};

// args are passed to the shell one by one, each single-quoted.
RunResult run(const std::vector<std::string>& args);
// agmap_binary() followed by args.
RunResult run_agmap(const std::vector<std::string>& args);

std::string read_text(const std::string& path);
void write_text(const std::string& path, const std::string& text);

}  // namespace agmap::test
