#include "agmap/pipeline/bake.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

#include "agmap/error.h"
#include "agmap/io/asset.h"
#include "agmap/pipeline/curves.h"
#include "agmap/pipeline/bake_points.h"
#include "agmap/pipeline/gltf_clouds.h"
#include "agmap/pipeline/options.h"
#include "agmap/pipeline/parts.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/outputs.h"
#include "agmap/pipeline/sources.h"
#include "agmap/pipeline/texture.h"
#include "agmap/solver/ag_map.h"
#include "agmap/geometry/curvature.h"
#include "agmap/speed/basic.h"
#include "agmap/speed/curvature_speed.h"

namespace agmap {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void check_settings(const BakeSettings& s) {
  if (s.input.empty()) throw Error("bake: no input file given");
  if (s.output.empty()) throw Error(s.input + ": no output file given (-o OUTPUT)");
  const std::string ext = std::filesystem::path(s.output).extension().string();
  if (is_ply_path(s.input)) {
    if (!is_ply_path(s.output)) throw Error(s.output + ": the output of a PLY input must end in .ply");
  } else if (ext != ".glb" && ext != ".gltf") {
    throw Error(s.output + ": the output must end in .glb or .gltf");
  }
  if (std::filesystem::exists(s.input) && std::filesystem::exists(s.output) &&
      std::filesystem::equivalent(s.input, s.output))
    throw Error(s.output + ": the output would overwrite the input");
  if (!(s.sigma > 0)) throw Error(s.input + ": --sigma must be positive");
  if (s.neighbors < 3) throw Error(s.input + ": --neighbors must be at least 3");
}

// The speed of eqs. (7) and (9) or an analytic one; `curvature` is filled when it was estimated.
SpeedField make_speed(const BakeSettings& s, const Surface& surface, const Curvature* curv, nlohmann::json& report) {
  report["metric"] = metric_name(s.metric);
  switch (s.metric) {
    case Metric::euclidean:
      return euclidean_speed(surface);
    case Metric::l1:
      report["frame_axis"] = std::string(1, "xyz"[s.frame_axis]);
      return l1_speed(surface, s.frame_axis);
    case Metric::curvature:
    case Metric::curvature_variation: {
      CurvatureSpeedOptions options;
      options.B = s.B;
      options.anisotropy = s.anisotropy;
      CurvatureSpeedStats stats;
      SpeedField field;
      try {
        field = s.metric == Metric::curvature ? curvature_speed(surface, *curv, options, &stats)
                                              : curvature_variation_speed(surface, *curv, options, &stats);
      } catch (const Error& e) {
        throw Error(s.input + ": " + e.what());
      }
      report_curvature_speed(report, stats);
      return field;
    }
  }
  throw Error(s.input + ": unknown metric");
}

bool needs_curvature(const BakeSettings& s) {
  return s.metric == Metric::curvature || s.metric == Metric::curvature_variation || s.write_curvature || s.ridges ||
         s.valleys;
}

}  // namespace

BakeResult bake(const BakeSettings& settings, const ProgressCallback& progress) {
  auto say = [&](const std::string& stage, double f) {
    if (progress) progress(stage, f);
  };
  check_settings(settings);
  if (settings.as_points || is_ply_path(settings.input)) return bake_points(settings, progress);
  check_texture_settings(settings);
  const auto t_total = Clock::now();
  BakeResult result;
  nlohmann::json& report = result.report;
  start_report(report, settings);
  nlohmann::json& timing = report["seconds"];

  say("load", 0.0);
  auto t = Clock::now();
  LoadOptions load_options;
  load_options.weld_tolerance = settings.weld_tolerance;
  const Asset asset = load_asset(settings.input, load_options);
  timing["load"] = seconds_since(t);
  if (asset.meshes.empty() && !asset.point_primitives.empty())
    return bake_gltf_points(settings, asset, seconds_since(t), progress);  // POINTS only: clouds

  // POINTS primitives beside the meshes are clouds of their own (gltf_clouds.h): no neighbourhood
  // joins a cloud to a mesh, and a source reaches only the surface it is on.
  const std::vector<GltfCloud> clouds = gltf_clouds(asset, settings.point_clouds, settings.input);
  const SourceSets sources = resolve_sources(asset, settings, &clouds);

  SolverOptions solver_options;
  solver_options.kind = settings.solver;
  solver_options.neighbourhood.sigma = settings.sigma;
  solver_options.neighbourhood.target_count = settings.neighbors;
  solver_options.neighbourhood.per_vertex = !settings.global_h;
  if (!settings.front_chords) solver_options.chords.clearance = 0;

  // --path-from vertices, by mesh and by cloud.
  const PathQueries queries = resolve_path_queries(asset, settings, sources, clouds);
  const std::vector<std::vector<int>>& path_queries = queries.per_mesh;

  std::vector<MeshOutputs> outputs(asset.meshes.size());
  nlohmann::json curves_doc = {{"curves", nlohmann::json::array()}};
  StageSeconds seconds;
  std::vector<std::vector<double>> distances(asset.meshes.size());
  std::vector<Coverage> coverage;
  report["meshes"] = nlohmann::json::array();
  for (size_t m = 0; m < asset.meshes.size(); ++m) {
    const MeshSurface& mesh = asset.meshes[m];
    const Surface& surface = mesh.surface;
    nlohmann::json mj;
    mj["name"] = mesh.name;
    mj["mesh"] = mesh.mesh;
    mj["vertices"] = mesh.stats.input_vertices;
    mj["welded_vertices"] = mesh.stats.welded_vertices;
    mj["triangles"] = surface.F.rows();
    mj["sources"] = sources.per_mesh[m].size();
    std::vector<double>& u = distances[m];
    u.assign(surface.V.rows(), std::numeric_limits<double>::infinity());
    if (!sources.per_mesh[m].empty()) {
      say("speed", 0.1 + 0.7 * m / asset.meshes.size());
      t = Clock::now();
      nlohmann::json speed_report;
      std::optional<Curvature> curv;
      if (needs_curvature(settings)) {
        CurvatureOptions copt;
        copt.neighbourhood = solver_options.neighbourhood;
        curv = curvature(surface, copt);
        speed_report["flipped_normals"] = curv->flipped_normals;
      }
      const SpeedField speed = make_speed(settings, surface, curv ? &*curv : nullptr, speed_report);
      seconds.speed += seconds_since(t);
      if (settings.write_curvature) {
        VertexAttribute kmin{"_AG_KMIN", 1, false, {}}, kmax{"_AG_KMAX", 1, false, {}}, kdir{"_AG_KDIR_MAX", 3, false, {}};
        kmin.values.assign(curv->k_min.data(), curv->k_min.data() + curv->k_min.size());
        kmax.values.assign(curv->k_max.data(), curv->k_max.data() + curv->k_max.size());
        kdir.values.assign(curv->e2.data(), curv->e2.data() + curv->e2.size());
        for (auto* a : {&kmin, &kmax, &kdir}) outputs[m].attributes.push_back(std::move(*a));
      }
      say("solve", 0.2 + 0.7 * m / asset.meshes.size());
      const AGMap map = ag_map(surface, speed, sources.per_mesh[m], solver_options);
      u = map.distance;
      seconds.add_solve(map.stats);
      mj["speed"] = speed_report;
      report_solve(mj, map);
      if (wants_curves(settings)) {
        say("curves", 0.3 + 0.6 * m / asset.meshes.size());
        const auto t_curves = Clock::now();
        nlohmann::json curve_report;
        const std::vector<Curve> curves = bake_curves(settings, surface, map, sources.per_mesh[m], path_queries[m],
                                                      curv ? &*curv : nullptr, solver_options, curve_report);
        mj["curves"] = curve_report;
        std::map<std::string, CurveSet> sets;
        for (const Curve& c : curves) {
          CurveSet& set = sets[curve_node_name(c.kind)];
          set.node_name = curve_node_name(c.kind);
          set.curves.push_back({c.points, c.values, c.closed});
          curves_doc["curves"].push_back(curve_json(c, static_cast<int>(m), mesh.name));
        }
        for (auto& [name, set] : sets) outputs[m].curves.push_back(std::move(set));
        seconds.extract += seconds_since(t_curves);
      }
      if (settings.direction_attribute) {
        VertexAttribute dir{"_AG_DIRECTION", 3, false, {}};
        dir.values.assign(map.direction.data(), map.direction.data() + map.direction.size());
        outputs[m].attributes.push_back(std::move(dir));
      }
    }
    int reached = 0;
    VertexAttribute dist{"_AG_DISTANCE", 1, false, u};
    VertexAttribute reach{"_AG_REACHED", 1, true, std::vector<double>(u.size(), 0.0)};
    double umax = 0;
    for (size_t v = 0; v < u.size(); ++v)
      if (std::isfinite(u[v])) {
        reach.values[v] = 1;
        ++reached;
        umax = std::max(umax, u[v]);
      }
    mj["reached_vertices"] = reached;
    mj["max_distance"] = umax;
    const Parts parts = mesh_parts(surface.F, static_cast<int>(surface.V.rows()));
    coverage.push_back(map_coverage("mesh '" + mesh.name + "'", u, &parts));
    report_coverage(mj, coverage.back());
    outputs[m].attributes.insert(outputs[m].attributes.begin(), {std::move(dist), std::move(reach)});
    report["meshes"].push_back(mj);
  }
  GltfCloudsBake cloud_bake;
  if (!clouds.empty()) {
    cloud_bake = bake_gltf_clouds(settings, asset, clouds, sources.per_cloud, queries.per_cloud, progress);
    for (auto& entry : cloud_bake.curves_json) curves_doc["curves"].push_back(std::move(entry));
    for (auto& entry : cloud_bake.report) report["meshes"].push_back(std::move(entry));
    report["two_sheet_points"] = cloud_bake.two_sheet_points;
    seconds += cloud_bake.seconds;
    coverage.insert(coverage.end(), cloud_bake.coverage.begin(), cloud_bake.coverage.end());
  }
  warn_unreached(settings.input, coverage, report);
  seconds.write(timing);

  say("write", 0.9);
  t = Clock::now();
  OutputFiles files;  // removes what it wrote unless committed
  if (!settings.dump_values.empty())  // triangle vertices, then points: the input numbering
    files.write_text(settings.dump_values,
                     dump_values_text(asset, distances, settings.unreached_value) + dump_values_text(cloud_bake.values, settings.unreached_value));
  if (!settings.curves_json.empty()) files.write_text(settings.curves_json, curves_doc.dump(1) + "\n");
  WriteOptions write_options;
  set_provenance(write_options, settings);
  write_options.points = std::move(cloud_bake.outputs);
  write_options.point_curves = std::move(cloud_bake.curves);
  if (wants_texture(settings)) {
    say("texture", 0.9);
    const auto t_texture = Clock::now();
    report["textures"] = bake_textures(settings, asset, distances, outputs, write_options, files);
    timing["texture"] = seconds_since(t_texture);
  }
  files.write_with(settings.output, [&](const std::string& path) { write_asset(asset, outputs, path, write_options); });
  result.written = finish_report(report, settings, seconds_since(t), seconds_since(t_total), files);
  say("done", 1.0);
  return result;
}

}  // namespace agmap
