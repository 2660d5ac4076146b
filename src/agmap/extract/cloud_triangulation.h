// A triangulation of a point cloud made only so that the mesh curve extractors (isocontours,
// paths, offsets, medial axis) can run on a cloud's AG map (paper Section 6.4 solves on the points
// alone; Section 6.3's curves are piecewise linear on triangles). It is never written out.
//
// Method, local Delaunay umbrellas with voting (in the spirit of Gopi et al. 2000 and Boissonnat
// and Flototto's "lazy" local triangulations):
//   1. For each point i: its k nearest points whose normals agree with n_i within
//      max_normal_angle (points of another sheet are left out), laid on i's tangent plane (at
//      their distance from i: see `unfold`), and their 2-D Delaunay triangulation (CGAL). The
//      triangles incident to i form its umbrella; one is kept only if its circumcircle lies well
//      inside the disc of the k-th neighbour (a point outside the k nearest could otherwise break
//      the empty-circle property: hull triangles at the cloud's border and slivers across gaps are
//      dropped this way).
//   2. A triangle votes once per corner whose umbrella holds it. Triangles with at least
//      min_votes votes are taken greedily, most votes first (then the better shaped), so that
//      triangles only one umbrella has just fill what the agreed ones leave open, as long as
//      every edge stays on at most two triangles, used once in each direction: the result is an
//      edge-manifold, consistently oriented set (orientation: counter-clockwise seen from the
//      side the normals point to).
//   3. Small holes (boundary loops of at most max_hole_edges edges, where neighbouring umbrellas
//      disagreed) are closed by ear clipping in the loop's mean tangent plane, so that contours
//      come out as long strips instead of fragments. Longer loops are the cloud's real borders.
// Unlike a global surface reconstruction this needs no watertightness and no parameters beyond
// the neighbour count, and is linear in the number of points.
#pragma once
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

struct CloudTriangulationOptions {
  int neighbors = 32;                    // k of each umbrella (>= 3)
  int min_votes = 1;                     // 1, 2 or 3 corners whose umbrellas hold the triangle
  double max_normal_angle_degrees = 60;  // neighbours whose normals differ more are another sheet
  // Umbrella triangles whose circumcircle reaches farther than this fraction of the k-th
  // neighbour's distance from i are not trusted (step 1).
  double circle_reach = 0.9;
  int max_hole_edges = 12;  // boundary loops up to this long are filled (0: none)
  // Neighbours are laid on the tangent plane at their straight-line distance from i, in the
  // direction of their orthogonal projection (a first-order exponential map), rather than
  // projected orthogonally, which folds the far side of creases and tight bends onto i.
  bool unfold = true;
};

struct CloudTriangulation {
  Surface surface;          // V = the points (same order), F = the triangles
  int candidates = 0;       // distinct umbrella triangles
  int rejected = 0;         // candidates with enough votes refused by the manifold rule
  int filled_holes = 0;     // loops closed in step 3
  int boundary_edges = 0;   // edges on one triangle after step 3
  int isolated_points = 0;  // points on no triangle
};

// points: #P x 3; normals: #P x 3 unit normals, consistently oriented (the cloud bake's). Throws
// agmap::Error when the sizes disagree or options are out of range. Deterministic (parallel
// umbrellas, serial selection in a fixed order).
CloudTriangulation cloud_triangulation(const RowMatrixX3d& points, const RowMatrixX3d& normals,
                                       const CloudTriangulationOptions& options = {});

}  // namespace agmap
