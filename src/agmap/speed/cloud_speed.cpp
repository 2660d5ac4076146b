#include "agmap/speed/cloud_speed.h"

#include <cmath>

#include "agmap/geometry/curvature.h"
#include "agmap/geometry/point_normals.h"
#include "agmap/mesh/point_neighbourhood.h"
#include "agmap/speed/basic.h"

namespace agmap {

CloudSpeed cloud_speed(const RowMatrixX3d& P, const RowMatrixX3d& normal,
                       const Neighbourhoods& neighbourhoods, Metric metric, int frame_axis,
                       const CurvatureSpeedOptions& options, bool fit_curvature) {
  const int np = static_cast<int>(P.rows());
  CloudSpeed out;
  SpeedField& speed = out.field;
  speed.metric = metric;
  speed.normal = normal;
  const bool curved = metric == Metric::curvature || metric == Metric::curvature_variation;
  if (!curved)
    axis_tangent_frames(normal, metric == Metric::l1 ? frame_axis : 0, speed.e1, speed.e2);
  if (metric == Metric::euclidean) {
    speed.f_min = speed.f_max = 1.0;
  } else if (metric == Metric::l1) {
    speed.f_min = 1.0 / std::sqrt(2.0);  // as l1_speed: 1 / (|a1| + |a2|) over unit a
    speed.f_max = 1.0;
  }
  if (!curved && !fit_curvature) return out;
  Surface cloud;
  cloud.V = P;
  const Adjacency graph = neighbourhood_graph(neighbourhoods, 12);
  Curvature curv = curvature(cloud, graph, neighbourhoods);
  align_curvature(curv, normal);
  out.curvature.setZero(np, 3);
  out.curvature.col(0) = curv.k_min;
  out.curvature.col(1) = curv.k_max;
  if (curved) {
    // curvature_speed takes its length scale from the vertices faces use: every point gets a
    // degenerate face (v, v, v) for that purpose alone.
    Surface scaled;
    scaled.V = P;
    scaled.F.resize(np, 3);
    for (int v = 0; v < np; ++v) scaled.F.row(v).setConstant(v);
    speed = metric == Metric::curvature
                ? curvature_speed(scaled, curv, options, &out.stats)
                : curvature_variation_speed(scaled, curv, options, &out.stats);
  }
  return out;
}

}  // namespace agmap
