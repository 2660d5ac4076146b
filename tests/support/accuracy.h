// Error measures the validation tests share (the paper's mean relative error, Section 6.1).
#pragma once
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap::test {

// Mean of |u - exact| / exact over the vertices with exact > 0; a test assertion fails when any
// vertex of u is unreached (not finite).
double mean_relative_error(const std::vector<double>& u, const std::vector<double>& exact);

// The paper's Section 6.1 plane: `count` points of the unit square (geometry/sampled_surfaces.h,
// seed 1), Delaunay-triangulated.
Surface random_plane(int count = 3000);

// n uniformly random points of the sphere of radius r about the origin (normal deviates,
// normalized; clusters and gaps included, as scans have), as #n x 3.
RowMatrixX3d sphere_points(int n, double r, unsigned seed);

// The vertex of V nearest to (x, y, z).
int nearest_vertex(const RowMatrixX3d& V, double x, double y, double z);

}  // namespace agmap::test
