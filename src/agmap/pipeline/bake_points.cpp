#include "agmap/pipeline/bake_points.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <utility>

#include "agmap/error.h"
#include "agmap/geometry/curvature.h"
#include "agmap/geometry/point_normals.h"
#include "agmap/geometry/sheets.h"
#include "agmap/io/asset.h"
#include "agmap/io/point_cloud.h"
#include "agmap/mesh/point_neighbourhood.h"
#include "agmap/pipeline/cloud_curves.h"
#include "agmap/pipeline/curves.h"
#include "agmap/pipeline/gltf_clouds.h"
#include "agmap/pipeline/options.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/outputs.h"
#include "agmap/pipeline/sources.h"
#include "agmap/speed/basic.h"
#include "agmap/speed/curvature_speed.h"

namespace agmap {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void check_cloud_settings(const BakeSettings& s) {
  if (s.input.empty()) throw Error("bake: no input file given");
  if (s.output.empty()) throw Error(s.input + ": no output file given (-o OUTPUT)");
  const std::string in = lower_extension(s.input), out = lower_extension(s.output);
  if (in == ".ply" && out != ".ply") throw Error(s.output + ": the output of a PLY input must end in .ply");
  if (in != ".ply" && out != ".glb" && out != ".gltf")
    throw Error(s.output + ": the output must end in .glb or .gltf");
  if (std::filesystem::exists(s.input) && std::filesystem::exists(s.output) &&
      std::filesystem::equivalent(s.input, s.output))
    throw Error(s.output + ": the output would overwrite the input");
  if (!(s.sigma > 0)) throw Error(s.input + ": --sigma must be positive");
  if (s.neighbors < 3) throw Error(s.input + ": --neighbors must be at least 3");
  if (s.solver == SolverKind::ts) throw Error(s.input + ": --solver ts needs triangles; a point cloud has none");
  check_cloud_curves(s);
  if (!s.texture.empty() || !s.preview.empty() || s.embed_texture)
    throw Error(s.input + ": textures need a mesh with UVs, not a point cloud");
}

}  // namespace

bool is_ply_path(const std::string& path) { return lower_extension(path) == ".ply"; }

CloudMap cloud_ag_map(const RowMatrixX3d& P, const RowMatrixX3d& N, const std::vector<int>& sources,
                      const BakeSettings& settings, const std::string& name) {
  const int np = static_cast<int>(P.rows());
  if (np < 3) throw Error(name + ": a point cloud needs at least 3 points, got " + std::to_string(np));
  if (N.rows() != 0 && N.rows() != np)
    throw Error(name + ": " + std::to_string(N.rows()) + " normals for " + std::to_string(np) + " points");
  if (settings.solver == SolverKind::ts) throw Error(name + ": --solver ts needs triangles; a point cloud has none");
  CloudMap out;
  nlohmann::json& mj = out.report;

  // Neighbourhoods by straight-line distance (Section 6.4 with eq. 4).
  auto t = Clock::now();
  NeighbourhoodOptions nopt;
  nopt.sigma = settings.sigma;
  nopt.target_count = settings.neighbors;
  nopt.per_vertex = !settings.global_h;
  nopt.keep_distance = false;
  Neighbourhoods nb;
  try {
    nb = point_neighbourhoods(P, nopt);
  } catch (const Error& e) {
    throw Error(name + ": " + e.what());
  }
  out.seconds.clouds = true;
  out.seconds.neighbourhoods = seconds_since(t);
  out.parts = cloud_parts(nb);
  out.sources = sources;
  if (settings.source_per_part) {
    std::optional<Eigen::Vector3d> point;
    if (!settings.source_point.empty()) point = settings.source_point.front();
    add_part_sources(out.parts, P, point, out.sources);
  }

  // Normals: the file's, or estimated and oriented.
  t = Clock::now();
  if (N.rows() == np) {
    out.normal = N;
    mj["normals"] = "input";
  } else {
    const PointNormals pn = point_normals(P);
    out.normal = pn.normal;
    out.normals_estimated = true;
    mj["normals"] = "estimated";
    mj["normal_parts"] = pn.parts;
    mj["unoriented_normals"] = pn.unoriented;
  }
  out.seconds.normals = seconds_since(t);

  const SheetReport sheets = two_sheet_points(P, out.normal, nb);
  out.two_sheet_points = sheets.count;
  mj["two_sheet_points"] = sheets.count;

  // Speed on the cloud's own normals and frames.
  t = Clock::now();
  nlohmann::json speed_report;
  speed_report["metric"] = metric_name(settings.metric);
  SpeedField speed;
  const bool curved = settings.metric == Metric::curvature || settings.metric == Metric::curvature_variation;
  if (settings.metric == Metric::euclidean) {
    speed = euclidean_speed(out.normal);
  } else if (settings.metric == Metric::l1) {
    speed_report["frame_axis"] = std::string(1, "xyz"[settings.frame_axis]);
    speed = l1_speed(out.normal, settings.frame_axis);
  }
  if (curved || settings.write_curvature) {
    // The jet fit on the same rows; its walk and its orientation want an adjacency, which a cloud
    // lacks: the symmetric 12-nearest graph stands in, and the fit's normals are then turned to
    // agree with the cloud's (its own orientation looks at faces).
    Surface cloud;
    cloud.V = P;
    const Adjacency graph = neighbourhood_graph(nb, 12);
    Curvature curv = curvature(cloud, graph, nb);
    align_curvature(curv, out.normal);
    out.curvature.setZero(np, 3);
    out.curvature.col(0) = curv.k_min;
    out.curvature.col(1) = curv.k_max;
    if (curved) {
      // B is relative to the cloud's bounding-box diagonal, as a mesh's to its own.
      const double L = np > 0 ? (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm() : 0.0;
      CurvatureSpeedOptions copt;
      copt.B = settings.B;
      copt.anisotropy = settings.anisotropy;
      CurvatureSpeedStats stats;
      try {
        speed = settings.metric == Metric::curvature ? curvature_speed(curv, L, copt, &stats)
                                                     : curvature_variation_speed(curv, L, copt, &stats);
      } catch (const Error& e) {
        throw Error(name + ": " + e.what());
      }
      report_curvature_speed(speed_report, stats);
    }
  }
  out.seconds.speed = seconds_since(t);

  for (int s : out.sources)
    if (s < 0 || s >= np)
      throw Error(name + ": source point " + std::to_string(s) + " is out of range (the cloud has " +
                  std::to_string(np) + " points)");
  SolverOptions sopt;
  sopt.kind = SolverKind::ti;
  if (!settings.front_chords) sopt.chords.clearance = 0;
  Surface cloud;
  cloud.V = P;
  out.map = ag_map(cloud, speed, std::move(nb), out.sources, sopt);
  out.seconds.add_solve(out.map.stats);
  mj["speed"] = speed_report;
  report_solve(mj, out.map);
  return out;
}

BakeResult bake_points(const BakeSettings& settings, const ProgressCallback& progress) {
  auto say = [&](const std::string& stage, double f) {
    if (progress) progress(stage, f);
  };
  check_cloud_settings(settings);
  const auto t_total = Clock::now();
  BakeResult result;
  nlohmann::json& report = result.report;
  start_report(report, settings);
  report["input_kind"] = is_ply_path(settings.input) ? "ply" : "mesh vertices";
  nlohmann::json& timing = report["seconds"];
  report["meshes"] = nlohmann::json::array();
  StageSeconds seconds;
  seconds.clouds = true;
  nlohmann::json curves_doc = {{"curves", nlohmann::json::array()}};
  int two_sheets = 0, sheet_cloud_points = 0;
  double sheet_h = 0;
  auto add_times = [&](const CloudMap& c) {
    seconds += c.seconds;
    two_sheets += c.two_sheet_points;
    sheet_cloud_points += static_cast<int>(c.normal.rows());
    sheet_h = std::max(sheet_h, c.map.stats.h_max);
  };
  auto finish_timing = [&] {
    warn_two_sheets(settings.input, two_sheets, sheet_cloud_points, sheet_h);  // one line for all clouds
    seconds.write(timing);
  };

  say("load", 0.0);
  auto t = Clock::now();
  OutputFiles files;  // removes what it wrote unless committed
  if (is_ply_path(settings.input)) {
    const PlyAsset ply = load_ply(settings.input);
    timing["load"] = seconds_since(t);
    const int np = static_cast<int>(ply.cloud.P.rows());
    if (settings.source_boundary) throw Error(settings.input + ": --source-boundary: a point cloud has no boundary");
    if (!settings.source_attribute.empty())
      throw Error(settings.input + ": --source-attribute is not read from PLY files; use --source-vertex or --source-point");
    // A point number of --source-vertex or --path-from, checked against the cloud.
    auto point_number = [&](const char* flag, long long i) {
      if (i < 0 || i >= np)
        throw Error(settings.input + ": " + flag + " " + std::to_string(i) + " is out of range (the cloud has " +
                    std::to_string(np) + " points, numbered from 0)");
      return static_cast<int>(i);
    };
    std::vector<int> sources;
    for (long long i : settings.source_vertex) sources.push_back(point_number("--source-vertex", i));
    for (const Eigen::Vector3d& p : settings.source_point) {
      Eigen::Index best = 0;
      (ply.cloud.P.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&best);
      sources.push_back(static_cast<int>(best));
    }
    if (sources.empty() && !settings.source_per_part)
      throw Error(settings.input + ": no source given (--source-vertex, --source-point or --source-per-part)");
    std::vector<int> path_queries;
    for (long long i : settings.path_from) path_queries.push_back(point_number("--path-from", i));
    say("solve", 0.1);
    const CloudMap c = cloud_ag_map(ply.cloud.P, ply.cloud.N, sources, settings, settings.input);
    add_times(c);
    nlohmann::json mj = c.report;
    mj["name"] = std::filesystem::path(settings.input).stem().string();
    if (wants_curves(settings)) {
      // A PLY holds no polylines: the curves go to --curves-json only (check_cloud_curves).
      say("curves", 0.8);
      const auto t_curves = Clock::now();
      std::vector<CurveSet> sets;
      collect_curves(cloud_curves(settings, ply.cloud.P, c, c.sources, path_queries, mj["curves"]), 0, mj["name"].get<std::string>(), sets,
                     curves_doc);
      seconds.extract += seconds_since(t_curves);
    }
    mj["mesh"] = 0;
    mj["vertices"] = np;
    mj["welded_vertices"] = np;
    mj["triangles"] = 0;
    mj["sources"] = c.sources.size();
    const Coverage coverage = map_coverage("cloud '" + mj["name"].get<std::string>() + "'", c.map.distance, &c.parts);
    report_coverage(mj, coverage);
    report["meshes"].push_back(mj);
    finish_timing();
    warn_unreached(settings.input, {coverage}, report);

    say("write", 0.9);
    t = Clock::now();
    const std::vector<double>& u = c.map.distance;
    if (!settings.dump_values.empty()) files.write_text(settings.dump_values, dump_values_text(u, settings.unreached_value));
    if (!settings.curves_json.empty()) files.write_text(settings.curves_json, curves_doc.dump(1) + "\n");
    std::vector<PlyProperty> props;
    props.push_back({"ag_distance", u});
    // ASCII PLY has no NaN that readers agree on (CGAL's, and so agmap's own, refuses "nan"): an
    // ASCII output stores -1 for unreached points even with --unreached-value nan; ag_reached = 0
    // marks them either way.
    const double unreached = std::isfinite(settings.unreached_value) || ply.binary ? settings.unreached_value : -1.0;
    for (double& x : props.back().values)
      if (!std::isfinite(x)) x = unreached;
    std::vector<double> reached(u.size());
    for (size_t i = 0; i < u.size(); ++i) reached[i] = std::isfinite(u[i]) ? 1.0 : 0.0;
    props.push_back({"ag_reached", reached});
    if (settings.write_curvature) {
      std::vector<double> kmin(np), kmax(np);
      for (int i = 0; i < np; ++i) kmin[i] = c.curvature(i, 0), kmax[i] = c.curvature(i, 1);
      props.push_back({"ag_kmin", kmin});
      props.push_back({"ag_kmax", kmax});
    }
    if (settings.direction_attribute)
      for (int d = 0; d < 3; ++d) {
        std::vector<double> comp(np);
        for (int i = 0; i < np; ++i) comp[i] = c.map.direction(i, d);
        props.push_back({std::string("ag_direction_") + "xyz"[d], comp});
      }
    files.write_with(settings.output, [&](const std::string& path) { write_ply(ply, props, path); });
  } else {
    // --as-points: each mesh's welded vertices as a cloud, the glTF written as bake writes it.
    LoadOptions load_options;
    load_options.weld_tolerance = settings.weld_tolerance;
    const Asset asset = load_asset(settings.input, load_options);
    timing["load"] = seconds_since(t);
    // The file's POINTS primitives are clouds already and are baked as bake does for mixed
    // files (gltf_clouds.h); --as-points turns its triangle meshes into clouds as well.
    const std::vector<GltfCloud> clouds =
        asset.point_primitives.empty() ? std::vector<GltfCloud>{} : gltf_clouds(asset, settings.point_clouds, settings.input);
    const SourceSets sources = resolve_sources(asset, settings, clouds.empty() ? nullptr : &clouds);
    const PathQueries queries = resolve_path_queries(asset, settings, sources, clouds);
    const std::vector<std::vector<int>>& path_queries = queries.per_mesh;
    std::vector<MeshOutputs> outputs(asset.meshes.size());
    std::vector<std::vector<double>> distances(asset.meshes.size());
    std::vector<Coverage> coverage;
    for (size_t m = 0; m < asset.meshes.size(); ++m) {
      const MeshSurface& mesh = asset.meshes[m];
      const int nv = static_cast<int>(mesh.surface.V.rows());
      std::vector<double>& u = distances[m];
      u.assign(nv, std::numeric_limits<double>::infinity());
      nlohmann::json mj;
      const std::string label = "mesh '" + mesh.name + "'";
      size_t source_count = sources.per_mesh[m].size();
      if (!sources.per_mesh[m].empty() || settings.source_per_part) {
        say("solve", 0.1 + 0.8 * m / asset.meshes.size());
        CloudMap c = cloud_ag_map(mesh.surface.V, RowMatrixX3d(), sources.per_mesh[m], settings,
                                  settings.input + " (" + mesh.name + ")");
        add_times(c);
        u = c.map.distance;
        mj = c.report;
        source_count = c.sources.size();
        coverage.push_back(map_coverage(label, u, &c.parts));
        if (wants_curves(settings)) {
          say("curves", 0.1 + 0.8 * (m + 0.5) / asset.meshes.size());
          const auto t_curves = Clock::now();
          collect_curves(cloud_curves(settings, mesh.surface.V, c, c.sources, path_queries[m], mj["curves"]),
                         static_cast<int>(m), mesh.name, outputs[m].curves, curves_doc);
          seconds.extract += seconds_since(t_curves);
        }
        if (settings.write_curvature) {
          VertexAttribute kmin{"_AG_KMIN", 1, false, {}}, kmax{"_AG_KMAX", 1, false, {}};
          for (int v = 0; v < nv; ++v) kmin.values.push_back(c.curvature(v, 0)), kmax.values.push_back(c.curvature(v, 1));
          outputs[m].attributes.push_back(std::move(kmin));
          outputs[m].attributes.push_back(std::move(kmax));
        }
        if (settings.direction_attribute) {
          VertexAttribute dir{"_AG_DIRECTION", 3, false, {}};
          dir.values.assign(c.map.direction.data(), c.map.direction.data() + c.map.direction.size());
          outputs[m].attributes.push_back(std::move(dir));
        }
      } else {
        int reached = 0;
        mj["reached_vertices"] = reached;
        mj["max_distance"] = 0.0;
        coverage.push_back(map_coverage(label, u, nullptr));  // no neighbourhoods, so no parts
      }
      mj["name"] = mesh.name;
      mj["mesh"] = mesh.mesh;
      mj["vertices"] = mesh.stats.input_vertices;
      mj["welded_vertices"] = mesh.stats.welded_vertices;
      mj["triangles"] = 0;  // ignored: the vertices are solved as a cloud
      mj["sources"] = source_count;
      report_coverage(mj, coverage.back());
      VertexAttribute dist{"_AG_DISTANCE", 1, false, u};
      VertexAttribute reach{"_AG_REACHED", 1, true, std::vector<double>(u.size(), 0.0)};
      for (size_t v = 0; v < u.size(); ++v) reach.values[v] = std::isfinite(u[v]) ? 1.0 : 0.0;
      outputs[m].attributes.insert(outputs[m].attributes.begin(), {std::move(dist), std::move(reach)});
      report["meshes"].push_back(mj);
    }
    GltfCloudsBake cloud_bake;
    if (!clouds.empty()) {
      cloud_bake = bake_gltf_clouds(settings, asset, clouds, sources.per_cloud, queries.per_cloud, progress);
      for (auto& entry : cloud_bake.curves_json) curves_doc["curves"].push_back(std::move(entry));
      for (auto& entry : cloud_bake.report) report["meshes"].push_back(std::move(entry));
      seconds += cloud_bake.seconds;
    }
    finish_timing();  // warns for the meshes' clouds; bake_gltf_clouds warned for its own
    two_sheets += cloud_bake.two_sheet_points;
    coverage.insert(coverage.end(), cloud_bake.coverage.begin(), cloud_bake.coverage.end());
    warn_unreached(settings.input, coverage, report);
    say("write", 0.9);
    t = Clock::now();
    if (!settings.dump_values.empty())
      files.write_text(settings.dump_values, dump_values_text(asset, distances, settings.unreached_value) + dump_values_text(cloud_bake.values, settings.unreached_value));
    if (!settings.curves_json.empty()) files.write_text(settings.curves_json, curves_doc.dump(1) + "\n");
    WriteOptions write_options;
    set_provenance(write_options, settings);
    write_options.points = std::move(cloud_bake.outputs);
    write_options.point_curves = std::move(cloud_bake.curves);
    files.write_with(settings.output, [&](const std::string& path) { write_asset(asset, outputs, path, write_options); });
  }
  report["two_sheet_points"] = two_sheets;
  result.written = finish_report(report, settings, seconds_since(t), seconds_since(t_total), files);
  say("done", 1.0);
  return result;
}

}  // namespace agmap

namespace agmap {

BakeResult bake_gltf_points(const BakeSettings& settings, const Asset& asset, double load_seconds,
                            const ProgressCallback& progress) {
  auto say = [&](const std::string& stage, double f) {
    if (progress) progress(stage, f);
  };
  check_cloud_settings(settings);
  const auto t_total = Clock::now();
  BakeResult result;
  nlohmann::json& report = result.report;
  start_report(report, settings);
  report["input_kind"] = "gltf points";
  nlohmann::json& timing = report["seconds"];
  timing["load"] = load_seconds;
  report["meshes"] = nlohmann::json::array();
  if (settings.source_boundary) throw Error(settings.input + ": --source-boundary: a point cloud has no boundary");

  // Clouds by --point-clouds (gltf_clouds.h); sources in the asset's numbering (points after the
  // triangle vertices, of which a points-only asset has none).
  const std::vector<GltfCloud> clouds = gltf_clouds(asset, settings.point_clouds, settings.input);
  const SourceSets sources = resolve_sources(asset, settings, &clouds);
  const PathQueries queries = resolve_path_queries(asset, settings, sources, clouds);
  GltfCloudsBake baked = bake_gltf_clouds(settings, asset, clouds, sources.per_cloud, queries.per_cloud, progress);
  report["meshes"] = std::move(baked.report);
  baked.seconds.write(timing);
  warn_unreached(settings.input, baked.coverage, report);
  const int two_sheets = baked.two_sheet_points;
  const std::vector<double>& all_values = baked.values;
  WriteOptions write_options;
  write_options.points = std::move(baked.outputs);
  write_options.point_curves = std::move(baked.curves);

  say("write", 0.9);
  const auto t = Clock::now();
  OutputFiles files;  // removes what it wrote unless committed
  if (!settings.dump_values.empty()) files.write_text(settings.dump_values, dump_values_text(all_values, settings.unreached_value));
  if (!settings.curves_json.empty())
    files.write_text(settings.curves_json, nlohmann::json({{"curves", baked.curves_json}}).dump(1) + "\n");
  set_provenance(write_options, settings);
  files.write_with(settings.output, [&](const std::string& path) { write_asset(asset, {}, path, write_options); });
  report["two_sheet_points"] = two_sheets;
  result.written = finish_report(report, settings, seconds_since(t), seconds_since(t_total) + load_seconds, files);
  say("done", 1.0);
  return result;
}

}  // namespace agmap
