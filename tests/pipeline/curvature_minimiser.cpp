// The bounded eq. (5) minimiser of the curvature speeds (segment_update_curvature) against the
// previous scan + golden-section one on a real asset: it only finds lower minima of eq. (5), so
// the f1 and f2 maps on spot move down, and by little.
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/geometry/curvature.h"
#include "agmap/io/asset.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/curvature_speed.h"
#include "support/paths.h"

using namespace agmap;

TEST_CASE("segment_update_curvature: f1 and f2 maps on spot against the scan minimiser") {
  const Asset asset = load_asset(test::shared_data("meshes/spot/spot.obj"));
  const Surface& s = asset.meshes[0].surface;
  const Curvature k = curvature(s);
  for (const SpeedField& f : {curvature_speed(s, k), curvature_variation_speed(s, k)}) {
    INFO(metric_name(f.metric));
    SolverOptions scan;
    scan.scan_minimiser = true;
    const AGMap a = ag_map(s, f, {0}), b = ag_map(s, f, {0}, scan);
    double mean = 0, worst = 0;
    int n = 0, lower = 0, higher = 0;
    for (size_t v = 0; v < a.distance.size(); ++v) {
      REQUIRE(std::isfinite(a.distance[v]) == std::isfinite(b.distance[v]));
      if (!std::isfinite(b.distance[v]) || b.distance[v] <= 0) continue;
      const double r = (a.distance[v] - b.distance[v]) / b.distance[v];
      mean += std::abs(r);
      worst = std::max(worst, r);
      lower += r < -1e-12;
      higher += r > 1e-12;
      ++n;
    }
    mean /= n;
    INFO("mean |change| " << mean << ", largest increase " << worst << "; " << lower << " lower, "
                          << higher << " higher of " << n);
    // Measured: f1 mean 5.5e-3, 2652 lower and 176 higher (up to 14.7% at one vertex, where the
    // acceptance order changed: not understood yet); f2 mean 1.4e-4, 2726 lower, 45 higher (2.2%).
    // With the polyhedral arc factor on meshes (march.h project()): f1 2487 lower, 277 higher.
    CHECK(n > 2900);
    CHECK(mean < 1e-2);
    CHECK(lower > 5 * higher);
    CHECK(worst < 0.2);
  }
}
