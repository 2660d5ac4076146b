// Vertex normals for tangent planes: the solver projects onto them (eq. 5) and the speed frames
// are built on them, so they must agree in orientation across each connected component.
#pragma once
#include "agmap/mesh/surface.h"

namespace agmap {

// surface: V #V x 3, F #F x 3. Returns #V x 3 unit normals, each the angle-weighted sum of its
// faces' unit normals (area-weighted where a corner angle degenerates), with the faces first
// oriented consistently across shared edges component by component (a face whose winding
// disagrees with its neighbour's is counted flipped). Each component keeps the orientation that
// makes its signed volume positive when closed, or that most of its input faces already had by
// area when open. Vertices in no face (or only in zero-area faces) get (0, 0, 1).
// Throws agmap::Error if F indexes outside V.
RowMatrixX3d vertex_normals(const Surface& surface);

}  // namespace agmap
