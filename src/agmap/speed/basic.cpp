// euclidean and l1 speed fields (see basic.h).
#include "agmap/speed/basic.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "agmap/error.h"
#include "agmap/mesh/normals.h"

namespace agmap {

void axis_tangent_frames(const RowMatrixX3d& normal, int axis, RowMatrixX3d& e1, RowMatrixX3d& e2) {
  if (axis < 0 || axis > 2)
    throw Error("speed: frame axis must be 0, 1 or 2 (x, y, z), got " + std::to_string(axis));
  const int nv = static_cast<int>(normal.rows());
  e1.resize(nv, 3);
  e2.resize(nv, 3);
  for (int v = 0; v < nv; ++v) {
    const Eigen::Vector3d n = normal.row(v);
    int ax = axis;
    // A normal within about 0.08 degrees of the axis leaves too short a projection to normalise
    // stably; the next axis is perpendicular enough there.
    if (std::abs(n(ax)) > 1 - 1e-6) ax = (ax + 1) % 3;
    Eigen::Vector3d t = Eigen::Vector3d::Unit(ax) - n(ax) * n;
    t.normalize();
    e1.row(v) = t.transpose();
    e2.row(v) = n.cross(t).transpose();
  }
}

SpeedField euclidean_speed(const RowMatrixX3d& normal) {
  SpeedField field;
  field.metric = Metric::euclidean;
  field.normal = normal;
  axis_tangent_frames(field.normal, 0, field.e1, field.e2);
  field.f_min = field.f_max = 1.0;
  return field;
}

SpeedField euclidean_speed(const Surface& surface) {
  return euclidean_speed(vertex_normals(surface));
}

SpeedField l1_speed(const Surface& surface, int axis) {
  return l1_speed(vertex_normals(surface), axis);
}

SpeedField l1_speed(const RowMatrixX3d& normal, int axis) {
  if (axis < 0 || axis > 2)
    throw Error("speed: frame axis must be 0, 1 or 2 (x, y, z), got " + std::to_string(axis));
  SpeedField field;
  field.metric = Metric::l1;
  field.normal = normal;
  axis_tangent_frames(field.normal, axis, field.e1, field.e2);
  // 1 / (|a1| + |a2|) over unit a: 1 on the axes, 1/sqrt(2) on the diagonals (eq. 3 bounds).
  field.f_min = 1.0 / std::sqrt(2.0);
  field.f_max = 1.0;
  return field;
}

}  // namespace agmap
