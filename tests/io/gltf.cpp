// Loading glTF: the input-vertex numbering over meshes and primitives, strips and fans, strides,
// sparse and quantized accessors, Draco, non-triangle primitives carried through.
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "agmap/io/accessor.h"
#include "agmap/io/asset.h"
#include "agmap/io/document.h"
#include "agmap/io/inspect.h"
#include "io/fixtures.h"
#include "support/paths.h"
#include "support/validator.h"

using namespace agmap;
using agmap::test::GltfBuilder;
using agmap::test::many_kinds;

namespace {

void check_many_kinds(const Asset& a) {
  REQUIRE(a.meshes.size() == 4);
  REQUIRE(a.input_vertex_count == 12 + 3 + 6 + 3);
  const MeshSurface& sheet = a.meshes[0];
  REQUIRE(sheet.mesh == 0);
  REQUIRE(sheet.name == "sheet");
  REQUIRE(sheet.first_input_vertex == 0);
  REQUIRE(sheet.primitives.size() == 3);  // the LINES primitive takes no numbers
  REQUIRE(sheet.primitives[1].primitive == 1);
  REQUIRE(sheet.primitives[1].first_input_vertex == 4);
  REQUIRE(sheet.primitives[2].first_input_vertex == 8);
  REQUIRE(sheet.stats.input_vertices == 12);
  REQUIRE(sheet.stats.input_triangles == 2 + 2 + 2);
  REQUIRE(sheet.stats.welded_vertices == 7);
  REQUIRE(sheet.stats.components == 1);
  REQUIRE(sheet.stats.boundary_loops == 1);
  REQUIRE(sheet.stats.boundary_edges == 6);
  REQUIRE(sheet.stats.nonmanifold_edges == 0);
  // Welding across primitives: the strip's first vertex is the square's second.
  REQUIRE(sheet.welded_of_input[4] == sheet.welded_of_input[1]);
  REQUIRE(sheet.welded_of_input[9] == sheet.welded_of_input[3]);
  // Every face keeps the primitives' counter-clockwise winding (+z normals).
  for (int f = 0; f < sheet.surface.F.rows(); ++f) {
    const Eigen::RowVector3d a0 = sheet.surface.V.row(sheet.surface.F(f, 0));
    const Eigen::Vector3d e1 = (sheet.surface.V.row(sheet.surface.F(f, 1)) - a0).transpose();
    const Eigen::Vector3d e2 = (sheet.surface.V.row(sheet.surface.F(f, 2)) - a0).transpose();
    REQUIRE(e1.cross(e2).z() > 0);
  }

  const MeshSurface& inter = a.meshes[1];
  REQUIRE(inter.first_input_vertex == 12);
  REQUIRE(inter.surface.V.rows() == 3);
  REQUIRE(inter.surface.V(1, 0) == 3.0);  // not the normal's bytes
  REQUIRE(inter.surface.V(2, 1) == 3.0);

  const MeshSurface& quant = a.meshes[2];
  REQUIRE(quant.first_input_vertex == 15);
  REQUIRE(quant.stats.input_vertices == 6);
  REQUIRE(quant.surface.V.rows() == 5);  // (0,0,0) shared by both primitives
  REQUIRE(quant.surface.V.colwise().maxCoeff()(0) == 2.0);
  REQUIRE(quant.surface.V(1, 0) == 1.0);  // 32767 normalized

  const MeshSurface& sparse = a.meshes[3];
  REQUIRE(sparse.first_input_vertex == 21);
  REQUIRE(sparse.surface.V.rows() == 3);
  REQUIRE(sparse.surface.V(1, 0) == 5.0);
  REQUIRE(sparse.surface.V(2, 1) == 5.0);
}

}  // namespace

TEST_CASE("load_asset: glTF numbering, strips, fans, strides, quantized and sparse accessors") {
  const std::string dir = test::scratch_dir("io_gltf_kinds");
  const GltfBuilder b = many_kinds();
  for (const std::string& p : {b.write_gltf(dir, "kinds"), b.write_embedded(dir, "kinds_embedded"),
                               b.write_glb(dir, "kinds")}) {
    INFO(p);
    check_many_kinds(load_asset(p));
    const test::ValidatorReport r = test::validate_gltf(p);
    INFO(r.summary());
    REQUIRE(r.errors == 0);
  }
}

TEST_CASE("load_asset: the shared glTF samples weld to the counts SOURCES.md gives") {
  struct Case {
    const char* file;
    int input, welded, components, uv_sets;
  };
  for (const Case& c :
       {Case{"gltf/Box/glTF/Box.gltf", 24, 8, 1, 0},
        Case{"gltf/Box/glTF-Binary/Box.glb", 24, 8, 1, 0},
        Case{"gltf/Box/glTF-Draco-Binary/Box_Draco.glb", 24, 8, 1, 0},
        Case{"gltf/BoxTextured/glTF/BoxTextured.gltf", 24, 8, 1, 1},
        Case{"gltf/BoxTextured/glTF-Binary/BoxTextured.glb", 24, 8, 1, 1},
        Case{"gltf/BoxTextured/glTF-Embedded/BoxTextured.gltf", 24, 8, 1, 1},
        Case{"gltf/Duck/glTF/Duck.gltf", 2399, 2108, 1, 1},
        Case{"gltf/Duck/glTF-Binary/Duck.glb", 2399, 2108, 1, 1},
        Case{"gltf/Fox/glTF/Fox.gltf", 1728, 290, 1, 1},
        Case{"gltf/Fox/glTF-Binary/Fox.glb", 1728, 290, 1, 1},
        Case{"gltf/SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf", 14, 14, 1, 0},
        Case{"gltf/SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf", 14, 14, 1, 0}}) {
    INFO(c.file);
    const Asset a = load_asset(test::shared_data(c.file));
    REQUIRE(a.meshes.size() == 1);
    const WeldStats& s = a.meshes[0].stats;
    REQUIRE(s.input_vertices == c.input);
    REQUIRE(s.welded_vertices == c.welded);
    REQUIRE(s.components == c.components);
    REQUIRE(a.meshes[0].uv_sets.size() == static_cast<size_t>(c.uv_sets));
    REQUIRE(s.nonmanifold_edges == 0);
    REQUIRE(s.degenerate_faces == 0);
  }
  // Closed surfaces.
  for (const char* f :
       {"gltf/Box/glTF/Box.gltf", "gltf/Duck/glTF/Duck.gltf", "gltf/Fox/glTF-Binary/Fox.glb"})
    REQUIRE(load_asset(test::shared_data(f)).meshes[0].stats.boundary_loops == 0);
  // The milk truck: two meshes, two primitives each; the numbering runs over both.
  const Asset truck =
      load_asset(test::shared_data("gltf/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf"));
  REQUIRE(truck.meshes.size() == 2);
  REQUIRE(truck.meshes[0].stats.input_vertices + truck.meshes[1].stats.input_vertices == 2978);
  REQUIRE(truck.meshes[1].first_input_vertex == truck.meshes[0].stats.input_vertices);
  REQUIRE(truck.input_vertex_count == 2978);
  REQUIRE(truck.meshes[0].stats.input_triangles + truck.meshes[1].stats.input_triangles == 2856);
}

TEST_CASE("load_asset: Draco decodes to the same box as the plain GLB") {
  const Asset plain = load_asset(test::shared_data("gltf/Box/glTF-Binary/Box.glb"));
  const Asset draco = load_asset(test::shared_data("gltf/Box/glTF-Draco-Binary/Box_Draco.glb"));
  REQUIRE(draco.meshes[0].surface.F.rows() == 12);
  const Eigen::RowVector3d lo0 = plain.meshes[0].surface.V.colwise().minCoeff(),
                           hi0 = plain.meshes[0].surface.V.colwise().maxCoeff();
  const Eigen::RowVector3d lo1 = draco.meshes[0].surface.V.colwise().minCoeff(),
                           hi1 = draco.meshes[0].surface.V.colwise().maxCoeff();
  REQUIRE((lo0 - lo1).norm() < 1e-3);
  REQUIRE((hi0 - hi1).norm() < 1e-3);
  REQUIRE(draco.meshes[0].stats.boundary_loops == 0);
}

TEST_CASE("inspect_json: counts of the Duck and the text form") {
  const Asset a = load_asset(test::shared_data("gltf/Duck/glTF/Duck.gltf"));
  const nlohmann::json j = inspect_json(a);
  REQUIRE(j["format"] == "gltf");
  REQUIRE(j["input_vertices"] == 2399);
  REQUIRE(j["counts"]["nodes"] == 3);
  REQUIRE(j["counts"]["images"] == 1);
  REQUIRE(j["meshes"].size() == 1);
  REQUIRE(j["meshes"][0]["welded_vertices"] == 2108);
  REQUIRE(j["meshes"][0]["input_triangles"] == 4212);
  REQUIRE(j["meshes"][0]["components"] == 1);
  REQUIRE(j["meshes"][0]["boundary_loops"] == 0);
  REQUIRE(j["meshes"][0]["uv_sets"] == nlohmann::json::array({0}));
  REQUIRE(j["meshes"][0]["primitives"][0]["mode"] == "TRIANGLES");
  const std::string t = inspect_text(a);
  REQUIRE(t.find("welded: 2108 vertices") != std::string::npos);
  REQUIRE(t.find("TEXCOORD_0") != std::string::npos);

  const std::string dir = test::scratch_dir("io_inspect");
  const Asset k = load_asset(many_kinds().write_glb(dir, "kinds"));
  const nlohmann::json jk = inspect_json(k);
  REQUIRE(jk["format"] == "glb");
  REQUIRE(jk["other_primitives"].size() == 1);
  REQUIRE(jk["other_primitives"][0]["mode"] == "LINES");
  REQUIRE(jk["meshes"][0]["primitives"][1]["mode"] == "TRIANGLE_STRIP");
  REQUIRE(jk["meshes"][0]["primitives"][1]["indexed"] == false);
  REQUIRE(inspect_text(k).find("(carried through)") != std::string::npos);

  // The CesiumMilkTruck's body has TEXCOORD_0 on one of its three primitives: no set on every
  // primitive (what a texture bake uses), and the text says which set some of them have; it said
  // "UV sets: none" alone.
  const Asset truck =
      load_asset(test::shared_data("gltf/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf"));
  REQUIRE(inspect_json(truck)["meshes"][0]["uv_sets"].empty());
  const std::string tt = inspect_text(truck);
  CHECK(tt.find("UV sets: none on every primitive (TEXCOORD_0 on 1 of 3 primitives)\n") !=
        std::string::npos);
  CHECK(tt.find("UV sets: TEXCOORD_0\n") != std::string::npos);  // the wheels: on every one
}
