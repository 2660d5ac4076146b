#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "agmap/mesh/shapes.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"

using namespace agmap;

TEST_CASE("ag_map ti: probe") {
  Surface s = grid_plane(60, 60);
  SpeedField f = euclidean_speed(s);
  const int src = 30 * 61 + 30;
  AGMap m = ag_map(s, f, {src});
  double mx = 0, mean = 0;
  int cnt = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    const double exact = (s.V.row(v) - s.V.row(src)).norm();
    const double e = std::abs(m.distance[v] - exact);
    mx = std::max(mx, e);
    if (exact > 0) { mean += e / exact; ++cnt; }
  }
  std::printf("max err %g mean rel %g nb %g nf %g fallback %lld updates %lld region %g cand %g\n", mx, mean / cnt,
              m.stats.mean_neighbours, m.stats.mean_near_front, m.stats.fallback_accepts, m.stats.updates,
              m.stats.mean_update_region, m.stats.mean_candidates);
  SolverOptions ts;
  ts.kind = SolverKind::ts;
  AGMap t = ag_map(s, f, {src}, ts);
  mx = 0; mean = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    const double exact = (s.V.row(v) - s.V.row(src)).norm();
    const double e = std::abs(t.distance[v] - exact);
    mx = std::max(mx, e);
    if (exact > 0) mean += e / exact;
  }
  std::printf("TS max err %g mean rel %g\n", mx, mean / cnt);
  CHECK(mx < 1);
}
