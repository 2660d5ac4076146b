#include "agmap/mesh/neighbourhood.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "agmap/error.h"
#include "agmap/mesh/topology.h"
#include "agmap/mesh/union_find.h"

namespace agmap {
namespace {

struct Scratch {
  std::vector<double> dist;
  std::vector<int> touched;
  std::vector<std::pair<double, int>> heap;  // gather's min-heap, kept so a row allocates nothing
  std::vector<int> mark;                     // refine_row's membership flags, all 0 between calls
  std::vector<std::pair<int, int>> edges;    // refine_row's boundary edges
  std::vector<double> edge_xy;               // and their ends in the centre's chart, 4 per edge
  explicit Scratch(size_t n) : dist(n, std::numeric_limits<double>::infinity()), mark(n, 0) {}
};

struct Row {
  std::vector<int> index;
  std::vector<float> distance;
};

// Appends a batch's rows (vertices b0 .. b1 - 1, rows[v - b0]) to nb's arrays. Where they would
// not fit, it reserves from the mean row length so far with 15% slack (the last batch: exactly),
// so the arrays do not double past what they need: a bake holds them through the jet fit and the
// march (up to 2x their size at 1M vertices otherwise), and a reallocation copies them.
void append_batch(Neighbourhoods& nb, const std::vector<Row>& rows, int b0, int b1, int nv,
                  bool keep_distance) {
  size_t add = 0;
  for (int v = b0; v < b1; ++v) add += rows[v - b0].index.size();
  const size_t need = nb.index.size() + add;
  if (need > nb.index.capacity()) {
    const size_t estimate =
        b1 == nv
            ? need
            : std::max(need,
                       static_cast<size_t>(1.15 * double(need) / double(b1) * double(nv)) + 64);
    nb.index.reserve(estimate);
    if (keep_distance) nb.distance.reserve(estimate);
  }
  for (int v = b0; v < b1; ++v) {
    const Row& row = rows[v - b0];
    nb.index.insert(nb.index.end(), row.index.begin(), row.index.end());
    if (keep_distance)
      nb.distance.insert(nb.distance.end(), row.distance.begin(), row.distance.end());
    nb.offsets[v + 1] = static_cast<int>(nb.index.size());
  }
}

// The mesh boundary as a vertex-to-vertex CSR (the edges that exactly one face uses), and for each
// boundary vertex the corners of its faces there, as pairs of the faces' other two vertices.
struct BoundaryEdges {
  std::vector<int> offsets, other;
  std::vector<int> corner_offsets;  // #V+1; empty rows for interior vertices
  std::vector<std::pair<int, int>> corners;
  bool empty() const { return other.empty(); }
  const int* begin(int v) const { return other.data() + offsets[v]; }
  const int* end(int v) const { return other.data() + offsets[v + 1]; }
  bool on_boundary(int v) const { return offsets[v + 1] > offsets[v]; }
};

BoundaryEdges boundary_csr(const Surface& surface) {
  const int nv = static_cast<int>(surface.V.rows());
  BoundaryEdges out;
  out.offsets.assign(size_t(nv) + 1, 0);
  std::vector<std::pair<int, int>> once;
  for (const auto& [a, b] : agmap::boundary_edges(surface.F)) {
    once.emplace_back(a, b);
    once.emplace_back(b, a);
  }
  std::sort(once.begin(), once.end());
  for (const auto& e : once) ++out.offsets[e.first + 1];
  for (int v = 0; v < nv; ++v) out.offsets[v + 1] += out.offsets[v];
  out.other.reserve(once.size());
  for (const auto& e : once) out.other.push_back(e.second);
  out.corner_offsets.assign(size_t(nv) + 1, 0);
  if (once.empty()) return out;
  std::vector<std::pair<int, std::pair<int, int>>> corners;
  for (int f = 0; f < surface.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int v = surface.F(f, c);
      if (out.on_boundary(v))
        corners.push_back({v, {surface.F(f, (c + 1) % 3), surface.F(f, (c + 2) % 3)}});
    }
  std::sort(corners.begin(), corners.end());
  for (const auto& e : corners) ++out.corner_offsets[e.first + 1];
  for (int v = 0; v < nv; ++v) out.corner_offsets[v + 1] += out.corner_offsets[v];
  for (const auto& e : corners) out.corners.push_back(e.second);
  return out;
}

// What the refinements of neighbourhood.h need besides the options.
struct Refine {
  const RowMatrixX3d* normals = nullptr;
  const BoundaryEdges* boundary = nullptr;
  std::vector<std::pair<int, int>>* edges = nullptr;  // scratch
  std::vector<double>* edge_xy = nullptr;             // scratch: the edges' ends in the chart
};

// Whether the segments p0 p1 and q0 q1 (2-D) cross at a point interior to both.
bool segments_cross(const double p0[2], const double p1[2], const double q0[2],
                    const double q1[2]) {
  auto orient = [](const double a[2], const double b[2], const double c[2]) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  };
  const double d1 = orient(q0, q1, p0), d2 = orient(q0, q1, p1);
  const double d3 = orient(p0, p1, q0), d4 = orient(p0, p1, q1);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// The refinements of neighbourhood.h on one gathered row (nearest first, within `radius`): cuts
// the row at the shrunken radius (returned) and drops hidden neighbours.
double refine_row(const Surface& surface, const Adjacency& adj, const Refine& refine, int source,
                  const NeighbourhoodOptions& opt, double spacing, double radius, Row& row,
                  std::vector<int>& mark) {
  const RowMatrixX3d& N = *refine.normals;
  const Eigen::RowVector3d n0 = N.row(source);
  if (opt.max_normal_angle > 0) {
    double floor_r = opt.min_sigma * spacing;
    for (const int* w = adj.begin(source); w != adj.end(source); ++w)
      floor_r = std::max(floor_r, (surface.V.row(source) - surface.V.row(*w)).norm() * (1 + 1e-9));
    const double cmin = std::cos(opt.max_normal_angle);
    for (size_t k = 0; k < row.index.size() && row.distance[k] <= radius; ++k) {
      if (row.distance[k] <= floor_r || n0.dot(N.row(row.index[k])) >= cmin) continue;
      // Just inside this neighbour's distance, so that it and all farther ones leave the row.
      radius = std::max(floor_r, std::nextafter(double(row.distance[k]), 0.0));
      break;
    }
  }
  while (!row.distance.empty() && row.distance.back() > radius) {
    row.distance.pop_back();
    row.index.pop_back();
  }
  if (!opt.boundary_visibility || refine.boundary == nullptr || refine.boundary->empty())
    return radius;
  // Boundary edges with both ends in the ball (the centre included): an edge with an end outside
  // is at most partly inside, and a chord that it hides is hidden by the next edge in, too.
  const BoundaryEdges& be = *refine.boundary;
  for (int v : row.index) mark[v] = 1;
  mark[source] = 1;
  std::vector<std::pair<int, int>>& edges = *refine.edges;
  edges.clear();
  auto take = [&](int v) {
    for (const int* w = be.begin(v); w != be.end(v); ++w)
      if (*w > v && mark[*w]) edges.emplace_back(v, *w);
  };
  take(source);
  for (int v : row.index) take(v);
  for (int v : row.index) mark[v] = 0;
  mark[source] = 0;
  if (edges.empty()) return radius;  // no boundary vertex in the ball either
  Eigen::RowVector3d t1 =
      std::abs(n0.x()) < 0.9 ? Eigen::RowVector3d(1, 0, 0) : Eigen::RowVector3d(0, 1, 0);
  t1 = (t1 - t1.dot(n0) * n0).normalized();
  const Eigen::RowVector3d t2 = n0.cross(t1);
  auto chart = [&](int v, double out[2]) {
    const Eigen::RowVector3d d = surface.V.row(v) - surface.V.row(source);
    out[0] = d.dot(t1);
    out[1] = d.dot(t2);
  };
  const double o[2] = {0, 0};
  std::vector<double>& xy = *refine.edge_xy;
  xy.resize(4 * edges.size());
  for (size_t e = 0; e < edges.size(); ++e) {
    chart(edges[e].first, &xy[4 * e]);
    chart(edges[e].second, &xy[4 * e + 2]);
  }
  // Whether the chord leaves boundary vertex `from` into one of its faces (towards `to`): a chord
  // that leaves through the open side of a boundary vertex runs outside the surface at once, and
  // crosses no boundary edge properly on its way out.
  auto enters_surface = [&](int from, int to) {
    double f0[2], t0[2];
    chart(from, f0);
    chart(to, t0);
    const double d[2] = {t0[0] - f0[0], t0[1] - f0[1]};
    for (int c = be.corner_offsets[from]; c < be.corner_offsets[from + 1]; ++c) {
      double a[2], b[2];
      chart(be.corners[c].first, a);
      chart(be.corners[c].second, b);
      const double a0 = a[0] - f0[0], a1 = a[1] - f0[1], b0 = b[0] - f0[0], b1 = b[1] - f0[1];
      const double ab = a0 * b1 - a1 * b0, ad = a0 * d[1] - a1 * d[0], db = d[0] * b1 - d[1] * b0;
      const double tol = 1e-9 * (std::abs(a0 * d[1]) + std::abs(a1 * d[0]) + std::abs(d[0] * b1) +
                                 std::abs(d[1] * b0));
      if (ab > 0 ? (ad >= -tol && db >= -tol) : (ad <= tol && db <= tol)) return true;
    }
    return false;
  };
  const bool source_on_boundary = be.on_boundary(source);
  size_t keep = 0;
  for (size_t k = 0; k < row.index.size(); ++k) {
    const int p = row.index[k];
    double pp[2];
    chart(p, pp);
    bool hidden = (source_on_boundary && !enters_surface(source, p)) ||
                  (be.on_boundary(p) && !enters_surface(p, source));
    const double len2 = pp[0] * pp[0] + pp[1] * pp[1];
    for (size_t e = 0; e < edges.size() && !hidden; ++e) {
      const auto [a, b] = edges[e];
      if (a == source || b == source || a == p || b == p) continue;
      const double* qa = &xy[4 * e];
      const double* qb = &xy[4 * e + 2];
      if (segments_cross(o, pp, qa, qb)) {
        hidden = true;
        break;
      }
      // A chord through a boundary vertex (grids put them exactly in line) crosses no edge
      // properly; it stays on the surface only if it enters a face there both ways.
      for (int w : {a, b}) {
        const double* q = w == a ? qa : qb;
        const double t = (q[0] * pp[0] + q[1] * pp[1]) / len2;
        const double off = q[0] * pp[1] - q[1] * pp[0];  // |chord| times the distance from it
        if (t > 1e-9 && t < 1 - 1e-9 && std::abs(off) <= 1e-9 * len2 &&
            !(enters_surface(w, source) && enters_surface(w, p))) {
          hidden = true;
          break;
        }
      }
    }
    if (hidden) continue;
    row.index[keep] = p;
    row.distance[keep] = row.distance[k];
    ++keep;
  }
  row.index.resize(keep);
  row.distance.resize(keep);
  return radius;
}

// One row of eq. (4) built from the pops of a best-first search from `source`: every settled
// vertex joins it until the n-th (which defines s_i), and then out to the radius that s_i
// implies, or to `fixed_radius` when that is given, or until max_count. gather() drives one for
// its own row; a search for fewer vertices (the jet fit's 36 nearest against the solver's 64 and
// their ball) pops the same vertices in the same order (the pushes do not depend on where a
// search stops), so a second builder with the smaller search's options, fed the same pops, reads
// that row off the larger search's prefix with the same rule.
struct RowBuilder {
  const NeighbourhoodOptions* opt = nullptr;
  double fixed_radius = 0.0;
  Row* row = nullptr;
  double limit = std::numeric_limits<double>::infinity();
  double last = 0.0, spacing = 0.0, radius = 0.0;
  int settled = 0;
  bool have_spacing = false;
  bool stopped = false;  // by the radius or the cap, not by running out of vertices

  void start(const NeighbourhoodOptions& options, double fixed, Row& out) {
    opt = &options;
    fixed_radius = fixed;
    row = &out;
    row->index.clear();
    row->distance.clear();
    limit = fixed_radius > 0 ? fixed_radius : std::numeric_limits<double>::infinity();
    last = spacing = radius = 0.0;
    settled = 0;
    have_spacing = stopped = false;
  }
  // One settled pop at distance d; false once the rule has ended the row (now or before).
  bool pop(double d, int v, int source) {
    if (stopped) return false;
    if (d > limit) {
      stopped = true;
      return false;
    }
    if (v != source) {
      row->index.push_back(v);
      row->distance.push_back(static_cast<float>(d));
      if (static_cast<int>(row->index.size()) >= opt->max_count) {
        stopped = true;
        return false;
      }
    }
    ++settled;
    last = std::max(last, d);  // best-first by straight-line distance need not be monotone
    if (!have_spacing && settled >= opt->target_count) {
      // eq. (4): pi s_i^2 / n_i is the area per vertex near p_i.
      const double pi = 3.14159265358979323846;
      spacing = std::sqrt(pi * last * last / opt->target_count);
      have_spacing = true;
      if (fixed_radius <= 0) limit = opt->sigma * spacing;
    }
    return true;
  }
  // The end of the search: the spacing of a small component, the radius, nearest first.
  void finish() {
    const double pi = 3.14159265358979323846;
    double reach = limit;
    if (!have_spacing) {
      // A component smaller than n_i vertices: its own extent is the spacing estimate.
      spacing = settled > 1 ? std::sqrt(pi * last * last / settled) : 0.0;
      if (fixed_radius <= 0) {
        // Everything reachable was gathered already.
        reach = opt->sigma * spacing;
      }
    }
    radius = fixed_radius > 0 ? fixed_radius
                              : (have_spacing ? reach : std::max(last, opt->sigma * spacing));
    std::vector<float>& distance = row->distance;
    if (!opt->edge_paths && !std::is_sorted(distance.begin(), distance.end())) {
      // A vertex reached round a hole or fold arrives after farther ones: restore nearest first.
      std::vector<std::pair<float, int>> order(row->index.size());
      for (size_t k = 0; k < order.size(); ++k) order[k] = {distance[k], row->index[k]};
      std::sort(order.begin(), order.end());
      for (size_t k = 0; k < order.size(); ++k)
        distance[k] = order[k].first, row->index[k] = order[k].second;
    }
  }
};

// The prefix row that gather() builds beside its own (see RowBuilder).
struct Prefix {
  Row row;
  RowBuilder build;
  bool complete = false;  // row, spacing and radius are final
};

// With sigma * sqrt(pi / n_i) < 1 the radius falls inside the n_i vertices already gathered.
void trim_row(double radius, Row& row) {
  while (!row.distance.empty() && row.distance.back() > radius) {
    row.distance.pop_back();
    row.index.pop_back();
  }
}

// A best-first search from `source` for its row (RowBuilder). The key is the straight-line
// distance to `source` (default) or the edge-path distance (opt.edge_paths, plain Dijkstra). With
// the straight-line key a vertex joins the row only if the mesh connects it to the source inside
// the ball, so other sheets that pass close by stay out, and the rows do not depend on how the
// points are triangulated; edge paths zigzag across skinny triangles and overestimate distances
// there, which moves s_i, h_i and the rows with the triangulation.
// prefix: null, or a Prefix started with options that keep edge_paths as `opt` does and a
// fixed_radius of 0; on return prefix->complete says whether this search went far enough to
// finish its row.
void gather(const Surface& surface, const Adjacency& adj, Refine refine, int source,
            const NeighbourhoodOptions& opt, double fixed_radius, Scratch& scratch, Row& row,
            double& spacing, double& radius, Prefix* prefix = nullptr) {
  // A min-heap on (distance, vertex) in the scratch's storage: the same strict order as a
  // std::priority_queue with std::greater, so the same rows, without an allocation per row.
  std::vector<std::pair<double, int>>& heap = scratch.heap;
  heap.clear();
  const auto later = std::greater<std::pair<double, int>>();
  const double* V = surface.V.data();  // row-major #V x 3
  auto straight = [&](int w) {
    const double x = V[3 * size_t(source)] - V[3 * size_t(w)],
                 y = V[3 * size_t(source) + 1] - V[3 * size_t(w) + 1],
                 z = V[3 * size_t(source) + 2] - V[3 * size_t(w) + 2];
    return std::sqrt(x * x + y * y + z * z);
  };
  scratch.dist[source] = 0.0;
  scratch.touched.push_back(source);
  heap.emplace_back(0.0, source);
  RowBuilder own;
  own.start(opt, fixed_radius, row);

  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const auto [d, v] = heap.back();
    heap.pop_back();
    if (d > scratch.dist[v]) continue;
    if (prefix) prefix->build.pop(d, v, source);
    if (!own.pop(d, v, source)) break;
    for (const int* w = adj.begin(v); w != adj.end(v); ++w) {
      const bool seen = scratch.dist[*w] != std::numeric_limits<double>::infinity();
      // The straight-line key of a vertex is fixed, so once seen it cannot improve: skipping the
      // distance there (most adjacency visits) took the sqrt that dominated the rows' cost.
      if (seen && !opt.edge_paths) continue;
      const double nd =
          opt.edge_paths ? d + (surface.V.row(v) - surface.V.row(*w)).norm() : straight(*w);
      if (nd < scratch.dist[*w]) {
        if (!seen) scratch.touched.push_back(*w);
        scratch.dist[*w] = nd;
        heap.emplace_back(nd, *w);
        std::push_heap(heap.begin(), heap.end(), later);
      }
    }
  }
  // The prefix's row is final when its own rule stopped it, or when this search ran out of
  // vertices (its search would have too); when this one stopped first it is not.
  if (prefix) {
    RowBuilder& p = prefix->build;
    prefix->complete = p.stopped || !own.stopped;
    if (prefix->complete) {
      p.finish();
      trim_row(p.radius, *p.row);
    }
  }
  own.finish();
  spacing = own.spacing;
  radius = own.radius;
  if (refine.normals) {
    refine.edges = &scratch.edges;
    refine.edge_xy = &scratch.edge_xy;
    // `radius` stays eq. (4)'s h_i: the near front of an anisotropic speed reaches gamma h_i from
    // it (over rows, which stay connected through the one-ring floor).
    refine_row(surface, adj, refine, source, opt, spacing, radius, row, scratch.mark);
  }
  trim_row(radius, row);
  for (int t : scratch.touched) scratch.dist[t] = std::numeric_limits<double>::infinity();
  scratch.touched.clear();
}

// The mesh edges between the pieces the rows (and `extra`'s pairs) fall apart into, appended to
// `extra` both ways.
void bridge_row_pieces(const Adjacency& adjacency, const Neighbourhoods& nb,
                       std::vector<std::pair<int, int>>& extra) {
  const int nv = static_cast<int>(nb.offsets.size()) - 1;
  UnionFind pieces(nv);
  for (int v = 0; v < nv; ++v)
    for (const int* p = nb.begin(v); p != nb.end(v); ++p) pieces.unite(v, *p);
  for (const auto& [row, w] : extra) pieces.unite(row, w);
  for (int v = 0; v < nv; ++v)
    for (const int* w = adjacency.begin(v); w != adjacency.end(v); ++w)
      if (pieces.find(v) != pieces.find(*w))
        extra.emplace_back(v, *w);  // (and (*w, v) from *w's side)
}

// A vertex whose edges are all longer than the rows around it reach (the centre of a coarse fan on
// a finely divided rim, like the CesiumMilkTruck's wheel hubs) is in no row but its own, and its
// own eq. (4) ball, a few rim spacings, holds no vertex either. The march updates the rows of
// accepted vertices, so without both repairs below it never reaches such a vertex, and a
// source there, or a front arriving there, reaches nothing beyond it (a source at the centre of
// a 400-triangle fan reached 0 of its 400 rim vertices; from a rim vertex the euclidean map went
// round the rim, pi, where the geodesic crosses the fan, 2):
//   - a vertex in no row joins the rows of its mesh neighbours;
//   - a vertex with edges and an empty row gets its mesh neighbours as its row.
//   - where the rows, with those repairs, still fall apart into pieces that the mesh's edges join
//     (a detail joined to the rest of its part only by edges longer than the rows on either side
//     reach: the CesiumMilkTruck body's 46-vertex cluster hangs on edges of 2.22 with rows of
//     1.98, and stayed unreached from a source on the rest of its part), every mesh edge between
//     two pieces joins the rows of its ends. Every such edge, not only enough of them to connect
//     the pieces: through one edge the far piece was reached by a detour (11% over the straight
//     line across a strip of such edges, tests/solver/ti.cpp), while with all of them eq. (5)
//     has segments across.
// Rows that grow reach their new members (radius). Only those vertices: a one-ring floor on every
// row would let the long edges of skinny triangles widen the rows and undo the triangulation
// invariance.
void join_coarse_fans(const Surface& surface, const Adjacency& adjacency, Neighbourhoods& nb,
                      bool keep_distance) {
  const int nv = static_cast<int>(nb.offsets.size()) - 1;
  std::vector<unsigned char> listed(nv, 0);
  for (int v : nb.index) listed[v] = 1;
  std::vector<std::pair<int, int>> extra;  // (row, vertex)
  for (int v = 0; v < nv; ++v) {
    if (!listed[v])
      for (const int* w = adjacency.begin(v); w != adjacency.end(v); ++w) extra.emplace_back(*w, v);
    if (nb.count(v) == 0)
      for (const int* w = adjacency.begin(v); w != adjacency.end(v); ++w) extra.emplace_back(v, *w);
  }
  bridge_row_pieces(adjacency, nb, extra);
  if (extra.empty()) return;
  std::sort(extra.begin(), extra.end());
  // An unlisted vertex next to an empty row is both a new member and a new row's.
  extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
  std::vector<int> offsets(size_t(nv) + 1, 0), index;
  std::vector<float> distance;
  index.reserve(nb.index.size() + extra.size());
  if (keep_distance) distance.reserve(index.capacity());
  std::vector<std::pair<float, int>> row;
  size_t e = 0;
  for (int v = 0; v < nv; ++v) {
    row.clear();
    const bool grows = e < extra.size() && extra[e].first == v;
    for (int k = nb.offsets[v]; k < nb.offsets[v + 1]; ++k)
      row.emplace_back(
          keep_distance ? nb.distance[k]
          : grows       ? static_cast<float>((surface.V.row(v) - surface.V.row(nb.index[k])).norm())
                        : 0.0f,
          nb.index[k]);
    for (; e < extra.size() && extra[e].first == v; ++e) {
      const int w = extra[e].second;
      const double d = (surface.V.row(v) - surface.V.row(w)).norm();
      row.emplace_back(static_cast<float>(d), w);
      nb.radius[v] = std::max(nb.radius[v], d);
    }
    if (grows) std::stable_sort(row.begin(), row.end());  // nearest first, as rows are
    for (const auto& [d, w] : row) {
      index.push_back(w);
      if (keep_distance) distance.push_back(d);
    }
    offsets[v + 1] = static_cast<int>(index.size());
  }
  nb.offsets.swap(offsets);
  nb.index.swap(index);
  nb.distance.swap(distance);
}

// The checks every public form makes of its options.
void check_options(const NeighbourhoodOptions& options) {
  if (options.target_count < 3) throw Error("neighbourhoods: --neighbors must be at least 3");
  if (!(options.sigma > 0)) throw Error("neighbourhoods: --sigma must be positive");
}

// h_max and h_min of eq. (4) over the vertices that have edges.
void radius_range(const Adjacency& adjacency, Neighbourhoods& out) {
  double h_max = 0, h_min = std::numeric_limits<double>::infinity();
  for (int v = 0; v + 1 < static_cast<int>(adjacency.offsets.size()); ++v) {
    if (adjacency.count(v) == 0) continue;
    h_max = std::max(h_max, out.radius[v]);
    h_min = std::min(h_min, out.radius[v]);
  }
  out.h_max = h_max;
  out.h_min = std::isfinite(h_min) ? h_min : 0;
}

// Both public forms: prefix_options / prefix_out null for the rows of `options` alone.
Neighbourhoods neighbourhoods(const Surface& surface, const Adjacency& adjacency,
                              const NeighbourhoodOptions& options, const RowMatrixX3d* normals,
                              const NeighbourhoodOptions* prefix_options,
                              Neighbourhoods* prefix_out) {
  check_options(options);
  const int nv = static_cast<int>(surface.V.rows());
  Neighbourhoods out;
  out.radius.assign(nv, 0.0);
  out.spacing.assign(nv, 0.0);
  if (normals && normals->rows() != nv)
    throw Error("neighbourhoods: " + std::to_string(normals->rows()) + " normals for " +
                std::to_string(nv) + " vertices");
  tbb::enumerable_thread_specific<Scratch> scratch([nv] { return Scratch(nv); });
  // The refinements apply to per-vertex radii only: the global-h mode is the paper's.
  BoundaryEdges boundary;
  Refine refine;
  if (normals && options.per_vertex) {
    refine.normals = normals;
    if (options.boundary_visibility) boundary = boundary_csr(surface);
    refine.boundary = &boundary;
  }
  // The prefix rows, read off the first pass's searches (they stop later than the prefix's own:
  // where one did not, that vertex's prefix search runs again alone).
  Neighbourhoods unused;
  Neighbourhoods& pre = prefix_out ? *prefix_out : unused;
  tbb::enumerable_thread_specific<Prefix> prefixes;
  std::vector<Row> prefix_rows;
  if (prefix_out) {
    pre = Neighbourhoods{};
    pre.radius.assign(nv, 0.0);
    pre.spacing.assign(nv, 0.0);
    pre.offsets.assign(nv + 1, 0);
  }

  // Rows are gathered in parallel a batch at a time and appended in vertex order, so the only
  // per-vertex storage is the final flat arrays (plus one batch of rows), not a vector pair per
  // vertex: that held peak memory at about twice the result.
  const int batch = 8192;
  std::vector<Row> rows(std::min(nv, batch));
  if (prefix_out) prefix_rows.resize(rows.size());
  auto pass = [&](bool fixed, double h, bool store) {
    const bool with_prefix = prefix_out && !fixed;
    if (store) {
      out.offsets.assign(nv + 1, 0);
      out.index.clear();
      out.distance.clear();
    }
    for (int b0 = 0; b0 < nv; b0 += batch) {
      const int b1 = std::min(nv, b0 + batch);
      tbb::parallel_for(tbb::blocked_range<int>(b0, b1, 256),
                        [&](const tbb::blocked_range<int>& r) {
                          Scratch& s = scratch.local();
                          Prefix* p = with_prefix ? &prefixes.local() : nullptr;
                          for (int v = r.begin(); v < r.end(); ++v) {
                            double spacing = 0, radius = 0;
                            if (p) p->build.start(*prefix_options, 0.0, p->row);
                            gather(surface, adjacency, fixed ? Refine{} : refine, v, options,
                                   fixed ? h : 0.0, s, rows[v - b0], spacing, radius, p);
                            if (!fixed) out.spacing[v] = spacing;
                            out.radius[v] = radius;
                            if (!p) continue;
                            if (!p->complete)
                              gather(surface, adjacency, Refine{}, v, *prefix_options, 0.0, s,
                                     p->row, p->build.spacing, p->build.radius);
                            pre.spacing[v] = p->build.spacing;
                            pre.radius[v] = p->build.radius;
                            // Copied out, not swapped: the thread's prefix row keeps its
                            // capacity for the next vertex instead of growing a new one by
                            // doubling (the allocations were most of what the prefix added to
                            // the solver's searches).
                            Row& kept = prefix_rows[v - b0];
                            kept.index.assign(p->row.index.begin(), p->row.index.end());
                            if (prefix_options->keep_distance)
                              kept.distance.assign(p->row.distance.begin(), p->row.distance.end());
                          }
                        });
      if (with_prefix) append_batch(pre, prefix_rows, b0, b1, nv, prefix_options->keep_distance);
      if (!store) continue;
      append_batch(out, rows, b0, b1, nv, options.keep_distance);
    }
  };
  pass(false, 0.0, options.per_vertex);
  if (options.per_vertex) join_coarse_fans(surface, adjacency, out, options.keep_distance);
  // The reserve's slack (about 15%) stays with the solver through the whole march: giving it back
  // would copy the arrays while the reserved ones still exist, which made the peak of a 100K f1
  // bake (+19 MB, heaptrack) and of the speed stage at 1M (+195 MB). Only a far-off estimate is
  // worth that copy.
  if (out.index.capacity() > out.index.size() + out.index.size() / 4) {
    out.index.shrink_to_fit();
    out.distance.shrink_to_fit();
  }
  if (prefix_out) {
    join_coarse_fans(surface, adjacency, pre, prefix_options->keep_distance);
    radius_range(adjacency, pre);
  }
  if (!boundary.empty()) {
    out.near_boundary.assign(nv, 0);
    for (int v = 0; v < nv; ++v) {
      out.near_boundary[v] = boundary.on_boundary(v);
      for (const int* p = out.begin(v); p != out.end(v) && !out.near_boundary[v]; ++p)
        out.near_boundary[v] = boundary.on_boundary(*p);
    }
  }
  radius_range(adjacency, out);
  if (!options.per_vertex) {
    if (out.h_max > 0) {
      pass(true, out.h_max, true);
      join_coarse_fans(surface, adjacency, out, options.keep_distance);
    } else {
      out.offsets.assign(nv + 1, 0);  // no edges anywhere: every row is empty
    }
    out.h_min = out.h_max;
  }
  return out;
}

}  // namespace

Neighbourhoods geodesic_neighbourhoods(const Surface& surface, const Adjacency& adjacency,
                                       const NeighbourhoodOptions& options,
                                       const RowMatrixX3d* normals) {
  return neighbourhoods(surface, adjacency, options, normals, nullptr, nullptr);
}

Neighbourhoods geodesic_neighbourhoods(const Surface& surface, const Adjacency& adjacency,
                                       const NeighbourhoodOptions& options,
                                       const RowMatrixX3d* normals,
                                       const NeighbourhoodOptions& prefix_options,
                                       Neighbourhoods& prefix) {
  check_options(prefix_options);
  // The prefix's rows come out of the same searches only when they use the same key and are
  // per-vertex (a global h is the largest row's radius, known only at the end).
  if (prefix_options.edge_paths != options.edge_paths || !prefix_options.per_vertex) {
    prefix = neighbourhoods(surface, adjacency, prefix_options, nullptr, nullptr, nullptr);
    return neighbourhoods(surface, adjacency, options, normals, nullptr, nullptr);
  }
  return neighbourhoods(surface, adjacency, options, normals, &prefix_options, &prefix);
}

SurfaceRows surface_rows(const Surface& surface, const Adjacency& adjacency,
                         const NeighbourhoodOptions& fit_options,
                         const NeighbourhoodOptions* solver_options, const RowMatrixX3d& normals) {
  SurfaceRows out;
  if (solver_options)
    out.solver = geodesic_neighbourhoods(surface, adjacency, *solver_options, &normals, fit_options,
                                         out.fit);
  else
    out.fit = geodesic_neighbourhoods(surface, adjacency, fit_options);
  return out;
}

}  // namespace agmap
