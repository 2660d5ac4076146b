// bake_part: one function for a mesh part and a cloud part, the same outputs for both kinds.
#include "agmap/pipeline/part.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "agmap/io/accessor.h"
#include "agmap/io/asset.h"
#include "agmap/io/document.h"
#include "agmap/mesh/shapes.h"
#include "agmap/pipeline/bake.h"
#include "support/paths.h"

using namespace agmap;

namespace {

Part part_of(const Surface& s, PartKind kind) {
  Part p;
  p.kind = kind;
  p.name = "cylinder";
  p.label = "mesh 'cylinder'";
  p.context = "cylinder";
  p.surface.V = s.V;
  if (kind == PartKind::mesh) p.surface.F = s.F;
  return p;
}

BakeSettings curvature_settings() {
  BakeSettings s;
  s.input = "cylinder";
  s.metric = Metric::euclidean;
  s.write_curvature = true;
  s.direction_attribute = true;
  return s;
}

std::vector<std::string> names(const std::vector<VertexAttribute>& attributes) {
  std::vector<std::string> out;
  for (const VertexAttribute& a : attributes) out.push_back(a.name);
  return out;
}

// Of the rows whose |z| is inside [0.25, 0.75] of the length (away from the open rims, where
// either fit is one-sided), the share whose k_max direction lies within `degrees` of the
// horizontal circle direction around the z axis.
double share_around_axis(const Surface& s, const RowMatrixX3d& kdir, double degrees) {
  int inside = 0, good = 0;
  for (Eigen::Index v = 0; v < s.V.rows(); ++v) {
    if (s.V(v, 2) < 0.25 * 2 || s.V(v, 2) > 0.75 * 2) continue;
    ++inside;
    const Eigen::Vector3d around = Eigen::Vector3d(-s.V(v, 1), s.V(v, 0), 0).normalized();
    const Eigen::Vector3d d = kdir.row(v).transpose().normalized();
    good += std::abs(d.dot(around)) > std::cos(degrees * M_PI / 180);
  }
  return inside ? static_cast<double>(good) / inside : 0.0;
}

}  // namespace

TEST_CASE(
    "bake_part: a mesh part and a cloud part give the same attributes, k_max around a cylinder") {
  const Surface s = cylinder(48, 24, 1.0, 2.0);  // 48 x 25 vertices
  const BakeSettings settings = curvature_settings();
  const PartBake mesh = bake_part(settings, part_of(s, PartKind::mesh), {0}, {}, {}, 0, 1);
  const PartBake cloud = bake_part(settings, part_of(s, PartKind::cloud), {0}, {}, {}, 0, 1);
  const std::vector<std::string> expected = {"_AG_DISTANCE", "_AG_REACHED",  "_AG_KMIN",
                                             "_AG_KMAX",     "_AG_KDIR_MAX", "_AG_DIRECTION"};
  CHECK(names(part_attributes(mesh)) == expected);
  CHECK(names(part_attributes(cloud)) == expected);  // clouds used to lack _AG_KDIR_MAX
  REQUIRE(mesh.curvature_direction.rows() == s.V.rows());
  REQUIRE(cloud.curvature_direction.rows() == s.V.rows());
  // The cylinder's k_max = 1/R runs around the axis: measured 1.0 (mesh) and 1.0 (cloud) of the
  // rows away from the rims within 10 degrees; 0.98 allows a stray row or two of the cloud fit.
  CHECK(share_around_axis(s, mesh.curvature_direction, 10) > 0.98);
  CHECK(share_around_axis(s, cloud.curvature_direction, 10) > 0.98);
  CHECK(mesh.report.coverage.unreached == 0);
  CHECK(cloud.report.coverage.unreached == 0);
  CHECK(part_report_json(mesh.report)["sources"] == 1);
  CHECK(part_report_json(cloud.report)["sources"] == 1);
}

TEST_CASE("bake_part: a part without a source is unreached, with its parts counted for a mesh") {
  const Surface s = cylinder(16, 4);
  const BakeSettings settings = curvature_settings();
  const PartBake mesh = bake_part(settings, part_of(s, PartKind::mesh), {}, {}, {}, 0, 1);
  CHECK_FALSE(mesh.solved);
  CHECK(mesh.report.coverage.unreached == s.V.rows());
  CHECK(mesh.report.coverage.parts == 1);
  CHECK(mesh.report.coverage.parts_without_source == 1);
  CHECK(names(part_attributes(mesh)) == std::vector<std::string>{"_AG_DISTANCE", "_AG_REACHED"});
  const PartBake cloud = bake_part(settings, part_of(s, PartKind::cloud), {}, {}, {}, 0, 1);
  CHECK(cloud.report.coverage.parts ==
        -1);  // a cloud's parts come from neighbourhoods it never built
  CHECK(part_report_json(cloud.report)["reached_vertices"] == 0);
}

TEST_CASE("bake: --as-points --write-curvature writes _AG_KDIR_MAX as a mesh bake does") {
  const std::string dir = test::scratch_dir("pipeline_part");
  const Surface s = cylinder(48, 24, 1.0, 2.0);
  const std::string in = dir + "/cylinder.obj";
  {
    std::ofstream f(in);
    f.precision(17);
    for (Eigen::Index v = 0; v < s.V.rows(); ++v)
      f << "v " << s.V(v, 0) << " " << s.V(v, 1) << " " << s.V(v, 2) << "\n";
    for (Eigen::Index t = 0; t < s.F.rows(); ++t)
      f << "f " << s.F(t, 0) + 1 << " " << s.F(t, 1) + 1 << " " << s.F(t, 2) + 1 << "\n";
  }
  BakeSettings settings = curvature_settings();
  settings.input = in;
  settings.as_points = true;
  settings.source_vertex = {0};
  settings.output = dir + "/cylinder.glb";
  bake(settings);
  const Asset a = load_asset(settings.output);
  const auto& attrs = a.document->json["meshes"][0]["primitives"][0]["attributes"];
  REQUIRE(attrs.contains("_AG_KDIR_MAX"));
  const std::vector<double> d = read_accessor(*a.document, attrs["_AG_KDIR_MAX"].get<int>(), true);
  REQUIRE(d.size() ==
          3 * static_cast<size_t>(s.V.rows()));  // OBJ output: one vertex per distinct corner
}
