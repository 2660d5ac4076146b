// Euclidean neighbourhoods of a point cloud (paper Section 6.4): the neighbour determination of
// eq. (4) with straight-line instead of geodesic distance, found with a k-d tree (nanoflann), so
// the TI solver can run on points without any triangulation. Also the symmetric k-nearest graph
// the normal orientation and the curvature fit walk on.
#pragma once
#include <vector>

#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/surface.h"

namespace agmap {

// points: #P x 3 positions. For every point i, s_i is the distance to its (n_i - 1)-th nearest
// other point (n_i = options.target_count counts i itself, as geodesic_neighbourhoods does), h_i =
// sigma * sqrt(pi s_i^2 / n_i) (eq. 4), and the row holds every other point within h_i, nearest
// first, at most options.max_count of them. options.per_vertex = false gathers every row to
// h = max_i h_i. options.edge_paths is ignored (a cloud has no edges). Same Neighbourhoods layout
// as geodesic_neighbourhoods; a cloud of fewer than n_i points uses all of them for s_i. Rows are
// computed in parallel; the result does not depend on the number of threads. Non-finite
// coordinates or bad options throw agmap::Error.
Neighbourhoods point_neighbourhoods(const RowMatrixX3d& points,
                                    const NeighbourhoodOptions& options = {});

// The k nearest other points of every point (#P rows of at most k ids, nearest first), by a k-d
// tree; fewer where the cloud has fewer points.
std::vector<std::vector<int>> nearest_points(const RowMatrixX3d& points, int k);

// A symmetric graph from the first k entries of each neighbourhood row (i ~ j when either is
// among the other's k nearest), as an Adjacency (sorted rows, no self): what the curvature fit
// grows sparse rows along and its normal orientation walks on, where a mesh would give its edges.
Adjacency neighbourhood_graph(const Neighbourhoods& neighbourhoods, int k);

}  // namespace agmap
