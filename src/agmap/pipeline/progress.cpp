#include "agmap/pipeline/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace agmap {

std::function<void(double)> solve_progress(const ProgressCallback& progress, double from,
                                           double to) {
  if (!progress) return {};
  const auto start = std::chrono::steady_clock::now();
  return [progress, from, to, start, percent = -1, decile = -1,
          stage = std::string()](double accepted) mutable {
    const double a = std::clamp(accepted, 0.0, 1.0);
    const int p = static_cast<int>(100 * a);
    if (p == percent) return;
    percent = p;
    if (p / 10 != decile) {  // the text (and its estimate) changes once per 10%
      decile = p / 10;
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      char text[96];
      if (decile > 0 && p < 100)
        std::snprintf(text, sizeof text, "solve: %d%% accepted, ~%.0f s left", 10 * decile,
                      elapsed * (1 - a) / a);
      else
        std::snprintf(text, sizeof text, "solve: %d%% accepted", 10 * decile);
      stage = text;
    }
    progress(stage, from + (to - from) * a);
  };
}

ProgressPrinter::ProgressPrinter(std::ostream& out, bool terminal, bool quiet)
    : out_(out), terminal_(terminal), quiet_(quiet), start_(std::chrono::steady_clock::now()) {}

ProgressCallback ProgressPrinter::callback() {
  return [this](const std::string& stage, double fraction) { update(stage, fraction); };
}

void ProgressPrinter::update(const std::string& stage, double fraction) {
  if (quiet_) return;
  const int percent = static_cast<int>(std::lround(100 * std::clamp(fraction, 0.0, 1.0)));
  if (stage == last_stage_ && percent == last_percent_) return;
  if (terminal_) {
    const int width = 30, filled = percent * width / 100;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    char eta[32] = "";
    if (percent > 5 && percent < 100 && stage.find(" left") == std::string::npos)
      std::snprintf(eta, sizeof eta, " ~%.0fs left", elapsed * (100 - percent) / percent);
    out_ << "\r[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] " << percent
         << "% " << stage << eta << "\033[K" << std::flush;
    drew_ = true;
  } else if (stage != last_stage_) {
    char line[64];
    std::snprintf(line, sizeof line, "agmap: [%3d%%] ", percent);
    out_ << line << stage << "\n" << std::flush;
  }
  last_stage_ = stage;
  last_percent_ = percent;
}

void ProgressPrinter::finish() {
  if (terminal_ && drew_) out_ << "\n" << std::flush;
}

}  // namespace agmap
