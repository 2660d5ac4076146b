// Progress of a bake on stdout: a redrawn bar on a terminal, plain lines ("agmap: [ 42%] solve")
// when stdout is a file or a pipe (the Blender addon parses those), nothing when quiet. Errors go
// to stderr alone, as one line.
#pragma once
#include <chrono>
#include <functional>
#include <ostream>
#include <string>

#include "agmap/pipeline/settings.h"

namespace agmap {

// The solver's accepted fraction (SolverOptions::progress) as bake progress: the fraction
// from + (to - from) * accepted, and the stage "solve: 40% accepted, ~12 s left", whose text
// changes every 10% (so plain output gets about ten lines per solve, and a bar redraws each 1%).
std::function<void(double)> solve_progress(const ProgressCallback& progress, double from,
                                           double to);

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
