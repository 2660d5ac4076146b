#include "agmap/pipeline/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "agmap/pipeline/fingerprint.h"
#include "agmap/pipeline/options.h"
#include "agmap/version.h"

namespace agmap {
namespace {

nlohmann::json percentiles_json(const Percentiles& p) {
  return {{"p50", p.p50}, {"p90", p.p90}, {"p95", p.p95}, {"p99", p.p99}, {"max", p.max}};
}

}  // namespace

void start_report(nlohmann::json& report, const BakeSettings& settings) {
  report["agmap_version"] = AGMAP_VERSION;
  report["agmap_build"] = build_id();
  report["settings"] = settings_to_json(settings);
}

StageSeconds& StageSeconds::operator+=(const StageSeconds& o) {
  neighbourhoods += o.neighbourhoods;
  normals += o.normals;
  speed += o.speed;
  preprocess += o.preprocess;
  solve += o.solve;
  extract += o.extract;
  clouds = clouds || o.clouds;
  return *this;
}

void StageSeconds::write(nlohmann::json& seconds) const {
  if (clouds) {
    seconds["neighbourhoods"] = neighbourhoods;
    seconds["normals"] = normals;
  }
  seconds["speed"] = speed;
  seconds["preprocess"] = preprocess;
  seconds["solve"] = solve;
  seconds["extract"] = extract;
}

std::vector<std::string> finish_report(nlohmann::json& report, const BakeSettings& settings,
                                       double write_seconds, double total_seconds,
                                       OutputFiles& files) {
  report["seconds"]["write"] = write_seconds;
  report["seconds"]["total"] = total_seconds;
  if (!settings.report.empty()) files.write_text(settings.report, report.dump(2) + "\n");
  return files.commit();
}

void set_provenance(WriteOptions& options, const BakeSettings& settings) {
  options.non_finite_value = settings.unreached_value;
  options.extras["version"] = AGMAP_VERSION;
  options.extras["build"] = build_id();
  options.map_texcoord = settings.map_texcoord;
  options.generator = version_line();
  options.extras["fingerprint"] = bake_fingerprint(settings);
  options.extras["settings"] = portable_settings(settings);
}

void report_curvature_speed(nlohmann::json& report, const CurvatureSpeedStats& stats) {
  report["B_mode"] = stats.mode;
  report["B"] = stats.B;
  report["B_absolute"] = stats.B_absolute;
  report["length_scale"] = stats.length_scale;
  report["gamma"] = stats.gamma;
  if (stats.requested_gamma > 0) report["requested_gamma"] = stats.requested_gamma;
  report["curvature_bound"] = stats.bound;
  report["bound_percentile"] = stats.percentile;
  report["clamped_vertices"] = stats.clamped_vertices;
  report["abs_k_min"] = percentiles_json(stats.k_min);
  report["abs_k_max"] = percentiles_json(stats.k_max);
  report["abs_C"] = percentiles_json(stats.C);
}

void report_solve(nlohmann::json& report, const AGMap& map) {
  const SolveStats& st = map.stats;
  report["gamma"] = st.gamma;
  report["h"] = st.h_max;
  report["h_min"] = st.h_min;
  report["mean_neighbours"] = st.mean_neighbours;
  report["max_neighbours"] = st.max_neighbours;
  report["mean_near_front"] = st.mean_near_front;
  report["max_near_front"] = st.max_near_front;
  report["mean_near_front_gamma"] =
      st.mean_near_front_gamma;  // ti: gamma unless --near-front local
  report["updates"] = st.updates;
  report["mean_front_chords"] =
      st.mean_chords;  // ti: chords applied per acceptance (front_chords.h)
  int reached = 0;
  double umax = 0;
  for (double u : map.distance)
    if (std::isfinite(u)) {
      ++reached;
      umax = std::max(umax, u);
    }
  report["reached_vertices"] = reached;
  report["max_distance"] = umax;
}

void warn_two_sheets(const std::string& file, int count, int points, double h) {
  if (count <= 0) return;
  std::fprintf(stderr,
               "agmap: warning: %s: %d of %d points have neighbourhoods spanning two sheets "
               "(surfaces closer than "
               "the neighbourhood radius h = %.4g): distances there may shortcut between sheets\n",
               file.c_str(), count, points, h);
}

}  // namespace agmap
