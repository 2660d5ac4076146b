// The Khronos glTF-Validator as a real client of what agmap writes: tests/validator/validate.js run
// by /usr/bin/node (set-up: `npm ci --prefix tests/validator`).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace agmap::test {

struct ValidatorIssue {
  std::string code, message, pointer;
};

struct ValidatorReport {
  int errors = 0;
  int warnings = 0;
  int infos = 0;
  std::vector<ValidatorIssue>
      error_issues;  // all of them (validate.js asks for up to 100000 issues)
  std::vector<ValidatorIssue> warning_issues;
  nlohmann::json raw;  // what validate.js printed
  // Error codes with how often each occurs, e.g. {"ACCESSOR_INVALID_FLOAT": 3}.
  std::vector<std::pair<std::string, int>> error_codes() const;
  std::string summary() const;  // one line: counts and the first error codes
};

// Throws std::runtime_error when node or the validator cannot be run.
ValidatorReport validate_gltf(const std::string& path);

// Errors of `output` whose code does not occur in `input`, or occurs more often: what writing
// added.
std::vector<std::string> new_validator_errors(const ValidatorReport& input,
                                              const ValidatorReport& output);

}  // namespace agmap::test
