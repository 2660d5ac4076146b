#include "agmap/geometry/reference_geodesic.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/error.h"
#include "agmap/geometry/sampled_surfaces.h"
#include "agmap/mesh/shapes.h"

using namespace agmap;

namespace {

// Mean of |d - exact| / exact over vertices with exact > 0.
double mean_relative_error(const std::vector<double>& d, const std::vector<double>& exact) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < d.size(); ++i)
    if (exact[i] > 0) sum += std::abs(d[i] - exact[i]) / exact[i], ++n;
  return sum / n;
}

Surface random_plane(int count) {
  SquareSampleOptions o;
  o.count = count;
  return delaunay_plane(sample_unit_square(o));
}

}  // namespace

TEST_CASE("exact_geodesic_distance: a plane is euclidean, on Delaunay and skinny meshes") {
  const Surface plane = random_plane(2000);
  const Surface skinny = skinny_retriangulation(plane).surface;
  const int source = 0;  // an interior point
  for (const Surface* s : {&plane, &skinny}) {
    const std::vector<double> d = exact_geodesic_distance(*s, {source});
    REQUIRE(d.size() == 2000);
    for (int v = 0; v < 2000; ++v)
      REQUIRE(d[v] == Approx((s->V.row(v) - s->V.row(source)).norm()).margin(1e-9));
  }
}

TEST_CASE("exact_geodesic_distance: several sources take the nearest, the cylinder unrolls") {
  const Surface plane = random_plane(2000);
  const BentCylinder cyl = bent_cylinder(plane);
  // Two sources: the minimum of two euclidean distances on the plane.
  const int a = 0, b = 1;
  const std::vector<double> d = exact_geodesic_distance(plane, {a, b, a});
  for (int v = 0; v < 2000; ++v)
    REQUIRE(d[v] == Approx(std::min((plane.V.row(v) - plane.V.row(a)).norm(),
                                    (plane.V.row(v) - plane.V.row(b)).norm()))
                        .margin(1e-9));
  // On the inscribed cylinder the distance is the flat one on the unrolled square, the seam
  // wrapping around, up to the chords' shrinking (1 - theta^2 / 24 per edge) and the small angle
  // defects at the polyhedron's vertices.
  const std::vector<double> dc = exact_geodesic_distance(cyl.surface, {cyl.of_plane[a]});
  for (int v = 0; v < plane.V.rows(); ++v) {
    double dx = std::abs(plane.V(v, 0) - plane.V(a, 0));
    dx = std::min(dx, 1 - dx);
    const double flat = std::hypot(dx, plane.V(v, 1) - plane.V(a, 1));
    const double got = dc[cyl.of_plane[v]];
    REQUIRE(got == Approx(flat).epsilon(0.01).margin(1e-9));
  }
}

TEST_CASE("exact_geodesic_distance: great circles on a sphere, other components unreached") {
  const Surface sphere = icosphere(4);  // 2562 vertices on the unit sphere
  const int source = 0;
  const std::vector<double> d = exact_geodesic_distance(sphere, {source});
  for (int v = 0; v < sphere.V.rows(); ++v) {
    const double angle =
        std::acos(std::clamp(sphere.V.row(v).dot(sphere.V.row(source)), -1.0, 1.0));
    // The inscribed polyhedron is a little smaller than the sphere.
    REQUIRE(d[v] <= angle + 1e-9);
    REQUIRE(d[v] >= 0.99 * angle - 1e-9);
  }
  // Two disjoint spheres: the second is unreached; an unreferenced vertex too.
  Surface two;
  const int n = static_cast<int>(sphere.V.rows());
  two.V.resize(2 * n + 1, 3);
  two.V << sphere.V, (sphere.V.rowwise() + Eigen::RowVector3d(5, 0, 0)),
      Eigen::RowVector3d(9, 9, 9);
  two.F.resize(2 * sphere.F.rows(), 3);
  two.F << sphere.F, (sphere.F.array() + n).matrix();
  const std::vector<double> d2 = exact_geodesic_distance(two, {source});
  for (int v = 0; v < n; ++v) REQUIRE(d2[v] == Approx(d[v]).margin(1e-12));
  for (int v = n; v <= 2 * n; ++v) REQUIRE(std::isinf(d2[v]));
  const std::vector<double> h2 = heat_method_distance(two, {source});
  for (int v = n; v <= 2 * n; ++v) REQUIRE(std::isinf(h2[v]));
}

TEST_CASE("exact_geodesic_distance: bad input throws") {
  const Surface plane = grid_plane(4, 4);
  REQUIRE_THROWS_AS(exact_geodesic_distance(plane, {}), Error);
  REQUIRE_THROWS_AS(exact_geodesic_distance(plane, {25}), Error);
  REQUIRE_THROWS_AS(heat_method_distance(plane, {-1}), Error);
  Surface fin = plane;  // a third face on one edge
  fin.V.conservativeResize(fin.V.rows() + 1, 3);
  fin.V.row(fin.V.rows() - 1) << 0.1, 0.0, 1.0;
  fin.F.conservativeResize(fin.F.rows() + 1, 3);
  fin.F.row(fin.F.rows() - 1) << plane.F(5, 0), plane.F(5, 1), static_cast<int>(fin.V.rows()) - 1;
  REQUIRE_THROWS_AS(exact_geodesic_distance(fin, {0}), Error);
}

TEST_CASE("heat_method_distance: within a few percent of euclidean on a random plane") {
  const Surface plane = random_plane(4000);
  const int source = 0;
  std::vector<double> exact(plane.V.rows());
  for (int v = 0; v < plane.V.rows(); ++v) exact[v] = (plane.V.row(v) - plane.V.row(source)).norm();
  const std::vector<double> heat = heat_method_distance(plane, {source});
  const double mre = mean_relative_error(heat, exact);
  INFO("heat method mean relative error " << mre);
  REQUIRE(mre < 0.03);
  REQUIRE(mre > 0);  // an approximation, not the exact distance under another name
  HeatMethodOptions direct;
  direct.intrinsic_delaunay = false;
  REQUIRE(mean_relative_error(heat_method_distance(plane, {source}, direct), exact) < 0.03);
}
