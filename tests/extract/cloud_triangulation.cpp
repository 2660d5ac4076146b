// Known-answer tests of the extraction triangulation of a cloud: on a closed sphere cloud it is a
// closed, oriented, edge-manifold surface (Euler characteristic 2), on a plane patch its border is
// the patch's, and the mesh isocontour code on it gives one closed circle per level at the right
// latitude; points of a second sheet never join the first's triangles.
#include "agmap/extract/cloud_triangulation.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "agmap/error.h"
#include "agmap/extract/isocontour.h"
#include "support/accuracy.h"

using namespace agmap;
using agmap::test::sphere_points;

namespace {

constexpr double kPi = 3.14159265358979323846;

RowMatrixX3d unit_rows(const RowMatrixX3d& P) {
  RowMatrixX3d N = P;
  for (int i = 0; i < N.rows(); ++i) N.row(i).normalize();
  return N;
}

struct EdgeCount {
  std::map<std::pair<int, int>, int> directed;
  int undirected = 0, boundary = 0, worst_multiplicity = 0;
};

EdgeCount count_edges(const Surface& s) {
  EdgeCount e;
  for (int f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++e.directed[{s.F(f, k), s.F(f, (k + 1) % 3)}];
  std::set<std::pair<int, int>> undirected;
  for (const auto& [ab, n] : e.directed) {
    e.worst_multiplicity = std::max(e.worst_multiplicity, n);
    undirected.insert({std::min(ab.first, ab.second), std::max(ab.first, ab.second)});
    if (!e.directed.count({ab.second, ab.first})) ++e.boundary;
  }
  e.undirected = static_cast<int>(undirected.size());
  return e;
}

}  // namespace

TEST_CASE("cloud_triangulation: a random sphere cloud gives a closed oriented surface") {
  const RowMatrixX3d P = sphere_points(4000, 2.0, 11);
  const CloudTriangulation t = cloud_triangulation(P, unit_rows(P));
  const Surface& s = t.surface;
  const EdgeCount e = count_edges(s);
  INFO("triangles " << s.F.rows() << " boundary " << e.boundary << " filled " << t.filled_holes
                    << " isolated " << t.isolated_points << " rejected " << t.rejected);
  CHECK(e.worst_multiplicity == 1);  // every directed edge once: edge-manifold and oriented
  CHECK(e.boundary == 0);
  CHECK(t.boundary_edges == 0);
  CHECK(t.isolated_points == 0);
  // A closed genus-0 surface: V - E + F = 2.
  CHECK(P.rows() - e.undirected + s.F.rows() == 2);
  // Oriented outward, as the normals point.
  int outward = 0;
  for (int f = 0; f < s.F.rows(); ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    outward += (b - a).cross(c - a).dot(a + b + c) > 0;
  }
  CHECK(outward == s.F.rows());
}

TEST_CASE("cloud_triangulation: isocontours of the exact map are one circle per level") {
  const double r = 2.0;
  const RowMatrixX3d P = sphere_points(6000, r, 5);
  const CloudTriangulation t = cloud_triangulation(P, unit_rows(P));
  const Eigen::Vector3d pole(0, 0, 1);
  std::vector<double> u(P.rows());
  for (int i = 0; i < P.rows(); ++i)
    u[i] = r * std::acos(std::clamp(P.row(i).normalized().dot(pole), -1.0, 1.0));
  IsocontourOptions o;
  o.levels = {0.4, 1.5, 3.1, 4.6, 5.8};
  const std::vector<Curve> curves = isocontours(t.surface, u, o);
  REQUIRE(curves.size() == o.levels.size());
  for (size_t k = 0; k < curves.size(); ++k) {
    const Curve& c = curves[k];
    CHECK(c.closed);
    CHECK(c.level == o.levels[k]);
    // On the chords of the triangles: the circle of latitude level / r, up to the sagitta of an
    // edge (about 0.01 r at this density) and the linear interpolation of u along it.
    const double expected = r * std::sin(c.level / r);
    double worst = 0;
    for (const Eigen::Vector3d& p : c.points) {
      const double latitude_radius = std::hypot(p.x(), p.y());
      const double polar = std::acos(std::clamp(p.normalized().dot(pole), -1.0, 1.0));
      worst = std::max(worst, std::abs(latitude_radius / p.norm() * r - expected));
      CHECK(std::abs(polar * r - c.level) < 0.03 * r);
    }
    CHECK(worst < 0.03 * r);
    CHECK(curve_length(c) == Approx(2 * kPi * expected).epsilon(0.03));
  }
}

TEST_CASE("cloud_triangulation: a plane patch keeps its border, two sheets stay apart") {
  // A jittered grid on z = 0 and the same grid at z = 0.6 spacing, normals opposite (a thin plate).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  const int n = 40;
  RowMatrixX3d P(2 * n * n, 3), N(2 * n * n, 3);
  for (int sheet = 0; sheet < 2; ++sheet)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int v = sheet * n * n + i * n + j;
        P.row(v) << i + jitter(rng), j + jitter(rng), sheet * 0.6;
        N.row(v) << 0, 0, sheet == 0 ? -1 : 1;
      }
  const CloudTriangulation t = cloud_triangulation(P, N);
  const EdgeCount e = count_edges(t.surface);
  CHECK(e.worst_multiplicity == 1);
  CHECK(t.isolated_points == 0);
  int mixed = 0;
  for (int f = 0; f < t.surface.F.rows(); ++f) {
    const int s0 = t.surface.F(f, 0) / (n * n);
    mixed += t.surface.F(f, 1) / (n * n) != s0 || t.surface.F(f, 2) / (n * n) != s0;
  }
  CHECK(mixed == 0);
  // Each sheet is one disc: V - E + F = 1, and its border runs round the square through the
  // grid's 4 (n - 1) outer points (a few fewer where jitter tucks one inside its neighbours), with
  // no long hull triangles across the border's dents (the trusted-circle rule of step 1).
  CHECK(P.rows() - e.undirected + t.surface.F.rows() == 2);
  CHECK(e.boundary >= 2 * 4 * (n - 1) * 0.9);
  CHECK(e.boundary <= 2 * 4 * (n - 1) * 1.1);
}

TEST_CASE("cloud_triangulation: bad input") {
  const RowMatrixX3d P = sphere_points(50, 1.0, 1);
  CHECK_THROWS_AS(cloud_triangulation(P, RowMatrixX3d(10, 3)), Error);
  CloudTriangulationOptions o;
  o.min_votes = 4;
  CHECK_THROWS_AS(cloud_triangulation(P, unit_rows(P), o), Error);
  CHECK(cloud_triangulation(P.topRows(2), unit_rows(P).topRows(2)).surface.F.rows() == 0);
}
