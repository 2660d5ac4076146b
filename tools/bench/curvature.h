// bench curvature (curvature.cpp): roughness and cost of the f1 / f2 maps against euclidean.
#pragma once
#include <string>
#include <vector>

#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/surface.h"
#include "agmap/solver/ag_map.h"

namespace agmap::bench {

struct CurvatureBenchArgs {
  std::string data;               // the shared data folder
  std::string extra;              // a folder of further .obj meshes (not in the repository)
  std::vector<std::string> only;  // keep meshes whose name contains one of these
  std::vector<std::string> metrics = {"f1"};  // f1 and / or f2
  int repeat = 3;
  int max_vertices = 200000;
  bool generated = true;      // the torus, bumpy plane and icosphere
  bool heat = false;          // whole in-process bake against CGAL's heat method
  double anisotropy = 0;      // > 0: --anisotropy (else the default, 4)
  double B = -1;              // >= 0: --B instead
  std::string label;          // printed in the title (which variant ran)
  bool vertex_frames = true;  // false: the speeds in the jet fit's frames (before issue 14's fix)
  SolverOptions solver;
  bool compare_global = false;  // also solve with NearFront::global: MRE, NF, time against it
  // Each repeat runs the euclidean map and every metric's once, in turn (false: all repeats of
  // one map, then the next's, as before session 8).
  bool interleave = true;
  bool print_repeats = false;  // a line per run: construction and march, wall and CPU seconds
};

// Vertices strictly below every mesh neighbour, sources and unreached vertices excepted.
int spurious_minima(const Adjacency& adjacency, const std::vector<double>& u,
                    const std::vector<int>& sources);
// Curves of `levels` evenly spaced isocontours (extract/isocontour.h), as --isocontours writes.
int contour_pieces(const Surface& s, const std::vector<double>& u, int levels);

void curvature_bench(const CurvatureBenchArgs& args);

// --near-front local against global where a reference exists: a plane whose speed steps smoothly
// from isotropic to gamma 4 (an f1 of the form exp(-B (a . g)^2)), coarse grids of `coarse` + 1
// vertices a side against the global map on a grid `refine` times finer, at the shared vertices.
void near_front_reference(int coarse, int refine);

// The near front's radius against a finer solve of the same speed on real meshes (refine.h): each
// of args' meshes split 1-to-4 `splits` times with the speed carried to the new vertices, solved
// at the default radius; each radius (SolverTuning::gamma_override, in x*'s row reaches; one at or
// above the speed's gamma is the default) solved on the original mesh and compared with it at the
// original vertices, beside the euclidean map's error against the euclidean map of the split mesh.
void refined_reference(const CurvatureBenchArgs& args, const std::vector<double>& radii,
                       int splits);

// How much the default maps move under rounding-level changes of their input (the noise floor a
// change that is exact in real arithmetic but reorders floating point is judged against): each
// mesh's f1 / f2 map solved as a bake computes its curvature, then `seeds` more times with every
// curvature entry (N, C, k_min, k_max) moved by curvature_eps times the mesh's largest |k| times
// a uniform number in [-1, 1] (curvature_eps 0: unmoved), or every vertex position by
// position_eps times the bounding-box diagonal in each coordinate (the whole stage recomputed).
void noise_floor(const CurvatureBenchArgs& args, double curvature_eps, double position_eps,
                 int seeds);

}  // namespace agmap::bench
