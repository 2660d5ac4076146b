// AG paths under f1 (paper eq. 7) on a real asset bend away from curved regions: compared with the
// euclidean path between the same vertices they see less curvature and are longer (paper Fig. 1
// and Section 6.3).
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/extract/path.h"
#include "agmap/geometry/curvature.h"
#include "agmap/io/asset.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "agmap/speed/curvature_speed.h"
#include "support/paths.h"

using namespace agmap;

namespace {

// The curvature magnitude max(|k_min|, |k_max|) at point p, inverse-distance weighted over the 4
// nearest vertices (brute force: a few thousand vertices and a few hundred points).
double curvature_at(const Surface& s, const Eigen::VectorXd& magnitude, const Eigen::Vector3d& p) {
  std::pair<double, int> best[4];
  for (auto& b : best) b = {1e300, -1};
  for (int v = 0; v < s.V.rows(); ++v) {
    const double d = (s.V.row(v).transpose() - p).squaredNorm();
    if (d >= best[3].first) continue;
    best[3] = {d, v};
    for (int i = 3; i > 0 && best[i].first < best[i - 1].first; --i)
      std::swap(best[i], best[i - 1]);
  }
  double sum = 0, weight = 0;
  for (const auto& b : best) {
    if (b.second < 0) continue;
    const double w = 1 / (std::sqrt(b.first) + 1e-12);
    sum += w * magnitude[b.second];
    weight += w;
  }
  return sum / weight;
}

// The arc-length mean of the curvature magnitude along a curve (each segment takes the mean of its
// two ends).
double mean_curvature_along(const Surface& s, const Eigen::VectorXd& magnitude, const Curve& c) {
  double sum = 0, length = 0;
  double previous = curvature_at(s, magnitude, c.points[0]);
  for (size_t i = 1; i < c.points.size(); ++i) {
    const double here = curvature_at(s, magnitude, c.points[i]);
    const double l = (c.points[i] - c.points[i - 1]).norm();
    sum += 0.5 * (previous + here) * l;
    length += l;
    previous = here;
  }
  return length > 0 ? sum / length : 0;
}

}  // namespace

// eq. (5) takes u(x) from near-front segments up to h * gamma away, not from the one-ring (the
// TI f1 map on spot once had ~110 vertices lower than all their mesh neighbours, 2 since the near
// front stays on the surface). The tracer looks for its next lower vertex within that radius.
TEST_CASE("curvature_paths: an f1 path on spot avoids the curvature the euclidean path crosses") {
  const Asset asset = load_asset(test::shared_data("meshes/spot/spot.obj"));
  REQUIRE(asset.meshes.size() == 1);
  const Surface& s = asset.meshes[0].surface;
  const Curvature k = curvature(s);
  CurvatureSpeedStats stats;
  const SpeedField f1 = curvature_speed(s, k, {}, &stats);  // the default: gamma = 4
  // The magnitude the speed sees: clamped at the bound K like the speed's tensor.
  Eigen::VectorXd magnitude(s.V.rows());
  for (int v = 0; v < s.V.rows(); ++v)
    magnitude[v] = std::min(stats.bound, std::max(std::abs(k.k_min[v]), std::abs(k.k_max[v])));
  // Source 0 and query 2283 (welded numbering): of 16 farthest-point queries from vertex 0, the
  // euclidean path from 2283 crosses the most curvature for its length (mean clamped |k| 12 against
  // 3 to 9 for the others, the median |k| being ~5), so a flatter detour exists and f1 (4x faster
  // along flat directions than across the 95th-percentile curvature) should take it.
  const int source = 0, query = 2283;
  const AGMap curved = ag_map(s, f1, {source});
  const AGMap flat = ag_map(s, euclidean_speed(s), {source});
  PathOptions popt;
  popt.sources = {source};
  // Each map's upwind vertices lie within its near-front radius h * gamma (as the pipeline sets
  // it).
  PathOptions curved_opt = popt, flat_opt = popt;
  curved_opt.upwind_reach = curved.stats.h_max * curved.stats.gamma;
  flat_opt.upwind_reach = flat.stats.h_max * flat.stats.gamma;
  const Curve a =
      PathTracer(s, MapView{&curved.distance, &curved.direction}, curved_opt).trace(query);
  const Curve b = PathTracer(s, MapView{&flat.distance, &flat.direction}, flat_opt).trace(query);
  REQUIRE(b.source == source);
  const double k_flat = mean_curvature_along(s, magnitude, b),
               k_curved = mean_curvature_along(s, magnitude, a);
  INFO("f1 path: length " << curve_length(a) << ", mean |k| " << k_curved << ", source " << a.source
                          << "; euclidean path: length " << curve_length(b) << ", mean |k| "
                          << k_flat);
  REQUIRE(a.source == source);
  // Measured in the vertex normals' frames: mean |k| 5.87 against 8.15, 2.6% longer (in the jet
  // fit's frames 5.81, 3.0%; with SolverOptions::path_quadrature 5.73, 1.6%).
  CHECK(k_curved < 0.8 * k_flat);
  CHECK(curve_length(a) > 1.02 * curve_length(b));
}
