// The bake of one asset: load -> weld -> speed -> solve -> extract -> write, as `agmap bake` and
// each batch job run it.
#pragma once
#include <nlohmann/json.hpp>

#include "agmap/pipeline/settings.h"

namespace agmap {

struct BakeResult {
  nlohmann::json report;             // what --report writes: settings, measurements, timings
  std::vector<std::string> written;  // the files the bake wrote
};

// Throws agmap::Error on bad input or settings; then no output file of this bake is left behind
// and the input is untouched.
BakeResult bake(const BakeSettings& settings, const ProgressCallback& progress = {});

}  // namespace agmap
