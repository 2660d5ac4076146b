// Front chords (solver/front_chords.h): the extra eq. (5) segments of the TI march, chosen from the
// points and rows alone.
#include "agmap/solver/front_chords.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <set>
#include <utility>

#include "agmap/geometry/sampled_surfaces.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "support/accuracy.h"

using namespace agmap;

namespace {

std::set<std::pair<int, int>> chord_set(const FrontChords& c, int nv) {
  std::set<std::pair<int, int>> out;
  for (int v = 0; v < nv && !c.empty(); ++v)
    for (const int* p = c.begin(v); p != c.end(v); ++p) out.emplace(v, *p);
  return out;
}

std::set<std::pair<int, int>> edge_set(const Surface& s) {
  std::set<std::pair<int, int>> out;
  for (int f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = s.F(f, c), b = s.F(f, (c + 1) % 3);
      out.emplace(a, b);
      out.emplace(b, a);
    }
  return out;
}

}  // namespace

TEST_CASE(
    "front_chords: with clearance 1 and no length limit they are Gabriel edges, hence Delaunay "
    "edges") {
  const Surface s = agmap::test::random_plane(3000);
  const Neighbourhoods nb = geodesic_neighbourhoods(s, vertex_adjacency(s));
  FrontChordOptions o;
  o.clearance = 1;
  o.max_spacings = 0;
  const FrontChords c = front_chords(s, nb, o);
  const auto chords = chord_set(c, int(s.V.rows()));
  const auto edges = edge_set(s);
  long outside = 0;
  for (const auto& e : chords) outside += edges.count(e) == 0;
  INFO(chords.size() << " chords, " << outside << " not Delaunay edges");
  // The Gabriel graph is a subgraph of the Delaunay triangulation, and a row holds every vertex
  // within h, so an empty ball inside the row is empty outright.
  CHECK(outside == 0);
  // Mean Gabriel degree of uniform random points is 4; the boundary lowers it a little.
  CHECK(double(chords.size()) / double(s.V.rows()) > 3.5);
  CHECK(double(chords.size()) / double(s.V.rows()) < 4.5);
}

TEST_CASE(
    "front_chords: the default keeps more chords, all row members, none longer than the limit") {
  const Surface s = agmap::test::random_plane(3000);
  const Neighbourhoods nb = geodesic_neighbourhoods(s, vertex_adjacency(s));
  FrontChordOptions gabriel;
  gabriel.clearance = 1;
  const FrontChordOptions defaults;
  const FrontChords c = front_chords(s, nb, defaults), g = front_chords(s, nb, gabriel);
  REQUIRE(c.index.size() > g.index.size());
  for (int v = 0; v < s.V.rows(); ++v)
    for (const int* p = c.begin(v); p != c.end(v); ++p) {
      REQUIRE(std::find(nb.begin(v), nb.end(v), *p) != nb.end(v));
      const double limit = defaults.max_spacings * std::min(nb.spacing[v], nb.spacing[*p]);
      REQUIRE((s.V.row(v) - s.V.row(*p)).norm() <= limit * (1 + 1e-12));
    }
  FrontChordOptions none;
  none.clearance = 0;
  CHECK(front_chords(s, nb, none).empty());
}

TEST_CASE(
    "front_chords: the same on two triangulations of one point set, and for any thread count") {
  const Surface d = agmap::test::random_plane(3000);
  const Surface k = skinny_retriangulation(d).surface;
  const Neighbourhoods nd = geodesic_neighbourhoods(d, vertex_adjacency(d));
  const Neighbourhoods nk = geodesic_neighbourhoods(k, vertex_adjacency(k));
  const auto a = chord_set(front_chords(d, nd), int(d.V.rows()));
  const auto b = chord_set(front_chords(k, nk), int(k.V.rows()));
  long common = 0;
  for (const auto& e : a) common += b.count(e);
  INFO(a.size() << " and " << b.size() << " chords, " << common << " in both");
  // Rows hold the vertices the mesh connects to the centre inside the ball, so a skinny
  // triangulation can lose a few members at the rim; the chords, near the centre, hardly move.
  CHECK(double(common) > 0.99 * double(std::max(a.size(), b.size())));
  FrontChords one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = front_chords(d, nd);
  }
  const FrontChords two = front_chords(d, nd);
  CHECK(one.offsets == two.offsets);
  CHECK(one.index == two.index);
}

TEST_CASE(
    "front_chords: with normals, no chord joins vertices whose normals turn more than the limit") {
  // All normals equal: the same chords as without normals.
  const Surface plane_mesh = agmap::test::random_plane(3000);
  const Neighbourhoods nb = geodesic_neighbourhoods(plane_mesh, vertex_adjacency(plane_mesh));
  RowMatrixX3d up(plane_mesh.V.rows(), 3);
  up.setZero();
  up.col(2).setOnes();
  const FrontChords flat = front_chords(plane_mesh, nb, {}, &up);
  CHECK(flat.index == front_chords(plane_mesh, nb).index);
  // Tilt every other vertex's normal by 20 degrees: chords between the two halves go.
  RowMatrixX3d tilted = up;
  for (int v = 0; v < tilted.rows(); v += 2) tilted.row(v) << std::sin(0.35), 0, std::cos(0.35);
  const FrontChords c = front_chords(plane_mesh, nb, {}, &tilted);
  REQUIRE(!c.empty());
  for (int v = 0; v < tilted.rows(); ++v)
    for (const int* p = c.begin(v); p != c.end(v); ++p) REQUIRE((v % 2) == (*p % 2));
}

TEST_CASE(
    "front_chords: on a random plane they lower TI's euclidean error and keep the map within "
    "TS's") {
  // The point of the chords: strands of the accepted front that no segment bridged left vertices
  // with point updates off their characteristic (front_chords.h). At 3000 points the mean relative
  // error was 1.8e-3 without chords and 1.0e-3 with them (TS 9.2e-4).
  const Surface s = agmap::test::random_plane(3000);
  const int source = agmap::test::nearest_vertex(s.V, 0.5, 0.5, 0);
  std::vector<double> exact(s.V.rows());
  for (int v = 0; v < s.V.rows(); ++v) exact[v] = (s.V.row(v) - s.V.row(source)).norm();
  const SpeedField speed = euclidean_speed(s);
  SolverOptions off;
  off.front_chords = false;
  const AGMap with = ag_map(s, speed, {source}), without = ag_map(s, speed, {source}, off);
  SolverOptions ts;
  ts.kind = SolverKind::ts;
  const double e_with = agmap::test::mean_relative_error(with.distance, exact);
  const double e_without = agmap::test::mean_relative_error(without.distance, exact);
  const double e_ts =
      agmap::test::mean_relative_error(ag_map(s, speed, {source}, ts).distance, exact);
  INFO("TI MRE with chords " << e_with << ", without " << e_without << ", TS " << e_ts);
  CHECK(with.stats.mean_chords > 1);
  CHECK(without.stats.mean_chords == 0);
  CHECK(e_with < 0.7 * e_without);
  CHECK(e_with < 1.25 * e_ts);
}
