// A bake's --report as plain structs that the stages fill (load: PartIdentity; speed: SpeedReport;
// solve: SolveStats; curves: CurveReport; clouds: CloudReport), and the one function that turns
// them into the report's JSON (report_json). Meshes and point clouds fill the same structs, so both
// say the same things under the same names. The keys are a contract: scripts and tests read them.
#pragma once
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "agmap/io/asset.h"
#include "agmap/pipeline/outputs.h"
#include "agmap/pipeline/parts.h"
#include "agmap/pipeline/settings.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/curvature_speed.h"

namespace agmap {

// The stage clock of the report's "seconds".
using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Seconds per stage of one bake, summed over its meshes and clouds, for the report's "seconds".
// neighbourhoods and normals are cloud stages, written only when `clouds` is set (a bake that
// solved clouds), so a mesh-only report has the keys it always had.
struct StageSeconds {
  double neighbourhoods = 0, normals = 0, speed = 0, preprocess = 0, solve = 0, extract = 0;
  bool clouds = false;
  void add_solve(const SolveStats& stats) {
    preprocess += stats.preprocess_seconds;
    solve += stats.solve_seconds;
  }
  StageSeconds& operator+=(const StageSeconds& other);
};

// What a report entry says a part is (the loader's numbering): name, mesh, vertices,
// welded_vertices, triangles; a glTF POINTS cloud also kind "points", cloud, coordinates,
// primitives and, for a one-primitive cloud, primitive.
struct PartIdentity {
  std::string name;
  int mesh = 0;  // the asset's mesh (a cloud: its first primitive's; PLY: 0)
  long long vertices = 0, welded_vertices = 0, triangles = 0;
  int cloud = -1;      // a glTF POINTS cloud's index (-1: not one)
  bool world = false;  // the cloud's coordinates: world (true) or mesh-local
  std::vector<std::pair<int, int>> primitives;  // the cloud's (mesh, primitive) members
};

// The speed stage ("speed"): the metric, l1's frame axis, and the curvature speeds' B and
// curvature distribution.
struct SpeedReport {
  Metric metric = Metric::euclidean;
  int frame_axis = -1;  // l1: 0, 1, 2 for x, y, z (-1: not l1)
  int flipped_normals =
      -1;  // meshes whose curvature was fitted: normals the fit flipped (-1: none)
  std::optional<CurvatureSpeedStats> curvature;  // the curvature speeds
};

// One kind of curve ("isocontours", "paths", ...): its pieces and their total length.
struct CurveCount {
  std::string kind;  // the report key; its length is under kind + "_length"
  size_t pieces = 0;
  double length = 0;
};

// Ridges or valleys (paper Algorithm 2): the seeds found and the f2 map solved from them.
struct FeatureReport {
  size_t samples = 0, groups = 0;
  double mean_curvature_threshold = 0;
  std::vector<int> seeds;
  bool solved = false;  // false: no seed, no f2 map (f2_gamma, f2_B_absolute, curves not reported)
  double f2_gamma = 1, f2_B_absolute = 0;
  size_t curves = 0;
};

// A cloud's extraction triangles (extract/cloud_triangulation.h).
struct TriangulationReport {
  long long triangles = 0;
  int boundary_edges = 0, filled_holes = 0, isolated_points = 0;
};

// The curve stage ("curves").
struct CurveReport {
  std::vector<CurveCount> counts;  // in the order the kinds were made
  std::optional<FeatureReport> ridges, valleys;
  std::optional<TriangulationReport> triangulation;  // clouds
};

// A cloud's normals and sheets.
struct CloudReport {
  bool normals_estimated = false;                // "normals": "estimated" or "input"
  int normal_parts = 0, unoriented_normals = 0;  // estimated normals only
  int two_sheet_points = 0;
};

// One entry of the report's "meshes": what the part is and what its stages measured.
struct PartReport {
  PartIdentity identity;
  std::optional<SpeedReport> speed;  // solved parts
  std::optional<SolveStats> solve;   // solved parts
  int reached_vertices = 0;
  double max_distance = 0;
  std::optional<CloudReport> cloud;   // solved clouds
  std::optional<CurveReport> curves;  // solved parts with curves asked for
  bool morton_order = false;          // solved in a Morton work order (pipeline/work_order.h)
  size_t sources = 0;
  Coverage coverage;
};

// The whole --report of a bake.
struct BakeReport {
  const char* input_kind = nullptr;     // "ply", "mesh vertices", "gltf points" (none for meshes)
  std::vector<PartReport> parts;        // "meshes"
  std::optional<int> two_sheet_points;  // bakes with clouds: summed over them
  std::vector<std::string> warnings;    // "file: line" of each warning printed
  StageSeconds seconds;
  double load_seconds = 0, write_seconds = 0, total_seconds = 0;
  std::optional<double> texture_seconds;
  std::optional<nlohmann::json> textures;  // pipeline/texture.h bake_textures (also the extras')
};

// reached_vertices and max_distance of a map.
void set_reach(PartReport& report, const std::vector<double>& distance);

// The report's JSON: agmap_version, agmap_build, settings (settings_to_json), input_kind, meshes,
// two_sheet_points, warnings, seconds, textures.
nlohmann::json report_json(const BakeSettings& settings, const BakeReport& report);
nlohmann::json part_report_json(const PartReport& report);  // one entry of "meshes"
nlohmann::json curve_report_json(const CurveReport& report);
nlohmann::json speed_report_json(const SpeedReport& report);

// Writes --report (last, so that it holds the whole report), then commits every output file;
// returns the files written.
std::vector<std::string> finish_report(const nlohmann::json& report, const BakeSettings& settings,
                                       OutputFiles& files);

// What every glTF a bake writes records: the unreached stand-in, and under extras the version, the
// fingerprint (input files + settings) that batch runs compare, and the portable settings.
void set_provenance(WriteOptions& options, const BakeSettings& settings);

// The two-sheet warning (geometry/sheets.h), one line on stderr whatever --quiet says (it is about
// correctness): `count` of `points` points of `file`, h the largest neighbourhood radius. Nothing
// when count is 0.
void warn_two_sheets(const std::string& file, int count, int points, double h);

}  // namespace agmap
