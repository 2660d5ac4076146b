// The point of the TI method (paper Section 4.1): on one vertex set, its map should hardly depend
// on the triangulation. The same 3000 random points, Delaunay and with many edges flipped into
// skinny triangles; TI's map must move much less between the two than TS's.
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/geometry/sampled_surfaces.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"

using namespace agmap;

namespace {

// Mean over vertices of |a - b| / exact (exact > 0); every vertex must be reached in both.
double mean_change(const std::vector<double>& a, const std::vector<double>& b,
                   const std::vector<double>& exact) {
  double sum = 0;
  long n = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    REQUIRE(std::isfinite(a[i]));
    REQUIRE(std::isfinite(b[i]));
    if (exact[i] > 0) sum += std::abs(a[i] - b[i]) / exact[i], ++n;
  }
  return sum / n;
}

struct Pair {
  Surface delaunay, skinny;
  int source = 0;
};

Pair surfaces() {
  SquareSampleOptions o;
  o.count = 3000;
  Pair p;
  p.delaunay = delaunay_plane(sample_unit_square(o));
  p.skinny = skinny_retriangulation(p.delaunay).surface;
  // Vertex ids are shared, so one source serves both; the point nearest the centre.
  for (int v = 1; v < p.delaunay.V.rows(); ++v)
    if ((p.delaunay.V.row(v) - Eigen::RowVector3d(0.5, 0.5, 0)).norm() <
        (p.delaunay.V.row(p.source) - Eigen::RowVector3d(0.5, 0.5, 0)).norm())
      p.source = v;
  return p;
}

double change(const Pair& p, SolverKind kind, bool euclidean, const std::vector<double>& exact) {
  SolverOptions o;
  o.kind = kind;
  const SpeedField fd = euclidean ? euclidean_speed(p.delaunay) : l1_speed(p.delaunay, 0);
  const SpeedField fs = euclidean ? euclidean_speed(p.skinny) : l1_speed(p.skinny, 0);
  return mean_change(ag_map(p.delaunay, fd, {p.source}, o).distance,
                     ag_map(p.skinny, fs, {p.source}, o).distance, exact);
}

}  // namespace

TEST_CASE(
    "validation: euclidean TI map changes less than half as much as TS's between triangulations") {
  const Pair p = surfaces();
  std::vector<double> exact(p.delaunay.V.rows());
  for (int v = 0; v < p.delaunay.V.rows(); ++v)
    exact[v] = (p.delaunay.V.row(v) - p.delaunay.V.row(p.source)).norm();
  const double ti = change(p, SolverKind::ti, true, exact);
  const double ts = change(p, SolverKind::ts, true, exact);
  INFO("mean relative change: TI " << ti << ", TS " << ts);
  REQUIRE(ti < 0.5 * ts);
  // Measured: TI 1.1e-7 (its rows and candidate sets are the vertex set's, not the faces'), TS
  // 7.9e-4: the flips do change TS's map, so the test can fail.
  REQUIRE(ti < 1e-6);
  REQUIRE(ts > 3e-4);
}

TEST_CASE("validation: l1 TI map changes less than half as much as TS's between triangulations") {
  const Pair p = surfaces();
  std::vector<double> exact(p.delaunay.V.rows());
  for (int v = 0; v < p.delaunay.V.rows(); ++v)
    exact[v] = std::abs(p.delaunay.V(v, 0) - p.delaunay.V(p.source, 0)) +
               std::abs(p.delaunay.V(v, 1) - p.delaunay.V(p.source, 1));
  const double ti = change(p, SolverKind::ti, false, exact);
  const double ts = change(p, SolverKind::ts, false, exact);
  INFO("mean relative change: TI " << ti << ", TS " << ts);
  REQUIRE(ti < 0.5 * ts);
  // Measured: TI 0 (identical maps), TS 1.6e-4.
  REQUIRE(ti < 1e-6);
  REQUIRE(ts > 6e-5);
}
