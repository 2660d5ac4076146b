// How far a UV layout is from an isometry of the surface, and how much of the square it uses.
#pragma once
#include <Eigen/Core>

#include "agmap/mesh/surface.h"

namespace agmap {

struct UVDistortion {
  // Sander et al. 2001, "Texture mapping progressive meshes": the Jacobian of UV -> surface has
  // singular values G >= g per triangle, measured after scaling the UVs so that their total
  // area equals the surface's (so a uniform scale is no distortion).
  double stretch_l2 = 0;   // sqrt(sum A_f (G^2 + g^2) / 2 / sum A_f); 1 for an isometry
  double stretch_max = 0;  // max over triangles of G (L-infinity stretch)
  double area_mean = 0;    // area-weighted mean of max(G g, 1 / (G g)); 1: area kept
  double area_max = 0;
  double angle_mean = 0;  // area-weighted mean of G / g (conformal ratio); 1: angles kept
  double angle_max = 0;
  double square_use = 0;  // total UV area of the triangles / area of the unit square
  int flipped = 0;        // triangles whose orientation in (u, 1 - v) is negative
  int degenerate = 0;     // zero UV or surface area: left out of the measures
};

// In: a surface (#V x 3, #F x 3) and corner_uv (3*#F x 2, glTF convention). Orientation: a
// triangle counter-clockwise on the surface should be counter-clockwise in the picture of the
// texture (u right, v down as displayed), i.e. positive area in (u, 1 - v); others are flipped.
UVDistortion uv_distortion(const Surface& surface, const Eigen::MatrixX2d& corner_uv);

}  // namespace agmap
