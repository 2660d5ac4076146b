// Neighbourhoods that span two sheets of a point cloud: the case where Euclidean neighbourhoods
// (paper Section 6.4) silently go wrong. Where two parts of the surface pass closer than the
// neighbourhood radius h (thin plates, folds, touching parts), a point's row holds points of the
// other sheet and the solver takes shortcuts through the gap. Such neighbours stand out from the
// point's tangent plane (a smooth sheet sampled finely enough bends away from it by about
// r^2 / 2R, far below r) while their normals are (anti)parallel to the point's.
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
};

struct SheetReport {
  std::vector<char> two_sheets;  // #P: 1 where the point's neighbourhood spans two sheets
  int count = 0;                 // points flagged
};

// points #P x 3, normal #P x 3 unit normals (any orientation; only the lines matter), neighbourhoods
// of those points (point_neighbourhoods). Throws agmap::Error when the sizes disagree.
SheetReport two_sheet_points(const RowMatrixX3d& points, const RowMatrixX3d& normal,
                             const Neighbourhoods& neighbourhoods, const SheetOptions& options = {});

}  // namespace agmap
