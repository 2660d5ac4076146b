// Known-answer tests of AG maps on point clouds: the paper's Section 6.1 surfaces as clouds
// against their closed forms and their meshed versions, a sphere cloud without normals, two
// sheets, and the bake end to end with PLY input and output.
#include "agmap/pipeline/bake_points.h"

#include <CGAL/Point_set_3.h>
#include <CGAL/Point_set_3/IO/PLY.h>
#include <CGAL/Simple_cartesian.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "agmap/error.h"
#include "agmap/geometry/sampled_surfaces.h"
#include "agmap/mesh/shapes.h"
#include "agmap/pipeline/bake.h"
#include "agmap/speed/basic.h"
#include "support/accuracy.h"
#include "support/paths.h"

using namespace agmap;
using agmap::test::mean_relative_error;
using agmap::test::random_plane;
using agmap::test::sphere_points;

namespace {

constexpr double kPi = 3.14159265358979323846;

BakeSettings with_metric(Metric m, int axis = 0) {
  BakeSettings s;
  s.metric = m;
  s.frame_axis = axis;
  return s;
}

// An ASCII PLY of the points with a colour per point and no normals.
void write_cloud(const std::string& path, const RowMatrixX3d& P) {
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\nelement vertex " << P.rows()
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar "
         "red\nend_header\n";
  out.precision(17);
  for (int i = 0; i < P.rows(); ++i)
    out << P(i, 0) << ' ' << P(i, 1) << ' ' << P(i, 2) << ' ' << (i % 256) << '\n';
}

}  // namespace

TEST_CASE("cloud_ag_map: a random plane cloud under l1 and euclidean, as good as the mesh") {
  const Surface plane = random_plane();
  const int source = agmap::test::nearest_vertex(plane.V, 0.5, 0.5, 0);
  std::vector<double> l1(plane.V.rows()), eu(plane.V.rows());
  for (int v = 0; v < plane.V.rows(); ++v) {
    const Eigen::RowVector3d d = plane.V.row(v) - plane.V.row(source);
    l1[v] = std::abs(d.x()) + std::abs(d.y());
    eu[v] = d.norm();
  }
  // Normals from the points (no file normals): the plane's come out +-z.
  const CloudMap cl1 = cloud_ag_map(plane.V, {}, {source}, with_metric(Metric::l1, 0), "plane");
  const CloudMap ceu = cloud_ag_map(plane.V, {}, {source}, with_metric(Metric::euclidean), "plane");
  REQUIRE(cl1.normals_estimated);
  REQUIRE(cl1.two_sheet_points == 0);
  const double cloud_l1 = mean_relative_error(cl1.map.distance, l1);
  const double cloud_eu = mean_relative_error(ceu.map.distance, eu);
  const double mesh_l1 =
      mean_relative_error(ag_map(plane, l1_speed(plane, 0), {source}).distance, l1);
  const double mesh_eu =
      mean_relative_error(ag_map(plane, euclidean_speed(plane), {source}).distance, eu);
  INFO("l1 MRE cloud " << cloud_l1 << " mesh " << mesh_l1 << "; euclidean cloud " << cloud_eu
                       << " mesh " << mesh_eu);
  REQUIRE(cloud_l1 < 0.005);
  REQUIRE(cloud_eu < 0.005);
  REQUIRE(cloud_l1 <= 1.25 * mesh_l1 + 1e-4);
  REQUIRE(cloud_eu <= 1.25 * mesh_eu + 1e-4);
}

TEST_CASE("cloud_ag_map: the bent cylinder cloud under l1 and euclidean, as good as the mesh") {
  const BentCylinder cyl = bent_cylinder(random_plane());
  const Surface& s = cyl.surface;
  const int source = agmap::test::nearest_vertex(s.V, cyl.radius, 0, 0.5);
  const double theta0 = std::atan2(s.V(source, 1), s.V(source, 0));
  std::vector<double> l1(s.V.rows()), eu(s.V.rows());
  for (int v = 0; v < s.V.rows(); ++v) {
    double dtheta = std::abs(std::atan2(s.V(v, 1), s.V(v, 0)) - theta0);
    dtheta = std::min(dtheta, 2 * kPi - dtheta);
    const double dz = std::abs(s.V(v, 2) - s.V(source, 2));
    l1[v] = dz + cyl.radius * dtheta;
    eu[v] = std::hypot(dz, cyl.radius * dtheta);
  }
  const CloudMap cl1 = cloud_ag_map(s.V, {}, {source}, with_metric(Metric::l1, 2), "cylinder");
  const CloudMap ceu = cloud_ag_map(s.V, {}, {source}, with_metric(Metric::euclidean), "cylinder");
  REQUIRE(cl1.two_sheet_points == 0);
  // The estimated normals are radial and all on one side.
  int outward = 0;
  for (int v = 0; v < s.V.rows(); ++v) {
    const Eigen::RowVector3d radial = Eigen::RowVector3d(s.V(v, 0), s.V(v, 1), 0).normalized();
    REQUIRE(std::abs(cl1.normal.row(v).dot(radial)) > 0.95);
    outward += cl1.normal.row(v).dot(radial) > 0;
  }
  REQUIRE((outward == 0 || outward == s.V.rows()));
  const double cloud_l1 = mean_relative_error(cl1.map.distance, l1);
  const double cloud_eu = mean_relative_error(ceu.map.distance, eu);
  const double mesh_l1 = mean_relative_error(ag_map(s, l1_speed(s, 2), {source}).distance, l1);
  const double mesh_eu = mean_relative_error(ag_map(s, euclidean_speed(s), {source}).distance, eu);
  INFO("l1 MRE cloud " << cloud_l1 << " mesh " << mesh_l1 << "; euclidean cloud " << cloud_eu
                       << " mesh " << mesh_eu);
  REQUIRE(cloud_l1 < 0.006);  // measured 2.7e-3 (mesh 4.7e-3)
  REQUIRE(cloud_eu < 0.005);  // measured 2.1e-3 (mesh 2.0e-3)
  REQUIRE(cloud_l1 <= 1.25 * mesh_l1 + 1e-3);
  REQUIRE(cloud_eu <= 1.25 * mesh_eu + 1e-3);
}

TEST_CASE("cloud_ag_map: a sphere cloud without normals, euclidean against great circles") {
  const RowMatrixX3d P = sphere_points(4000, 1.0, 11);
  const int source = agmap::test::nearest_vertex(P, 0, 0, 1);
  const CloudMap c = cloud_ag_map(P, {}, {source}, with_metric(Metric::euclidean), "sphere");
  REQUIRE(c.normals_estimated);
  int outward = 0;
  for (int v = 0; v < P.rows(); ++v) {
    REQUIRE(std::abs(c.normal.row(v).dot(P.row(v))) > 0.98);
    outward += c.normal.row(v).dot(P.row(v)) > 0;
  }
  REQUIRE(outward == P.rows());  // all outward (the orientation seeds the top point upward)
  std::vector<double> exact(P.rows());
  for (int v = 0; v < P.rows(); ++v)
    exact[v] = std::acos(std::clamp(P.row(v).dot(P.row(source)), -1.0, 1.0));
  const double mre = mean_relative_error(c.map.distance, exact);
  INFO("MRE " << mre);
  REQUIRE(mre < 0.0025);  // measured 9.5e-4
  REQUIRE(part_report_json(c.report)["two_sheet_points"] == 0);
}

TEST_CASE("bake: PLY in, PLY out, end to end, two sheets warned, as-points on a mesh") {
  const std::string dir = test::scratch_dir("pipeline_bake_points");
  const RowMatrixX3d P = sphere_points(2000, 1.0, 4);
  write_cloud(dir + "/sphere.ply", P);
  BakeSettings s;
  s.input = dir + "/sphere.ply";
  s.output = dir + "/sphere_out.ply";
  s.metric = Metric::euclidean;
  s.source_point.emplace_back(0, 0, 1);
  s.dump_values = dir + "/values.txt";
  s.report = dir + "/report.json";
  const BakeResult r = bake(s);
  REQUIRE(r.written.size() == 3);
  REQUIRE(r.report["two_sheet_points"] == 0);
  REQUIRE(r.report["meshes"][0]["reached_vertices"] == 2000);
  REQUIRE(r.report["meshes"][0]["normals"] == "estimated");
  for (const char* key : {"h", "gamma", "mean_neighbours", "updates", "max_distance"})
    REQUIRE(r.report["meshes"][0].contains(key));
  // The output keeps the colour and carries ag_distance equal to the dumped values.
  CGAL::Point_set_3<CGAL::Simple_cartesian<double>::Point_3> ps;
  std::ifstream in(s.output);
  REQUIRE(CGAL::IO::read_PLY(in, ps));
  auto red = ps.property_map<unsigned char>("red");
  auto dist = ps.property_map<float>("ag_distance");
  auto reached = ps.property_map<float>("ag_reached");
  REQUIRE(red.second);
  REQUIRE(dist.second);
  REQUIRE(reached.second);
  std::ifstream values(s.dump_values);
  const int source = agmap::test::nearest_vertex(P, 0, 0, 1);
  int i = 0;
  double err = 0;
  for (auto it = ps.begin(); it != ps.end(); ++it, ++i) {
    double u;
    values >> u;
    REQUIRE(int(red.first[*it]) == i % 256);
    REQUIRE(dist.first[*it] == Approx(u).epsilon(1e-6));
    REQUIRE(reached.first[*it] == 1.0f);
    err += std::abs(u - std::acos(std::clamp(P.row(i).dot(P.row(source)), -1.0, 1.0)));
  }
  REQUIRE(err / 2000 < 0.03);

  // Two sheets 0.04 apart, closer than h: counted in the report.
  const Surface g = grid_plane(30, 30);
  RowMatrixX3d two(2 * g.V.rows(), 3);
  two.topRows(g.V.rows()) = g.V;
  two.bottomRows(g.V.rows()) = g.V;
  two.bottomRows(g.V.rows()).col(2).array() += 0.04;
  write_cloud(dir + "/sheets.ply", two);
  BakeSettings t;
  t.input = dir + "/sheets.ply";
  t.output = dir + "/sheets_out.ply";
  t.metric = Metric::euclidean;
  t.source_vertex = {0};
  const BakeResult rt = bake(t);
  REQUIRE(rt.report["two_sheet_points"] == two.rows());

  // Settings a cloud cannot honour fail before anything is written.
  BakeSettings bad = s;
  bad.output = dir + "/x.glb";
  REQUIRE_THROWS_AS(bake(bad), Error);
  bad = s;
  bad.output = dir + "/x.ply";
  bad.solver = SolverKind::ts;
  REQUIRE_THROWS_AS(bake(bad), Error);
  bad = s;
  bad.output = dir + "/x.ply";
  bad.source_point.clear();
  bad.source_vertex = {2000};
  REQUIRE_THROWS_AS(bake(bad), Error);
  REQUIRE_FALSE(std::filesystem::exists(dir + "/x.ply"));

  // --as-points: an OBJ icosphere's vertices as a cloud, written to glTF as for meshes; the map
  // is the great-circle distance within about what the mesh solve makes.
  const Surface ico = icosphere(3, 1.0);
  {
    std::ofstream obj(dir + "/ico.obj");
    obj.precision(17);
    for (int v = 0; v < ico.V.rows(); ++v)
      obj << "v " << ico.V(v, 0) << ' ' << ico.V(v, 1) << ' ' << ico.V(v, 2) << '\n';
    for (int f = 0; f < ico.F.rows(); ++f)
      obj << "f " << ico.F(f, 0) + 1 << ' ' << ico.F(f, 1) + 1 << ' ' << ico.F(f, 2) + 1 << '\n';
  }
  BakeSettings a;
  a.input = dir + "/ico.obj";
  a.output = dir + "/ico.glb";
  a.as_points = true;
  a.metric = Metric::euclidean;
  a.source_vertex = {0};
  a.dump_values = dir + "/ico.txt";
  const BakeResult ra = bake(a);
  REQUIRE(std::filesystem::exists(a.output));
  REQUIRE(ra.report["meshes"][0]["reached_vertices"] == ico.V.rows());
  std::ifstream iv(a.dump_values);
  double sum = 0;
  for (int v = 0; v < ico.V.rows(); ++v) {
    double u;
    iv >> u;
    sum += std::abs(u - std::acos(std::clamp(ico.V.row(v).dot(ico.V.row(0)), -1.0, 1.0)));
  }
  REQUIRE(sum / ico.V.rows() < 0.03);
}
