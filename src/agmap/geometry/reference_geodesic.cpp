// Exact and heat-method geodesic distances through CGAL, kept in this one translation unit because
// their headers are heavy.
#include "agmap/geometry/reference_geodesic.h"

// Heat_method_3 solves with Eigen only when CGAL is told Eigen is there; Eigen is a dependency
// of every stage already.
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED
#endif

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <limits>
#include <string>

#include "agmap/error.h"
#include "agmap/mesh/union_find.h"

namespace agmap {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using VD = Mesh::Vertex_index;

// One connected component holding a source, as a CGAL mesh with the map back to the surface.
struct Piece {
  Mesh mesh;
  std::vector<int> surface_vertex;  // mesh vertex index -> surface vertex
  std::vector<VD> sources;
};

// Splits the faces into connected components (through shared vertices) and builds a CGAL mesh of
// each component that holds a source. Throws on bad sources or a face CGAL cannot add.
std::vector<Piece> source_pieces(const Surface& s, const std::vector<int>& sources,
                                 const char* who) {
  const int n = static_cast<int>(s.V.rows());
  if (sources.empty()) throw Error(std::string(who) + ": no source vertices");
  for (int v : sources)
    if (v < 0 || v >= n)
      throw Error(std::string(who) + ": source vertex " + std::to_string(v) + " is out of range (" +
                  std::to_string(n) + " vertices)");
  for (int f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (s.F(f, c) < 0 || s.F(f, c) >= n)
        throw Error(std::string(who) + ": face " + std::to_string(f) + " indexes a missing vertex");
  UnionFind sets(n);
  for (int f = 0; f < s.F.rows(); ++f)
    for (int c = 1; c < 3; ++c) sets.unite(s.F(f, c), s.F(f, 0));
  std::vector<int> piece_of_root(n, -1);
  std::vector<Piece> pieces;
  for (int v : sources) {
    const int r = sets.find(v);
    if (piece_of_root[r] == -1) {
      piece_of_root[r] = static_cast<int>(pieces.size());
      pieces.emplace_back();
    }
  }
  std::vector<int> local(n, -1);
  for (int f = 0; f < s.F.rows(); ++f) {
    const int p = piece_of_root[sets.find(s.F(f, 0))];
    if (p == -1) continue;
    Piece& piece = pieces[p];
    VD vd[3];
    for (int c = 0; c < 3; ++c) {
      const int v = s.F(f, c);
      if (local[v] == -1) {
        local[v] = static_cast<int>(piece.surface_vertex.size());
        piece.surface_vertex.push_back(v);
        piece.mesh.add_vertex(K::Point_3(s.V(v, 0), s.V(v, 1), s.V(v, 2)));
      }
      vd[c] = VD(local[v]);
    }
    if (piece.mesh.add_face(vd[0], vd[1], vd[2]) == Mesh::null_face())
      throw Error(std::string(who) + ": face " + std::to_string(f) +
                  " makes the mesh non-manifold or is degenerate");
  }
  for (int v : sources) {
    Piece& piece = pieces[piece_of_root[sets.find(v)]];
    if (local[v] == -1)
      throw Error(std::string(who) + ": source vertex " + std::to_string(v) + " is in no face");
    piece.sources.push_back(VD(local[v]));
  }
  return pieces;
}

}  // namespace

std::vector<double> exact_geodesic_distance(const Surface& surface,
                                            const std::vector<int>& sources) {
  using Traits = CGAL::Surface_mesh_shortest_path_traits<K, Mesh>;
  using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;
  std::vector<double> d(surface.V.rows(), std::numeric_limits<double>::infinity());
  for (Piece& piece : source_pieces(surface, sources, "exact_geodesic_distance")) {
    ShortestPath paths(piece.mesh);
    for (VD s : piece.sources) paths.add_source_point(s);
    paths.build_sequence_tree();
    for (VD v : piece.mesh.vertices())
      d[piece.surface_vertex[v.idx()]] = paths.shortest_distance_to_source_points(v).first;
  }
  return d;
}

std::vector<double> heat_method_distance(const Surface& surface, const std::vector<int>& sources,
                                         const HeatMethodOptions& options) {
  std::vector<double> d(surface.V.rows(), std::numeric_limits<double>::infinity());
  for (Piece& piece : source_pieces(surface, sources, "heat_method_distance")) {
    auto dist = piece.mesh.add_property_map<VD, double>("v:agmap_distance", 0.0).first;
    if (options.intrinsic_delaunay) {
      CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<
          Mesh, CGAL::Heat_method_3::Intrinsic_Delaunay>
          hm(piece.mesh);
      hm.add_sources(piece.sources);
      hm.estimate_geodesic_distances(dist);
    } else {
      CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Mesh, CGAL::Heat_method_3::Direct> hm(
          piece.mesh);
      hm.add_sources(piece.sources);
      hm.estimate_geodesic_distances(dist);
    }
    for (VD v : piece.mesh.vertices()) d[piece.surface_vertex[v.idx()]] = dist[v];
  }
  return d;
}

}  // namespace agmap
