#include "agmap/bake/uv_atlas.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/bake/gutter.h"
#include "agmap/bake/rasterise.h"
#include "agmap/bake/uv_overlap.h"
#include "agmap/error.h"
#include "agmap/mesh/shapes.h"
#include "bake/obj_mesh.h"
#include "support/paths.h"

using namespace agmap;

namespace {

// What every atlas must satisfy, whatever the mesh.
void check_atlas(const Surface& s, const UVAtlas& a, const UVAtlasOptions& opt) {
  const int nf = static_cast<int>(s.F.rows());
  REQUIRE(a.uv.rows() == 3 * nf);
  REQUIRE(a.uv.minCoeff() >= 0.0);
  REQUIRE(a.uv.maxCoeff() <= 1.0);
  // Every triangle positive area in (u, 1 - v): the surface's orientation kept.
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector2d p0(a.uv(3 * f, 0), 1 - a.uv(3 * f, 1)),
        p1(a.uv(3 * f + 1, 0), 1 - a.uv(3 * f + 1, 1)),
        p2(a.uv(3 * f + 2, 0), 1 - a.uv(3 * f + 2, 1));
    const Eigen::Vector2d e1 = p1 - p0, e2 = p2 - p0;
    REQUIRE(e1.x() * e2.y() - e1.y() * e2.x() > 0);
  }
  REQUIRE(a.distortion.flipped == 0);
  REQUIRE(a.distortion.degenerate == 0);
  // No two triangles share UV area (charts do not overlap each other or themselves).
  REQUIRE(uv_overlap(a.uv).pair_count == 0);
  // Charts partition the faces; chart_of_face agrees.
  int counted = 0;
  for (size_t c = 0; c < a.charts.size(); ++c)
    for (int f : a.charts[c]) {
      REQUIRE(a.chart_of_face[f] == static_cast<int>(c));
      ++counted;
    }
  REQUIRE(counted == nf);
  // Charts keep the margin: rasterised with gutters of half the margin, no texel is claimed by
  // two charts (each chart baked alone, texel sets disjoint).
  const int N = opt.texture_size;
  std::vector<int> owner(static_cast<size_t>(N) * N, -1);
  for (size_t c = 0; c < a.charts.size(); ++c) {
    UVTriangles t;
    t.uv.resize(3 * a.charts[c].size(), 2);
    for (size_t i = 0; i < a.charts[c].size(); ++i)
      t.uv.middleRows(3 * i, 3) = a.uv.middleRows(3 * a.charts[c][i], 3);
    t.value.assign(t.uv.rows(), static_cast<double>(c));
    Texture tex = rasterise(t, {N, N});
    add_gutters(
        tex, opt.margin_texels / 2 - 1);  // conservative coverage may take one texel more per side
    for (size_t i = 0; i < owner.size(); ++i)
      if (tex.state[i] != Texel::background) {
        REQUIRE(owner[i] == -1);
        owner[i] = static_cast<int>(c);
      }
  }
  // The split list: exactly the vertices whose corners lie in more than one place.
  for (int v : a.split.split_vertices)
    REQUIRE(std::count(a.split.original_vertex.begin(), a.split.original_vertex.end(), v) > 1);
}

}  // namespace

TEST_CASE("uv_atlas: a plane is one chart without distortion") {
  const Surface s = grid_plane(8, 8, 2.0, 1.0);
  UVAtlasOptions opt;
  opt.texture_size = 256;
  const UVAtlas a = uv_atlas(s, opt);
  check_atlas(s, a, opt);
  REQUIRE(a.charts.size() == 1);
  REQUIRE(a.split.split_vertices.empty());
  REQUIRE(a.distortion.stretch_l2 == Approx(1.0).margin(1e-6));
  REQUIRE(a.distortion.angle_max == Approx(1.0).margin(1e-6));
  // 2:1 rectangle lying wide in the square less the margin: width 1 - 8/256.
  REQUIRE(a.uv_per_unit == Approx((1.0 - 8.0 / 256) / 2.0).margin(1e-6));
  REQUIRE(a.distortion.square_use == Approx(0.5 * std::pow(1.0 - 8.0 / 256, 2)).margin(1e-6));
}

TEST_CASE("uv_atlas: a sphere is cut into disks with bounded distortion") {
  const Surface s = icosphere(3);
  UVAtlasOptions opt;
  opt.texture_size = 256;
  opt.margin_texels = 4;
  const UVAtlas a = uv_atlas(s, opt);
  check_atlas(s, a, opt);
  REQUIRE(a.charts.size() >= 2);  // a closed surface is no disk
  REQUIRE(a.charts.size() <= 40);
  REQUIRE(!a.split.split_vertices.empty());
  // Charts within 60-degree normal cones of a sphere: LSCM keeps them nearly isometric.
  REQUIRE(a.distortion.stretch_l2 < 1.15);
  REQUIRE(a.distortion.angle_mean < 1.1);
  REQUIRE(a.distortion.area_mean < 1.3);
  REQUIRE(a.distortion.square_use > 0.3);
  WARN("icosphere(3): " << a.charts.size() << " charts, L2 " << a.distortion.stretch_l2
                        << ", angle " << a.distortion.angle_mean << ", area "
                        << a.distortion.area_mean << ", use " << a.distortion.square_use);
}

TEST_CASE("uv_atlas: spot (a real mesh) gets a valid atlas with bounded distortion") {
  const test::ObjMesh spot = test::load_obj_mesh(test::shared_data("meshes/spot/spot.obj"));
  UVAtlasOptions opt;
  opt.texture_size = 512;
  opt.margin_texels = 4;
  const UVAtlas a = uv_atlas(spot.surface, opt);
  check_atlas(spot.surface, a, opt);
  REQUIRE(a.distortion.stretch_l2 < 1.5);
  REQUIRE(a.distortion.angle_mean < 1.3);
  REQUIRE(a.distortion.square_use > 0.25);
  WARN("spot: " << a.charts.size() << " charts, L2 " << a.distortion.stretch_l2 << ", angle "
                << a.distortion.angle_mean << ", area " << a.distortion.area_mean << ", use "
                << a.distortion.square_use);
}

TEST_CASE("uv_vertex_split: a vertex on a seam gets one copy per chart") {
  RowMatrixX3i F(2, 3);
  F << 0, 1, 2, 2, 1, 3;
  Eigen::MatrixX2d uv(6, 2);
  uv << 0, 0, 1, 0, 0, 1,  // face 0
      0, 1, 1, 0, 1, 1;    // face 1 shares vertices 1 and 2 with the same UVs
  UVSplit s = uv_vertex_split(F, uv);
  REQUIRE(s.original_vertex.size() == 4);
  REQUIRE(s.split_vertices.empty());
  uv.row(3) << 0.5, 0.5;  // vertex 2 at another place in face 1
  s = uv_vertex_split(F, uv);
  REQUIRE(s.original_vertex.size() == 5);
  REQUIRE(s.split_vertices == std::vector<int>{2});
  REQUIRE(s.vertex_of_corner[2] != s.vertex_of_corner[3]);
  REQUIRE(s.vertex_of_corner[1] == s.vertex_of_corner[4]);
  REQUIRE_THROWS_AS(uv_vertex_split(F, Eigen::MatrixX2d(3, 2)), Error);
  REQUIRE_THROWS_AS(uv_atlas(Surface{}), Error);
}
