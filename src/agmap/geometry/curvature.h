// Per-vertex curvature of a welded surface (paper Section 5): the normal, the principal curvatures
// and directions, the second fundamental tensor N (eq. 6) and its derivative tensor C (eq. 8),
// estimated by fitting a polynomial jet (CGAL Monge_via_jet_fitting) to each vertex's
// neighbourhood.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/surface.h"

namespace agmap {

struct CurvatureOptions {
  // Degree of the fitted jet. The Monge form read from it is of degree min(jet_degree, 3): its
  // third-order coefficients are C. A degree-4 jet estimates those third derivatives one order
  // more accurately than a degree-3 one (Cazals and Pouget), at 15 unknowns instead of 10.
  int jet_degree = 4;
  // A fit of degree d needs (d+1)(d+2)/2 points; ask for this many times more so that the least
  // squares problem is overdetermined and noise averages out. Sparse rows are grown by rings
  // and, if the component is too small, the degree is lowered (4 -> 3 -> 2 -> plane).
  double oversampling = 1.5;
  // Fits whose (preconditioned) Vandermonde condition number is larger are treated as failed
  // and retried one degree lower: nearly collinear samples give meaningless jets. It is the
  // Frobenius condition number |M|_F |M^+|_F, between the 2-norm one and 15 times it.
  double max_condition = 1e8;
  // When the samples reach further than max_reach / |k| (k the fitted curvature of largest
  // magnitude), the jet is refitted on the nearest samples only (the fewest oversampling allows).
  double max_reach = 0.5;
  // The jet is fitted to v and its nearest neighbours, this many samples in all (at least the
  // degree's need above; samples tied in distance with the last are added): about 2.4 times the
  // 15 coefficients of degree 4, which averages the noise of real meshes (30 left the torus's
  // third-order entry d at 0.26 where its test allows 0.25). Nearer samples also keep the
  // height-function model valid (see max_reach); a whole sigma = 4 neighbourhood (~50) costs
  // more and fits no better.
  int fit_samples = 36;
  // Used only by the one-shot form, which gathers its own rows of the fit_samples nearest
  // vertices with these options' distance key (edge_paths) and cap; target_count, sigma and
  // per_vertex are the solver's and are not used, since the fit needs a count, not a radius.
  NeighbourhoodOptions neighbourhood = {};
};

// Sign convention: k > 0 where the surface bends away from its normal, so a sphere with outward
// normals has k_min = k_max = 1/R. N and C are the second and third derivatives of the height
// over the tangent plane measured along -normal, in the frame (e1, e2):
//   normal curvature  k(a) = a^T N a = N11 x^2 + 2 N12 x y + N22 y^2,
//   C(a, a, a)        = a x^3 + 3 b x^2 y + 3 c x y^2 + d y^3      for a = x e1 + y e2,
// so that (eq. 8) a = D_e1 k_min, b = D_e2 k_min, c = D_e1 k_max, d = D_e2 k_max.
struct Curvature {
  RowMatrixX3d normal;           // #V x 3 unit normals, consistently oriented per component
  RowMatrixX3d e1;               // #V x 3 unit direction of k_min (sign arbitrary)
  RowMatrixX3d e2;               // #V x 3 normal x e1: the direction of k_max
  Eigen::VectorXd k_min, k_max;  // #V, k_min <= k_max
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> N;  // #V x 3: N11 N12 N22 in (e1, e2)
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> C;  // #V x 4: a b c d in (e1, e2)
  // Per vertex: the jet degree actually fitted (4, 3, 2: curvature only, C = 0; 1: a plane, N = C
  // = 0; 0: no fit at all, a vertex no face uses, normal from its faces or +z) and the samples
  // used.
  std::vector<int> degree;
  std::vector<int> samples;
  // Jet normals turned round to agree with the component's orientation. CGAL's jet normal has an
  // arbitrary sign (that of its PCA), so about half is usual; the count is for debugging.
  int flipped_normals = 0;
};

// surface: #V x 3 positions, #F x 3 triangles; adjacency and neighbourhoods of that surface (the
// fitting samples of vertex v are v and the nearest of its neighbourhood row, fit_samples in all,
// grown by adjacency rings when the row is too small). Every output is finite. Vertices are fitted
// in parallel; the result does not depend on the number of threads.
Curvature curvature(const Surface& surface, const Adjacency& adjacency,
                    const Neighbourhoods& neighbourhoods, const CurvatureOptions& options = {});
// The same, taking the rows over: they are freed as soon as the fit has read them, before the
// outputs are allocated (a bake's peak memory is at the end of the fit).
Curvature curvature(const Surface& surface, const Adjacency& adjacency,
                    Neighbourhoods&& neighbourhoods, const CurvatureOptions& options = {});
// One-shot form: builds the adjacency and the rows of fit_neighbourhood_options(options).
Curvature curvature(const Surface& surface, const CurvatureOptions& options = {});

// A bake's fit (pipeline/part.cpp, api/distance.cpp): the jet fit of options and, when
// solver_rows is given (the TI solver's row options), the TI solver's rows, from one gathering
// (surface_rows, mesh/neighbourhood.h) cut by `normals` (#V x 3, vertex_normals(surface)). The
// fit's rows are options.neighbourhood's key and cap (fit_neighbourhood_options), freed once the
// fit has read them. reversed: reversed_faces(surface) (mesh/normals.h), as vertex_normals hands
// it out beside the normals; computed here when not given.
struct FitAndRows {
  Curvature curvature;
  std::optional<Neighbourhoods> solver_rows;  // given solver_rows: the TI solver's rows
  double rows_seconds = 0;  // given solver_rows: wall seconds of the gathering (the solver's part)
};
FitAndRows fit_with_rows(const Surface& surface, const RowMatrixX3d& normals,
                         const CurvatureOptions& options, const NeighbourhoodOptions* solver_rows,
                         const std::vector<signed char>* reversed = nullptr);

// The rows the one-shot form fits on: options.neighbourhood's key and cap, gathered to the
// fit_samples nearest vertices (and their ties). A bake reads them off the solver's own
// searches (geodesic_neighbourhoods with a prefix, neighbourhood.h) instead of searching twice.
NeighbourhoodOptions fit_neighbourhood_options(const CurvatureOptions& options = {});

// max over unit a of |C(a, a, a)| for C = (a, b, c, d) as above: the largest curvature variation
// in any direction, the bound of eq. (9) at one vertex.
double cubic_form_max(double a, double b, double c, double d);

}  // namespace agmap
