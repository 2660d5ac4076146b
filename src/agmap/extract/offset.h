// Geodesic offset curves (paper Section 6.3, "Offset curves and medial axes"): the curves at
// given distances from a connected source set (e.g. the boundary, or a painted region), i.e. the
// isocontours of the map from that set, extracted as in isocontour.h.
#pragma once
#include <vector>

#include "agmap/extract/curve.h"
#include "agmap/mesh/surface.h"

namespace agmap {

struct OffsetOptions {
  int count = 5;                  // N offsets at max(u) * k / (N + 1), k = 1..N
  std::vector<double> distances;  // when not empty: these distances instead (each > 0)
  double min_length = 0;          // curves shorter than this are dropped
};

// The distances `options` asks for on the map u (#V, +inf where unreached); throws agmap::Error
// for a distance that is not positive and finite.
std::vector<double> offset_distances(const std::vector<double>& u, const OffsetOptions& options);

// surface: #V x 3, #F x 3; u: #V, the map from the source set. Curves of kind offset, level = the
// distance, every point's value equal to it.
std::vector<Curve> offset_curves(const Surface& surface, const std::vector<double>& u,
                                 const OffsetOptions& options = {});

}  // namespace agmap
