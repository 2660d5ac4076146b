// Geodesic neighbourhoods (paper Section 4.2, "Neighbor determination", eq. 4): for every vertex,
// the vertices within radius h of it. Distances are straight-line distances to the centre, over
// the vertices that the mesh connects to it inside the ball (a local geodesic distance that does
// not depend on the triangulation), or edge-path Dijkstra distances with edge_paths.
#pragma once
#include <vector>

#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/surface.h"

namespace agmap {

struct NeighbourhoodOptions {
  int target_count = 64;    // n_i of eq. (4): vertices that define the local sample spacing s_i
  double sigma = 4.0;       // sigma of eq. (4)
  bool per_vertex = true;   // h_i per vertex; false: the paper's single h = max_i h_i
  int max_count = 4096;     // a cap on neighbours per vertex so one bad region cannot exhaust memory
  bool edge_paths = false;  // true: Dijkstra over edge lengths (triangulation-dependent)
  bool keep_distance = true;  // false: leave Neighbourhoods::distance empty (the solver does not
                              // read it; it is 4 bytes per neighbour, a third of the rows' memory)
};

struct Neighbourhoods {
  std::vector<int> offsets;       // #V+1 compressed rows
  std::vector<int> index;         // neighbour ids, nearest first, the vertex itself excluded
  std::vector<float> distance;    // distance to each neighbour, as NeighbourhoodOptions says (empty when
                                  // NeighbourhoodOptions::keep_distance is false)
  std::vector<double> radius;     // h_i, the radius each row was gathered to
  std::vector<double> spacing;    // s_i * sqrt(pi / n_i): the local sample spacing estimate
  double h_max = 0.0;             // eq. (4): max_i h_i
  double h_min = 0.0;             // min_i h_i (the paper's path-tracing step d uses it)
  int count(int v) const { return offsets[v + 1] - offsets[v]; }
  const int* begin(int v) const { return index.data() + offsets[v]; }
  const int* end(int v) const { return index.data() + offsets[v + 1]; }
};

// Rows are computed in parallel; the result does not depend on the number of threads.
// Isolated vertices get empty rows and radius 0.
Neighbourhoods geodesic_neighbourhoods(const Surface& surface, const Adjacency& adjacency,
                                       const NeighbourhoodOptions& options = {});

}  // namespace agmap
