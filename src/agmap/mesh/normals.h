// Vertex normals for tangent planes: the solver projects onto them (eq. 5) and the speed frames
// are built on them, so they must agree in orientation across each connected component.
#pragma once
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

// surface: V #V x 3, F #F x 3. Returns #V x 3 unit normals, each the angle-weighted sum of its
// faces' unit normals (area-weighted where a corner angle degenerates), with the faces first
// oriented consistently across shared edges component by component (a face whose winding
// disagrees with its neighbour's is counted flipped). Each component keeps the orientation that
// makes its signed volume positive when closed, or that most of its input faces already had by
// area when open. Vertices in no face (or only in zero-area faces) get (0, 0, 1).
// reversed: when given, receives reversed_faces(surface) below, the orientation the normals are
// built on (a bake needs both, and the orientation is most of the normals' cost).
// Throws agmap::Error if F indexes outside V.
RowMatrixX3d vertex_normals(const Surface& surface, std::vector<signed char>* reversed = nullptr);

// Face f's normal, |result| = 2 * area, from its corners rotated to start at the smallest vertex
// index: the same numbers, negated exactly, for the face wound the other way, (a, c, b) or
// (c, b, a). vertex_normals and the curvature fit (geometry/curvature.cpp) sum these, so that
// which faces an input winds the other way changes no bit of either.
Eigen::Vector3d winding_free_normal(const Surface& surface, int f);

// The face orientation vertex_normals uses: #F entries, 1 where face f is taken reversed (its
// winding disagrees with its component's, or the whole component is turned round as above), else
// 0. It depends on the input's winding only through an open component's majority by area.
// Throws agmap::Error if F indexes outside V.
std::vector<signed char> reversed_faces(const Surface& surface);

}  // namespace agmap
