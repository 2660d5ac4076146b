// The curvature speeds of paper Section 5 as SpeedFields for the solver: f1 (eq. 7) penalises
// normal curvature, f2 (eq. 9) curvature variation, each with a B that means the same on a 1 cm
// and a 1 m asset.
//
// B. Curvature has units 1/length and its derivative 1/length^2, so the paper's raw B (tuned by
// hand per model, 0.0035 to 2.5) has units length resp. length^2. Here B is dimensionless,
// relative to the mesh's length scale L = the diagonal of the bounding box of the vertices that
// faces use:
//   f1: B_absolute = B * L    so B_absolute * |k|           = B * (L |k|)       is dimensionless;
//   f2: B_absolute = B * L^2  so B_absolute * |C(a, a, a)|  = B * (L^2 |C|)     is dimensionless.
// SpeedField::B_absolute is the B of eqs. (7) and (9) in the mesh's own units.
//
// Robust bound. Jet fits at noisy or sharp vertices give curvatures far above the rest; one such
// vertex would set f_min (eq. 3) and so gamma = f_max / f_min, the solver's near-front radius
// h * gamma. So the per-vertex tensor used in the speed is clamped at K, the given percentile
// (95th by default) of the per-vertex magnitudes |k|_max = max(|k_min|, |k_max|) for f1 and
// |C|_max = max over unit a of |C(a, a, a)| for f2: N's eigenvalues are clamped to [-K, K], C is
// scaled down to |C|_max <= K. Then f_min = exp(-B_absolute K) really bounds the speed, and
// f_max = exp(-B_absolute m) with m the smallest min_a |k(a)| over all vertices (0 as soon as one
// vertex is hyperbolic or flat; always 0 for f2, a cubic form vanishing in some direction).
//
// Anisotropy. Given gamma, B_absolute = ln(gamma) / K: a flat direction is gamma times faster
// than one of curvature K. Then f_max / f_min = exp(B_absolute (K - m)) is exactly gamma whenever
// m = 0, which holds as soon as one vertex has a flat or asymptotic direction (any hyperbolic,
// parabolic or planar vertex: virtually every real asset, and always for f2). On a strictly convex
// shape (m > 0) it is less than gamma, and the stats report the gamma achieved. Dividing by K - m
// instead would reach gamma there too, but on a near-umbilic shape (a sphere, K - m = fitting
// noise) B would explode and the speed underflow.
// Default (neither B nor gamma): gamma = 4. The speed then varies 4 to 1 between flat directions
// and the 95th-percentile curvature, a travel-time ratio big enough that paths visibly leave
// curved regions (exp(-1.4) per unit of curvature-weighted length) while the near-front radius
// h * gamma stays 4 neighbourhood radii, which keeps the solve's cost within a small factor of
// the isotropic one. Much larger gammas make the near front, and the solve, grow in proportion.
//
// Noise floor of f2. A cubic form vanishes in some direction, so f2's m is always 0 and the
// anisotropy rule above would give every surface gamma, even one whose C is only the jet fit's
// error: on an icosphere (C = 0 exactly) B = ln(gamma) / K scaled that noise to gamma 4 and the
// f2 map had 127 spurious minima. So for B the f2 bound is at least variation_noise_floor * K1^2,
// K1 the f1 clamp (the percentile of |k|_max): C / k^2 is the relative change of curvature per
// radian of turning (dk over an arc ds = 1 / k), which does not depend on the mesh's scale.
// Measured C95 / K1^2: exact spheres and cylinders 1.3e-4 (icosphere 5), 9.6e-4 (icosphere 4),
// 2.2e-2 (icosphere 3), 6.1e-3 (uv sphere 40x80), 1.2e-2 (cylinder 64x32); real shapes 0.42 (torus
// 1 / 0.3), 0.63 (fandisk), 1.1-2.4 (Fox, rocker arm, cow, Duck, spot, bunny). The floor 0.1 lies
// between the two with a factor 4 to each; below it the achieved gamma is gamma^(C95 / floor)
// (icosphere 5: 1.002), and the stats report it, as for f1 on a convex shape. An explicit B is
// used as given.
#pragma once
#include <optional>

#include "agmap/geometry/curvature.h"
#include "agmap/mesh/surface.h"
#include "agmap/speed/speed.h"

namespace agmap {

struct CurvatureSpeedOptions {
  std::optional<double> B;           // dimensionless B (see above); exclusive with anisotropy
  std::optional<double> anisotropy;  // target gamma = f_max / f_min >= 1; exclusive with B
  double default_anisotropy = 4.0;   // used when neither is given
  double percentile = 95.0;          // of the per-vertex magnitudes: the clamp K, in (0, 100]
  double max_anisotropy =
      1e6;  // a B giving more than this is rejected (h * gamma would span the mesh)
  double variation_noise_floor = 0.1;  // f2: B's bound is at least this times K1^2 (see above)
};

struct Percentiles {
  double p50 = 0, p90 = 0, p95 = 0, p99 = 0, max = 0;
};

// What the report records (issue 4): the B actually used, in both forms, and the curvature
// distribution it was chosen from. Percentiles are over the vertices with a jet fit (degree >= 1).
struct CurvatureSpeedStats {
  Metric metric = Metric::curvature;
  const char* mode = "default";  // "B", "anisotropy" or "default"
  double B = 0;                  // dimensionless
  double B_absolute = 0;         // in the mesh's units: length (f1) or length^2 (f2)
  double length_scale = 0;       // L, the bounding-box diagonal
  double gamma = 1;              // f_max / f_min of the field returned
  double requested_gamma = 0;    // the gamma asked for (anisotropy and default modes), else 0
  double bound = 0;              // K: the clamp, |k| (f1) or |C| (f2) at `percentile`
  double noise_floor = 0;        // f2: variation_noise_floor * K1^2, the least bound B uses
  double percentile = 95;
  int clamped_vertices = 0;     // vertices whose tensor the clamp reduced
  Percentiles k_min, k_max, C;  // of |k_min|, |k_max| and |C|_max
};

// L: the diagonal of the axis-aligned bounding box of the vertices referenced by F (0 when none).
double length_scale(const Surface& surface);

// The curvature's N and C carried into the tangent planes of the mesh's own vertex normals
// (mesh/normals.h): each vertex's tensors are restricted to the plane of its vertex normal and
// re-diagonalised there (e1, e2 its principal axes; N and C change sign where the two normals
// point apart). Vertices in no face of non-zero area keep the fit's normal and frame.
//
// Why: the euclidean speed's frames are the vertex normals, and the solver builds rows, near
// fronts and eq. (5)'s projections on the speed's normals. With the jet fit's normals an f1 map
// at gamma -> 1 (a nearly constant speed) kept more spurious minima than the euclidean map; in
// the vertex normals' planes it has the euclidean count (tools/bench/README.md, "Curvature maps"
// and "Measurements behind code choices").
// vertex_normals: #V x 3, vertex_normals(surface), for a caller that has them already (a bake
// gathers its rows with them); the form without computes them.
Curvature in_vertex_frames(const Surface& surface, const Curvature& curvature,
                           const RowMatrixX3d& vertex_normals);
Curvature in_vertex_frames(const Surface& surface, const Curvature& curvature);

// f1 (eq. 7) from the curvature of `surface`: a #V-row SpeedField with metric curvature, the
// mesh's vertex normals with the curvature carried into their frames (in_vertex_frames), N
// clamped as above, C zero, B_absolute, f_min and f_max.
// Throws agmap::Error when both B and anisotropy are given, or on a negative B or gamma < 1.
SpeedField curvature_speed(const Surface& surface, const Curvature& curvature,
                           const CurvatureSpeedOptions& options = {},
                           CurvatureSpeedStats* stats = nullptr);
// The same with the mesh's vertex normals given (#V x 3, vertex_normals(surface)), as the cloud
// forms below take theirs: the field's normals are then these wherever a face with an area
// defines one (in_vertex_frames).
SpeedField curvature_speed(const Surface& surface, const Curvature& curvature,
                           const RowMatrixX3d& vertex_normals,
                           const CurvatureSpeedOptions& options = {},
                           CurvatureSpeedStats* stats = nullptr);
// The same, taking the curvature over (a bake that reads it no further): it is carried into the
// vertex frames in place and its frames moved into the field, the same field without two copies
// of the frames (a bake's speed stage held the fit's Curvature, its copy in vertex frames and the
// field's frames at once).
SpeedField curvature_speed(const Surface& surface, Curvature&& curvature,
                           const RowMatrixX3d& vertex_normals,
                           const CurvatureSpeedOptions& options = {},
                           CurvatureSpeedStats* stats = nullptr);
// The same on any #V rows of curvature (a mesh's or a cloud's) with the length scale L given (the
// B of options is relative to it; length_scale(surface) for a mesh, the points' bounding-box
// diagonal for a cloud), in the curvature's own normals and frames.
SpeedField curvature_speed(const Curvature& curvature, double length_scale,
                           const CurvatureSpeedOptions& options = {},
                           CurvatureSpeedStats* stats = nullptr);

// f2 (eq. 9): as curvature_speed with metric curvature_variation, C clamped, N zero.
SpeedField curvature_variation_speed(const Surface& surface, const Curvature& curvature,
                                     const CurvatureSpeedOptions& options = {},
                                     CurvatureSpeedStats* stats = nullptr);
SpeedField curvature_variation_speed(const Surface& surface, const Curvature& curvature,
                                     const RowMatrixX3d& vertex_normals,
                                     const CurvatureSpeedOptions& options = {},
                                     CurvatureSpeedStats* stats = nullptr);
SpeedField curvature_variation_speed(const Surface& surface, Curvature&& curvature,
                                     const RowMatrixX3d& vertex_normals,
                                     const CurvatureSpeedOptions& options = {},
                                     CurvatureSpeedStats* stats = nullptr);
SpeedField curvature_variation_speed(const Curvature& curvature, double length_scale,
                                     const CurvatureSpeedOptions& options = {},
                                     CurvatureSpeedStats* stats = nullptr);

}  // namespace agmap
