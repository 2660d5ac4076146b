// Isocontours of a per-vertex map u (paper Section 6.3, "Isocontours"): polylines where the
// piecewise linear interpolant of u equals a level, by marching triangles.
//
// Vertices exactly on a level are decided by symbolic perturbation: a vertex with u == level
// counts as above it (as if the level were lowered by an infinitesimal), so every edge is crossed
// or not by the same rule in both its triangles; the crossing point of an edge is computed once
// and shared, which gives no gaps and no doubled segments. A crossing at a vertex on the level
// sits exactly on that vertex; the zero-length pieces this makes are dropped from the output.
// Triangles with an unreached (non-finite) corner are skipped, so contours end at the edge of the
// reached region. Segments are joined into maximal strips, closed where they close, oriented so
// that larger u lies to the left seen from the side the faces' normals point to.
#pragma once
#include <vector>

#include "agmap/extract/curve.h"
#include "agmap/mesh/surface.h"

namespace agmap {

struct IsocontourOptions {
  int count = 10;              // N levels evenly spaced strictly inside the reached range (below)
  std::vector<double> levels;  // when not empty: these levels instead of `count`
  double min_length = 0;  // curves shorter than this are dropped (0: keep every non-degenerate one)
  CurveKind kind =
      CurveKind::isocontour;  // the kind stamped on the curves (offset_curves uses offset)
};

// The N levels lo + (hi - lo) * k / (N + 1), k = 1..N, where [lo, hi] is the range of the finite
// values of u; empty when N < 1 or no value is finite or lo == hi.
std::vector<double> evenly_spaced_levels(const std::vector<double>& u, int count);

// surface: #V x 3, #F x 3; u: #V values (+inf where unreached). Returns every curve of every level
// (options.levels or the evenly spaced ones), each point's value equal to its level.
// Throws agmap::Error if u has the wrong size.
std::vector<Curve> isocontours(const Surface& surface, const std::vector<double>& u,
                               const IsocontourOptions& options = {});

// The curves of one level.
std::vector<Curve> isocontour(const Surface& surface, const std::vector<double>& u, double level,
                              CurveKind kind = CurveKind::isocontour);

}  // namespace agmap
