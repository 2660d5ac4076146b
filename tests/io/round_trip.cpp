// Every glTF and OBJ in shared/data, loaded and written back as .glb and .gltf: nothing of the
// input lost, the new attributes on every triangle primitive, the output loads again in tinygltf
// and in agmap, and the Khronos glTF-Validator finds no error the input did not already have.
#include <tiny_gltf.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "agmap/io/accessor.h"
#include "agmap/io/asset.h"
#include "agmap/io/document.h"
#include "support/paths.h"
#include "support/validator.h"

using namespace agmap;
namespace fs = std::filesystem;

namespace {

// Distance from welded vertex 0, a flag, and one polyline through the first few vertices.
std::vector<MeshOutputs> sample_outputs(const Asset& a) {
  std::vector<MeshOutputs> outs;
  for (const MeshSurface& m : a.meshes) {
    MeshOutputs o;
    VertexAttribute d{"_AG_DISTANCE", 1, false, {}};
    VertexAttribute r{"_AG_REACHED", 1, true, {}};
    for (int v = 0; v < m.surface.V.rows(); ++v) {
      d.values.push_back((m.surface.V.row(v) - m.surface.V.row(0)).norm());
      r.values.push_back(v % 2);
    }
    o.attributes = {d, r};
    Polyline pl;
    for (int v = 0; v < std::min<int>(6, static_cast<int>(m.surface.V.rows())); ++v) {
      pl.points.push_back(m.surface.V.row(v).transpose());
      pl.values.push_back(d.values[v]);
    }
    o.curves.push_back(CurveSet{"AG_paths", {pl}});
    outs.push_back(o);
  }
  return outs;
}

std::vector<std::string> shared_inputs() {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(AGMAP_SHARED_DIR) / "data")) {
    const std::string ext = e.path().extension().string();
    if (ext == ".gltf" || ext == ".glb" || ext == ".obj") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

int instancing_nodes(const tinygltf::Model& m, int mesh) {
  int n = 0;
  for (const tinygltf::Node& node : m.nodes) n += node.mesh == mesh;
  return n;
}

void check_round_trip(const std::string& input, const std::string& output) {
  const Asset in = load_asset(input);
  const std::vector<MeshOutputs> outs = sample_outputs(in);
  WriteOptions wo;
  wo.extras = {{"job", "round trip"}, {"sources", {1, 2}}};
  write_asset(in, {outs}, output, wo);
  REQUIRE(fs::exists(output));
  const AssetDocument& din = *in.document;
  const bool from_obj = din.kind == AssetDocument::Kind::obj;

  // tinygltf opens it on its own.
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = output.substr(output.size() - 4) == ".glb"
                      ? loader.LoadBinaryFromFile(&model, &err, &warn, output)
                      : loader.LoadASCIIFromFile(&model, &err, &warn, output);
  INFO(err);
  REQUIRE(ok);
  REQUIRE(model.buffers.size() == 1);
  REQUIRE(model.asset.extras.Get("agmap").Get("job").Get<std::string>() == "round trip");

  // Counts kept; curves add one mesh per curve set and one node per instancing node.
  int added_nodes = 0;
  if (!from_obj) {
    const tinygltf::Model& m0 = din.model;
    for (const MeshSurface& ms : in.meshes) added_nodes += instancing_nodes(m0, ms.mesh);
    REQUIRE(model.nodes.size() == m0.nodes.size() + added_nodes);
    REQUIRE(model.meshes.size() == m0.meshes.size() + in.meshes.size());
    REQUIRE(model.materials.size() == m0.materials.size());
    REQUIRE(model.textures.size() == m0.textures.size());
    REQUIRE(model.images.size() == m0.images.size());
    REQUIRE(model.samplers.size() == m0.samplers.size());
    REQUIRE(model.animations.size() == m0.animations.size());
    REQUIRE(model.skins.size() == m0.skins.size());
    REQUIRE(model.cameras.size() == m0.cameras.size());
    REQUIRE(model.scenes.size() == m0.scenes.size());
    for (size_t i = 0; i < m0.nodes.size(); ++i) REQUIRE(model.nodes[i].name == m0.nodes[i].name);
    for (size_t i = 0; i < m0.meshes.size(); ++i) {
      REQUIRE(model.meshes[i].name == m0.meshes[i].name);
      REQUIRE(model.meshes[i].primitives.size() == m0.meshes[i].primitives.size());
      for (size_t p = 0; p < m0.meshes[i].primitives.size(); ++p) {
        REQUIRE(model.meshes[i].primitives[p].material == m0.meshes[i].primitives[p].material);
        REQUIRE(model.meshes[i].primitives[p].targets.size() ==
                m0.meshes[i].primitives[p].targets.size());
        for (const auto& kv : m0.meshes[i].primitives[p].attributes)
          REQUIRE(model.meshes[i].primitives[p].attributes.at(kv.first) == kv.second);
      }
    }
    REQUIRE(model.extensionsUsed.size() + (din.draco_primitives.empty() ? 0 : 1) ==
            m0.extensionsUsed.size());
  } else {
    REQUIRE(model.meshes.size() == 2);
    REQUIRE(model.nodes.size() == 2);
  }

  // agmap reads it again: same welded surfaces, and the original accessors' bytes are identical.
  const Asset out = load_asset(output);
  REQUIRE(out.meshes.size() == in.meshes.size());
  for (size_t i = 0; i < in.meshes.size(); ++i) {
    REQUIRE(out.meshes[i].stats.welded_vertices == in.meshes[i].stats.welded_vertices);
    REQUIRE(out.meshes[i].surface.F.rows() == in.meshes[i].surface.F.rows());
    REQUIRE(out.meshes[i].stats.components == in.meshes[i].stats.components);
    REQUIRE(out.meshes[i].stats.boundary_loops == in.meshes[i].stats.boundary_loops);
  }
  const AssetDocument& dout = *out.document;
  if (!from_obj) {
    REQUIRE(out.input_vertex_count == in.input_vertex_count);
    for (size_t a = 0; a < din.model.accessors.size(); ++a) {
      INFO("accessor " << a);
      REQUIRE(accessor_bytes(din, static_cast<int>(a)) ==
              accessor_bytes(dout, static_cast<int>(a)));
    }
  }

  // The new attributes on every triangle primitive, each vertex carrying its welded vertex's value.
  for (size_t i = 0; i < in.meshes.size(); ++i) {
    const MeshSurface& ms = out.meshes[i];
    for (const PrimitiveRange& pr : ms.primitives) {
      const tinygltf::Primitive& prim = model.meshes[ms.mesh].primitives[pr.primitive];
      REQUIRE(prim.attributes.count("_AG_DISTANCE") == 1);
      REQUIRE(prim.attributes.count("_AG_REACHED") == 1);
      const tinygltf::Accessor& acc = model.accessors[prim.attributes.at("_AG_DISTANCE")];
      REQUIRE(acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
      REQUIRE(acc.type == TINYGLTF_TYPE_SCALAR);
      REQUIRE(static_cast<int>(acc.count) == pr.vertex_count);
      const std::vector<double> d = read_accessor(dout, prim.attributes.at("_AG_DISTANCE"));
      const std::vector<double> r = read_accessor(dout, prim.attributes.at("_AG_REACHED"));
      for (int k = 0; k < pr.vertex_count; ++k) {
        const int w = ms.welded_of_input[pr.first_input_vertex + k];
        REQUIRE(w >= 0);
        if (!from_obj) {
          // The output's welded numbering equals the input's (same positions, same order).
          REQUIRE(d[k] == static_cast<double>(static_cast<float>(outs[i].attributes[0].values[w])));
          REQUIRE(r[k] == w % 2);
        } else {
          // An OBJ's output vertices are its distinct corners: compare by position.
          const double expect = (ms.surface.V.row(w) - in.meshes[i].surface.V.row(0)).norm();
          REQUIRE(d[k] == Approx(expect).margin(1e-5 * (1 + expect)));
        }
      }
    }
    // The curve mesh and its nodes.
    const int curve_mesh = static_cast<int>(model.meshes.size()) -
                           static_cast<int>(in.meshes.size()) + static_cast<int>(i);
    REQUIRE(model.meshes[curve_mesh].name == "AG_paths");
    REQUIRE(model.meshes[curve_mesh].primitives[0].mode == TINYGLTF_MODE_LINE_STRIP);
    const tinygltf::Accessor& cp =
        model.accessors[model.meshes[curve_mesh].primitives[0].attributes.at("POSITION")];
    REQUIRE(cp.minValues.size() == 3);
    REQUIRE(cp.maxValues.size() == 3);
    for (size_t n = 0; n < model.nodes.size(); ++n)
      if (model.nodes[n].mesh == ms.mesh) {
        bool found = false;
        for (int c : model.nodes[n].children)
          found = found || (model.nodes[c].name == "AG_paths" && model.nodes[c].mesh == curve_mesh);
        REQUIRE(found);
      }
  }
}

}  // namespace

TEST_CASE("write_asset: round trip of every shared glTF and OBJ, checked by glTF-Validator") {
  const std::string dir = test::scratch_dir("io_round_trip");
  const std::vector<std::string> inputs = shared_inputs();
  REQUIRE(inputs.size() >= 17);
  for (const std::string& input : inputs) {
    const std::string stem =
        fs::path(input).parent_path().filename().string() + "_" + fs::path(input).stem().string();
    const bool from_obj = fs::path(input).extension() == ".obj";
    test::ValidatorReport before;
    if (!from_obj) before = test::validate_gltf(input);
    for (const char* ext : {".glb", ".gltf"}) {
      const std::string output = (fs::path(dir) / (stem + ext)).string();
      INFO(input << " -> " << output);
      check_round_trip(input, output);
      const test::ValidatorReport after = test::validate_gltf(output);
      INFO(after.summary());
      if (from_obj) {
        REQUIRE(after.errors == 0);
      } else {
        REQUIRE(test::new_validator_errors(before, after).empty());
        REQUIRE(after.errors <= before.errors);
      }
      REQUIRE(after.raw.value("truncated", false) == false);
    }
  }
  // A .gltf gets exactly one buffer beside it and needs nothing else: the input's images travel
  // inside.
  REQUIRE(fs::exists(fs::path(dir) / "glTF_Duck.bin"));
  for (const auto& e : fs::directory_iterator(dir)) REQUIRE(e.path().extension() != ".png");
}
