#include "agmap/solver/cloud_ag_map.h"

#include <chrono>
#include <string>
#include <utility>

#include "agmap/error.h"
#include "agmap/geometry/point_normals.h"
#include "agmap/geometry/sheets.h"
#include "agmap/mesh/point_neighbourhood.h"

namespace agmap {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

CloudGeometry cloud_geometry(const RowMatrixX3d& P, const RowMatrixX3d& N,
                             const CloudSolveOptions& options) {
  const int np = static_cast<int>(P.rows());
  if (np < 3) throw Error("a point cloud needs at least 3 points, got " + std::to_string(np));
  if (N.rows() != 0 && N.rows() != np)
    throw Error(std::to_string(N.rows()) + " normals for " + std::to_string(np) + " points");
  CloudGeometry g;
  g.points = P;

  auto t = Clock::now();
  NeighbourhoodOptions nopt = options.neighbourhood;
  nopt.keep_distance = false;  // the solver reads none
  g.neighbourhoods = point_neighbourhoods(P, nopt);
  g.neighbourhood_seconds = seconds_since(t);

  t = Clock::now();
  if (N.rows() == np) {
    g.normal = N;
  } else {
    PointNormals pn = point_normals(P);
    g.normal = std::move(pn.normal);
    g.normals_estimated = true;
    g.normal_parts = pn.parts;
    g.unoriented_normals = pn.unoriented;
  }
  g.normal_seconds = seconds_since(t);
  g.two_sheet_points = two_sheet_points(P, g.normal, g.neighbourhoods).count;

  t = Clock::now();
  g.speed = cloud_speed(P, g.normal, g.neighbourhoods, options.metric, options.frame_axis,
                        options.curvature, options.fit_curvature);
  g.speed_seconds = seconds_since(t);
  return g;
}

AGMap cloud_ag_map(CloudGeometry& geometry, const std::vector<int>& sources,
                   const CloudSolveOptions& options) {
  const int np = static_cast<int>(geometry.points.rows());
  for (int s : sources)
    if (s < 0 || s >= np)
      throw Error("source point " + std::to_string(s) + " is out of range (the cloud has " +
                  std::to_string(np) + " points)");
  SolverOptions sopt;
  sopt.kind = SolverKind::ti;
  sopt.front_chords = options.front_chords;
  sopt.near_front = options.near_front;
  sopt.progress = options.progress;
  Surface cloud;
  cloud.V = geometry.points;
  return ag_map(cloud, geometry.speed.field, std::move(geometry.neighbourhoods), sources, sopt);
}

}  // namespace agmap
