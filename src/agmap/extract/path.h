// AG paths (paper Section 6.3, "AG paths"): from a query vertex back to a source along the
// characteristic directions W(x) of the map, in three steps repeated: slide on the tangent plane
// by a small step, project onto the surface (the closest point on the triangles near the current
// one), interpolate the characteristic direction there.
//
// Robustness beyond the paper: every accepted step must lower the interpolated u. A step that
// does not is retried shorter, then along -grad u of the current triangle, and if that fails too
// the path hops to the lowest-u vertex nearby (a discrete descent, which always lowers u and ends
// on a local minimum). The trace ends on a source vertex - its position and value are the path's
// last point - when one is within a step, or gives up after max_steps (curve.source == -1).
#pragma once
#include <memory>
#include <vector>

#include "agmap/extract/curve.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/surface.h"

namespace agmap {

enum class DirectionInterpolation {
  barycentric,        // W at a point: the barycentric blend of its triangle's corner directions
  neighbour_average,  // the paper's: the average of the directions at the vertices near the point
                      // (the triangle's corners and their one-ring), weighted by inverse distance
};

struct PathOptions {
  // Slide length. <= 0: half the mean edge length (the paper uses d = min_i h_i of eq. 4, which
  // is about one sample spacing; half an edge keeps the projection inside the triangles it
  // searches).
  double step = 0;
  int max_steps = 100000;
  DirectionInterpolation interpolation = DirectionInterpolation::barycentric;
  // The source vertices. Empty: every vertex with u <= source_tolerance.
  std::vector<int> sources;
  double source_tolerance = 0;
  CurveKind kind = CurveKind::path;  // stamped on the curves (ridges and valleys reuse the tracer)
  // How far (straight-line, over mesh-connected vertices) the tracer looks for a lower vertex when
  // no vertex of the one-rings around it is lower. The TI solver computes u(x) from near-front
  // segments up to h * gamma away (eq. 5, NF(x)), so with an anisotropic speed a vertex can be
  // lower than every mesh neighbour without being a source; its upwind vertices lie within that
  // radius. <= 0: eight mean edge lengths. The pipeline passes the solver's h_max * gamma.
  double upwind_reach = 0;
};

// The per-vertex map the tracer reads, as plain arrays (AGMap's fields).
struct MapView {
  const std::vector<double>* distance = nullptr;  // #V, u; +inf where unreached
  const RowMatrixX3d* direction = nullptr;        // #V x 3 unit tangents pointing upwind (toward
                                                  // the source); zero rows at sources are allowed
};

// Keeps the incidence and adjacency so many paths are traced on one surface and map.
class PathTracer {
 public:
  // The surface and the map's arrays are referenced, not copied: they must outlive the tracer.
  // Throws agmap::Error if the map's arrays do not match the surface or a source is out of range.
  PathTracer(const Surface& surface, MapView map, const PathOptions& options = {});
  // One path from `query` (a vertex id). The curve starts at the query vertex, ends on the source
  // reached (curve.source) and has u strictly decreasing along it. A query that is itself a source
  // gives a one-point curve; an unreached query (u = inf) gives an empty curve with source -1.
  Curve trace(int query) const;
  double step() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

// One-shot form: a curve per query vertex.
std::vector<Curve> ag_paths(const Surface& surface, MapView map, const std::vector<int>& queries,
                            const PathOptions& options = {});

// `count` vertices spread over the surface by farthest-point sampling in edge-path distance,
// starting from the reached vertex with the largest u; only reached vertices with u > 0 are
// chosen. surface: #V x 3, #F x 3; u: #V. Returns at most `count` distinct vertex ids.
std::vector<int> spread_query_vertices(const Surface& surface, const std::vector<double>& u,
                                       int count);

}  // namespace agmap
