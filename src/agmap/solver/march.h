// State shared by the TI and TS marches: arrival times, labels, directions, the lazy heap and
// the one place where eq. (5) results are applied. Internal to solver/.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "agmap/mesh/surface.h"
#include "agmap/solver/ag_map.h"
#include "agmap/solver/segment_update.h"
#include "agmap/speed/speed.h"

namespace agmap::detail {

enum : unsigned char { kFar = 0, kConsidered = 1, kAccepted = 2 };

// Speeds with gamma up to this are treated as isotropic by the refinements that ag_map.cpp
// applies to isotropic speeds only (jet-fitted curvature on a sphere gives f1 a gamma of
// 1 + 1e-4, not 1, and that must not switch them off).
constexpr double kNearlyIsotropic = 1.05;

struct March {
  const double* V;   // #V x 3 row-major positions
  const double* e1;  // tangent frames of the speed field, row-major
  const double* e2;
  const SpeedField* field;
  int n = 0;
  bool keep_length = true;  // chord_length or arc_length: rescale the projection
  bool arc_length = true;   // arc_length: and lengthen the chord by arc_factor
  // ti on meshes: Neighbourhoods::spacing, whose sqrt(2 / sqrt 3) multiple is the expected edge
  // length at each vertex (see project()); null: the plain arc factor, as on point clouds.
  const double* spacing = nullptr;
  std::vector<double>& u;            // tentative, then final arrival times (the output's)
  std::vector<unsigned char> state;  // kFar / kConsidered / kAccepted
  std::vector<int>& label;           // source index or -1 (the output's)
  double* dir;                       // 3 per vertex, world upwind direction (the output's)
  std::vector<int> nf_count;         // segments evaluated for each vertex: its |NF(x)| over time
  std::vector<double> f_top;         // speed_max per vertex: the bound eq. (5)'s pruning uses
  long long pruned = 0;              // updates settled by that bound
  bool prune = true;                 // SolverTuning::prune
  SegmentMinimiser minimiser = nullptr;      // SolverTuning::minimiser
  std::vector<std::pair<double, int>> heap;  // min-heap by time; stale entries skipped on pop
  long long updates = 0;

  // Writes into out.distance, out.source_label and out.direction, sized here.
  March(const Surface& s, const SpeedField& f, TangentProjection projection, AGMap& out)
      : V(s.V.data()),
        e1(f.e1.data()),
        e2(f.e2.data()),
        field(&f),
        n(int(s.V.rows())),
        keep_length(projection != TangentProjection::orthogonal),
        arc_length(projection == TangentProjection::arc_length),
        u(out.distance),
        state(n, kFar),
        label(out.source_label),
        dir(nullptr),
        nf_count(n, 0) {
    u.assign(n, std::numeric_limits<double>::infinity());
    label.assign(n, -1);
    out.direction.setZero(n, 3);
    dir = out.direction.data();
    f_top.resize(n);
    for (int v = 0; v < n; ++v) f_top[v] = speed_max(f, v);
  }

  // The plain orthogonal projection of (p - x) onto x's tangent plane, in x's frame. Returns
  // |p - x|^2, which stretch() needs to turn it into project()'s.
  double project_plane(int x, int p, double out[2]) const {
    return project_plane_point(x, V + 3 * size_t(p), out);
  }
  // The same for a point given by its position (a NodeRecord's copy).
  double project_plane_point(int x, const double* pp, double out[2]) const {
    const double d0 = pp[0] - V[3 * x], d1 = pp[1] - V[3 * x + 1], d2 = pp[2] - V[3 * x + 2];
    out[0] = d0 * e1[3 * x] + d1 * e1[3 * x + 1] + d2 * e1[3 * x + 2];
    out[1] = d0 * e2[3 * x] + d1 * e2[3 * x + 1] + d2 * e2[3 * x + 2];
    return d0 * d0 + d1 * d1 + d2 * d2;
  }

  // (p - x) in x's tangent frame (eq. 5's projection onto the tangent plane at x). With
  // keep_length the projected vector is rescaled to the chord length |p - x|: the orthogonal
  // projection shortens a chord spanning geodesic distance d on curvature radius R by about
  // d^2 / (6 R^2), four times the chord's own shortfall, and TI's segments reach h (several
  // spacings) away, so on curved surfaces that bias accumulates along the march.
  void project(int x, int p, double out[2]) const { stretch(x, p, project_plane(x, p, out), out); }

  // project()'s rescaling of the plain projection out of (p - x), whose squared length is len3.
  void stretch(int x, int p, double len3, double out[2]) const {
    stretch_to(x, field->normal.data() + 3 * size_t(p), len3, out);
  }
  // The same with p given by its normal np (a NodeRecord's copy).
  void stretch_to(int x, const double* np, double len3, double out[2]) const {
    if (keep_length) {
      const double len2 = out[0] * out[0] + out[1] * out[1];
      if (len2 > 0) {
        double s = std::sqrt(len3 / len2);
        if (arc_length) {
          // On a mesh the surface is the polyhedron, whose geodesic between x and p runs over
          // chords of about one edge e, not along the arc: an inscribed polygon of edge e on
          // curvature radius R is d (1 - e^2 / 24 R^2) long against the chord's d (1 - d^2 / 24
          // R^2) and the arc's d, so it lies the fraction 1 - (e / d)^2 of the way from chord to
          // arc (0 for a one-ring neighbour, which the mesh joins by a straight edge). e comes from
          // the sample spacing (triangulation-invariant): an equilateral triangulation with s^2
          // per vertex has e = s sqrt(2 / sqrt 3).
          double w = 1;
          if (spacing) {
            const double e = 1.074569931823542 * spacing[x];  // sqrt(2 / sqrt 3)
            w = std::clamp(1 - e * e / len3, 0.0, 1.0);
          }
          s *= 1 + w * (arc_factor_to(x, np) - 1);
        }
        out[0] *= s;
        out[1] *= s;
      }
    }
  }

  // Arc over chord for a circular arc whose ends have the normals of x and p: with theta the
  // angle between them, (theta / 2) / sin(theta / 2) = asin(r) / r for r = sin(theta / 2). Exact
  // for great circles, 1 on a plane, and it does not depend on the triangulation.
  double arc_factor(int x, int p) const {
    return arc_factor_to(x, field->normal.data() + 3 * size_t(p));
  }
  double arc_factor_to(int x, const double* np) const {
    const double c = facing_to(x, np);
    const double r2 = std::max(0.0, 0.5 * (1 - c));
    if (r2 < 0.0625)  // r < 1/4: the series to r^6 is within 1e-6 of asin(r) / r
      return 1 + r2 * (1.0 / 6 + r2 * (3.0 / 40 + r2 * (5.0 / 112)));
    const double r = std::sqrt(std::min(1.0, r2));
    return std::asin(r) / r;
  }

  double dist2(int a, int b) const { return dist2_points(V + 3 * size_t(a), V + 3 * size_t(b)); }
  static double dist2_points(const double* a, const double* b) {
    const double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    return d0 * d0 + d1 * d1 + d2 * d2;
  }

  // eq. (5) through the accepted segment (j, k) (j == k: a point update); keeps the result if it
  // lowers u[x]. Returns whether it did.
  bool improve(int x, int j, int k) {
    double A[2];
    project(x, j, A);
    return improve_from(x, j, A, k);
  }

  // improve() with x_j already projected to x's plane (A): several segments that share x_j
  // (the TI march's halves and chords of a newly accepted vertex) project it once.
  bool improve_from(int x, int j, const double A[2], int k) {
    return improve_from(x, j, A, k, updates, pruned, repeated_charges);
  }
  // The same, counting into the caller's tallies. The TI march runs the updates of one
  // acceptance's region on several threads at once (ti.cpp, accept), one x per thread: this and
  // what it calls write only x's own u, label, dir, nf_count and charge record (own_row's) and
  // read the accepted ones, so nothing here may keep shared scratch (own_row is filled before,
  // see there).
  bool improve_from(int x, int j, const double A[2], int k, long long& n_updates,
                    long long& n_pruned, long long& n_repeats) {
    if (skip_folded && (folded(x, j) || folded(x, k))) {
      ++n_updates;  // evaluated, and settled without the minimiser, as cannot_lower counts
      ++nf_count[x];
      return false;
    }
    double B[2];
    if (k == j) {
      B[0] = A[0];
      B[1] = A[1];
    } else {
      project(x, k, B);
    }
    // Only a value below u[x] is kept, so u[x] is the cutoff: identical maps, less work.
    const double cutoff = prune ? u[x] : std::numeric_limits<double>::infinity();
    SegmentUpdate r = minimiser ? minimiser(*field, x, A, B, u[j], u[k], cutoff, f_top[x])
                                : segment_update(*field, x, A, B, u[j], u[k], cutoff, f_top[x]);
    ++n_updates;
    n_pruned += r.pruned;
    ++nf_count[x];
    if (!(r.value < u[x])) return false;
    // Below the cutoff r is exact with or without pruning, so the quadrature sees the same r.
    if (path_rows && !(r.a1 == 0 && r.a2 == 0)) {
      r.value = path_time(x, j, k, A, B, r);
      if (!(r.value < u[x])) return false;
    } else if (upwind_rows && !(r.a1 == 0 && r.a2 == 0)) {
      r.value = upwind_time(x, j, k, A, B, r, n_repeats);
      if (charge_samples > 1 && k != j) charge_along(x, j, k, A, B, r, n_repeats);
      if (!(r.value < u[x])) return false;
    }
    u[x] = r.value;
    label[x] = r.t >= 0.5 ? label[j] : label[k];
    for (int c = 0; c < 3; ++c)
      dir[3 * size_t(x) + c] = r.a1 * e1[3 * x + c] + r.a2 * e2[3 * x + c];
    return true;
  }

  // SolverTuning::charge_samples: the charge priced with its front point at evenly spaced t of
  // the segment (j, k) as well, r set to the least (value, t, direction). eq. (5)'s minimiser
  // picks the front point and direction at x's speed alone, so the upwind charge is priced at a
  // direction chosen to be fast at x, which the nodes along the path are slower in on average:
  // on spot f1 the charge's own least over 9 points lay at another t in 56% of the winning
  // updates, and the maps' bias against a once-split solve fell (bunny +1.72% -> +1.39%, spot
  // +1.08% -> +0.89%), but fandisk's low bias grew (-0.90% -> -1.02%; tools/bench/README.md,
  // "The f1 maps' bias (session 14)"). Each sample is cut off at the least so far: u[x] is
  // lowered to it while the sample is priced, which only prunes (upwind_time reads u[x] as a
  // bound and returns it for a repeat), and the caller then sets u[x] to at most that least, so
  // a repeat's record stays right. The same maps as pricing every sample in full.
  int charge_samples = 0;
  void charge_along(int x, int j, int k, const double A[2], const double B[2], SegmentUpdate& r,
                    long long& n_repeats) {
    const double t_eq5 = r.t, u_x = u[x];
    for (int i = 0; i < charge_samples; ++i) {
      SegmentUpdate q = r;
      q.t = double(i) / double(charge_samples - 1);
      if (q.t == t_eq5) continue;
      const double p1 = B[0] + q.t * (A[0] - B[0]), p2 = B[1] + q.t * (A[1] - B[1]);
      const double tau = std::sqrt(p1 * p1 + p2 * p2);
      if (!(tau > 0)) continue;
      q.a1 = p1 / tau, q.a2 = p2 / tau;
      // eq. (5)'s time at this point: upwind_time's for a path no longer than e
      q.value = u[k] + q.t * (u[j] - u[k]) + tau / speed(*field, x, q.a1, q.a2);
      u[x] = std::min(u_x, r.value);
      const double v = upwind_time(x, j, k, A, B, q, n_repeats);
      if (v < r.value) r.value = v, r.t = q.t, r.a1 = q.a1, r.a2 = q.a2;
    }
    u[x] = u_x;
  }

  // SolverTuning::skip_folded_segments: eq. (5) measures the segment in x's tangent plane, a chart
  // of the surface only as far as the surface is a height function over that plane, i.e. where
  // its normal is within 90 degrees of x's. An end beyond that lies across a fold (the far side
  // of a thin sheet, a sharp rim or crease), where the projection can put the segment anywhere,
  // even on x: it is no approximation of a path on the surface, and the characteristic is relayed
  // by the vertices on x's side instead. A mesh edge from x is a path on the surface whatever the
  // normals, and x's only way across a fold with no vertex on it (one band of wall faces round
  // a sheet's rim): its end stays usable. Measured (tools/bench/README.md, "Roughness"): most of
  // the cow's f1 minima came from such updates (normals 100-177 degrees from x's, projected path
  // 0-0.1 edges for ends 0.6-3 edges away in space).
  bool skip_folded = false;
  std::vector<unsigned long long> folded_edges;  // mesh edges across a fold, edge_key(), sorted
  static unsigned long long edge_key(int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<unsigned long long>(a) << 32) | static_cast<unsigned>(b);
  }
  double facing(int x, int p) const { return facing_to(x, field->normal.data() + 3 * size_t(p)); }
  // n_x . n, for the normal n of another vertex (or its NodeRecord copy).
  double facing_to(int x, const double* np) const {
    const double* N = field->normal.data();
    return N[3 * x] * np[0] + N[3 * x + 1] * np[1] + N[3 * x + 2] * np[2];
  }
  bool folded(int x, int p) const {
    return facing(x, p) < 0 &&
           !std::binary_search(folded_edges.begin(), folded_edges.end(), edge_key(x, p));
  }
  // Turns skip_folded on: the mesh edges whose ends face away from each other, from F.
  void skip_folded_segments(const Surface& surface) {
    skip_folded = true;
    folded_edges.clear();
    for (int f = 0; f < surface.F.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        const int a = surface.F(f, c), b = surface.F(f, (c + 1) % 3);
        if (a != b && facing(a, b) < 0) folded_edges.push_back(edge_key(a, b));
      }
    std::sort(folded_edges.begin(), folded_edges.end());
    folded_edges.erase(std::unique(folded_edges.begin(), folded_edges.end()), folded_edges.end());
  }

  // SolverOptions::path_quadrature: the rows the interior nodes come from (null: off).
  const Neighbourhoods* path_rows = nullptr;
  // SolverTuning::upwind_node, used when path_rows is null: the rows upwind_time reads (null: off).
  const Neighbourhoods* upwind_rows = nullptr;
  bool upwind_hops = true;  // SolverTuning::upwind_hops: upwind_time's strip beyond x's row
  bool skip_repeated_charges = true;  // SolverTuning::skip_repeated_charges (upwind_time)
  long long repeated_charges = 0;     // upwind_time calls it settled as repeats
  // The rows own_row() projects: path_rows, or upwind_rows when only that is set.
  const Neighbourhoods& kept_rows() const { return path_rows ? *path_rows : *upwind_rows; }

  // What upwind_time reads of a strip node or hop member q, copied from V, the field's normal,
  // frame and tensor and f_top into one 128-byte record (two cache lines, which the hardware
  // fetches as a pair) instead of six arrays: the hops visit row members scattered over the
  // mesh, and those reads missed the cache one array at a time. The same doubles in the same
  // expressions, so the same results bit for bit. Built by march_ti with upwind_rows.
  struct alignas(64) NodeRecord {
    double p[3], n[3], e1[3], e2[3];
    double w[4];  // f1: N11, N12, N22, f_top; f2: the cubic's a, b, c, d (as speed(); its
                  // f_top is 1 and not read)
  };
  std::vector<NodeRecord> node_records;
  void build_node_records() {
    node_records.resize(size_t(n));
    const double* N = field->normal.data();
    const bool cubic = field->metric == Metric::curvature_variation;
    for (int v = 0; v < n; ++v) {
      NodeRecord& r = node_records[size_t(v)];
      for (int c = 0; c < 3; ++c) {
        r.p[c] = V[3 * v + c];
        r.n[c] = N[3 * v + c];
        r.e1[c] = e1[3 * v + c];
        r.e2[c] = e2[3 * v + c];
      }
      if (cubic) {
        for (int c = 0; c < 4; ++c) r.w[c] = field->C(v, c);
      } else {
        for (int c = 0; c < 3; ++c) r.w[c] = field->N(v, c);
        r.w[3] = f_top[size_t(v)];
      }
    }
  }
  // speed_toward(q, a) from q's record: speed()'s own curvature functions on the same doubles.
  double record_speed_toward(const NodeRecord& r, const double a[3], int x) const {
    double a1, a2;
    toward_in_frame(r.e1, r.e2, r.n, x, a, a1, a2);
    if (field->metric == Metric::curvature_variation)
      return curvature_variation_speed_of(field->B_absolute, r.w[0], r.w[1], r.w[2], r.w[3], a1,
                                          a2);
    return curvature_speed_of(field->B_absolute, r.w[0], r.w[1], r.w[2], a1, a2);
  }

  // eq. (5) with its travel time tau / f(x, a) replaced by the integral of 1 / f along the path
  // from x to the front point p(t), by the trapezoid rule over the nodes that x's own row puts on
  // it: x, then the row members in the strip within kStripHalfWidth expected edges e of the path
  // (their speed toward a, at their distance along it), held to the row's reach; beyond x's row,
  // the same strip from the rows of the farthest node so far (hops, each through the 12 nearest
  // members of that node's row, projected to x's plane), until the strip reaches the front point
  // or stops advancing; what is still left at the slower of the last node and the front point
  // (speed t f(x_j, a) + (1 - t) f(x_k, a)). A path no longer than e, or a point cloud (no
  // spacing): eq. (5)'s time.
  //
  // Why: the default f1 maps' spurious minima were eq. (5)'s sink (tools/bench/README.md,
  // "Roughness"): a fast, nearly isotropic x among slower neighbours, reached by a long update
  // (the front point 5-7 spacings away) at its own speed all the way "through" its slower upwind
  // neighbour, accepted after x. Session 7's fix charged half the path at one interpolated node
  // one edge upwind: any vertex-to-vertex jitter of that node's speed is multiplied by tau / 2,
  // and on an irregular sampling the two row members it interpolated were often beside x, not
  // upwind (the chord crossed the path 0.06-0.4 e from x in 11 of the bumpy plane's 15 minima it
  // made; 9 -> 16 there). Here each node weighs only its own stretch of the path, so a node that
  // enters or leaves the strip moves the time by about e times its speed contrast, which is what
  // a true map changes by from one vertex to the next. The strip's half width 0.7 e is about the
  // circumradius of a vertex's Voronoi cell (e / sqrt 3) with a margin: the vertices whose cells
  // the path crosses. Cost: x's row is projected once (own_row); per improving update, a scan of
  // the row as far as tau and a speed evaluation per strip member (about tau / e of them), where
  // path_time's three interior nodes from three rows cost 2-4x the solve. Consistent: as the rows
  // shrink every node tends to x and the time to eq. (5)'s.
  //
  // The hops (session 9): without them the middle of a long update was unpriced (Igea f1: 265 of
  // 330 minima from paths of 8 spacings or more, x's row reaching about 3.4), and charging only
  // the front end's row as well made as many minima as it removed (some updates priced more
  // exactly than their neighbours'). Every node the hops add lies on the path beyond the last, so
  // the sum so far plus the rest at f_max is a lower bound: a call stops as soon as that cannot
  // lower u[x], before the next hop's row is read (the maps do not depend on it).
  double upwind_time(int x, int j, int k, const double A[2], const double B[2],
                     const SegmentUpdate& r, long long& n_repeats) {
    if (!spacing) return r.value;
    const double p1 = B[0] + r.t * (A[0] - B[0]), p2 = B[1] + r.t * (A[1] - B[1]);
    const double tau2 = p1 * p1 + p2 * p2;
    const double e = 1.074569931823542 * spacing[x];  // sqrt(2 / sqrt 3), as in project()
    if (e * e >= tau2) return r.value;
    const double tau = std::sqrt(tau2), half_width = kStripHalfWidth * e;
    const double interp = u[k] + r.t * (u[j] - u[k]);
    // A charge already made: with its front point at a segment end (t 0 or 1) this function
    // reads only x, that end, p, a and interp (the other end's speed and value enter times 0),
    // and every one of them is fixed once accepted. Whatever that call returned, u[x] is now at
    // most it (the caller kept a lower value; a bound that ended it early was not below the u[x]
    // of then, and u[x] only falls), so the same call again cannot lower u[x]: return u[x],
    // which the caller discards as it would have discarded the result. A third of the bunny f1's
    // calls were such repeats (tools/bench/README.md, "Measurements behind code choices").
    const double* row = own_row(x);
    if (skip_repeated_charges && (r.t == 0 || r.t == 1)) {
      const double key[kChargeKey] = {double(r.t == 0 ? k : j), p1, p2, r.a1, r.a2, interp};
      if (charged_before(x, key)) return ++n_repeats, u[x];
    }
    // No path is faster than f_max: a bound that already fails to lower u[x] settles the call
    // (the caller keeps only a value below u[x]) without the row scan.
    const double bound = interp + tau / field->f_max;
    if (!(bound < u[x])) return bound;
    double a[3];
    for (int c = 0; c < 3; ++c) a[c] = r.a1 * e1[3 * x + c] + r.a2 * e2[3 * x + c];
    // The strip's nodes (distance along the path, 1 / f there), sorted by distance. Rows hold the
    // nearest first, so the scan stops at the first member farther than tau (none beyond can lie
    // on the path); the row's reach is then the path's whole length.
    const int* members = upwind_rows->begin(x);
    const int count = upwind_rows->count(x);
    double time = 0, s0 = 0, g0 = 1 / speed(*field, x, r.a1, r.a2);
    const bool bound_by_top = field->metric == Metric::curvature;
    double settled = 0;  // the lower bound that ended the call: not below u[x]
    int last = -1;       // the vertex of the farthest node so far
    // One row's strip nodes, sorted by distance, added to the trapezoid sum beyond s0.
    double along[kStripNodes];
    int node_id[kStripNodes];
    int nodes = 0;
    auto add_node = [&](double s, int q) {
      int at = nodes++;
      for (; at > 0 && along[at - 1] > s; --at)
        along[at] = along[at - 1], node_id[at] = node_id[at - 1];
      along[at] = s, node_id[at] = q;
    };
    // Adds the nodes to the sum in order; false once the sum, with the rest of the path at f_max,
    // cannot lower u[x] (the caller keeps only a value below u[x]), before the rest's speeds.
    auto integrate = [&]() {
      // First the same sum with each node at its speed_max (f_top), no faster than its speed in
      // any direction and read from one array: the speeds' evaluation only if that sum can still
      // lower u[x]. f2's speed_max is 1 (a cubic form vanishes in some direction): f1 only.
      if (bound_by_top && nodes > 0) {
        double lower = time, l0 = g0, ls = s0;
        for (int i = 0; i < nodes; ++i) {
          const double g = 1 / node_records[size_t(node_id[i])].w[3];
          lower += (along[i] - ls) * 0.5 * (l0 + g);
          ls = along[i], l0 = g;
        }
        // (less a margin for rounding: speed_max is a closed form, the speed a sum of products)
        settled = interp + (lower + (tau - ls) / field->f_max) * (1 - 1e-9);
        if (!(settled < u[x])) return false;
      }
      for (int i = 0; i < nodes; ++i) {
        const double g = 1 / record_speed_toward(node_records[size_t(node_id[i])], a, x);
        time += (along[i] - s0) * 0.5 * (g0 + g);
        s0 = along[i], g0 = g, last = node_id[i];
        settled = interp + time + (tau - s0) / field->f_max;
        if (!(settled < u[x])) return false;
      }
      nodes = 0;
      return true;
    };
    // The front point's own vertex, when the front point is a segment end (t 0 or 1), is never a
    // node: the path ends there, and within the row's reach its last stretch is priced like any
    // other, at the last node's speed. As a row member that vertex lies at s = tau in exact
    // arithmetic, so rounding decided whether s < tau took it as a node, the last stretch then
    // the trapezoid to its speed: a 3e-10 change of the curvature moved the fandisk f1 map 0.30%
    // MRE (one vertex 0.099 -> 0.246) and every f1 / f2 map 0.05-1.2%; now 0.0000% but on the
    // regular torus and icosphere (0.02-0.06%). Taking it always as a node instead was as
    // deterministic but further from finer solves on 12 of 16 maps (bunny f1 1.74 -> 2.10%); never
    // is nearer on 11 (tools/bench/README.md, "The maps' noise floor").
    const int front_vertex = r.t == 0 ? k : r.t == 1 ? j : -1;
    double reach2 = 0;
    for (int i = 0; i < count && nodes < kStripNodes; ++i) {
      const double* q = row + 3 * i;
      reach2 = q[2];
      if (q[2] > tau2) break;
      const double s = q[0] * r.a1 + q[1] * r.a2;
      if (!(s > 0) || s >= tau || std::abs(q[0] * r.a2 - q[1] * r.a1) > half_width ||
          members[i] == front_vertex)
        continue;
      add_node(s, members[i]);
    }
    if (!integrate()) return settled;
    double reach = std::min(tau, std::sqrt(reach2));
    // HOPS: the rows of the farthest node so far carry the strip on towards the front point.
    // The rest of the path is no faster than f_max: a sum that cannot lower u[x] ends the call
    // (integrate() checks that bound at every node, so a hop starts only below u[x]).
    for (int hop = 0; upwind_hops && hop < kMaxHops && reach < tau && last >= 0; ++hop) {
      const int w = last;
      const double sw = s0;
      const double ahead = 1.25 * (tau - sw) + half_width;
      const int* wr = upwind_rows->begin(w);
      const int wc = upwind_rows->count(w);
      double wreach2 = 0;
      const double* pw = node_records[size_t(w)].p;
      const int wn = std::min(wc, kHopMembers);
      for (int i = 0; i < wn; ++i) __builtin_prefetch(&node_records[size_t(wr[i])]);
      for (int i = 0; i < wn && nodes < kStripNodes; ++i) {
        const int q = wr[i];
        const NodeRecord& rq = node_records[size_t(q)];
        const double dw2 = dist2_points(pw, rq.p);
        wreach2 = dw2;
        if (dw2 > ahead * ahead) break;
        // project(x, q) in two steps: its plain projection first, as the stretch only lengthens
        // it (a cheap first test), then the stretch.
        double Q[2];
        const double len3 = project_plane_point(x, rq.p, Q);
        double s = Q[0] * r.a1 + Q[1] * r.a2;
        if (!(s > 0) || s >= tau || std::abs(Q[0] * r.a2 - Q[1] * r.a1) > half_width) continue;
        stretch_to(x, rq.n, len3, Q);
        s = Q[0] * r.a1 + Q[1] * r.a2;
        if (!(s > sw) || s >= tau || std::abs(Q[0] * r.a2 - Q[1] * r.a1) > half_width ||
            q == front_vertex)
          continue;
        add_node(s, q);
      }
      reach = std::min(tau, std::max(reach, sw + std::sqrt(wreach2)));
      if (!integrate()) return settled;
      if (last == w || s0 < sw + kMinHop * e) break;
    }
    // SolverTuning::max_unpriced_edges: a rest that long is no estimate of the path (the rocker
    // arm's wall between two faces, session 13), and rejecting the charge leaves x to others.
    if (max_unpriced_edges > 0 && tau - std::max(reach, s0) > max_unpriced_edges * e)
      return std::numeric_limits<double>::infinity();
    // Beyond the row, nothing is known of the path but its two ends: the slower of them. The
    // front point's speed alone undercut a path from a fast front across a slow band (14% low
    // on the smooth step of tests/solver/curvature_maps.cpp), the last node's alone one from a
    // slow front into a fast region (24% low).
    if (reach > s0) time += (reach - s0) * g0, s0 = reach;
    if (tau > s0) {
      const double g_front = 1 / (r.t * speed_toward(j, a, x) + (1 - r.t) * speed_toward(k, a, x));
      time += (tau - s0) * std::max(g0, g_front);
    }
    return interp + time;
  }
  double max_unpriced_edges = 0;                  // SolverTuning::max_unpriced_edges
  static constexpr double kStripHalfWidth = 0.7;  // in expected edge lengths
  static constexpr int kStripNodes = 32;
  // The path beyond x's row: hops through the rows of the farthest node so far, each read as far
  // as its kHopMembers nearest (about a ring and a half), while a hop gains at least kMinHop e.
  static constexpr int kHopMembers = 12;
  static constexpr int kMaxHops = 16;
  static constexpr double kMinHop = 0.5;

  // f(w, a) for a unit direction a tangent at vertex x, read in w's frame (toward_in_frame).
  double speed_toward(int w, const double a[3], int x) const {
    double a1, a2;
    const double* N = field->normal.data();
    toward_in_frame(e1 + 3 * size_t(w), e2 + 3 * size_t(w), N + 3 * size_t(w), x, a, a1, a2);
    return speed(*field, w, a1, a2);
  }
  // SolverTuning::transport_directions: the direction a, a unit tangent at x (normal nx), as a
  // unit direction (a1, a2) in the frame (e1w, e2w) of a vertex w with normal nw: a turned by
  // the least rotation taking nx to nw, R a = a - (a . nw) / (1 + nx . nw) (nx + nw), which is
  // tangent to w and of unit length (exact for a perpendicular to nx); without it (or with the
  // normals opposed), a projected to w's plane and renormalised. The projection shortens a's
  // component across the bend between x and w by the cosine of the normals' angle and keeps the
  // component along it, so it tilts a toward the bend's axis: on a cylinder that is f1's fast
  // direction (zero normal curvature), and every node of the upwind charge read a speed a little
  // too fast. Measured on a cylinder against the closed form (f1, gamma 4, 20 degrees): the map
  // was 1.84% low, 0.83% with the rotation, which is plain eq. (5)'s own error there (the rest
  // is the tangent-plane chart's, tools/bench/README.md "Directions carried to the nodes").
  void toward_in_frame(const double* e1w, const double* e2w, const double* nw, int x,
                       const double a[3], double& a1, double& a2) const {
    const double* nx = field->normal.data() + 3 * size_t(x);
    const double c = facing_to(x, nw);
    if (!transport_directions || !(c > -0.999)) return in_frame(e1w, e2w, a, a1, a2);
    const double k = (a[0] * nw[0] + a[1] * nw[1] + a[2] * nw[2]) / (1 + c);
    const double b[3] = {a[0] - k * (nx[0] + nw[0]), a[1] - k * (nx[1] + nw[1]),
                         a[2] - k * (nx[2] + nw[2])};
    in_frame(e1w, e2w, b, a1, a2);
  }
  bool transport_directions = false;  // SolverTuning::transport_directions (march_ti sets it)
  // The unit direction (a1, a2) of a's projection to the tangent plane of the frame (e1, e2);
  // (1, 0) when a is normal to it.
  static void in_frame(const double* e1w, const double* e2w, const double a[3], double& a1,
                       double& a2) {
    const double p = a[0] * e1w[0] + a[1] * e1w[1] + a[2] * e1w[2];
    const double q = a[0] * e2w[0] + a[1] * e2w[1] + a[2] * e2w[2];
    const double l = std::sqrt(p * p + q * q);
    a1 = l > 0 ? p / l : 1.0;
    a2 = l > 0 ? q / l : 0.0;
  }

  // eq. (5) with its travel time tau / f(x, a) replaced by tau times the mean of 1 / f along the
  // path from x to the front point p(t) (r: the minimiser's t and a), by the composite trapezoid
  // rule on 4 intervals. End nodes: f(x, a) and t f(x_j, a) + (1 - t) f(x_k, a); each interior
  // node takes the speed of the vertex of the rows of x, x_j and x_k whose projection to x's
  // tangent plane is nearest to it, if one lies within a quarter of the path (else the node is
  // left out and the weights renormalised).
  //
  // Why: eq. (5) charges the whole path, up to gamma times a row, with the speed at x alone. Where
  // the speed changes from one vertex to the next, a vertex x that is fast along a but lies behind
  // a slower neighbour z on the same line is reached "through" z at x's own speed and comes out
  // below z and below all its neighbours, a spurious minimum (the f1 maps' minima sat at vertices
  // much faster along their characteristic than their neighbours). A quadrature at the two ends
  // only helped a little, since z lies between them; the interior nodes see z
  // (tools/bench/README.md, "Curvature maps (issue 14)"). Consistent: as the rows shrink, every
  // node tends to x and the time to eq. (5)'s.
  double path_time(int x, int j, int k, const double A[2], const double B[2],
                   const SegmentUpdate& r) {
    const double p1 = B[0] + r.t * (A[0] - B[0]), p2 = B[1] + r.t * (A[1] - B[1]);
    const double tau = std::sqrt(p1 * p1 + p2 * p2);
    const double interp = u[k] + r.t * (u[j] - u[k]);
    double a[3];
    for (int c = 0; c < 3; ++c) a[c] = r.a1 * e1[3 * x + c] + r.a2 * e2[3 * x + c];
    NodeSearch ns{{p1, p2}, {}, {}};
    for (int i = 0; i < kPathNodes; ++i) {
      const double quarter = tau / (kPathNodes + 1);
      ns.best_d2[i] = quarter * quarter;
      ns.best[i] = -1;
    }
    // Rows hold the nearest first (straight-line distance), so a row is read only as far as a
    // member could still be within a quarter path of a node: from x, tau; from x_j (x_k), tau
    // plus p's distance from it along the segment; a quarter more for the chart's stretch.
    const double seg = std::sqrt((A[0] - B[0]) * (A[0] - B[0]) + (A[1] - B[1]) * (A[1] - B[1]));
    // x's row alone covers the nodes of a path shorter than its reach (its last member).
    const int nx = path_rows->count(x);
    const bool short_path =
        nx > 0 && 1.25 * tau * 1.25 * tau <= dist2(x, path_rows->begin(x)[nx - 1]);
    // The rows in the order x, x_j, x_k, as ties go to the first found. x's row in its own
    // plane is the same for every update of x and x_j's for the updates of x through one
    // accepted vertex (the TI march's halves and chords of x_j; a third of the calls on the
    // rocker arm), so both are projected once and kept (own_row, scan_slot_row).
    {
      const double reach = 1.25 * tau;
      const double* q = own_row(x);
      for (int i = 0; i < nx; ++i, q += 3) {
        if (q[2] > reach * reach) break;
        ns.consider(q, path_rows->begin(x)[i]);
      }
    }
    // A point update (x_j == x_k, seg = 0) reads x_j's row too: with x's row alone, 21 of the
    // bunny's 52 minima with the quadrature came from point updates (tools/bench/README.md,
    // "Roughness").
    if (!short_path) {
      const double reach_j = 1.25 * (tau + (1 - r.t) * seg);
      scan_slot_row(x, j, reach_j * reach_j, ns);
    }
    if (!short_path && k != j) {
      const double reach = 1.25 * (tau + r.t * seg), reach2 = reach * reach;
      for (const int* q = path_rows->begin(k); q != path_rows->end(k); ++q) {
        if (dist2(k, *q) > reach2) break;
        double Q[2];  // as A and B: the plain projection shortens across bends and misplaces
        project(x, *q, Q);
        ns.consider(Q, *q);
      }
    }
    const double fx = speed(*field, x, r.a1, r.a2);
    const double fp = r.t * speed_toward(j, a, x) + (1 - r.t) * speed_toward(k, a, x);
    double sum = 0.5 / fx + 0.5 / fp, weight = 1;
    for (int i = 0; i < kPathNodes; ++i)
      if (ns.best[i] >= 0) sum += 1 / speed_toward(ns.best[i], a, x), weight += 1;
    return interp + tau * sum / weight;
  }

  // path_time's interior nodes at 1/4, 1/2 and 3/4 of the path to the front point p: for each,
  // the row member whose projection Q is nearest, within a quarter path.
  static constexpr int kPathNodes = 3;
  struct NodeSearch {
    double p[2];
    double best_d2[kPathNodes];
    int best[kPathNodes];
    void consider(const double Q[2], int q) {
      for (int i = 0; i < kPathNodes; ++i) {
        const double s = double(i + 1) / (kPathNodes + 1);
        const double d0 = Q[0] - s * p[0], d1 = Q[1] - s * p[1];
        const double d2 = d0 * d0 + d1 * d1;
        if (d2 < best_d2[i]) best_d2[i] = d2, best[i] = q;
      }
    }
  };

  // x's row projected to x's plane, 3 per member (the projection, then the squared distance),
  // kept while x is not accepted. Only read while the TI march's updates run on several threads:
  // it stores the rows of the region's members before (ti.cpp, evaluate_region). Compacted
  // (accepted vertices' rows dropped) when the pool doubles, so it holds about twice the Considered
  // band's rows.
  // Each kept row is preceded by upwind_time's record of x's last kChargeSlots charges with the
  // front point at a segment end (charged_before): the next slot, the slots' keys, -1 unused.
  static constexpr int kChargeKey = 6;  // front vertex, p (2), a (2), interp
  static constexpr int kChargeSlots = 8;
  static constexpr int kChargeMemo = 1 + kChargeSlots * kChargeKey;
  std::vector<int> own_at;  // offset into own_pool, -1: not projected
  std::vector<double> own_pool;
  std::vector<int> own_list;  // the vertices with a kept row
  size_t own_compact_at = size_t(1) << 16;
  const double* own_row(int x) {
    if (own_at.empty()) own_at.assign(n, -1);
    if (own_at[x] < 0) {
      if (own_pool.size() > own_compact_at) compact_own_rows();
      // Sized once and written in place (an insert per member was a tenth of this function).
      const size_t at = own_pool.size();
      own_pool.resize(at + kChargeMemo + 3 * size_t(kept_rows().count(x)));
      double* memo = own_pool.data() + at;
      memo[0] = 0;
      std::fill(memo + 1, memo + kChargeMemo, -1.0);
      own_at[x] = int(at + kChargeMemo);
      own_list.push_back(x);
      double* out = memo + kChargeMemo;
      for (const int* q = kept_rows().begin(x); q != kept_rows().end(x); ++q, out += 3) {
        project(x, *q, out);
        out[2] = dist2(x, *q);
      }
    }
    return own_pool.data() + own_at[x];
  }
  // Whether x's charge record holds key (bit for bit); records it if not. x's row is kept.
  bool charged_before(int x, const double key[kChargeKey]) {
    double* memo = own_pool.data() + own_at[x] - kChargeMemo;
    double* slots = memo + 1;
    for (int i = 0; i < kChargeSlots; ++i)
      if (std::memcmp(slots + i * kChargeKey, key, sizeof(double) * kChargeKey) == 0) return true;
    const int next = int(memo[0]);
    std::memcpy(slots + next * kChargeKey, key, sizeof(double) * kChargeKey);
    memo[0] = double((next + 1) % kChargeSlots);
    return false;
  }
  void compact_own_rows() {
    std::vector<double> pool;
    std::vector<int> list;
    for (const int v : own_list) {
      const int at = own_at[v];
      own_at[v] = -1;
      if (state[v] == kAccepted) continue;
      own_at[v] = int(pool.size()) + kChargeMemo;
      list.push_back(v);
      pool.insert(pool.end(), own_pool.begin() + at - kChargeMemo,
                  own_pool.begin() + at + 3 * kept_rows().count(v));
    }
    own_pool.swap(pool);
    own_list.swap(list);
    own_compact_at = std::max(size_t(1) << 16, 2 * own_pool.size());
  }

  // x_j's row projected to x's plane (as own_row), for the last (x, x_j) pair, projected only as
  // far as a call has read it.
  int slot_x = -1, slot_j = -1;
  std::vector<double> slot_pool;  // 3 per member read so far
  void scan_slot_row(int x, int j, double reach2, NodeSearch& ns) {
    if (slot_x != x || slot_j != j) slot_x = x, slot_j = j, slot_pool.clear();
    const int* row = path_rows->begin(j);
    const int count = path_rows->count(j);
    for (int i = 0; i < count; ++i) {
      if (size_t(3 * i) == slot_pool.size()) {
        const double d2 = dist2(j, row[i]);
        if (d2 > reach2) break;
        double Q[2];
        project(x, row[i], Q);
        slot_pool.insert(slot_pool.end(), {Q[0], Q[1], d2});
      }
      const double* q = slot_pool.data() + 3 * i;
      if (q[2] > reach2) break;
      ns.consider(q, row[i]);
    }
  }

  // SolverOptions::progress, called every `progress_step` acceptances.
  const std::function<void(double)>* progress = nullptr;
  long long progress_count = 0, progress_step = 1;
  void accepted_one() {
    if (progress && ++progress_count % progress_step == 0)
      (*progress)(double(progress_count) / double(n));
  }
  void watch_progress(const std::function<void(double)>& f) {
    if (!f) return;
    progress = &f;
    progress_step = std::max<long long>(1, n / 200);
  }

  void push(int v) {
    heap.emplace_back(u[v], v);
    std::push_heap(heap.begin(), heap.end(), std::greater<>());
  }

  // The next Considered vertex by time, or -1; entries made stale by a later decrease, a return
  // to Far or acceptance are dropped here (lazy deletion).
  int pop() {
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), std::greater<>());
      const auto [t, v] = heap.back();
      heap.pop_back();
      if (state[v] == kConsidered && t == u[v]) return v;
    }
    return -1;
  }

  // Sources: u = 0, label = their index in `sources` (first occurrence), accepted.
  std::vector<int> seed(const std::vector<int>& sources) {
    std::vector<int> unique;
    for (size_t i = 0; i < sources.size(); ++i) {
      const int s = sources[i];
      if (state[s] == kAccepted) continue;
      state[s] = kAccepted;
      u[s] = 0;
      label[s] = int(i);
      unique.push_back(s);
    }
    return unique;
  }

  void finish(AGMap& out) {
    long long total = 0;
    int count = 0, mx = 0;
    for (int v = 0; v < n; ++v)
      if (std::isfinite(out.distance[v]) && nf_count[v] > 0) {
        total += nf_count[v];
        mx = std::max(mx, nf_count[v]);
        ++count;
      }
    out.stats.mean_near_front = count ? double(total) / count : 0.0;
    out.stats.max_near_front = mx;
    out.stats.updates = updates;
    out.stats.pruned_updates = pruned;
    out.stats.repeated_charges = repeated_charges;
  }
};

// The two marches (ti.cpp, ts.cpp). sources are validated by the caller.
void march_ti(const Surface& surface, const SpeedField& field, const Neighbourhoods& nb,
              const FrontChords& chords, const std::vector<int>& sources, double gamma,
              const SolverOptions& options, AGMap& out);
void march_ts(const Surface& surface, const SpeedField& field, const Adjacency& adjacency, double h,
              const std::vector<int>& sources, double gamma, const SolverOptions& options,
              AGMap& out);

}  // namespace agmap::detail
