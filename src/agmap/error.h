// The one error type every stage throws on bad input. what() is a complete one-line message that
// names the file (when there is one) and the problem; the CLI prints it and exits with code 1.
#pragma once
#include <stdexcept>
#include <string>

namespace agmap {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace agmap
