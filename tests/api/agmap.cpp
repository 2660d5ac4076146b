// <agmap/agmap.h>, the library's public API, used as a consumer uses it (Eigen matrices in,
// per-row values out): known answers on a plane and a sphere cloud, equality with the CLI's
// --dump-values on a shared mesh, the solver object against the one-shot form, welding of
// split vertices, curves, and the one-line errors.
#include <agmap/agmap.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/accuracy.h"
#include "support/obj_positions.h"
#include "support/paths.h"
#include "support/run.h"

using namespace agmap;

namespace {

// The OBJ's `v` and `f` lines as the public matrices.
void read_obj(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  const Surface s = test::read_obj_positions(path);
  V = s.V;
  F = s.F;
}

std::vector<double> read_dump(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> out;
  std::string word;
  while (in >> word) out.push_back(word == "inf" ? -1.0 : std::stod(word));
  return out;
}

// The unit-square plane of the validation tests, as public matrices.
void plane(Eigen::MatrixXd& V, Eigen::MatrixXi& F, int count = 3000) {
  const Surface s = test::random_plane(count);
  V = s.V;
  F = s.F;
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

TEST_CASE("distance: euclidean on the plane is the straight-line distance") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  plane(V, F);
  const int source = test::nearest_vertex(V, 0.5, 0.5, 0);
  DistanceOptions o;
  o.metric = "euclidean";
  const std::vector<double> u = distance(V, F, {source}, o);
  REQUIRE(u.size() == static_cast<size_t>(V.rows()));
  std::vector<double> exact(u.size());
  for (Eigen::Index v = 0; v < V.rows(); ++v) exact[v] = (V.row(v) - V.row(source)).norm();
  // Measured 0.00083.
  CHECK(test::mean_relative_error(u, exact) < 0.002);
  CHECK(u[source] == 0);
}

TEST_CASE("distance: equals the CLI's --dump-values on woody.obj, default and ts euclidean") {
  const std::string obj = test::shared_data("meshes/woody.obj");
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  read_obj(obj, V, F);
  const std::string dir = test::scratch_dir("api_woody");
  struct Case {
    std::vector<std::string> flags;
    DistanceOptions options;
  };
  DistanceOptions ts;
  ts.metric = "euclidean";
  ts.solver = "ts";
  DistanceOptions f2;
  f2.metric = "curvature-variation";
  f2.anisotropy = 3;
  for (const Case& c : {Case{{}, {}}, Case{{"--metric", "euclidean", "--solver", "ts"}, ts},
                        Case{{"--metric", "curvature-variation", "--anisotropy", "3"}, f2}}) {
    std::vector<std::string> args = {"bake",
                                     obj,
                                     "-o",
                                     dir + "/out.glb",
                                     "--source-vertex",
                                     "7",
                                     "--source-vertex",
                                     "300",
                                     "--dump-values",
                                     dir + "/u.txt",
                                     "--quiet"};
    args.insert(args.end(), c.flags.begin(), c.flags.end());
    const test::RunResult r = test::run_agmap(args);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const std::vector<double> cli = read_dump(dir + "/u.txt");
    const std::vector<double> lib = distance(V, F, {7, 300}, c.options);
    // The same stages on the same welded surface: equal up to the CLI's %.9g (measured 1.8e-9 of
    // the largest value, which is that rounding).
    double umax = 0;
    for (double x : cli) umax = std::max(umax, x);
    CHECK(max_abs_difference(lib, cli) <= 1e-8 * umax);
  }
}

TEST_CASE(
    "distance: equals the CLI's --dump-values on spot.obj, curvature and curvature-variation") {
  // woody (above) is planar, where both curvature speeds are 1: only a curved mesh checks that the
  // library's curvature stage and speed are the CLI's. A library built at an older commit than the
  // CLI differed by up to 2.2% on fandisk's f1 map (session 14).
  const std::string obj = test::shared_data("meshes/spot/spot.obj");
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  read_obj(obj, V, F);
  const std::string dir = test::scratch_dir("api_spot");
  DistanceOptions f2;
  f2.metric = "curvature-variation";
  for (const auto& [flag, options] :
       {std::pair<std::string, DistanceOptions>{"curvature", {}}, {"curvature-variation", f2}}) {
    INFO(flag);
    const test::RunResult r =
        test::run_agmap({"bake", obj, "-o", dir + "/out.glb", "--source-vertex", "0", "--metric",
                         flag, "--dump-values", dir + "/u.txt", "--quiet"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const std::vector<double> cli = read_dump(dir + "/u.txt");
    const std::vector<double> lib = distance(V, F, {0}, options);
    double umax = 0;
    for (double x : cli) umax = std::max(umax, x);
    // %.9g rounding, as above (measured 4.9e-9 relative at most, spot f1 and f2).
    CHECK(max_abs_difference(lib, cli) <= 1e-8 * umax);
  }
}

TEST_CASE(
    "DistanceSolver: many source sets, each equal to the one-shot map, also from two threads") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  read_obj(test::shared_data("meshes/woody.obj"), V, F);
  const DistanceSolver solver(V, F);
  CHECK(solver.rows() == V.rows());
  const std::vector<std::vector<int>> sets = {{0}, {100, 400}, {693}};
  std::vector<std::vector<double>> threaded(sets.size());
  std::vector<std::thread> threads;
  for (size_t k = 0; k < 2; ++k)
    threads.emplace_back([&, k] { threaded[k] = solver.solve(sets[k]); });
  for (auto& t : threads) t.join();
  threaded[2] = solver.solve(sets[2]);
  for (size_t k = 0; k < sets.size(); ++k) {
    const std::vector<double> once = distance(V, F, sets[k]);
    CHECK(max_abs_difference(threaded[k], once) == 0);
    for (int s : sets[k]) CHECK(once[s] == 0);
  }
  const DistanceMap map = solver.solve_map({0});
  CHECK(max_abs_difference(map.distance, threaded[0]) == 0);
  CHECK(map.reached == V.rows());
  CHECK(map.direction.rows() == V.rows());
  CHECK(map.direction.row(100).norm() == Approx(1.0));
}

TEST_CASE(
    "distance: rows split at a seam weld into one vertex with one value, unused rows get -1") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  plane(V, F, 800);
  // Split the plane along x = 0.5: every face right of it refers to copies of its vertices.
  const Eigen::Index n = V.rows();
  Eigen::MatrixXd Vs(2 * n + 1, 3);
  Vs << V, V, Eigen::RowVector3d(9, 9, 9);  // the last row: used by no face
  Eigen::MatrixXi Fs = F;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if ((V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).x() / 3 > 0.5)
      Fs.row(f).array() += static_cast<int>(n);
  DistanceOptions o;
  o.metric = "euclidean";
  const std::vector<double> whole = distance(V, F, {0}, o);
  const std::vector<double> split = distance(Vs, Fs, {0}, o);
  REQUIRE(split.size() == static_cast<size_t>(2 * n + 1));
  CHECK(split[2 * n] == -1);
  for (Eigen::Index v = 0; v < n; ++v) {
    // A copy that no face uses is -1; every used copy has the welded vertex's value.
    for (double x : {split[v], split[v + n]})
      if (x != -1) REQUIRE(x == whole[v]);
    REQUIRE(std::max(split[v], split[v + n]) == whole[v]);
  }
  o.weld_tolerance = 0;  // exact copies still weld: the positions are equal
  CHECK(max_abs_difference(distance(Vs, Fs, {0}, o), split) == 0);
}

TEST_CASE("distance_points: euclidean on a sphere cloud is the great-circle distance") {
  const RowMatrixX3d P = test::sphere_points(4000, 1.0, 7);
  DistanceOptions o;
  o.metric = "euclidean";
  const Eigen::MatrixXd Pm = P;
  const std::vector<double> u = distance_points(Pm, {0}, Eigen::MatrixXd(), o);
  std::vector<double> exact(u.size());
  for (Eigen::Index v = 0; v < Pm.rows(); ++v)
    exact[v] = std::acos(std::clamp(Pm.row(v).dot(Pm.row(0)), -1.0, 1.0));
  CHECK(test::mean_relative_error(u, exact) < 0.002);  // measured 0.00096
  // Given normals (the sphere's own) instead of estimated ones.
  const PointDistanceSolver solver(Pm, Pm, o);
  const std::vector<double> given = solver.solve({0});
  CHECK(test::mean_relative_error(given, exact) < 0.002);  // measured 0.00096
  CHECK((solver.normals() - Pm).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("isocontours: on the plane from its centre, circles at their level") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  plane(V, F);
  const int source = test::nearest_vertex(V, 0.5, 0.5, 0);
  DistanceOptions o;
  o.metric = "euclidean";
  const DistanceSolver solver(V, F, o);
  const std::vector<double> u = solver.solve({source});
  for (const std::vector<SurfaceCurve>& curves :
       {isocontours(V, F, u, {0.2, 0.3}), solver.isocontours(u, {0.2, 0.3})}) {
    REQUIRE(curves.size() == 2);
    for (const SurfaceCurve& c : curves) {
      CHECK(c.closed);
      REQUIRE(c.points.rows() > 20);
      REQUIRE(c.values.size() == static_cast<size_t>(c.points.rows()));
      for (Eigen::Index i = 0; i < c.points.rows(); ++i) {
        CHECK(c.values[i] == c.level);
        // Measured: every point within 0.64% of its level's radius.
        REQUIRE(std::abs((c.points.row(i) - V.row(source)).norm() - c.level) < 0.015 * c.level);
      }
    }
  }
}

TEST_CASE("trace_path: from a corner of the plane straight back to the source") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  plane(V, F);
  const int source = test::nearest_vertex(V, 0.5, 0.5, 0);
  const int start = test::nearest_vertex(V, 0.95, 0.9, 0);
  DistanceOptions o;
  o.metric = "euclidean";
  const DistanceSolver solver(V, F, o);
  const DistanceMap map = solver.solve_map({source});
  const double straight = (V.row(start) - V.row(source)).norm();
  for (const SurfaceCurve& p :
       {solver.trace_path(map, start), trace_path(V, F, map.distance, start, map.direction),
        trace_path(V, F, map.distance, start)}) {
    REQUIRE(p.source == source);
    REQUIRE(p.points.rows() > 2);
    CHECK((p.points.row(0) - V.row(start)).norm() == 0);
    CHECK((p.points.row(p.points.rows() - 1) - V.row(source)).norm() == 0);
    double length = 0;
    for (Eigen::Index i = 1; i < p.points.rows(); ++i) {
      length += (p.points.row(i) - p.points.row(i - 1)).norm();
      REQUIRE(p.values[i] < p.values[i - 1]);
    }
    // Measured 1.0003 (solver and one-shot with directions), 1.0072 (down the gradient).
    CHECK(length < straight * 1.02);
  }
}

TEST_CASE("agmap.h errors: one line naming the argument") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  plane(V, F, 200);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DistanceOptions o;
  o.metric = "taxicab";
  CHECK(message([&] { distance(V, F, {0}, o); }) ==
        "metric: unknown metric 'taxicab' (expected euclidean, l1, curvature or "
        "curvature-variation)");
  CHECK(message([&] { distance(V, F, {}); }) == "sources: no source vertex given");
  CHECK(message([&] { distance(V, F, {200}); }) ==
        "sources: vertex 200 is out of range (there are 200 rows, numbered from 0)");
  CHECK(message([&] { distance(V.leftCols(2), F, {0}); }) ==
        "V: 2 columns, expected 3 (#V x 3 positions)");
  Eigen::MatrixXi bad = F;
  bad(3, 1) = 500;
  CHECK(message([&] { distance(V, bad, {0}); }) ==
        "F: triangle 3 refers to vertex 500 (V has 200 rows)");
  Eigen::MatrixXd nan = V;
  nan(5, 2) = std::nan("");
  CHECK(message([&] { distance(nan, F, {0}); }) == "V: row 5 is not finite");
  o = {};
  o.B = 1;
  o.anisotropy = 2;
  CHECK(message([&] { distance(V, F, {0}, o); }) ==
        "curvature speed: give --B or --anisotropy, not both");
  o = {};
  o.anisotropy = 5000;
  CHECK(message([&] { distance(V, F, {0}, o); }) ==
        "anisotropy: 5000 is out of range (must be 1 to 1000)");
  o = {};
  o.solver = "ts";
  CHECK(message([&] { distance_points(V, {0}, Eigen::MatrixXd(), o); }) ==
        "solver: ts needs triangles; a point cloud has none");
  CHECK(message([&] { DistanceSolver(V, F).isocontours(std::vector<double>(3, 0.0), {0.5}); }) ==
        "u: 3 values for 200 rows of V");
}
