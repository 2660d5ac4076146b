// Small geometric queries the curve extractors share: vertex-face incidence, closest points on
// triangles, barycentric interpolation of per-vertex data, per-face gradients, and Dijkstra over
// mesh edges restricted to a vertex subset.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/surface.h"

namespace agmap {

// Faces around each vertex in compressed rows (faces of v: index[offsets[v] .. offsets[v+1])).
struct VertexFaces {
  std::vector<int> offsets;  // #V+1
  std::vector<int> index;    // face ids
  const int* begin(int v) const { return index.data() + offsets[v]; }
  const int* end(int v) const { return index.data() + offsets[v + 1]; }
  int count(int v) const { return offsets[v + 1] - offsets[v]; }
};
VertexFaces vertex_faces(const Surface& surface);

// A point on the surface: a face and barycentric weights of its three corners (sum 1, >= 0).
struct SurfacePoint {
  int face = -1;
  Eigen::Vector3d bary = Eigen::Vector3d::Zero();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// Closest point to p on the triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5);
// returns barycentric weights of a, b, c.
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Barycentric interpolation of a per-vertex scalar at a surface point.
double interpolate(const Surface& surface, const std::vector<double>& values,
                   const SurfacePoint& point);

// Unit normal of face f (zero for a degenerate face).
Eigen::Vector3d face_normal(const Surface& surface, int f);
// Gradient of the piecewise linear interpolant of `values` on face f (a vector in its plane).
Eigen::Vector3d face_gradient(const Surface& surface, const std::vector<double>& values, int f);

// Mean length of the mesh edges (each undirected edge once); 0 for an empty mesh.
double mean_edge_length(const Surface& surface, const Adjacency& adjacency);

// Multi-source Dijkstra over mesh edges (euclidean edge lengths) that only visits vertices with
// allowed[v] (all when `allowed` is empty) and stops expanding beyond `max_distance`.
// distance: #V in/out: vertices whose value is already lower are not relaxed, so calling it again
// with one more source updates a farthest-point sampling incrementally. Unvisited stay as given.
void edge_dijkstra(const Surface& surface, const Adjacency& adjacency,
                   const std::vector<int>& sources, const std::vector<char>& allowed,
                   double max_distance, std::vector<double>& distance);

}  // namespace agmap
