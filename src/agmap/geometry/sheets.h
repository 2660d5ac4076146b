// Neighbourhoods that span two sheets of a point cloud: the case where Euclidean neighbourhoods
// (paper Section 6.4) silently go wrong. Where two parts of the surface pass closer than the
// neighbourhood radius h (thin plates, folds, touching parts), a point's row holds points of the
// other sheet and the solver takes shortcuts through the gap. Such neighbours stand out from the
// point's tangent plane (a smooth sheet sampled finely enough bends away from it by about
// r^2 / 2R, far below r) while their normals are (anti)parallel to the point's, and the surface
// itself does not lead to them within a short walk (creases and thin, finely sampled parts do).
#pragma once
#include <vector>

#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/surface.h"

namespace agmap {

struct SheetOptions {
  // A neighbour at offset d is off the point's sheet when |d . n| > out_of_plane * |d| (above the
  // tangent plane by more than asin(out_of_plane), 45 degrees by default) and its normal is
  // within acos(parallel) of +-n (an unrelated sheet crossing at an angle is a crease, not this).
  double out_of_plane = 0.7071;
  double parallel = 0.7;
  // Neighbours closer than this many local spacings (Neighbourhoods::spacing) are ignored: noise
  // and duplicates make short offsets point anywhere.
  double min_distance = 0.5;
  // A point spans two sheets when at least this many of its neighbours are off its sheet.
  int min_neighbours = 3;
  // ... and a neighbour that passes the tests above is off the sheet only when no walk over the
  // surface graph reaches it within `detour` times the straight distance (a 90-degree crease
  // gives sqrt(2) at most, the far side of a thin tube pi / 2; two sheets across a gap have no
  // short walk). The graph joins each point to its first `graph_neighbours` row entries where the
  // edge lies within asin(in_plane) of both ends' tangent planes, so it does not jump the gap
  // (gaps narrower than about one spacing still can be jumped: they go undetected). detour <= 0
  // turns the walk off (the plane and normal tests alone).
  double detour = 2.0;
  int graph_neighbours = 6;
  double in_plane = 0.7071;
};

struct SheetReport {
  std::vector<char> two_sheets;  // #P: 1 where the point's neighbourhood spans two sheets
  int count = 0;                 // points flagged
};

// points #P x 3, normal #P x 3 unit normals (any orientation; only the lines matter),
// neighbourhoods of those points (point_neighbourhoods). Throws agmap::Error when the sizes
// disagree.
SheetReport two_sheet_points(const RowMatrixX3d& points, const RowMatrixX3d& normal,
                             const Neighbourhoods& neighbourhoods,
                             const SheetOptions& options = {});

}  // namespace agmap
