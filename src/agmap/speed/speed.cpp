// Metric names as the CLI and job files spell them.
#include "agmap/speed/speed.h"

#include "agmap/error.h"

namespace agmap {

const char* metric_name(Metric m) {
  switch (m) {
    case Metric::euclidean:
      return "euclidean";
    case Metric::l1:
      return "l1";
    case Metric::curvature:
      return "curvature";
    case Metric::curvature_variation:
      return "curvature-variation";
  }
  return "unknown";
}

Metric parse_metric(const std::string& name) {
  for (Metric m : {Metric::euclidean, Metric::l1, Metric::curvature, Metric::curvature_variation})
    if (name == metric_name(m)) return m;
  throw Error("metric: unknown metric '" + name +
              "' (expected euclidean, l1, curvature or curvature-variation)");
}

}  // namespace agmap
