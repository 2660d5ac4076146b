// Speed functions f(x, a) (paper eq. 2-3, Section 5) as plain per-vertex data the solver reads.
// A direction a is a unit vector in the tangent plane at a vertex, given by its coordinates
// (a1, a2) in that vertex's tangent frame (e1, e2); the frame and normal are part of the field so
// that the solver projects onto exactly the planes the speed is defined on.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

enum class Metric { euclidean, l1, curvature, curvature_variation };

const char* metric_name(Metric m);
Metric parse_metric(const std::string& name);  // throws agmap::Error on an unknown name

struct SpeedField {
  Metric metric = Metric::euclidean;
  RowMatrixX3d normal;  // #V x 3 unit normals, consistently oriented per component
  RowMatrixX3d e1;      // #V x 3 unit tangent, orthogonal to normal
  RowMatrixX3d e2;      // normal x e1
  // curvature: the second fundamental tensor N (eq. 6) in (e1, e2): N11, N12, N22
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> N;
  // curvature_variation: the derivative tensor C (eq. 8) in (e1, e2): a, b, c, d so that
  // C(a,a,a) = a*x^3 + 3b*x^2*y + 3c*x*y^2 + d*y^3 for a = (x, y)
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> C;
  double B_absolute = 0;        // the B of eqs. (7) and (9) in the mesh's own units
  double f_min = 1, f_max = 1;  // eq. (3) bounds over the whole surface
  double anisotropy() const { return f_max / f_min; }  // gamma = f2 / f1
};

// f(x_v, a) for a = (a1, a2) of unit length in v's frame.
inline double speed(const SpeedField& field, int v, double a1, double a2);

}  // namespace agmap

#include "agmap/speed/speed_inline.h"
