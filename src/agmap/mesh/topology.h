// Topology of a welded triangle surface: connected components, boundary edges and loops,
// non-manifold edges and vertices. Works on any index list, manifold or not, and never throws on
// non-manifold input.
#pragma once
#include <utility>
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

struct Topology {
  int components = 0;            // face-connected pieces (faces sharing a vertex are connected)
  int boundary_edges = 0;        // edges with exactly one face
  int boundary_loops = 0;        // closed chains of boundary edges (an open chain counts once too)
  int nonmanifold_edges = 0;     // edges with more than two faces
  int nonmanifold_vertices = 0;  // vertices whose faces form more than one edge-connected fan
  int isolated_vertices = 0;     // vertices no face uses
};

// F: #F x 3 indices into #V vertices (vertex_count). Components count pieces of faces; isolated
// vertices are counted separately, not as components.
Topology surface_topology(const RowMatrixX3i& F, int vertex_count);
inline Topology surface_topology(const Surface& s) {
  return surface_topology(s.F, static_cast<int>(s.V.rows()));
}

// Component id (0..count-1) of each face, numbered by first face; *count receives the count.
std::vector<int> face_components(const RowMatrixX3i& F, int vertex_count, int* count);

// The boundary edges (the edges exactly one face uses), each as (lower id, higher id), sorted.
std::vector<std::pair<int, int>> boundary_edges(const RowMatrixX3i& F);

// The boundary loops as vertex chains, each in walking order (first vertex not repeated).
std::vector<std::vector<int>> boundary_loops(const RowMatrixX3i& F, int vertex_count);

}  // namespace agmap
