// The pieces of a bake's --report that meshes and point clouds share, so both say the same
// things under the same names.
#pragma once
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>

#include "agmap/io/asset.h"
#include "agmap/pipeline/outputs.h"
#include "agmap/pipeline/settings.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/curvature_speed.h"

namespace agmap {

// The stage clock of the report's "seconds".
using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Seconds per stage of one bake, summed over its meshes and clouds, for the report's "seconds".
// neighbourhoods and normals are cloud stages, written only when `clouds` is set (a bake that
// solved clouds), so a mesh-only report has the keys it always had.
struct StageSeconds {
  double neighbourhoods = 0, normals = 0, speed = 0, preprocess = 0, solve = 0, extract = 0;
  bool clouds = false;
  void add_solve(const SolveStats& stats) {
    preprocess += stats.preprocess_seconds;
    solve += stats.solve_seconds;
  }
  StageSeconds& operator+=(const StageSeconds& other);
  void write(nlohmann::json& seconds) const;  // into report["seconds"]; other keys are kept
};

// agmap_version and settings: how every report starts.
void start_report(nlohmann::json& report, const BakeSettings& settings);

// How every bake ends: seconds.write and seconds.total, then --report (last, so that it holds the
// whole report), then the commit of every output file; returns the files written.
std::vector<std::string> finish_report(nlohmann::json& report, const BakeSettings& settings,
                                       double write_seconds, double total_seconds,
                                       OutputFiles& files);

// What every glTF a bake writes records: the unreached stand-in, and under extras the version, the
// fingerprint (input files + settings) that batch runs compare, and the portable settings.
void set_provenance(WriteOptions& options, const BakeSettings& settings);

// B_mode, B, B_absolute, length_scale, gamma, the clamp and the |k_min|, |k_max|, |C| percentiles.
void report_curvature_speed(nlohmann::json& report, const CurvatureSpeedStats& stats);

// gamma, h, h_min, neighbour and near-front sizes, updates, reached_vertices, max_distance.
void report_solve(nlohmann::json& report, const AGMap& map);

// The two-sheet warning (geometry/sheets.h), one line on stderr whatever --quiet says (it is about
// correctness): `count` of `points` points of `file`, h the largest neighbourhood radius. Nothing
// when count is 0.
void warn_two_sheets(const std::string& file, int count, int points, double h);

}  // namespace agmap
