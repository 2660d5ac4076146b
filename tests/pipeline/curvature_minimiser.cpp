// The bounded eq. (5) minimiser of the curvature speeds (segment_update_curvature) against the
// previous scan + golden-section one on a real asset: it only finds lower minima of eq. (5), so
// the f1 and f2 maps on spot move down, and by very little, and never up.
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/geometry/curvature.h"
#include "agmap/io/asset.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/curvature_speed.h"
#include "bench/segment_update_scan.h"
#include "support/paths.h"

using namespace agmap;

TEST_CASE("segment_update_curvature: f1 and f2 maps on spot against the scan minimiser") {
  const Asset asset = load_asset(test::shared_data("meshes/spot/spot.obj"));
  const Surface& s = asset.meshes[0].surface;
  const Curvature k = curvature(s);
  for (const SpeedField& f : {curvature_speed(s, k), curvature_variation_speed(s, k)}) {
    INFO(metric_name(f.metric));
    // eq. (5) alone: the upwind node (march.h upwind_time) reads the minimiser's direction a
    // at a second vertex, which turns the two minimisers' 1e-7 differences into acceptance-order
    // changes (measured with it: mean 1.7e-4, 977 vertices higher, by up to 0.86%).
    SolverOptions plain, scan;
    plain.detail.upwind_node = scan.detail.upwind_node = false;
    scan.detail.minimiser = bench::scan_minimiser;
    const AGMap a = ag_map(s, f, {0}, plain), b = ag_map(s, f, {0}, scan);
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
                          << higher << " higher of " << n << "; eq. (5) evaluations "
                          << a.stats.updates << " and " << b.stats.updates);
    // Measured (main after c5631cc): f1 mean 5.6e-8, 2083 lower, 0 higher, the largest drop
    // 1e-4; f2 mean 5.3e-8, 1482 lower, 0 higher; both runs evaluate eq. (5) equally often (f1
    // 161718, f2 162795 times). On the short segments in cut rows eq. (5) has one minimum, which
    // both find: the march is the same, so values only move down. The 14.7% rise at one vertex
    // (f1 mean 5.5e-3) measured before c5631cc (uncut rows for gamma > 1, a near front through
    // the surface) was an acceptance-order change: on long segments the scan's 8 points and the
    // bounded search find different local minima, vertices are accepted in another order, and the
    // map downstream moves either way. Reproduced today with uncut rows, every AF segment and
    // full candidate sets (max_normal_angle = 0, short_segments = false, candidate_reach = 0):
    // f1 337704 vs 337677 evaluations, 66 vertices higher, by up to 1.19%, in patches far from
    // the source (5 of the worst vertex's 6 neighbours higher too, its direction turned by 59
    // degrees).
    // In the vertex normals' frames (speed/curvature_speed in_vertex_frames, issue 14) the two
    // minimisers' 1e-7 differences reorder a few acceptances: f1 171169 vs 171176 evaluations,
    // mean 2.3e-7, 0 higher; f2 172548 vs 172549, mean 3.5e-6, 2 vertices higher by up to 0.105%.
    CHECK(n > 2900);
    CHECK(std::abs(double(a.stats.updates) - double(b.stats.updates)) <=
          1e-3 * double(b.stats.updates));
    CHECK(higher <= 10);
    CHECK(worst < 5e-3);
    CHECK(mean < 2e-5);
    CHECK(lower > 1000);
  }
}
