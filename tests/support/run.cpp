#include "support/run.h"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <stdexcept>

#include "support/paths.h"

namespace agmap::test {

namespace fs = std::filesystem;

std::vector<std::string> RunResult::err_lines() const {
  std::vector<std::string> lines;
  std::stringstream ss(err);
  std::string line;
  while (std::getline(ss, line))
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

static std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

RunResult run(const std::vector<std::string>& args) {
  static std::mt19937_64 rng(std::random_device{}());
  const fs::path dir = fs::temp_directory_path();
  const std::string tag = std::to_string(rng());
  const std::string out_path = (dir / ("agmap-run-" + tag + ".out")).string();
  const std::string err_path = (dir / ("agmap-run-" + tag + ".err")).string();
  std::string cmd;
  for (const auto& a : args) cmd += quote(a) + " ";
  cmd += "</dev/null >" + quote(out_path) + " 2>" + quote(err_path);
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out_path);
  r.err = read_text(err_path);
  fs::remove(out_path);
  fs::remove(err_path);
  return r;
}

RunResult run_agmap(const std::vector<std::string>& args) {
  std::vector<std::string> full{agmap_binary()};
  full.insert(full.end(), args.begin(), args.end());
  return run(full);
}

}  // namespace agmap::test
