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

void set_reach(PartReport& report, const std::vector<double>& distance) {
  report.reached_vertices = 0;
  report.max_distance = 0;
  for (double u : distance)
    if (std::isfinite(u)) {
      ++report.reached_vertices;
      report.max_distance = std::max(report.max_distance, u);
    }
}

nlohmann::json speed_report_json(const SpeedReport& r) {
  nlohmann::json j;
  j["metric"] = metric_name(r.metric);
  if (r.frame_axis >= 0) j["frame_axis"] = std::string(1, "xyz"[r.frame_axis]);
  if (r.flipped_normals >= 0) j["flipped_normals"] = r.flipped_normals;
  if (r.curvature) {
    const CurvatureSpeedStats& st = *r.curvature;
    j["B_mode"] = st.mode;
    j["B"] = st.B;
    j["B_absolute"] = st.B_absolute;
    j["length_scale"] = st.length_scale;
    j["gamma"] = st.gamma;
    if (st.requested_gamma > 0) j["requested_gamma"] = st.requested_gamma;
    j["curvature_bound"] = st.bound;
    j["bound_percentile"] = st.percentile;
    j["clamped_vertices"] = st.clamped_vertices;
    j["abs_k_min"] = percentiles_json(st.k_min);
    j["abs_k_max"] = percentiles_json(st.k_max);
    j["abs_C"] = percentiles_json(st.C);
  }
  return j;
}

nlohmann::json curve_report_json(const CurveReport& r) {
  nlohmann::json j;  // null when no kind was asked of this part (as --path-from on another mesh)
  for (const CurveCount& c : r.counts) {
    j[c.kind] = c.pieces;
    j[c.kind + "_length"] = c.length;
  }
  auto feature = [](const FeatureReport& f) {
    nlohmann::json k;
    k["samples"] = f.samples;
    k["groups"] = f.groups;
    k["mean_curvature_threshold"] = f.mean_curvature_threshold;
    k["seeds"] = f.seeds;
    if (f.solved) {
      k["f2_gamma"] = f.f2_gamma;
      k["f2_B_absolute"] = f.f2_B_absolute;
      k["curves"] = f.curves;
    }
    return k;
  };
  if (r.ridges) j["ridges"] = feature(*r.ridges);
  if (r.valleys) j["valleys"] = feature(*r.valleys);
  if (r.triangulation) {
    const TriangulationReport& t = *r.triangulation;
    j["triangulation"] = {{"triangles", t.triangles},
                          {"boundary_edges", t.boundary_edges},
                          {"filled_holes", t.filled_holes},
                          {"isolated_points", t.isolated_points}};
  }
  return j;
}

nlohmann::json part_report_json(const PartReport& r) {
  nlohmann::json j;
  const PartIdentity& id = r.identity;
  j["name"] = id.name;
  j["mesh"] = id.mesh;
  j["vertices"] = id.vertices;
  j["welded_vertices"] = id.welded_vertices;
  j["triangles"] = id.triangles;
  if (id.cloud >= 0) {
    j["kind"] = "points";
    j["cloud"] = id.cloud;
    j["coordinates"] = id.world ? "world" : "mesh-local";
    j["primitives"] = nlohmann::json::array();
    for (const auto& [mesh, primitive] : id.primitives)
      j["primitives"].push_back({{"mesh", mesh}, {"primitive", primitive}});
    if (id.primitives.size() == 1) j["primitive"] = id.primitives.front().second;
  }
  if (r.cloud) {
    const CloudReport& c = *r.cloud;
    j["normals"] = c.normals_estimated ? "estimated" : "input";
    if (c.normals_estimated) {
      j["normal_parts"] = c.normal_parts;
      j["unoriented_normals"] = c.unoriented_normals;
    }
    j["two_sheet_points"] = c.two_sheet_points;
  }
  if (r.speed) j["speed"] = speed_report_json(*r.speed);
  if (r.solve) {
    const SolveStats& st = *r.solve;
    j["gamma"] = st.gamma;
    j["h"] = st.h_max;
    j["h_min"] = st.h_min;
    j["mean_neighbours"] = st.mean_neighbours;
    j["max_neighbours"] = st.max_neighbours;
    j["mean_near_front"] = st.mean_near_front;
    j["max_near_front"] = st.max_near_front;
    j["mean_near_front_gamma"] = st.mean_near_front_gamma;  // ti: gamma unless --near-front local
    j["updates"] = st.updates;
    j["mean_front_chords"] = st.mean_chords;  // ti: chords applied per acceptance (front_chords.h)
  }
  j["reached_vertices"] = r.reached_vertices;
  j["max_distance"] = r.max_distance;
  if (r.curves) j["curves"] = curve_report_json(*r.curves);
  if (r.morton_order) j["vertex_order"] = "morton";
  j["sources"] = r.sources;
  const Coverage& c = r.coverage;
  j["unreached_vertices"] = c.unreached;
  if (c.parts >= 0) {
    j["parts"] = c.parts;
    j["parts_without_source"] = c.parts_without_source;
  }
  return j;
}

nlohmann::json report_json(const BakeSettings& settings, const BakeReport& r) {
  nlohmann::json j;
  j["agmap_version"] = AGMAP_VERSION;
  j["agmap_build"] = build_id();
  j["settings"] = settings_to_json(settings);
  if (r.input_kind) j["input_kind"] = r.input_kind;
  j["meshes"] = nlohmann::json::array();
  for (const PartReport& p : r.parts) j["meshes"].push_back(part_report_json(p));
  if (r.two_sheet_points) j["two_sheet_points"] = *r.two_sheet_points;
  for (const std::string& w : r.warnings) j["warnings"].push_back(w);
  nlohmann::json& seconds = j["seconds"];
  seconds["load"] = r.load_seconds;
  const StageSeconds& s = r.seconds;
  if (s.clouds) {
    seconds["neighbourhoods"] = s.neighbourhoods;
    seconds["normals"] = s.normals;
  }
  seconds["speed"] = s.speed;
  seconds["preprocess"] = s.preprocess;
  seconds["solve"] = s.solve;
  seconds["extract"] = s.extract;
  if (r.texture_seconds) seconds["texture"] = *r.texture_seconds;
  seconds["write"] = r.write_seconds;
  seconds["total"] = r.total_seconds;
  if (r.textures) j["textures"] = *r.textures;
  return j;
}

std::vector<std::string> finish_report(const nlohmann::json& report, const BakeSettings& settings,
                                       OutputFiles& files) {
  if (!settings.report.empty()) files.write_text(settings.report, report.dump(2) + "\n");
  return files.commit();
}

void set_provenance(WriteOptions& options, const BakeSettings& settings) {
  options.non_finite_value = settings.unreached_value;
  options.extras["version"] = AGMAP_VERSION;
  options.extras["build"] = build_id();
  options.map_texcoord = settings.map_texcoord;
  options.curve_lines = settings.curve_lines;
  options.generator = version_line();
  options.extras["fingerprint"] = bake_fingerprint(settings);
  options.extras["settings"] = portable_settings(settings);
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
