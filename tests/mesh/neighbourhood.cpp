#include "agmap/mesh/neighbourhood.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/mesh/normals.h"
#include "agmap/mesh/shapes.h"

using namespace agmap;

TEST_CASE("geodesic_neighbourhoods: regular grid radius follows eq. (4)") {
  // 41 x 41 grid of spacing 1/40: the area per vertex is (1/40)^2, so pi s^2 / n = (1/40)^2 far
  // from the boundary and h = sigma * sqrt(pi s^2 / n) is about sigma / 40 (edge paths are up to
  // sqrt(2) longer than straight lines, hence the tolerance).
  Surface s = grid_plane(40, 40);
  Adjacency adj = vertex_adjacency(s);
  NeighbourhoodOptions opt;
  opt.sigma = 4;
  opt.target_count = 64;
  Neighbourhoods nb = geodesic_neighbourhoods(s, adj, opt);
  const int centre = 20 * 41 + 20;
  REQUIRE(nb.radius[centre] > 4.0 / 40 * 0.8);
  REQUIRE(nb.radius[centre] < 4.0 / 40 * 1.4);
  // Every neighbour lies within the radius and rows are sorted nearest first.
  for (int k = nb.offsets[centre]; k < nb.offsets[centre + 1]; ++k) {
    REQUIRE(nb.distance[k] <= nb.radius[centre] + 1e-9);
    if (k > nb.offsets[centre]) REQUIRE(nb.distance[k] >= nb.distance[k - 1]);
    REQUIRE(nb.index[k] != centre);
  }
  // A corner vertex sees a quarter disc, so its spacing estimate is larger, and so is its h_i.
  REQUIRE(nb.radius[0] > nb.radius[centre]);
  REQUIRE(nb.h_max >= nb.radius[0]);
  REQUIRE(nb.h_min <= nb.radius[centre]);
}

TEST_CASE("geodesic_neighbourhoods: global h gathers every row to max h_i") {
  Surface s = grid_plane(20, 20);
  Adjacency adj = vertex_adjacency(s);
  NeighbourhoodOptions opt;
  opt.per_vertex = false;
  Neighbourhoods nb = geodesic_neighbourhoods(s, adj, opt);
  for (int v = 0; v < s.V.rows(); ++v) REQUIRE(nb.radius[v] == nb.h_max);
  NeighbourhoodOptions local = opt;
  local.per_vertex = true;
  Neighbourhoods nl = geodesic_neighbourhoods(s, adj, local);
  REQUIRE(nb.index.size() > nl.index.size());
}

TEST_CASE("geodesic_neighbourhoods: isolated vertices and tiny components") {
  Surface s = grid_plane(1, 1);  // 4 vertices, fewer than n_i
  s.V.conservativeResize(5, 3);
  s.V.row(4) << 5, 5, 5;  // referenced by no face
  Adjacency adj = vertex_adjacency(s);
  Neighbourhoods nb = geodesic_neighbourhoods(s, adj);
  REQUIRE(nb.count(4) == 0);
  REQUIRE(nb.radius[4] == 0);
  REQUIRE(nb.count(0) == 3);  // the whole small component
}

TEST_CASE("geodesic_neighbourhoods: rejects bad options") {
  Surface s = grid_plane(2, 2);
  Adjacency adj = vertex_adjacency(s);
  NeighbourhoodOptions opt;
  opt.target_count = 1;
  REQUIRE_THROWS(geodesic_neighbourhoods(s, adj, opt));
}

namespace {

// Every array of two neighbourhood sets, exactly.
void require_same(const Neighbourhoods& a, const Neighbourhoods& b) {
  REQUIRE(a.offsets == b.offsets);
  REQUIRE(a.index == b.index);
  REQUIRE(a.distance == b.distance);
  REQUIRE(a.radius == b.radius);
  REQUIRE(a.spacing == b.spacing);
  REQUIRE(a.near_boundary == b.near_boundary);
  REQUIRE(a.h_max == b.h_max);
  REQUIRE(a.h_min == b.h_min);
}

}  // namespace

TEST_CASE("geodesic_neighbourhoods: prefix rows read off the same searches equal their own") {
  // The jet fit's rows (36 nearest, curvature.h fit_neighbourhood_options) against the solver's
  // (64, then out to h, cut by normals): the prefix form must give exactly what a gathering of its
  // own gives, whatever the larger rows do, on surfaces that exercise each ending of a search.
  Surface bent = grid_plane(30, 30);
  for (int v = 0; v < bent.V.rows(); ++v) {
    // Jittered and bent, so that best-first order is not monotone everywhere.
    bent.V(v, 0) += 0.004 * std::sin(37.0 * v);
    bent.V(v, 1) += 0.004 * std::cos(53.0 * v);
    bent.V(v, 2) = 0.3 * std::sin(3 * bent.V(v, 0)) * std::cos(2 * bent.V(v, 1));
  }
  Surface small = grid_plane(1, 1);  // 4 vertices: a component smaller than either target
  small.V.conservativeResize(5, 3);
  small.V.row(4) << 5, 5, 5;  // referenced by no face
  const std::vector<std::pair<const char*, Surface>> surfaces = {
      {"bent jittered grid", bent},
      {"torus", torus(48, 16)},
      {"open cylinder", cylinder(24, 10)},
      {"coarse fan", coarse_fan(400)},
      {"tiny component", small}};
  NeighbourhoodOptions fit;
  fit.target_count = 36;
  fit.sigma = std::sqrt(36 / M_PI) * (1 + 1e-6);
  fit.keep_distance = false;
  for (const auto& [name, s] : surfaces) {
    INFO(name);
    const Adjacency adj = vertex_adjacency(s);
    const RowMatrixX3d normals = vertex_normals(s);
    struct Case {
      const char* what;
      NeighbourhoodOptions rows, prefix;
      bool with_normals;
    };
    std::vector<Case> cases;
    NeighbourhoodOptions rows;
    rows.keep_distance = false;
    cases.push_back({"solver rows with normals", rows, fit, true});
    cases.push_back({"plain balls", rows, fit, false});
    NeighbourhoodOptions kept = fit;
    kept.keep_distance = true;
    cases.push_back({"prefix keeps distances", rows, kept, true});
    NeighbourhoodOptions fewer = rows;
    fewer.target_count = 20;  // these searches stop before the fit's: those rows search again
    cases.push_back({"rows with fewer targets", fewer, fit, true});
    NeighbourhoodOptions capped = rows;
    capped.max_count = 12;
    cases.push_back({"capped rows", capped, fit, true});
    NeighbourhoodOptions global = rows;
    global.per_vertex = false;
    cases.push_back({"global h rows", global, fit, true});
    NeighbourhoodOptions paths = rows;
    paths.edge_paths = true;
    NeighbourhoodOptions fit_paths = fit;
    fit_paths.edge_paths = true;
    cases.push_back({"edge paths", paths, fit_paths, true});
    cases.push_back({"keys differ", paths, fit, true});
    for (const Case& c : cases) {
      INFO(c.what);
      const RowMatrixX3d* n = c.with_normals ? &normals : nullptr;
      Neighbourhoods prefix;
      const Neighbourhoods both = geodesic_neighbourhoods(s, adj, c.rows, n, c.prefix, prefix);
      require_same(both, geodesic_neighbourhoods(s, adj, c.rows, n));
      const Neighbourhoods alone = geodesic_neighbourhoods(s, adj, c.prefix);
      require_same(prefix, alone);
      // Not vacuous: the prefix rows are real rows, and other than the larger ones.
      REQUIRE(alone.index.size() > 0);
      if (c.rows.max_count > 12 && s.V.rows() > 100) REQUIRE(alone.index != both.index);
    }
  }
}

TEST_CASE("geodesic_neighbourhoods: the centre of a coarse fan has its one-ring as its row") {
  // 400 rim vertices 1 from the centre, 2 pi / 400 = 0.0157 apart: the centre's 64 nearest are
  // all at distance 1, so eq. (4) gives it h = 4 sqrt(pi / 64) = 0.886 < 1 and an empty ball
  // (main 892a091: an empty row, so a source there reached nothing). Its row must be the whole
  // rim, its radius the rim's distance; the rim rows hold the centre.
  const Surface fan = coarse_fan(400);
  const Adjacency adj = vertex_adjacency(fan);
  const RowMatrixX3d normals = vertex_normals(fan);
  for (bool per_vertex : {true, false}) {
    INFO((per_vertex ? "per-vertex h" : "global h"));
    NeighbourhoodOptions o;
    o.per_vertex = per_vertex;
    const Neighbourhoods nb = geodesic_neighbourhoods(fan, adj, o, &normals);
    REQUIRE(nb.count(0) == 400);
    std::vector<int> row(nb.begin(0), nb.end(0));
    std::sort(row.begin(), row.end());
    for (int k = 0; k < 400; ++k) REQUIRE(row[k] == k + 1);
    CHECK(nb.radius[0] == Approx(1.0).epsilon(1e-12));
    for (int v = 1; v <= 400; ++v) {
      REQUIRE(nb.count(v) > 0);
      REQUIRE(std::find(nb.begin(v), nb.end(v), 0) != nb.end(v));
    }
  }
}

TEST_CASE("surface_rows: the fit's and the solver's rows of one gathering equal their own") {
  // What a curvature bake gathers (pipeline/part.cpp): with solver options, both sets from one
  // search each, exactly as the two separate gatherings give them; without, the fit's alone.
  const Surface s = torus(48, 16);
  const Adjacency adj = vertex_adjacency(s);
  const RowMatrixX3d normals = vertex_normals(s);
  NeighbourhoodOptions fit;
  fit.target_count = 36;
  fit.sigma = std::sqrt(36 / M_PI) * (1 + 1e-6);
  fit.keep_distance = false;
  NeighbourhoodOptions solver;
  solver.keep_distance = false;
  const SurfaceRows ti = surface_rows(s, adj, fit, &solver, normals);
  REQUIRE(ti.solver);
  require_same(*ti.solver, geodesic_neighbourhoods(s, adj, solver, &normals));
  require_same(ti.fit, geodesic_neighbourhoods(s, adj, fit));
  REQUIRE(ti.fit.index != ti.solver->index);  // not vacuous: two different sets
  const SurfaceRows ts = surface_rows(s, adj, fit, nullptr, normals);
  REQUIRE(!ts.solver);
  require_same(ts.fit, ti.fit);
}

TEST_CASE("geodesic_neighbourhoods: rows join the pieces a mesh's long edges join") {
  // Two 10 x 10 grids of spacing 1/9 joined by a strip of edges 2 long (18 spacings): every row
  // of either grid stays within about 0.5, so the rows fell apart into the two grids, and a source
  // on one never reached the other (the CesiumMilkTruck body's 46 vertices, main 66cd5cc). Every
  // strip edge joins the rows of its ends, both ways: the 10 along x and the 9 quads' diagonals.
  // Nothing else crosses.
  const Surface s = bridged_grids(10, 2.0);
  const Adjacency adj = vertex_adjacency(s);
  const RowMatrixX3d normals = vertex_normals(s);
  for (bool per_vertex : {true, false}) {
    INFO((per_vertex ? "per-vertex h" : "global h"));
    NeighbourhoodOptions o;
    o.per_vertex = per_vertex;
    const Neighbourhoods nb = geodesic_neighbourhoods(s, adj, o, &normals);
    int across = 0;  // row entries from one grid into the other
    for (int v = 0; v < 200; ++v)
      for (const int* p = nb.begin(v); p != nb.end(v); ++p) across += (v < 100) != (*p < 100);
    CHECK(across == 2 * (10 + 9));
  }
}
