// The random-point test surfaces of the paper's Section 6.1: N random points of the unit square,
// Delaunay-triangulated (CGAL); the same points bent into a cylinder with its seam stitched; and
// the same points re-triangulated with many edges flipped into skinny triangles, so that a solver
// can be checked for triangulation invariance on one vertex set.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

using RowMatrixX2d = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

struct SquareSampleOptions {
  int count = 22000;  // total points, corners and boundary samples included
  int per_side = 0;   // jittered samples inside each side; 0: round(sqrt(count)), which matches
                      // the interior spacing so the boundary has no thin triangles
  unsigned long seed = 1;  // same seed, same points (std::mt19937_64, portable bit mixing)
};

// Points of [0,1]^2, as #count x 2, ordered: interior points, bottom (y = 0) and top (y = 1)
// samples, the left side x = 0 (corners included, ascending y), then the right side x = 1 with
// the same y values as the left side, last. The right side's mirror of the left lets the cylinder
// stitch its seam vertex to vertex. Throws agmap::Error if count is too small for the sides.
RowMatrixX2d sample_unit_square(const SquareSampleOptions& options = {});

// Delaunay triangulation (CGAL) of points (#P x 2) in z = 0; V is #P x 3 in the points' order,
// F counter-clockwise seen from +z. Throws agmap::Error on fewer than 3 points or repeated points.
Surface delaunay_plane(const RowMatrixX2d& points);

// delaunay_plane of sample_unit_square's `count` points (seed `seed`) lifted to the height field
// z = 0.06 sin(6 pi x) sin(4 pi y): a smooth surface whose curvature changes everywhere, on an
// irregular sampling (rows with members at a quarter of the expected edge and angular gaps of 60
// degrees and more). bench curvature's "bumpy plane 10K" is bumpy_plane(10000, 3).
Surface bumpy_plane(int count, unsigned long seed);

struct SkinnyFlipOptions {
  int passes = 2;  // sweeps over the edges, each in a fresh random order
  double min_area_fraction =
      0.05;  // a flip is refused if a new triangle's area falls below this
             // fraction of the mean triangle area (keeps the mesh non-degenerate)
  unsigned long seed = 7;
};

struct SkinnyResult {
  Surface surface;  // same V as the input, new F
  int flips = 0;    // edges flipped
};

// Re-triangulates a planar (z = 0, counter-clockwise) triangulation by flipping interior edges in
// random order whenever the flip makes the two triangles skinnier (lowers their smallest angle),
// the reverse of a Delaunay flip. Each flip keeps both triangles positively oriented (the quad is
// strictly convex), so the result stays a valid embedded manifold mesh on the same vertices.
SkinnyResult skinny_retriangulation(const Surface& plane, const SkinnyFlipOptions& options = {});

struct BentCylinder {
  Surface surface;            // #plane V minus the seam duplicates
  std::vector<int> of_plane;  // #plane V: the cylinder vertex of each plane vertex
  double radius = 0;          // 1 / (2 pi): the circumference is the square's width
};

// Bends a unit-square plane (from delaunay_plane or skinny_retriangulation on sample_unit_square
// points) around the z axis: (x, y) -> (R cos 2 pi x, R sin 2 pi x, y), so x becomes arc length
// around the circumference and y the axis, and merges each x = 1 vertex into the x = 0 vertex of
// the same y. Counter-clockwise faces become outward-facing. Throws agmap::Error if a right-side
// vertex has no left-side twin.
BentCylinder bent_cylinder(const Surface& plane);

}  // namespace agmap
