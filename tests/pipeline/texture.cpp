// The texture stage's pieces with known answers: file names per mesh, flag checks, the vertex
// copies a per-corner UV set needs, and the input UVs read per primitive.
#include "agmap/pipeline/texture.h"

#include <catch2/catch.hpp>

#include "agmap/error.h"
#include "agmap/io/uv.h"
#include "support/paths.h"

using namespace agmap;

TEST_CASE("texture_path: mesh 0 keeps the path, others get _<mesh> before the extension") {
  CHECK(texture_path("out/duck.exr", 0) == "out/duck.exr");
  CHECK(texture_path("out/duck.exr", 2) == "out/duck_2.exr");
  CHECK(texture_path("t.png", 1) == "t_1.png");
}

TEST_CASE("check_texture_settings: extensions, size, padding") {
  BakeSettings s;
  s.input = "in.glb";
  s.texture = "t.EXR";
  CHECK_NOTHROW(check_texture_settings(s));
  s.texture = "t.tiff";
  CHECK_NOTHROW(check_texture_settings(s));
  s.texture = "t.bmp";
  CHECK_THROWS_AS(check_texture_settings(s), Error);
  s.texture = "t.png";
  s.texture_size = 0;
  CHECK_THROWS_AS(check_texture_settings(s), Error);
  s.texture_size = 64;
  s.padding = -1;
  CHECK_THROWS_AS(check_texture_settings(s), Error);
  s.padding = 8;
  s.preview = "p.jpg";
  CHECK_THROWS_AS(check_texture_settings(s), Error);
  s.preview = "t.png";
  CHECK_THROWS_AS(check_texture_settings(s), Error);  // the same file as the texture
  BakeSettings none;
  none.texture_size = 0;  // no texture asked for: sizes do not matter
  CHECK_NOTHROW(check_texture_settings(none));
  CHECK_FALSE(wants_texture(none));
}

TEST_CASE("uv_copy_split: a quad cut along its diagonal seam copies the two seam vertices") {
  RowMatrixX3i T(2, 3);
  T << 0, 1, 2, 0, 2, 3;
  Eigen::MatrixX2d uv(6, 2);
  // Triangle 0 in one chart, triangle 1 in another: vertices 0 and 2 get two UVs each.
  uv << 0, 0, 0.4, 0, 0.4, 0.4, 0.6, 0.6, 1, 1, 0.6, 1;
  const UVCopySplit s = uv_copy_split(T, uv, 5);  // vertex 4 is unused
  CHECK(s.added == 2);
  CHECK(s.original_vertex == std::vector<int>{0, 1, 2, 3, 4, 0, 2});
  CHECK(s.vertex_of_corner == std::vector<int>{0, 1, 2, 5, 6, 3});
  CHECK(s.vertex_uv(5, 0) == 0.6);
  CHECK(s.vertex_uv(6, 1) == 1.0);
  CHECK(s.vertex_uv(4, 0) == 0.0);
  // Identical UVs on shared corners: no copy.
  Eigen::MatrixX2d same(6, 2);
  same << 0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1;
  CHECK(uv_copy_split(T, same, 4).added == 0);
  CHECK_THROWS_AS(uv_copy_split(T, same.topRows(3), 4), Error);
}

TEST_CASE("mesh_uv: Duck has TEXCOORD_0 per corner, Box has none") {
  const Asset duck = load_asset(test::shared_data("gltf/Duck/glTF-Binary/Duck.glb"));
  const MeshUV d = mesh_uv(duck, 0, 0);
  REQUIRE(d.complete);
  REQUIRE(d.primitives.size() == 1);
  CHECK(d.primitives[0].triangles.rows() == duck.meshes[0].stats.input_triangles);
  CHECK(d.primitives[0].corner_uv.rows() == 3 * d.primitives[0].triangles.rows());
  CHECK(d.primitives[0].corner_uv.minCoeff() >= 0.0);
  CHECK(d.primitives[0].corner_uv.maxCoeff() <= 1.0);
  CHECK_FALSE(mesh_uv(duck, 0, 1).complete);
  const Asset box = load_asset(test::shared_data("gltf/Box/glTF-Binary/Box.glb"));
  const MeshUV b = mesh_uv(box, 0, 0);
  CHECK_FALSE(b.complete);
  CHECK(b.primitives[0].triangles.rows() == 12);
  CHECK(b.primitives[0].corner_uv.rows() == 0);
}
