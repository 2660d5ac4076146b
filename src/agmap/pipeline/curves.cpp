#include "agmap/pipeline/curves.h"

#include <cmath>
#include <memory>
#include <optional>

#include "agmap/error.h"
#include "agmap/extract/isocontour.h"
#include "agmap/extract/medial_axis.h"
#include "agmap/extract/offset.h"
#include "agmap/extract/path.h"
#include "agmap/extract/ridges.h"
#include "agmap/speed/curvature_speed.h"

namespace agmap {

bool wants_curves(const BakeSettings& s) {
  return s.isocontours > 0 || !s.levels.empty() || s.paths > 0 || !s.path_from.empty() ||
         s.offsets > 0 || !s.offset_distances.empty() || s.medial_axis || s.ridges || s.valleys;
}

const char* curve_node_name(CurveKind kind) {
  switch (kind) {
    case CurveKind::path:
      return "AG_paths";
    case CurveKind::isocontour:
      return "AG_isocontours";
    case CurveKind::offset:
      return "AG_offsets";
    case CurveKind::medial_axis:
      return "AG_medial_axis";
    case CurveKind::ridge:
      return "AG_ridges";
    case CurveKind::valley:
      return "AG_valleys";
  }
  return "AG_curves";
}

namespace {

double bbox_diagonal(const Surface& s) {
  if (s.V.rows() == 0) return 0;
  return (s.V.colwise().maxCoeff() - s.V.colwise().minCoeff()).norm();
}

// The f2 map of ridges and valleys (paper Algorithm 2) with the bake's B settings: its speed field
// and solver, made at the first kind that has seeds and shared by both (the solver keeps a
// reference to `f2`, so this stays where it was made).
struct FeatureSolver {
  SpeedField f2;
  CurvatureSpeedStats stats;
  std::optional<AGMapSolver> solver;
};

std::unique_ptr<FeatureSolver> feature_solver(const BakeSettings& s, const Surface& surface,
                                              const Curvature& curv,
                                              const SolverOptions& solver_options,
                                              const FeatureInputs& reuse) {
  auto out = std::make_unique<FeatureSolver>();
  CurvatureSpeedOptions options;
  options.B = s.B;
  options.anisotropy = s.anisotropy;
  out->f2 = reuse.normals
                ? curvature_variation_speed(surface, curv, *reuse.normals, options, &out->stats)
                : curvature_variation_speed(surface, curv, options, &out->stats);
  // The bake's rows were gathered with these normals and the same neighbourhood options, as
  // this solver would gather its own (part.cpp bake_mesh).
  if (reuse.rows && solver_options.kind == SolverKind::ti)
    out->solver.emplace(surface, out->f2, std::move(*reuse.rows), solver_options);
  else
    out->solver.emplace(surface, out->f2, solver_options);
  return out;
}

// Ridges or valleys: seeds from the curvature, the f2 map from the seeds, and curves traced back
// from the queries agmap chose.
std::vector<Curve> features(const BakeSettings& s, const Surface& surface, const Curvature& curv,
                            FeatureKind kind, const SolverOptions& solver_options,
                            const FeatureInputs& reuse, std::unique_ptr<FeatureSolver>& shared,
                            FeatureReport& r) {
  const FeatureSet set = feature_groups(surface, curv, kind);
  r.samples = set.samples.size();
  r.groups = set.groups.size();
  r.mean_curvature_threshold = set.mean_curvature_threshold;
  const std::vector<int> seeds = set.seeds();
  r.seeds = seeds;
  if (seeds.empty()) return {};
  r.solved = true;
  if (!shared) shared = feature_solver(s, surface, curv, solver_options, reuse);
  r.f2_gamma = shared->stats.gamma;
  r.f2_B_absolute = shared->stats.B_absolute;
  const AGMap map = shared->solver->solve(seeds);
  MapView view{&map.distance, &map.direction};
  PathOptions path_options;
  path_options.upwind_reach = map.stats.h_max * map.stats.gamma;
  // Traces from one group's queries meet at their seeds: joined there into the feature's lines.
  std::vector<Curve> curves =
      join_curves(feature_curves(surface, set, view, path_options), 1e-9 * bbox_diagonal(surface));
  r.curves = curves.size();
  return curves;
}

}  // namespace

std::vector<Curve> bake_curves(const BakeSettings& s, const Surface& surface, const AGMap& map,
                               const std::vector<int>& sources,
                               const std::vector<int>& path_queries, const Curvature* curvature,
                               const SolverOptions& solver_options, CurveReport& report,
                               FeatureInputs reuse) {
  std::vector<Curve> all;
  // Per kind: its pieces (the polylines written) and their total length.
  auto take = [&](std::vector<Curve> curves, const char* name) {
    CurveCount& count = report.counts.emplace_back();
    count.kind = name;
    count.pieces = curves.size();
    for (const Curve& c : curves) count.length += curve_length(c);
    for (auto& c : curves) all.push_back(std::move(c));
  };
  if (s.isocontours > 0 || !s.levels.empty()) {
    IsocontourOptions o;
    o.count = s.isocontours;
    o.levels = s.levels;
    take(isocontours(surface, map.distance, o), "isocontours");
  }
  if (s.paths > 0 || !path_queries.empty()) {
    std::vector<int> queries = path_queries;
    if (s.paths > 0) {
      const auto spread = spread_query_vertices(surface, map.distance, s.paths);
      queries.insert(queries.end(), spread.begin(), spread.end());
    }
    PathOptions o;
    o.sources = sources;
    o.upwind_reach = map.stats.h_max * map.stats.gamma;
    MapView view{&map.distance, &map.direction};
    take(ag_paths(surface, view, queries, o), "paths");
  }
  if (s.offsets > 0 || !s.offset_distances.empty()) {
    OffsetOptions o;
    o.count = s.offsets;
    o.distances = s.offset_distances;
    take(offset_curves(surface, map.distance, o), "offsets");
  }
  if (s.medial_axis) {
    MedialAxisOptions o;
    if (s.medial_axis_prune) o.prune_length = *s.medial_axis_prune * bbox_diagonal(surface);
    take(medial_axis(surface, map.distance, map.direction, map.source_label, sources, o),
         "medial_axis");
  }
  if (s.ridges || s.valleys) {
    if (curvature == nullptr) throw Error(s.input + ": ridges and valleys need the curvature");
    std::unique_ptr<FeatureSolver> shared;
    if (s.ridges)
      take(features(s, surface, *curvature, FeatureKind::ridge, solver_options, reuse, shared,
                    report.ridges.emplace()),
           "ridge_curves");
    if (s.valleys)
      take(features(s, surface, *curvature, FeatureKind::valley, solver_options, reuse, shared,
                    report.valleys.emplace()),
           "valley_curves");
  }
  return all;
}

nlohmann::json curve_json(const Curve& c, int mesh, const std::string& mesh_name) {
  nlohmann::json j;
  j["kind"] = curve_kind_name(c.kind);
  j["mesh"] = mesh;
  j["mesh_name"] = mesh_name;
  j["closed"] = c.closed;
  if (std::isfinite(c.level)) j["level"] = c.level;
  if (c.source >= 0) j["source"] = c.source;
  if (c.start >= 0) j["start"] = c.start;
  nlohmann::json pts = nlohmann::json::array(), vals = nlohmann::json::array();
  for (size_t i = 0; i < c.points.size(); ++i) {
    pts.push_back({c.points[i].x(), c.points[i].y(), c.points[i].z()});
    vals.push_back(std::isfinite(c.values[i]) ? nlohmann::json(c.values[i]) : nlohmann::json());
  }
  j["points"] = pts;
  j["values"] = vals;
  return j;
}

}  // namespace agmap
