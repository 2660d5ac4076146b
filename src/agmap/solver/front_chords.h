// Front chords: for each vertex x, the members y of its neighbourhood row that eq. (5) may also use
// as segments x y once both are accepted, besides the two halves of the AF segment x splits.
//
// Why: TI's accepted front AF is grown by splitting, one vertex at a time, the nearest live segment
// whose candidate set holds the new vertex, and that polyline need not cross every vertex's
// characteristic near the vertex. On the 22K random plane whole strands of the front ran side by
// side with no segment bridging them, so a vertex there fell back on a point update from a
// neighbour up to a spacing off its characteristic, and the error made in the first rings round
// the source was carried outward along the rays (tools/bench/README.md, "front chords"). TS never
// misses one: every mesh edge between accepted vertices is on its front. The chords give TI the
// same cover without reading the triangulation: y is a chord end of x when no other member of x's
// row lies in the ball at the midpoint of x y of radius clearance * |x y| / 2 (clearance 1 is the
// Gabriel graph of the row; smaller keeps more chords), y is at most max_spacings local spacings
// from x, and their normals agree. The result depends on the points, normals and rows only, so it
// is as triangulation-invariant as they are.
// Meshes and point clouds alike. The measurements behind these choices: tools/bench/README.md,
// "Solver refinements: the measurements behind them".
#pragma once
#include <vector>

#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/surface.h"

namespace agmap {

struct FrontChordOptions {
  double clearance = 0.75;  // the empty ball's radius over |x y| / 2, in (0, 1]; 0: no chords
  // chords no longer than this many local sample spacings (Neighbourhoods::spacing, the smaller
  // of the two ends'); 0 or no spacings: any length (the empty ball still bounds it)
  double max_spacings = 2.5;
  // the same on point clouds (surface.F empty): 2.5 made a sphere cloud's map undershoot
  double cloud_max_spacings = 2.0;
  // with normals: nor between vertices whose normals differ by more than this (radians; 0: any)
  double max_normal_angle = 0.17;
  // The march's guard against chords over a shock (ti.cpp): a chord is used only when both ends
  // were reached from x's source and their characteristic directions differ by at most this
  // (radians), so it never spans the ridge of u where two fronts meet.
  double max_characteristic_angle = 0.785;
};

struct FrontChords {
  std::vector<int> offsets;  // #V+1 compressed rows (empty: no chords)
  std::vector<int> index;    // chord ends of each vertex, members of its row
  bool empty() const { return index.empty(); }
  const int* begin(int v) const { return index.data() + offsets[v]; }
  const int* end(int v) const { return index.data() + offsets[v + 1]; }
};

// Computed in parallel; the result does not depend on the number of threads. Rows need not be
// sorted. surface.V is read; faces are not.
FrontChords front_chords(const Surface& surface, const Neighbourhoods& neighbourhoods,
                         const FrontChordOptions& options = {},
                         const RowMatrixX3d* normals = nullptr);

}  // namespace agmap
