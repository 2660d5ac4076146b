// Progress of a bake on stdout: a redrawn bar on a terminal, plain lines ("agmap: [ 42%] solve")
// when stdout is a file or a pipe (the Blender addon parses those), nothing when quiet. Errors go
// to stderr alone, as one line.
#pragma once
#include <chrono>
#include <ostream>
#include <string>

#include "agmap/pipeline/settings.h"

namespace agmap {

class ProgressPrinter {
 public:
  ProgressPrinter(std::ostream& out, bool terminal, bool quiet);
  ProgressCallback callback();
  void finish();  // ends the bar's line on a terminal

 private:
  void update(const std::string& stage, double fraction);
  std::ostream& out_;
  bool terminal_, quiet_;
  std::string last_stage_;
  int last_percent_ = -1;
  bool drew_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace agmap
