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
#include "agmap/pipeline/outputs.h"
#include "agmap/pipeline/report.h"
#include "agmap/pipeline/sources.h"
#include "agmap/speed/basic.h"
#include "agmap/speed/curvature_speed.h"

namespace agmap {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

bool is_ply_path(const std::string& path) { return lower_extension(path) == ".ply"; }

CloudMap cloud_ag_map(const RowMatrixX3d& P, const RowMatrixX3d& N, const std::vector<int>& sources,
                      const BakeSettings& settings, const std::string& name) {
  const int np = static_cast<int>(P.rows());
  if (np < 3)
    throw Error(name + ": a point cloud needs at least 3 points, got " + std::to_string(np));
  if (N.rows() != 0 && N.rows() != np)
    throw Error(name + ": " + std::to_string(N.rows()) + " normals for " + std::to_string(np) +
                " points");
  if (settings.solver == SolverKind::ts)
    throw Error(name + ": --solver ts needs triangles; a point cloud has none");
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
  const bool curved =
      settings.metric == Metric::curvature || settings.metric == Metric::curvature_variation;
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
    out.curvature_direction = curv.e2;
    if (curved) {
      // B is relative to the cloud's bounding-box diagonal, as a mesh's to its own.
      const double L = np > 0 ? (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm() : 0.0;
      CurvatureSpeedOptions copt;
      copt.B = settings.B;
      copt.anisotropy = settings.anisotropy;
      CurvatureSpeedStats stats;
      try {
        speed = settings.metric == Metric::curvature
                    ? curvature_speed(curv, L, copt, &stats)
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
      throw Error(name + ": source point " + std::to_string(s) +
                  " is out of range (the cloud has " + std::to_string(np) + " points)");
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

}  // namespace agmap
