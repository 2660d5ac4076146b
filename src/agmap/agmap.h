// agmap as a library: anisotropic geodesic (AG) maps on triangle meshes and point clouds, and the
// curves read from them, for programs that call agmap instead of running the CLI. This is the
// installed public header (`#include <agmap/agmap.h>`, CMake target agmap::agmap); it needs
// Eigen and the standard library only, and it is kept small and stable: the stages behind it
// (src/agmap/mesh, geometry, speed, solver, extract) may change, this does not.
//
// Each computation comes as a one-shot function and as a solver object that keeps the
// precomputation (welding, geodesic neighbourhoods, curvature, the speed field) for many source
// sets, as geometry-central's heatMethodDistance() and HeatMethodDistanceSolver do.
//
// The maps are the CLI's: the same options (spelled as the `bake` flags), the same welding of
// vertices split at UV seams, the same solver, so distance(V, F, {s}) is what
// `agmap bake FILE --source-vertex s --dump-values` writes for an OBJ whose `v` and `f` lines are
// V and F. Values are per row of V; -1 where no source reaches (and on rows no face uses).
//
// Errors: bad input throws agmap::Error (a std::runtime_error) whose what() is one line naming
// the argument and the problem. The objects are immutable after construction: solve() may be
// called from several threads at once.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agmap/error.h"

// libagmap exports these declarations only (it is built with hidden visibility).
#define AGMAP_EXPORT __attribute__((visibility("default")))

namespace agmap {

// What `agmap bake` takes as --metric, --B, --anisotropy, --solver, ... (docs/cli.md).
struct DistanceOptions {
  std::string metric = "curvature";  // "euclidean", "l1", "curvature", "curvature-variation"
  std::optional<double> B;           // curvature speeds: dimensionless B, in [0, 1e6]
  std::optional<double> anisotropy;  // curvature speeds: choose B so that gamma reaches this, in
                                     // [1, 1000]; not both. Neither: gamma = 4.
  std::string solver = "ti";         // "ti" (triangulation-invariant) or "ts" (meshes only)
  char frame_axis = 'x';             // l1: the world axis 'x', 'y' or 'z' whose projection is e1
  double sigma = 4.0;                // neighbourhood radius factor of eq. (4), > 0
  int neighbors = 64;                // n_i of eq. (4), >= 3
  bool global_h = false;             // the paper's single h instead of per-vertex h_i
  bool front_chords = true;          // ti: eq. (5) on front chords too
  double weld_tolerance = 1e-6;      // meshes: vertices closer than this times the bounding-box
                                     // diagonal are one (0: only equal positions)
};

// A map with what AG paths need.
struct DistanceMap {
  std::vector<double> distance;  // #V arrival times, -1 where unreached
  Eigen::MatrixXd direction;     // #V x 3 unit tangents pointing upwind (toward the source that
                                 // reached the vertex); 0 at sources and unreached rows
  int reached = 0;               // rows with a finite time
};

// A curve on the surface.
struct SurfaceCurve {
  Eigen::MatrixXd points;      // #P x 3 positions
  std::vector<double> values;  // #P map values u at the points
  bool closed = false;         // the last point joins the first (which is not repeated)
  double level = 0;            // isocontours: the level every point lies on
  int source = -1;             // paths: the row of V (or P) of the source reached; -1 if none
};

// V: #V x 3 vertex positions; F: #F x 3 triangles, indices into V; sources: rows of V (at least
// one; duplicates allowed). Returns #V arrival times, -1 where unreached.
AGMAP_EXPORT std::vector<double> distance(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                          const std::vector<int>& sources,
                                          const DistanceOptions& options = {});

// Keeps the welded surface, its neighbourhoods, curvature and speed for many source sets.
class AGMAP_EXPORT DistanceSolver {
 public:
  // V, F as for distance(); throws agmap::Error on bad input or options.
  DistanceSolver(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                 const DistanceOptions& options = {});
  ~DistanceSolver();
  DistanceSolver(DistanceSolver&&) noexcept;
  DistanceSolver& operator=(DistanceSolver&&) noexcept;

  std::vector<double> solve(const std::vector<int>& sources) const;  // as distance()
  DistanceMap solve_map(const std::vector<int>& sources) const;      // with directions
  // The AG path from row `start` back to a source of `map` (a map of this solver), along its
  // characteristic directions: from the start's position to the source's, u decreasing.
  SurfaceCurve trace_path(const DistanceMap& map, int start) const;
  // The isocontours u = level of a #V map (-1 or any non-finite value: unreached, skipped).
  std::vector<SurfaceCurve> isocontours(const std::vector<double>& u,
                                        const std::vector<double>& levels) const;
  int rows() const;  // #V

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A point cloud, solved by the TI solver on the points alone (no triangulation): P #P x 3
// positions (at least 3), N #P x 3 oriented normals or empty to estimate them (CGAL jet normals,
// oriented per connected part), sources rows of P. options.solver must be "ti". Returns #P
// arrival times, -1 where unreached.
AGMAP_EXPORT std::vector<double> distance_points(const Eigen::MatrixXd& P,
                                                 const std::vector<int>& sources,
                                                 const Eigen::MatrixXd& N = Eigen::MatrixXd(),
                                                 const DistanceOptions& options = {});

// Keeps a cloud's neighbourhoods, normals, curvature and speed for many source sets.
class AGMAP_EXPORT PointDistanceSolver {
 public:
  PointDistanceSolver(const Eigen::MatrixXd& P, const Eigen::MatrixXd& N = Eigen::MatrixXd(),
                      const DistanceOptions& options = {});
  ~PointDistanceSolver();
  PointDistanceSolver(PointDistanceSolver&&) noexcept;
  PointDistanceSolver& operator=(PointDistanceSolver&&) noexcept;

  std::vector<double> solve(const std::vector<int>& sources) const;
  DistanceMap solve_map(const std::vector<int>& sources) const;
  Eigen::MatrixXd normals() const;  // #P x 3: the normals used (given or estimated)
  int rows() const;                 // #P

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot curves on a mesh (welded as DistanceOptions{}.weld_tolerance says).
// isocontours: u #V (per row of V; -1 or non-finite: unreached); one or more polylines per level.
AGMAP_EXPORT std::vector<SurfaceCurve> isocontours(const Eigen::MatrixXd& V,
                                                   const Eigen::MatrixXi& F,
                                                   const std::vector<double>& u,
                                                   const std::vector<double>& levels);
// The path from row `start` down u to a source (a row with u = 0). direction: the #V x 3
// upwind directions of a DistanceMap, or empty to descend along the gradient of u (exact for
// isotropic maps; an anisotropic map's characteristics differ from it, so pass them).
AGMAP_EXPORT SurfaceCurve trace_path(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                     const std::vector<double>& u, int start,
                                     const Eigen::MatrixXd& direction = Eigen::MatrixXd());

AGMAP_EXPORT const char* version();  // "0.1.0": the project version

}  // namespace agmap
