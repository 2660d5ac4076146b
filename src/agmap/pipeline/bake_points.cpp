#include "agmap/pipeline/bake_points.h"

#include <malloc.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>

#include "agmap/error.h"
#include "agmap/io/asset.h"
#include "agmap/io/point_cloud.h"
#include "agmap/pipeline/cloud_curves.h"
#include "agmap/pipeline/curves.h"
#include "agmap/pipeline/gltf_clouds.h"
#include "agmap/pipeline/options.h"
#include "agmap/pipeline/outputs.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/sources.h"
#include "agmap/solver/cloud_ag_map.h"

namespace agmap {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool is_ply_path(const std::string& path) { return lower_extension(path) == ".ply"; }

NeighbourhoodOptions neighbourhood_options(const BakeSettings& settings) {
  NeighbourhoodOptions o;
  o.sigma = settings.sigma;
  o.target_count = settings.neighbors;
  o.per_vertex = !settings.global_h;
  return o;
}

CloudSolveOptions cloud_solve_options(const BakeSettings& settings) {
  CloudSolveOptions o;
  o.metric = settings.metric;
  o.frame_axis = settings.frame_axis;
  o.curvature.B = settings.B;
  o.curvature.anisotropy = settings.anisotropy;
  o.fit_curvature = settings.write_curvature;
  o.neighbourhood = neighbourhood_options(settings);
  o.front_chords = settings.front_chords;
  o.near_front = settings.near_front;
  return o;
}

CloudMap cloud_ag_map(const RowMatrixX3d& P, const RowMatrixX3d& N, const std::vector<int>& sources,
                      const BakeSettings& settings, const std::string& name,
                      const std::function<void(double)>& solve_progress) {
  if (settings.solver == SolverKind::ts)
    throw Error(name + ": --solver ts needs triangles; a point cloud has none");
  CloudSolveOptions options = cloud_solve_options(settings);
  options.progress = solve_progress;
  CloudMap out;
  CloudGeometry g;
  try {
    g = cloud_geometry(P, N, options);
  } catch (const Error& e) {
    throw Error(name + ": " + e.what());
  }
  out.seconds.clouds = true;
  out.seconds.neighbourhoods = g.neighbourhood_seconds;
  out.seconds.normals = g.normal_seconds;
  out.seconds.speed = g.speed_seconds;
  out.parts = cloud_parts(g.neighbourhoods);
  out.sources = sources;
  if (settings.source_per_part) {
    std::optional<Eigen::Vector3d> point;
    if (!settings.source_point.empty()) point = settings.source_point.front();
    add_part_sources(out.parts, P, point, out.sources);
  }
  out.normal = g.normal;
  out.normals_estimated = g.normals_estimated;
  out.two_sheet_points = g.two_sheet_points;
  CloudReport& cloud = out.report.cloud.emplace();
  cloud.normals_estimated = g.normals_estimated;
  cloud.normal_parts = g.normal_parts;
  cloud.unoriented_normals = g.unoriented_normals;
  cloud.two_sheet_points = g.two_sheet_points;
  SpeedReport& speed = out.report.speed.emplace();
  speed.metric = settings.metric;
  if (settings.metric == Metric::l1) speed.frame_axis = settings.frame_axis;
  if (settings.metric == Metric::curvature || settings.metric == Metric::curvature_variation)
    speed.curvature = g.speed.stats;
  out.curvature = g.speed.curvature;
  out.curvature_direction = g.speed.curvature_direction;
#ifdef __GLIBC__
  // As a mesh bake does before its solve (part.cpp): the neighbourhood searches and the normal
  // and curvature fits freed their scratch into glibc's heap, which keeps those pages resident
  // through the solve. 100K-point cloud (random sphere --as-points, f1): resident 247 -> 87 MB
  // here and ~120 MB through the solve instead of 247; the peak (247 MB, reached before this
  // point) is unchanged (session 9).
  malloc_trim(0);
#endif
  try {
    out.map = cloud_ag_map(g, out.sources, options);
  } catch (const Error& e) {
    throw Error(name + ": " + e.what());
  }
  out.seconds.add_solve(out.map.stats);
  out.report.solve = out.map.stats;
  set_reach(out.report, out.map.distance);
  return out;
}

}  // namespace agmap
