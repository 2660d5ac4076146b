#include "agmap/pipeline/part.h"

#include <malloc.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "agmap/error.h"
#include "agmap/geometry/curvature.h"
#include "agmap/io/asset.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/normals.h"
#include "agmap/pipeline/bake_points.h"
#include "agmap/pipeline/cloud_curves.h"
#include "agmap/pipeline/curves.h"
#include "agmap/pipeline/progress.h"
#include "agmap/pipeline/work_order.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "agmap/speed/curvature_speed.h"

namespace agmap {
namespace {

bool needs_curvature(const BakeSettings& s) {
  return s.metric == Metric::curvature || s.metric == Metric::curvature_variation ||
         s.write_curvature || s.ridges || s.valleys;
}

SolverOptions mesh_solver_options(const BakeSettings& s) {
  SolverOptions o;
  o.kind = s.solver;
  o.neighbourhood = neighbourhood_options(s);
  o.front_chords = s.front_chords;
  o.near_front = s.near_front;
  return o;
}

// The speed of eqs. (7) and (9) or an analytic one on a mesh; normals: vertex_normals(surface).
// curv: the fit (when the metric needs it); with consume, the speed takes it over and leaves curv
// empty (curvature_speed.h: no copy of it in vertex frames).
SpeedField mesh_speed(const BakeSettings& s, const Surface& surface, const RowMatrixX3d& normals,
                      std::optional<Curvature>& curv, bool consume, SpeedReport& report) {
  report.metric = s.metric;
  switch (s.metric) {
    case Metric::euclidean:
      return euclidean_speed(normals);
    case Metric::l1:
      report.frame_axis = s.frame_axis;
      return l1_speed(normals, s.frame_axis);
    case Metric::curvature:
    case Metric::curvature_variation: {
      CurvatureSpeedOptions options;
      options.B = s.B;
      options.anisotropy = s.anisotropy;
      CurvatureSpeedStats stats;
      SpeedField field;
      const bool f1 = s.metric == Metric::curvature;
      try {
        if (consume) {
          Curvature k = std::move(*curv);
          curv.reset();
          field = f1 ? curvature_speed(surface, std::move(k), normals, options, &stats)
                     : curvature_variation_speed(surface, std::move(k), normals, options, &stats);
        } else {
          field = f1 ? curvature_speed(surface, *curv, normals, options, &stats)
                     : curvature_variation_speed(surface, *curv, normals, options, &stats);
        }
      } catch (const Error& e) {
        throw Error(s.input + ": " + e.what());
      }
      report.curvature = stats;
      return field;
    }
  }
  throw Error(s.input + ": unknown metric");
}

// The mesh branch: neighbourhoods on the triangles, inside ag_map.
void bake_mesh(const BakeSettings& settings, const Part& part, const std::vector<int>& path_queries,
               const std::function<void(const char*, double)>& say, PartBake& out) {
  const Surface& surface = part.surface;
  const SolverOptions solver_options = mesh_solver_options(settings);
  auto t = Clock::now();
  say("speed", 0.0);
  SpeedReport& speed_report = out.report.speed.emplace();
  std::optional<Curvature> curv;
  // The TI solver's rows and the jet fit's come from one gathering (neighbourhood.h
  // surface_rows). The rows are cut by the speed field's normals, and the speed takes the same
  // vertex normals (curvature_speed.h, basic.h), computed once here. The curvature speeds keep
  // the fit's normal only at a vertex in no face with an area; rows read normals only at vertices
  // with edges, and a part is welded (weld drops every face of no area), so there the speed's
  // normals are these and the rows are the solver's own.
  std::vector<signed char> reversed;  // the faces' orientation, which the fit reads too
  const RowMatrixX3d normals = vertex_normals(surface, &reversed);
  std::optional<Neighbourhoods> rows;
  double rows_seconds = 0;
  if (needs_curvature(settings)) {
    CurvatureOptions copt;
    copt.neighbourhood = solver_options.neighbourhood;
    const NeighbourhoodOptions row_options = solver_row_options(solver_options);
    const bool ti = solver_options.kind == SolverKind::ti;
    FitAndRows fit = fit_with_rows(surface, normals, copt, ti ? &row_options : nullptr, &reversed);
    rows_seconds = fit.rows_seconds;  // the solver's preprocessing (below)
    rows = std::move(fit.solver_rows);
    curv = std::move(fit.curvature);
    speed_report.flipped_normals = curv->flipped_normals;
  }
  // The written curvature is the fit's own (its frames, before the speed's vertex frames).
  if (settings.write_curvature) {
    out.curvature.setZero(surface.V.rows(), 3);
    out.curvature.col(0) = curv->k_min;
    out.curvature.col(1) = curv->k_max;
    out.curvature_direction = curv->e2;
  }
  // Past the speed only ridges and valleys read the curvature: otherwise the speed takes it over,
  // and it is gone before the solve.
  const bool keep_curvature = settings.ridges || settings.valleys;
  const SpeedField speed =
      mesh_speed(settings, surface, normals, curv, !keep_curvature, speed_report);
  // The rows are the solver's preprocessing, as when it gathers them itself.
  out.seconds.speed += seconds_since(t) - rows_seconds;
  out.seconds.preprocess += rows_seconds;
  if (!keep_curvature) curv.reset();
#ifdef __GLIBC__
  // The rows' gathering and the jet fit freed their scratch inside glibc's heap, which keeps those
  // pages resident; the solver's allocations (its near-front grid above all) then land beside them,
  // not in them, and the bake's peak RSS holds both. Handing the free pages back first: random
  // sphere f1 bake, peak RSS 127.3 -> 112.6 MB at 100K, 1083 -> 1011 MB at 1M (/usr/bin/time,
  // session 8).
  malloc_trim(0);
#endif
  say("solve", 0.1);
  // The accepted fraction as it grows ("solve: 40% accepted, ~12 s left"); the ridge and valley
  // maps of bake_curves report none of their own.
  SolverOptions solve_options = solver_options;
  solve_options.progress = solve_progress(
      [&say](const std::string& stage, double f) { say(stage.c_str(), f); }, 0.1, 0.8);
  // Ridges and valleys solve their f2 maps on the same rows (curves.h FeatureInputs): copied out
  // of the solver once its march is done, when its scratch memory is gone.
  const bool feature_maps = wants_curves(settings) && (settings.ridges || settings.valleys);
  std::optional<Neighbourhoods> feature_rows;
  AGMap map;
  {
    const AGMapSolver solver = rows ? AGMapSolver(surface, speed, std::move(*rows), solve_options)
                                    : AGMapSolver(surface, speed, solve_options);
    map = solver.solve(out.sources);
    if (feature_maps && solver_options.kind == SolverKind::ti)
      feature_rows = solver.neighbourhoods();
  }
  out.distance = map.distance;
  out.seconds.add_solve(map.stats);
  out.report.solve = map.stats;
  if (wants_curves(settings)) {
    say("curves", 0.8);
    t = Clock::now();
    FeatureInputs reuse;
    reuse.normals = &normals;
    reuse.rows = feature_rows ? &*feature_rows : nullptr;
    out.curves =
        bake_curves(settings, surface, map, out.sources, path_queries, curv ? &*curv : nullptr,
                    solver_options, out.report.curves.emplace(), reuse);
    out.seconds.extract += seconds_since(t);
  }
  if (settings.direction_attribute) out.direction = map.direction;
  const Parts parts = mesh_parts(surface.F, static_cast<int>(surface.V.rows()));
  out.report.coverage = map_coverage(part.label, out.distance, &parts);
}

// The cloud branch: Euclidean neighbourhoods and the cloud's normals (solver/cloud_ag_map.h).
void bake_cloud(const BakeSettings& settings, const Part& part, const std::vector<int>& sources,
                const std::vector<int>& path_queries,
                const std::function<void(const char*, double)>& say, PartBake& out) {
  // Neighbourhoods, normals and speed, then the solve's accepted fraction, as meshes report it.
  say("speed", 0.0);
  const CloudMap c = cloud_ag_map(
      part.surface.V, part.N, sources, settings, part.context,
      solve_progress([&say](const std::string& stage, double f) { say(stage.c_str(), f); }, 0.1,
                     0.8));
  out.sources = c.sources;
  out.distance = c.map.distance;
  out.seconds += c.seconds;
  out.report = c.report;
  out.two_sheet_points = c.two_sheet_points;
  out.h_max = c.map.stats.h_max;
  if (settings.write_curvature) {
    out.curvature = c.curvature;
    out.curvature_direction = c.curvature_direction;
  }
  if (settings.direction_attribute) out.direction = c.map.direction;
  // Ridges and valleys are meshes' alone (cloud_curves.h): a cloud gets the other kinds.
  BakeSettings cloud_settings = settings;
  cloud_settings.ridges = cloud_settings.valleys = false;
  if (wants_curves(cloud_settings)) {
    say("curves", 0.8);
    const auto t = Clock::now();
    out.curves = cloud_curves(cloud_settings, part.surface.V, c, c.sources, path_queries,
                              out.report.curves.emplace());
    out.seconds.extract += seconds_since(t);
  }
  out.report.coverage = map_coverage(part.label, out.distance, &c.parts);
}

}  // namespace

PartBake bake_part(const BakeSettings& settings, const Part& part, const std::vector<int>& sources,
                   const std::vector<int>& path_queries, const ProgressCallback& progress,
                   double progress_from, double progress_to) {
  auto say = [&](const char* stage, double f) {
    if (progress) progress(stage, progress_from + f * (progress_to - progress_from));
  };
  PartBake out;
  out.sources = sources;
  out.seconds.clouds = part.kind == PartKind::cloud;
  if (sources.empty() && !settings.source_per_part) {
    out.distance.assign(part.surface.V.rows(), std::numeric_limits<double>::infinity());
    if (part.kind == PartKind::mesh) {
      const Parts parts = mesh_parts(part.surface.F, static_cast<int>(part.surface.V.rows()));
      out.report.coverage = map_coverage(part.label, out.distance, &parts);
    } else {
      out.report.coverage =
          map_coverage(part.label, out.distance, nullptr);  // no neighbourhoods, so no parts
    }
  } else if (part.kind == PartKind::mesh) {
    out.solved = true;
    // A large mesh in a scattered vertex order is solved in a spatial order (work_order.h).
    const auto t = Clock::now();
    const VertexOrder order = work_order(part.surface);
    if (order.empty()) {
      bake_mesh(settings, part, path_queries, say, out);
    } else {
      Part work = part;
      work.surface = reorder(part.surface, order);
      out.sources = to_work_ids(sources, order);
      out.seconds.preprocess += seconds_since(t);
      bake_mesh(settings, work, to_work_ids(path_queries, order), say, out);
      to_input_order(out, order);
      out.report.morton_order = true;
    }
  } else {
    out.solved = true;
    bake_cloud(settings, part, sources, path_queries, say, out);
  }
  set_reach(out.report, out.distance);
  out.report.sources = out.sources.size();
  return out;
}

std::vector<VertexAttribute> part_attributes(const PartBake& baked) {
  const std::vector<double>& u = baked.distance;
  std::vector<VertexAttribute> out;
  out.push_back({"_AG_DISTANCE", 1, false, u});
  out.push_back({"_AG_REACHED", 1, true, std::vector<double>(u.size(), 0.0)});
  for (size_t v = 0; v < u.size(); ++v) out.back().values[v] = std::isfinite(u[v]) ? 1.0 : 0.0;
  auto column = [](const RowMatrixX3d& m, int c) {
    std::vector<double> v(m.rows());
    for (Eigen::Index i = 0; i < m.rows(); ++i) v[i] = m(i, c);
    return v;
  };
  auto rows = [](const RowMatrixX3d& m) {
    return std::vector<double>(m.data(), m.data() + m.size());
  };
  if (baked.curvature.rows() > 0) {
    out.push_back({"_AG_KMIN", 1, false, column(baked.curvature, 0)});
    out.push_back({"_AG_KMAX", 1, false, column(baked.curvature, 1)});
    out.push_back({"_AG_KDIR_MAX", 3, false, rows(baked.curvature_direction)});
  }
  if (baked.direction.rows() > 0) out.push_back({"_AG_DIRECTION", 3, false, rows(baked.direction)});
  return out;
}

}  // namespace agmap
