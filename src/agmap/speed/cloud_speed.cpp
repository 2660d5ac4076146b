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
  const bool curved = metric == Metric::curvature || metric == Metric::curvature_variation;
  if (metric == Metric::euclidean) out.field = euclidean_speed(normal);
  if (metric == Metric::l1) out.field = l1_speed(normal, frame_axis);
  if (!curved && !fit_curvature) return out;
  Surface cloud;
  cloud.V = P;
  const Adjacency graph = neighbourhood_graph(neighbourhoods, 12);
  Curvature curv = curvature(cloud, graph, neighbourhoods);
  align_curvature(curv, normal);
  out.curvature.setZero(np, 3);
  out.curvature.col(0) = curv.k_min;
  out.curvature.col(1) = curv.k_max;
  out.curvature_direction = curv.e2;
  if (curved) {
    // B is relative to the cloud's bounding-box diagonal, as a mesh's to its own.
    const double L = (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
    out.field = metric == Metric::curvature
                    ? curvature_speed(curv, L, options, &out.stats)
                    : curvature_variation_speed(curv, L, options, &out.stats);
  }
  return out;
}

}  // namespace agmap
