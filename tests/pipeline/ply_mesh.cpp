// A PLY mesh (a PLY with a face element) is baked as a mesh, not as its points (issue 15): the
// same map as the same mesh from an OBJ, value for value, its faces written back as they came, a
// vertex no face uses left unreached, and --as-points still solving it as a cloud.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "agmap/error.h"
#include "agmap/io/point_cloud.h"
#include "agmap/mesh/shapes.h"
#include "agmap/pipeline/bake.h"
#include "support/accuracy.h"
#include "support/paths.h"

using namespace agmap;

namespace {

// The icosphere as an ASCII PLY mesh (double coordinates) with one more vertex that no face uses,
// and as an OBJ.
void write_meshes(const Surface& s, const std::string& ply, const std::string& obj) {
  std::ofstream p(ply);
  p.precision(17);
  p << "ply\nformat ascii 1.0\nelement vertex " << s.V.rows() + 1
    << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << s.F.rows()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int v = 0; v < s.V.rows(); ++v)
    p << s.V(v, 0) << ' ' << s.V(v, 1) << ' ' << s.V(v, 2) << '\n';
  p << "3 3 3\n";  // the stray vertex, outside the sphere
  for (int f = 0; f < s.F.rows(); ++f)
    p << "3 " << s.F(f, 0) << ' ' << s.F(f, 1) << ' ' << s.F(f, 2) << '\n';
  std::ofstream o(obj);
  o.precision(17);
  for (int v = 0; v < s.V.rows(); ++v)
    o << "v " << s.V(v, 0) << ' ' << s.V(v, 1) << ' ' << s.V(v, 2) << '\n';
  for (int f = 0; f < s.F.rows(); ++f)
    o << "f " << s.F(f, 0) + 1 << ' ' << s.F(f, 1) + 1 << ' ' << s.F(f, 2) + 1 << '\n';
}

std::vector<double> read_dump(const std::string& path) {
  std::ifstream f(path);
  std::vector<double> v;
  for (std::string line; std::getline(f, line);) v.push_back(std::stod(line));
  return v;
}

}  // namespace

TEST_CASE("bake: a PLY mesh is solved on its triangles and written back with its faces") {
  const std::string dir = test::scratch_dir("pipeline_ply_mesh");
  const Surface ico = icosphere(3, 1.0);  // 642 vertices, 1280 triangles
  write_meshes(ico, dir + "/ico.ply", dir + "/ico.obj");

  BakeSettings s;
  s.input = dir + "/ico.ply";
  s.output = dir + "/out.ply";
  s.metric = Metric::euclidean;
  s.source_vertex = {0};
  s.dump_values = dir + "/ply.txt";
  const BakeResult r = bake(s);
  const nlohmann::json& m = r.report["meshes"][0];
  CHECK(m["triangles"] == 1280);
  CHECK(m["vertices"] == 643);
  CHECK(m["welded_vertices"] == 642);
  CHECK(m["reached_vertices"] == 642);
  CHECK(!m.contains("normals"));  // a cloud's key: the mesh needs no normals of its own

  // The same mesh from an OBJ: the same map, value for value (the PLY's stray vertex aside).
  BakeSettings o = s;
  o.input = dir + "/ico.obj";
  o.output = dir + "/out.glb";
  o.dump_values = dir + "/obj.txt";
  bake(o);
  const std::vector<double> u = read_dump(s.dump_values), w = read_dump(o.dump_values);
  REQUIRE(u.size() == 643);
  REQUIRE(w.size() == 642);
  for (int v = 0; v < 642; ++v) REQUIRE(u[v] == w[v]);
  CHECK(u[642] == -1.0);  // on no face: unreached
  std::vector<double> exact(642), mesh_u(u.begin(), u.begin() + 642);
  for (int v = 0; v < 642; ++v)
    exact[v] = std::acos(std::clamp(ico.V.row(v).dot(ico.V.row(0)), -1.0, 1.0));
  // solver/validation_euclidean measures 2.25e-3 on this icosphere from vertex 0.
  CHECK(test::mean_relative_error(mesh_u, exact) < 3.4e-3);

  // Written back: every face as it came, ag_distance and ag_reached per vertex of the file.
  const PlyAsset out = load_ply(s.output);
  REQUIRE(out.faces.size() == 1280);
  for (int f = 0; f < 1280; ++f)
    REQUIRE(out.faces[f] == std::vector<int>{ico.F(f, 0), ico.F(f, 1), ico.F(f, 2)});
  REQUIRE(out.cloud.P.rows() == 643);

  // A source on the stray vertex is refused; --solver ts (triangles) works on a PLY mesh.
  BakeSettings bad = s;
  bad.output = dir + "/bad.ply";
  bad.source_vertex = {642};
  REQUIRE_THROWS_WITH(bake(bad), s.input + ": --source-vertex 642: the vertex is on no face");
  bad.source_vertex = {643};
  REQUIRE_THROWS_WITH(bake(bad), s.input +
                                     ": --source-vertex 643 is out of range (the mesh has 643 "
                                     "vertices, numbered from 0)");
  bad.source_vertex = {0};
  bad.isocontours = 4;  // a PLY holds no polylines
  REQUIRE_THROWS_WITH(bake(bad), Catch::Contains("add --curves-json PATH"));
  REQUIRE_FALSE(std::filesystem::exists(bad.output));
  BakeSettings ts = s;
  ts.output = dir + "/ts.ply";
  ts.solver = SolverKind::ts;
  ts.dump_values = dir + "/ts.txt";
  bake(ts);
  const std::vector<double> t = read_dump(ts.dump_values);
  CHECK(t[0] == 0.0);
  CHECK(t[642] == -1.0);

  // --as-points: the vertices as a cloud (the stray one too), the faces still written back.
  BakeSettings cloud = s;
  cloud.as_points = true;
  cloud.output = dir + "/cloud.ply";
  cloud.dump_values = dir + "/cloud.txt";
  const BakeResult rc = bake(cloud);
  CHECK(rc.report["meshes"][0]["triangles"] == 0);
  CHECK(rc.report["meshes"][0].contains("normals"));
  CHECK(load_ply(cloud.output).faces.size() == 1280);
}
