#include "agmap/extract/offset.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "agmap/error.h"
#include "agmap/extract/isocontour.h"

namespace agmap {

std::vector<double> offset_distances(const std::vector<double>& u, const OffsetOptions& options) {
  if (!options.distances.empty()) {
    for (double d : options.distances)
      if (!(d > 0) || !std::isfinite(d))
        throw Error("offset_curves: offset distance " + std::to_string(d) + " is not positive");
    return options.distances;
  }
  // From the source set (u = 0) outwards, not from min u: offsets are distances to the set.
  double hi = 0;
  for (double x : u)
    if (std::isfinite(x)) hi = std::max(hi, x);
  std::vector<double> out;
  if (!(hi > 0)) return out;
  for (int k = 1; k <= options.count; ++k) out.push_back(hi * k / (options.count + 1));
  return out;
}

std::vector<Curve> offset_curves(const Surface& surface, const std::vector<double>& u,
                                 const OffsetOptions& options) {
  IsocontourOptions iso;
  iso.levels = offset_distances(u, options);
  iso.min_length = options.min_length;
  iso.kind = CurveKind::offset;
  if (iso.levels.empty()) return {};
  return isocontours(surface, u, iso);
}

}  // namespace agmap
