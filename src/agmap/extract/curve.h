// The plain curve every extractor returns (paper Section 6.3): a polyline on the surface with the
// map value u at each point. The pipeline converts these to io's Polyline / CurveSet; extract
// itself never sees io.
#pragma once
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace agmap {

enum class CurveKind { path, isocontour, offset, medial_axis, ridge, valley };

// "path", "isocontour", "offset", "medial_axis", "ridge", "valley" (the JSON `kind`).
const char* curve_kind_name(CurveKind kind);

struct Curve {
  std::vector<Eigen::Vector3d> points;  // positions in the surface's coordinates
  std::vector<double> values;           // u at each point (same length as points)
  bool closed = false;                  // the last point joins the first (not repeated)
  CurveKind kind = CurveKind::path;
  // isocontour, offset: the level u = level every point lies on; NaN otherwise.
  double level = std::numeric_limits<double>::quiet_NaN();
  // path, ridge, valley: the source (seed) vertex the trace ended on, -1 if it stopped before one.
  int source = -1;
  // path, ridge, valley: the query vertex the trace started from; -1 otherwise.
  int start = -1;
};

// Sum of the segment lengths (with the closing segment when closed).
double curve_length(const Curve& curve);

// Joins open curves of the same kind whose ends meet (closer than `tolerance`) into the longest
// polylines the meeting points allow: at a point where k curve ends meet, they are paired off
// straightest continuation first (k = 2: joined; k = 3: two joined, one ends there), and a chain
// that comes back to its start becomes one closed curve. Values follow their points; the joined
// curve keeps the level of its parts (when they agree) and the start and source of its first part.
// Closed curves and curves of fewer than two points are returned unchanged. The result lists the
// joined curves in the order of their first part.
std::vector<Curve> join_curves(std::vector<Curve> curves, double tolerance);

}  // namespace agmap
