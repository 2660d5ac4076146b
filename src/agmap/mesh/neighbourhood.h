// Geodesic neighbourhoods (paper Section 4.2, "Neighbor determination", eq. 4): for every vertex,
// the vertices within radius h of it. Distances are straight-line distances to the centre, over
// the vertices that the mesh connects to it inside the ball (a local geodesic distance that does
// not depend on the triangulation), or edge-path Dijkstra distances with edge_paths.
//
// Given vertex normals, two refinements make each row a patch on which eq. (5)'s tangent-plane
// chart is accurate (the paper's single h is set by sampling density alone, and the error of the
// chart grows with h over the curvature radius: a smaller sigma is more accurate where the surface
// bends and less where it is flat; tools/bench/README.md, "Measurements behind code choices"):
//   - the row stops short of the nearest neighbour whose normal turns more than max_normal_angle
//     from the centre's, so it reaches about max_normal_angle * R for curvature radius R, but
//     never less than min_sigma spacings nor less than the vertex's longest edge (the row always
//     holds the mesh's one-ring, so the march can always advance where TS's would); radius[v]
//     stays eq. (4)'s h_i, from which an anisotropic speed's near front reaches gamma h_i;
//   - a neighbour whose chord from the centre crosses the mesh boundary (projected to the centre's
//     tangent plane) is dropped: behind a reflex corner of a boundary the straight chord leaves the
//     surface and would shortcut the geodesic, which bends round the corner.
#pragma once
#include <optional>
#include <vector>

#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/surface.h"

namespace agmap {

struct NeighbourhoodOptions {
  int target_count = 64;   // n_i of eq. (4): vertices that define the local sample spacing s_i
  double sigma = 4.0;      // sigma of eq. (4)
  bool per_vertex = true;  // h_i per vertex; false: the paper's single h = max_i h_i
  int max_count = 4096;    // a cap on neighbours per vertex so one bad region cannot exhaust memory
  bool edge_paths = false;    // true: Dijkstra over edge lengths (triangulation-dependent)
  bool keep_distance = true;  // false: leave Neighbourhoods::distance empty (the solver does not
                              // read it; it is 4 bytes per neighbour, a third of the rows' memory)
  // The refinements above; they apply only when normals are passed. 0 turns the shrink off.
  double max_normal_angle = 0.35;  // radians (20 degrees; 10-30 tried in tools/bench/README.md)
  double min_sigma = 1.5;          // the floor of a shrunken h_i, in sample spacings
  bool boundary_visibility = true;
};

struct Neighbourhoods {
  std::vector<int> offsets;     // #V+1 compressed rows
  std::vector<int> index;       // neighbour ids, nearest first, the vertex itself excluded
  std::vector<float> distance;  // distance to each neighbour, as NeighbourhoodOptions says (empty
                                // when NeighbourhoodOptions::keep_distance is false)
  std::vector<double> radius;   // h_i of eq. (4), the radius each row was gathered to (the rows'
                                // refinements may keep only part of that ball)
  std::vector<double> spacing;  // s_i * sqrt(pi / n_i): the local sample spacing estimate
  std::vector<unsigned char> near_boundary;  // #V when rows were cut at the boundary (boundary
                                             // visibility): 1 where the vertex or a row member lies
                                             // on the boundary, so rows there may lack hidden
                                             // neighbours; empty otherwise
  double h_max = 0.0;                        // eq. (4): max_i h_i
  double h_min = 0.0;                        // min_i h_i (the paper's path-tracing step d uses it)
  int count(int v) const { return offsets[v + 1] - offsets[v]; }
  const int* begin(int v) const { return index.data() + offsets[v]; }
  const int* end(int v) const { return index.data() + offsets[v + 1]; }
};

// Rows are computed in parallel; the result does not depend on the number of threads.
// Isolated vertices get empty rows and radius 0. A vertex with edges never has an empty row, and
// is in some other vertex's row: where its own ball (or every ball around it) holds no vertex,
// as at the centre of a coarse fan, its mesh neighbours stand in (neighbourhood.cpp
// join_coarse_fans). normals: #V x 3 unit vertex normals for the
// refinements above, or null for plain eq. (4) balls. With the paper's global h (per_vertex false)
// the refinements are not applied: that mode reproduces the paper.
Neighbourhoods geodesic_neighbourhoods(const Surface& surface, const Adjacency& adjacency,
                                       const NeighbourhoodOptions& options = {},
                                       const RowMatrixX3d* normals = nullptr);

// The same rows, and in `prefix` the rows that geodesic_neighbourhoods(surface, adjacency,
// prefix_options) gives (exactly: same rows, radii and spacings), read off the same best-first
// searches: a search for fewer vertices (the jet fit's nearest 36 against the solver's 64 and
// their ball) pops the same vertices in the same order until it stops, so one gathering serves
// the curvature fit and the solver. Where a row's search stops before the prefix's would (a
// smaller target_count or max_count), that vertex's prefix is searched again on its own; when the
// two differ in edge_paths, or prefix_options has a global h, the prefix is computed separately.
Neighbourhoods geodesic_neighbourhoods(const Surface& surface, const Adjacency& adjacency,
                                       const NeighbourhoodOptions& options,
                                       const RowMatrixX3d* normals,
                                       const NeighbourhoodOptions& prefix_options,
                                       Neighbourhoods& prefix);

// The rows a curvature bake of a mesh needs, from one gathering: the jet fit's, of fit_options
// (geometry/curvature.h fit_neighbourhood_options), and with solver_options the TI solver's too,
// cut by `normals` (#V x 3, the speed field's: vertex_normals), the fit's then read off their
// searches (the prefix form above, exact). Without solver_options (the TS solver has no rows)
// the fit's alone, plain balls.
struct SurfaceRows {
  Neighbourhoods fit;
  std::optional<Neighbourhoods> solver;
};
SurfaceRows surface_rows(const Surface& surface, const Adjacency& adjacency,
                         const NeighbourhoodOptions& fit_options,
                         const NeighbourhoodOptions* solver_options, const RowMatrixX3d& normals);

}  // namespace agmap
