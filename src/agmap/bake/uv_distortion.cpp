// Per-triangle Jacobians of the UV -> surface map and their singular values.
#include "agmap/bake/uv_distortion.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "agmap/error.h"

namespace agmap {

UVDistortion uv_distortion(const Surface& surface, const Eigen::MatrixX2d& corner_uv) {
  const int nf = static_cast<int>(surface.F.rows());
  if (corner_uv.rows() != 3 * static_cast<Eigen::Index>(nf))
    throw Error("uv_distortion: " + std::to_string(corner_uv.rows()) + " corner UVs for " +
                std::to_string(nf) + " faces (need 3 per face)");
  UVDistortion d;
  struct Face {
    double area3 = 0, area2 = 0, G = 0, g = 0;
  };
  std::vector<Face> faces(nf);
  double total3 = 0, total2 = 0;
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = surface.V.row(surface.F(f, 0)), b = surface.V.row(surface.F(f, 1)),
                          c = surface.V.row(surface.F(f, 2));
    const Eigen::Vector3d e1 = b - a, e2 = c - a, n = e1.cross(e2);
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k)
      p[k] = Eigen::Vector2d(corner_uv(3 * f + k, 0), 1.0 - corner_uv(3 * f + k, 1));
    Eigen::Matrix2d P;
    P << p[1] - p[0], p[2] - p[0];
    const double area2 = 0.5 * P.determinant(), area3 = 0.5 * n.norm();
    if (std::abs(area2) < 1e-300 || area3 < 1e-300 || !std::isfinite(area2)) {
      ++d.degenerate;
      continue;
    }
    if (area2 < 0) ++d.flipped;
    // The triangle in its own plane: q0 = 0, q1 = (|e1|, 0), q2 in the frame (e1, n x e1).
    const Eigen::Vector3d x = e1.normalized(), y = n.normalized().cross(x);
    Eigen::Matrix2d Q;
    Q << e1.norm(), e2.dot(x), 0.0, e2.dot(y);
    const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(Q * P.inverse()).singularValues();
    faces[f] = {area3, std::abs(area2), s[0], s[1]};
    total3 += area3;
    total2 += std::abs(area2);
  }
  d.square_use = total2;
  if (total3 <= 0) return d;
  // UVs scaled by sqrt(total3 / total2) make the areas equal; the Jacobian scales inversely.
  const double k = std::sqrt(total2 / total3);
  double l2 = 0, area_sum = 0, angle_sum = 0;
  for (const Face& f : faces) {
    if (f.area3 == 0) continue;
    const double G = f.G * k, g = f.g * k;
    l2 += f.area3 * 0.5 * (G * G + g * g);
    d.stretch_max = std::max(d.stretch_max, G);
    const double area_ratio = std::max(G * g, 1.0 / (G * g));
    area_sum += f.area3 * area_ratio;
    d.area_max = std::max(d.area_max, area_ratio);
    const double angle = g > 0 ? G / g : std::numeric_limits<double>::infinity();
    angle_sum += f.area3 * angle;
    d.angle_max = std::max(d.angle_max, angle);
  }
  d.stretch_l2 = std::sqrt(l2 / total3);
  d.area_mean = area_sum / total3;
  d.angle_mean = angle_sum / total3;
  return d;
}

}  // namespace agmap
