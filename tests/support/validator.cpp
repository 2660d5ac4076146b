#include "support/validator.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace agmap::test {

namespace fs = std::filesystem;

namespace {

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::vector<ValidatorIssue> issues(const nlohmann::json& a) {
  std::vector<ValidatorIssue> out;
  if (a.is_array())
    for (const auto& m : a)
      out.push_back({m.value("code", ""), m.value("message", ""), m.value("pointer", "")});
  return out;
}

}  // namespace

std::vector<std::pair<std::string, int>> ValidatorReport::error_codes() const {
  std::map<std::string, int> n;
  for (const auto& e : error_issues) ++n[e.code];
  return {n.begin(), n.end()};
}

std::string ValidatorReport::summary() const {
  std::string s = std::to_string(errors) + " errors, " + std::to_string(warnings) + " warnings";
  int shown = 0;
  for (const auto& e : error_issues) {
    if (shown++ == 5) break;
    s += "; " + e.code + " at " + e.pointer + ": " + e.message;
  }
  return s;
}

ValidatorReport validate_gltf(const std::string& path) {
  const fs::path script = fs::path(AGMAP_SOURCE_DIR) / "tests" / "validator" / "validate.js";
  const fs::path module =
      fs::path(AGMAP_SOURCE_DIR) / "tests" / "validator" / "node_modules" / "gltf-validator";
  if (!fs::exists("/usr/bin/node"))
    throw std::runtime_error("validate_gltf: /usr/bin/node is not installed");
  if (!fs::exists(module))
    throw std::runtime_error(
        "validate_gltf: gltf-validator is not installed; run: npm ci --prefix " +
        (fs::path(AGMAP_SOURCE_DIR) / "tests" / "validator").string());
  const std::string cmd = "/usr/bin/node " + quote(script.string()) + " " + quote(path) + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw std::runtime_error("validate_gltf: cannot run node");
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe);
  if (status != 0 || out.empty())
    throw std::runtime_error("validate_gltf: " + path + ": validator exit status " +
                             std::to_string(WEXITSTATUS(status)) + ": " + out);
  ValidatorReport r;
  try {
    r.raw = nlohmann::json::parse(out);
  } catch (const std::exception& e) {
    throw std::runtime_error("validate_gltf: " + path + ": unreadable validator output: " + out);
  }
  r.errors = r.raw.value("numErrors", -1);
  r.warnings = r.raw.value("numWarnings", -1);
  r.infos = r.raw.value("numInfos", -1);
  r.error_issues = issues(r.raw["errors"]);
  r.warning_issues = issues(r.raw["warnings"]);
  return r;
}

std::vector<std::string> new_validator_errors(const ValidatorReport& input,
                                              const ValidatorReport& output) {
  std::map<std::string, int> before;
  for (const auto& [code, count] : input.error_codes()) before[code] = count;
  std::vector<std::string> added;
  for (const auto& e : output.error_issues) {
    if (before[e.code] > 0) {
      --before[e.code];
      continue;
    }
    added.push_back(e.code + " at " + e.pointer + ": " + e.message);
  }
  return added;
}

}  // namespace agmap::test
