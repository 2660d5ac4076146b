// An analytic f1-type speed's start, shared by the bench's smooth step (curvature.cpp) and the
// known-answer tests of tests/solver/curvature_maps.cpp: the mesh's euclidean frames, every
// tensor zero, B given; the caller sets N (and f_min, f_max) per vertex.
#pragma once
#include "agmap/speed/basic.h"

namespace agmap::bench {

// surface: #V x 3 positions, #F x 3 triangles. Returns a #V-row field with metric curvature, the
// vertex normals and frames of euclidean_speed(surface), N (#V x 3) and C (#V x 4) zero and
// B_absolute = B_absolute.
inline SpeedField zero_tensor_speed(const Surface& surface, double B_absolute) {
  SpeedField f = euclidean_speed(surface);
  const Eigen::Index nv = surface.V.rows();
  f.metric = Metric::curvature;
  f.N.setZero(nv, 3);
  f.C.setZero(nv, 4);
  f.B_absolute = B_absolute;
  return f;
}

}  // namespace agmap::bench
