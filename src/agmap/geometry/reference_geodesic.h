// Reference geodesic distances to check the solver against: the exact polyhedral geodesic distance
// (CGAL's Surface_mesh_shortest_path, Xin and Wang's exact method) and CGAL's heat method
// (Heat_method_3, Crane et al.), the usual fast approximation, whose error is the bar TI must meet.
#pragma once
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

// Exact distance along the polyhedral surface from each vertex to its nearest source vertex.
// surface: a manifold triangle mesh (boundaries allowed); sources: vertex ids (duplicates allowed).
// Returns #V distances; +inf on vertices in components without a source and on vertices that no
// face references. Throws agmap::Error on an empty or out-of-range source list or a non-manifold
// mesh.
std::vector<double> exact_geodesic_distance(const Surface& surface,
                                            const std::vector<int>& sources);

struct HeatMethodOptions {
  // Intrinsic Delaunay retriangulation before the Laplacian: robust on skinny triangles.
  bool intrinsic_delaunay = true;
};

// CGAL's heat-method distance from the sources, with the same inputs, outputs and errors as
// exact_geodesic_distance. Each component holding a source is solved on its own, since the heat
// method's Poisson solve needs a connected mesh.
std::vector<double> heat_method_distance(const Surface& surface, const std::vector<int>& sources,
                                         const HeatMethodOptions& options = {});

}  // namespace agmap
