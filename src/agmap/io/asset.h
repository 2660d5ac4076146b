// An input asset as agmap sees it: the document that must come back out unchanged, and one welded
// surface per glTF mesh (all its triangle primitives together) or per OBJ file.
#pragma once
#include <Eigen/Core>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

// What welding found, for `inspect` and reports.
struct WeldStats {
  int input_vertices = 0;   // vertices of this mesh's triangle primitives, as stored
  int input_triangles = 0;  // triangles after strips and fans were unrolled
  int welded_vertices = 0;
  int degenerate_faces = 0;  // dropped: repeated index after welding, or zero area
  int unreferenced_vertices = 0;
  int components = 0;
  int boundary_loops = 0;
  int boundary_edges = 0;
  int nonmanifold_edges = 0;  // edges with more than two faces
  int nonmanifold_vertices = 0;
  double weld_tolerance = 0;  // absolute, in the mesh's units
};

// A triangle primitive's place in the input-vertex numbering.
struct PrimitiveRange {
  int primitive = 0;           // index in mesh.primitives (glTF), 0 for OBJ
  int first_input_vertex = 0;  // offset into MeshSurface::welded_of_input
  int vertex_count = 0;        // the primitive's POSITION count
};

struct MeshSurface {
  std::string name;
  int mesh = 0;                // glTF mesh index; 0 for OBJ
  int first_input_vertex = 0;  // offset of this mesh in the asset's input-vertex numbering
  Surface surface;             // welded; positions in the mesh's own (local) coordinates
  std::vector<int>
      welded_of_input;  // input vertex of this mesh -> welded vertex (-1: no kept face uses it)
  std::vector<PrimitiveRange> primitives;
  std::vector<int> uv_sets;  // TEXCOORD_n sets present on every triangle primitive
  WeldStats stats;
};

// A glTF primitive of mode POINTS (0), read for point-cloud bakes (pipeline/bake_points.h) and
// otherwise carried through untouched.
struct PointPrimitive {
  std::string name;        // "mesh 'name' primitive p" (for messages)
  int mesh = 0;            // glTF mesh index
  int primitive = 0;       // index in mesh.primitives
  int first_point = 0;     // offset in the point numbering (see Asset::input_vertex_count)
  RowMatrixX3d positions;  // #P x 3, POSITION as stored (mesh-local), all finite
  RowMatrixX3d normals;    // #P x 3 NORMAL when the primitive has it (normalized), else empty
  // Where the scene puts it: the nodes of the glTF's scene (`scene`, else scene 0) that instance
  // this mesh, and the world transform (column vectors, world = T * local) of the first of them;
  // identity when no node does.
  int instances = 0;
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
};

struct AssetDocument;  // the loaded glTF model or OBJ data, opaque outside io/

struct Asset {
  std::string path;
  std::vector<MeshSurface> meshes;
  // Sum over meshes: the numbering --source-vertex uses. glTF: every mesh in order (meshes with
  // no triangle primitive are skipped), then each of its TRIANGLES / TRIANGLE_STRIP / TRIANGLE_FAN
  // primitives in order, its POSITION accessor's vertices as stored; points and lines take no
  // numbers here. OBJ: the file's `v` lines in order, 0-based.
  int input_vertex_count = 0;
  // glTF POINTS primitives (mode 0): mesh by mesh, primitive by primitive, as stored. Their
  // vertices are numbered for --source-vertex AFTER all triangle vertices: point i of primitive
  // p is input vertex input_vertex_count + p.first_point + i. They are baked as clouds, beside
  // the meshes or alone, grouped by --point-clouds (pipeline/gltf_clouds.h).
  std::vector<PointPrimitive> point_primitives;
  std::shared_ptr<const AssetDocument> document;
};

struct LoadOptions {
  double weld_tolerance = 1e-6;  // relative to the bounding-box diagonal of each mesh
};

// Throws agmap::Error naming the file and the problem on any broken or unsupported input.
Asset load_asset(const std::string& path, const LoadOptions& options = {});

// Results for one mesh, indexed by welded vertex; the writer maps them back to every primitive.
struct VertexAttribute {
  std::string name;            // "_AG_DISTANCE", "_AG_REACHED", ...
  int components = 1;          // 1 (SCALAR) or 3 (VEC3)
  bool unsigned_byte = false;  // UNSIGNED_BYTE instead of FLOAT
  std::vector<double> values;  // #welded x components, row-major; non-finite -> NaN in FLOAT
};

struct Polyline {
  std::vector<Eigen::Vector3d> points;  // mesh-local coordinates
  std::vector<double> values;           // _AG_DISTANCE per point
  bool closed = false;
};

struct CurveSet {
  std::string node_name;  // "AG_paths", "AG_isocontours", ...
  std::vector<Polyline> curves;
};

// A new TEXCOORD set for every triangle primitive of a mesh (e.g. a UV atlas made by agmap).
// glTF has one UV per vertex: a vertex whose corners get different UVs is copied, the copies
// appended after the primitive's vertices (which keep their numbers), every attribute and the
// values of `attributes` gathered for them, and the primitive rewritten as indexed TRIANGLES.
struct NewUVSet {
  int set = -1;  // TEXCOORD_<set>; -1: none
  // Per MeshSurface::primitives entry: 3*#T x 2 corner UVs (glTF convention) of the primitive's
  // triangles in the order io/uv.h's mesh_uv lists them (OBJ: the file's faces).
  std::vector<Eigen::MatrixX2d> corner_uv;
};

struct MeshOutputs {
  std::vector<VertexAttribute> attributes;
  std::vector<CurveSet> curves;
  NewUVSet new_uv_set;
};

// An image to embed (a baked texture), and a copy of its mesh showing it through an unlit
// material (KHR_materials_unlit), so that any viewer shows the map.
struct EmbeddedTexture {
  int mesh = 0;                    // index into Asset::meshes
  std::string name;                // of the image, texture, material and preview mesh/node
  std::vector<unsigned char> png;  // the image file's bytes (PNG)
  int uv_set = 0;                  // the TEXCOORD set the material reads
  bool preview_copy = true;        // add the preview mesh, a child node of every node instancing
                                   // the mesh, moved aside by 1.25 times its x extent
};

// Attributes for one glTF POINTS primitive, indexed by its vertices as stored.
struct PointOutputs {
  int point_primitive = 0;                  // index into Asset::point_primitives
  std::vector<VertexAttribute> attributes;  // values: #P x components (VertexAttribute rules)
};

// The curves of one glTF POINTS cloud (pipeline/gltf_clouds.h), placed by the frame its points are
// in.
struct PointCurves {
  // >= 0: the points (and so the curves) are in this glTF mesh's local frame; each CurveSet becomes
  // a child node of every node instancing the mesh, as MeshOutputs::curves do. -1: world
  // coordinates; each CurveSet becomes a root node without transform of the scene the POINTS
  // world transforms came from (`scene`, else scene 0), or a parentless node when there is none.
  int mesh = -1;
  std::vector<CurveSet> curves;
  nlohmann::json node_extras;  // the nodes' "extras" (e.g. which cloud); null: none
};

// What a write adds to the asset (write_asset's outputs; WriteOptions says how it writes them).
struct AssetOutputs {
  // The default initialisers let a caller write {meshes} without -Wmissing-field-initializers.
  std::vector<MeshOutputs> meshes{};        // one per asset.meshes entry, or none
  std::vector<PointOutputs> points{};       // new accessors on POINTS primitives (glTF input only)
  std::vector<PointCurves> point_curves{};  // line nodes for POINTS clouds (glTF input only)
  std::vector<EmbeddedTexture> textures{};  // images to embed (see EmbeddedTexture)
};

// How write_asset writes: provenance, the unreached stand-in, the map as a TEXCOORD set.
struct WriteOptions {
  nlohmann::json extras;  // merged into asset.extras.agmap of the output
  // asset.generator of the output ("agmap 0.1.0 (git:...)"); the input's, when it had one and
  // differs, goes to asset.extras.agmap.input_generator. Empty: the input's generator is kept.
  std::string generator;
  // What FLOAT attributes (and curve _AG_DISTANCE) store where a value is not finite or a vertex
  // has no welded vertex: -1 by default, a finite sentinel that keeps the file validator-clean
  // (glTF-Validator reports every NaN or infinity in an accessor as ACCESSOR_INVALID_FLOAT); NaN
  // for those who want it. UNSIGNED_BYTE attributes store 0 there.
  double non_finite_value = -1.0;
  // Also write the map as a TEXCOORD set on every primitive that gets _AG_DISTANCE: the next free
  // set of that primitive, u = _AG_DISTANCE (non_finite_value where unreached, 0 when that is not
  // finite), v = _AG_REACHED (1 or 0); its accessor is named "AG_map_texcoord". Tools and engines
  // that drop custom attributes (gltfpack, most engines) keep it.
  bool map_texcoord = false;
  // Each curve set as one indexed LINES primitive, whatever its number of polylines (default: a
  // LINE_STRIP primitive per polyline up to 32). glTF-Transform's join merges LINE_STRIP
  // primitives with primitive restart, which its weld then refuses.
  bool curve_lines = false;
};

// Writes `asset` with `outputs` (meshes: one per asset.meshes entry, or none; POINTS primitives'
// accessors, clouds' curve nodes, embedded textures) to `path`: .glb or .gltf by
// extension (a .gltf gets its one buffer beside it as <name>.bin; images that were files are
// embedded as buffer views, so the output stands alone). Everything of the input is kept; all its
// buffers are merged into one, the bytes of every buffer view unchanged. Each attribute becomes a
// new accessor on every triangle primitive of its mesh (values mapped from welded vertex back to
// each input vertex); each CurveSet a child node `node_name` of every node that instances the mesh,
// holding a new mesh of LINE_STRIP primitives (one LINES primitive when there are more than 32
// polylines, or with WriteOptions::curve_lines) with POSITION and _AG_DISTANCE. OBJ input is
// written as a new glTF (one node, one primitive; positions, and normals and UVs when every face
// has them). KHR_draco_mesh_compression input is written decoded: plain accessors, the extension
// dropped. Atomic: temporary files in the output folder renamed into place; on failure nothing is
// left. Refuses to overwrite any file the input was read from.
void write_asset(const Asset& asset, const AssetOutputs& outputs, const std::string& path,
                 const WriteOptions& options = {});

}  // namespace agmap
