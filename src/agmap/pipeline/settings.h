// Everything one bake needs, as a plain struct: the CLI fills it from flags, a batch manifest
// from JSON (the field names are the `bake` flags without their dashes).
#pragma once
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "agmap/solver/ag_map.h"
#include "agmap/speed/speed.h"

namespace agmap {

// How a glTF's POINTS primitives are grouped into clouds (pipeline/gltf_clouds.h): all of the
// scene's in world coordinates (node transforms applied), one cloud per mesh (mesh-local), or one
// per primitive.
enum class PointCloudGrouping { scene, mesh, primitive };

constexpr double kDefaultUnreachedValue = -1.0;

struct BakeSettings {
  std::string input;
  std::string output;  // .glb or .gltf; .ply for a .ply input

  // Sources (at least one kind must be given).
  std::vector<long long> source_vertex;  // input-vertex numbering (OBJ: file order; glTF: meshes,
                                         // then triangle primitives, then POSITION order)
  std::vector<Eigen::Vector3d> source_point;  // nearest vertex, in mesh-local coordinates
  bool source_boundary = false;               // every boundary vertex
  std::string source_attribute;               // vertices whose attribute value is above 0.5
  // Every part (a mesh's face-connected piece, a cloud's neighbourhood-connected piece) that no
  // other source reaches gets one: its vertex nearest the first --source-point, else its first.
  bool source_per_part = false;

  // Speed and solver.
  Metric metric = Metric::curvature;
  int frame_axis = 0;                // l1: the world axis whose projection is e1
  std::optional<double> B;           // dimensionless, see speed/curvature_speed.h
  std::optional<double> anisotropy;  // choose B so that gamma reaches this
  SolverKind solver = SolverKind::ti;
  double sigma = 4.0;        // eq. (4)
  int neighbors = 64;        // n_i of eq. (4)
  bool global_h = false;     // the paper's single h instead of per-vertex h_i
  bool front_chords = true;  // ti: eq. (5) on front chords too (solver/front_chords.h)
  NearFront near_front = NearFront::global;  // ti: the near-front bound (solver/ag_map.h)

  // Outputs beside the glTF.
  std::string dump_values;  // one value per input vertex, %.9g, unreached_value where unreached
  std::string report;       // JSON report
  std::string curves_json;
  bool write_curvature = false;      // _AG_KMIN, _AG_KMAX, _AG_KDIR_MAX
  bool direction_attribute = false;  // _AG_DIRECTION
  bool map_texcoord = false;         // the map also as a TEXCOORD set (u distance, v reached)
  bool curve_lines = false;          // --curve-primitive lines: each curve set as one indexed LINES

  // Curves.
  int isocontours = 0;
  std::vector<double> levels;
  std::vector<long long> path_from;
  int paths = 0;
  int offsets = 0;
  std::vector<double> offset_distances;
  bool medial_axis = false;
  std::optional<double> medial_axis_prune;  // branch length, relative to the bounding-box diagonal
  bool ridges = false;
  bool valleys = false;

  // Textures.
  std::string texture;
  std::string preview;
  int texture_size = 2048;
  int uv_set = 0;
  int padding = 8;
  bool embed_texture = false;

  double weld_tolerance = 1e-6;  // relative to each mesh's bounding-box diagonal
  bool as_points = false;        // solve a mesh's welded vertices as a point cloud (a .ply
                                 // input always is one): pipeline/bake_points.h
  PointCloudGrouping point_clouds = PointCloudGrouping::scene;  // glTF POINTS primitives
  // What every output stores for unreached vertices (_AG_DISTANCE, PLY ag_distance, --dump-values,
  // float textures): -1 by default, finite so that every consumer accepts the file (glTF-Validator
  // reports each NaN as ACCESSOR_INVALID_FLOAT; Blender's nodes and three.js break on it) and
  // unmistakable since distances are >= 0; _AG_REACHED (ag_reached, the PNG alpha) says which
  // values are real. NaN (`--unreached-value nan`) for those who want it.
  double unreached_value = kDefaultUnreachedValue;
};

// Progress of a long bake: a stage name and a fraction in [0, 1] of the whole bake.
using ProgressCallback = std::function<void(const std::string& stage, double fraction)>;

}  // namespace agmap
