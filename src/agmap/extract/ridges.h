// Ridges and valleys (paper Section 6.3 and Algorithm 2). A ridge is where the maximum principal
// curvature k_max has a maximum along its own direction (d = D_e2 k_max crosses zero, downward)
// on a convex region (k_max > |k_min|); a valley is where k_min has a minimum along its direction
// (a = D_e1 k_min crosses zero, upward) on a concave one (k_min < -|k_max|); curvature signs and
// the tensor C as geometry/curvature.h defines them (k > 0 where the surface bends away from its
// normal). The steps:
//   2-6 (feature_groups): sample the vertices where the derivative changes sign across an edge,
//       comparing the two ends with their principal directions turned to agree (flipping a
//       direction flips the sign of the derivative along it); drop samples whose mean curvature
//       is below the threshold; group the rest into connected groups over mesh edges; a seed per
//       group (largest |mean curvature|); and, where the paper lets a user pick, choose the query
//       vertices automatically: the group vertex farthest from the seed along the group, and the
//       one farthest from that (the group's other end) when it is not next to the seed.
//   7   (the pipeline): an f2 map (eq. 9, curvature variation) from all the seeds, by the solver.
//   8-11 (feature_curves): trace a curve back from every query vertex on that map.
#pragma once
#include <vector>

#include "agmap/extract/curve.h"
#include "agmap/extract/path.h"
#include "agmap/geometry/curvature.h"
#include "agmap/mesh/surface.h"

namespace agmap {

enum class FeatureKind { ridge, valley };

struct FeatureOptions {
  // Noise removal (Algorithm 2, step 3): samples with |H| = |k_min + k_max| / 2 below
  // max(mean_curvature_threshold, mean_curvature_fraction * the 95th percentile of |H| over the
  // surface) are dropped; the relative part makes the default independent of the mesh's scale.
  double mean_curvature_threshold = 0;
  double mean_curvature_fraction = 0.2;
  // Principal directions at an edge's two ends must be within this angle (up to sign) to compare
  // their derivatives; near umbilics and where k_min and k_max swap they are not.
  double max_direction_angle_degrees = 45;
  int min_group_size = 5;  // groups with fewer samples are noise
  double min_query_separation =
      -1;  // a second query only this far (along the group) from the seed; < 0: 3 mean edges
};

struct FeatureGroup {
  std::vector<int> vertices;  // the group's samples, ascending
  int seed = -1;              // the sample with the largest |mean curvature|
  std::vector<int> queries;   // one or two vertices to trace back from
};

struct FeatureSet {
  FeatureKind kind = FeatureKind::ridge;
  double mean_curvature_threshold = 0;  // the threshold actually applied
  std::vector<int> samples;             // every sample that passed the threshold, ascending
  std::vector<FeatureGroup> groups;
  std::vector<int> seeds() const;  // the groups' seeds: the sources of the f2 map
};

// surface: #V x 3, #F x 3; curvature: per-vertex fields of that surface (k_min, k_max, e1, e2, C;
// other fields unused). Throws agmap::Error when the curvature's arrays do not match the surface.
FeatureSet feature_groups(const Surface& surface, const Curvature& curvature, FeatureKind kind,
                          const FeatureOptions& options = {});

// The ridge or valley curves: one traced path per query vertex on `f2_map` (solved from
// features.seeds(), or from a superset), of kind ridge or valley, each ending on a seed.
// path_options.sources and .kind are set here.
std::vector<Curve> feature_curves(const Surface& surface, const FeatureSet& features,
                                  MapView f2_map, PathOptions path_options = {});

}  // namespace agmap
