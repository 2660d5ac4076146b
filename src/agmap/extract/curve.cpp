#include "agmap/extract/curve.h"

namespace agmap {

const char* curve_kind_name(CurveKind kind) {
  switch (kind) {
    case CurveKind::path: return "path";
    case CurveKind::isocontour: return "isocontour";
    case CurveKind::offset: return "offset";
    case CurveKind::medial_axis: return "medial_axis";
    case CurveKind::ridge: return "ridge";
    case CurveKind::valley: return "valley";
  }
  return "unknown";
}

double curve_length(const Curve& curve) {
  double length = 0;
  const size_t n = curve.points.size();
  for (size_t i = 1; i < n; ++i) length += (curve.points[i] - curve.points[i - 1]).norm();
  if (curve.closed && n > 2) length += (curve.points[0] - curve.points[n - 1]).norm();
  return length;
}

}  // namespace agmap
