// The two analytic speeds: euclidean (f = 1, the isotropic geodesic) and l1
// (f = 1 / (|a.e1| + |a.e2|), whose exact map on a plane is |dx| + |dy|: the paper's Fig. 7).
#pragma once
#include "agmap/mesh/surface.h"
#include "agmap/speed/speed.h"

namespace agmap {

// Tangent frames from a world axis: normal #V x 3 unit normals in, e1 = the projection of world
// axis `axis` (0, 1, 2 = x, y, z) onto each tangent plane, normalised, and e2 = n x e1 out (both
// #V x 3). Where that projection vanishes (|n . axis| > 1 - 1e-6) the next axis (axis + 1) % 3
// is used, so every vertex gets a frame. Throws agmap::Error if axis is not 0, 1 or 2.
void axis_tangent_frames(const RowMatrixX3d& normal, int axis, RowMatrixX3d& e1, RowMatrixX3d& e2);

// f = 1 everywhere, f_min = f_max = 1 (gamma = 1), on #V x 3 unit normals (a mesh's or a
// cloud's); the frame is the x-axis frame (any frame gives the same map).
SpeedField euclidean_speed(const RowMatrixX3d& normal);
// The same with the normals from vertex_normals(surface).
SpeedField euclidean_speed(const Surface& surface);

// The l1 metric in the frame of world axis `axis` (0/1/2 = x/y/z) on #V x 3 unit normals:
// f = 1 / (|a1| + |a2|), which lies in [1/sqrt(2), 1], so gamma = sqrt(2). Throws agmap::Error if
// axis is not 0, 1 or 2.
SpeedField l1_speed(const RowMatrixX3d& normal, int axis = 0);
// The same with the normals from vertex_normals(surface).
SpeedField l1_speed(const Surface& surface, int axis = 0);

}  // namespace agmap
