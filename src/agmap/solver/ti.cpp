// The triangulation-invariant march (paper Section 4.2, Algorithm 1): geodesic neighbourhoods
// instead of mesh edges, candidate sets C_jk of empty triangles on each candidate's tangent plane,
// Considered as their union, and the accepted front AF updated by splitting the segment nearest
// to each newly accepted vertex.
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "agmap/solver/march.h"

namespace agmap::detail {
namespace {

// One segment x_a x_b of AF, one-sided: its candidates lie on the side `outward` points to (the
// accepted region is on the other). a == b is a point (a source or an isolated acceptance): its
// candidates are all around it.
struct Segment {
  int a, b;
  double outward[3];
  int cand_begin, cand_end;  // its C_ab in `entries`
  bool live;
};

// Membership of vertex in the candidate set of seg; `next` links the entries of one vertex.
struct Entry {
  int vertex, seg, next;
};

// min over unit a of f(x_v, a), or a lower bound of it: 1 for euclidean, 1/sqrt(2) for l1 (the
// diagonals), exp(-B max |eigenvalue of N|) for f1; for f2 exp(-B (|a| + 3|b| + 3|c| + |d|)),
// as each monomial of C(a, a, a) is at most 1 on the unit circle, and never below f_min (the
// clamp bounds |C(a, a, a)| by the K that set f_min). The local near front only needs a bound.
double speed_min(const SpeedField& field, int v) {
  switch (field.metric) {
    case Metric::euclidean:
      return 1.0;
    case Metric::l1:
      return field.f_min;
    case Metric::curvature: {
      const double a = field.N(v, 0), b = field.N(v, 1), c = field.N(v, 2);
      const double mean = 0.5 * (a + c), half = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
      return std::max(field.f_min, std::exp(-field.B_absolute * (std::abs(mean) + half)));
    }
    case Metric::curvature_variation: {
      const double bound = std::abs(field.C(v, 0)) + 3 * std::abs(field.C(v, 1)) +
                           3 * std::abs(field.C(v, 2)) + std::abs(field.C(v, 3));
      return std::max(field.f_min, std::exp(-field.B_absolute * bound));
    }
  }
  return field.f_min;
}

// The local near-front bound (SolverOptions::near_front = local): per vertex v the factor g_v
// with NF(v) = the AF segments of acceptances x* within g_v r_{x*} of v (r_{x*} the reach of x*'s
// row, as the global bound's h), and per x* the walk factor that reaches every such v.
//
// Why it is safe: Sethian and Vladimirsky's argument for eq. (3)'s bound, with the speeds of the
// region it is about instead of the whole surface's. Let v be accepted with U = u(v), and let its
// characteristic leave the accepted front at x~, on a segment x_j x_k of AF, at distance D from v.
// The segment is live, so an end z of it has a candidate w not yet accepted, within z's row
// (r_z): u(w) >= U, and u is Lipschitz with constant 1 / F1 along the way from z to w, so
// u(x~) >= min(u(x_j), u(x_k)) >= U - r_z / F1. The characteristic from x~ to v costs at least
// its length over F2, the greatest speed on it: U >= u(x~) + D / F2. Together D <= r_z F2 / F1.
// The AF near v is therefore not a level set (its values spread by r / F1), which is why F1 must
// be the least speed where that front piece and its candidates are, not v's own row's (a version
// with v's row alone moved the f1 maps several times more). Both the path
// and the front piece lie in the ball of radius D + r around v, so D is a fixed point:
// D = r F2(B(v, D)) / F1(B(v, D + r)), grown from D = r until it holds, capped at the global
// gamma r (F2 / F1 over the whole surface, the paper's bound). Balls are counted in row hops
// (k hops of rows stand for the ball of radius k r; the walk below is cut at the same normal
// turn as the rows, so it does not leave the surface either): g_v is the smallest
// HI_k(v) / LO_{k+1}(v) <= k, HI and LO the largest speed_max and least speed_min within k
// hops. Where f is nearly isotropic over a few rows g_v is near 1 and NF(v) is about its row.
// Safe is not the same as equal: the far segments the global bound adds are a wider stencil,
// and where the two maps differ the global one is the more accurate (an isotropic half-plane,
// where the exact answer is known, and a finer grid: tools/bench/README.md, "Local near
// front"), which is why global is the default.
// The same argument with the time bounded by the gauge of K, the convex hull of the Wulff shapes
// {a f(p, a)} over the positions p the characteristic can cross (within gamma r of v), instead of
// by D / F2, gives a direction-dependent near front, elongated where f is fast one way over the
// whole ball. It cuts nothing on the bench's meshes: within one row reach some position is fast in
// every direction, so K is the disk of radius F2 (tools/bench/README.md, "A direction-dependent
// (Wulff) near front").
void local_bounds(const SpeedField& field, const Neighbourhoods& nb, double gamma,
                  std::vector<double>& g, std::vector<double>& walk) {
  const int n = int(field.normal.rows());
  const int hops = std::min(int(std::ceil(gamma)) + 1, 16);
  std::vector<double> lo(n), hi(n), lo_next(n), hi_next(n), lo_ahead(n);
  for (int v = 0; v < n; ++v) lo[v] = speed_min(field, v), hi[v] = speed_max(field, v);
  // One more hop of rows: the least (most) value within one row of each vertex.
  auto dilate = [&](const std::vector<double>& in, std::vector<double>& out, bool least) {
    for (int v = 0; v < n; ++v) {
      double m = in[v];
      for (const int* p = nb.begin(v); p != nb.end(v); ++p)
        m = least ? std::min(m, in[*p]) : std::max(m, in[*p]);
      out[v] = m;
    }
  };
  g.assign(n, gamma);
  std::vector<char> done(n, 0);
  dilate(lo, lo_next, true);   // LO_1
  dilate(hi, hi_next, false);  // HI_1
  lo.swap(lo_next);
  hi.swap(hi_next);
  for (int k = 1; k <= hops; ++k) {
    dilate(lo, lo_ahead, true);  // LO_{k+1}
    for (int v = 0; v < n; ++v) {
      if (done[v] || !(lo_ahead[v] > 0)) continue;
      const double ratio = hi[v] / lo_ahead[v];
      if (ratio <= k) {
        g[v] = std::clamp(ratio, 1.0, gamma);
        done[v] = 1;
      }
    }
    lo.swap(lo_ahead);
    dilate(hi, hi_next, false);
    hi.swap(hi_next);
  }
  // The walk from x* reaches v when |v - x*| <= g_v r_{x*}: g_v <= gamma, so within gamma r of
  // x*, at most `hops` rows; the largest g_v there bounds the radius the walk needs.
  walk = g;
  std::vector<double> next(n);
  for (int k = 0; k < hops; ++k) {
    dilate(walk, next, false);
    walk.swap(next);
  }
}

// The near-front walk's test of a vertex at p with normal np against x (normal nx): within r2 of
// x and its normal within the walk's angle. One expression for TiMarch::walk_by_rows and
// WalkGrid::query: the two walks give the same set only if they make the same decisions on the
// same doubles.
inline bool in_walk_ball(const double* p, const double* np, const double* x, const double* nx,
                         double r2, double min_cos) {
  const double d0 = p[0] - x[0], d1 = p[1] - x[1], d2 = p[2] - x[2];
  return !(d0 * d0 + d1 * d1 + d2 * d2 > r2) &&
         !(np[0] * nx[0] + np[1] * nx[1] + np[2] * nx[2] < min_cos);
}

// The vertices in a uniform grid of cubes, sorted by cell (x fastest), with their positions and
// normals packed: the near-front walk's ball query (TiMarch::walk_by_ball) streams the cells of
// one row of the grid as one block instead of chasing rows of neighbours across the mesh.
struct WalkGrid {
  struct Record {
    double p[3], n[3];
    int vertex;
  };
  std::vector<Record> records;
  std::vector<int> start;  // first record of each cell, #cells + 1
  double lo[3] = {0, 0, 0}, inv_cell = 1;
  int dim[3] = {1, 1, 1};

  int cell_of(double c, int axis) const {
    const double t = std::floor((c - lo[axis]) * inv_cell);
    return int(std::clamp(t, 0.0, double(dim[axis] - 1)));
  }

  void build(const double* V, const double* N, int n, double cell) {
    double hi[3];
    for (int c = 0; c < 3; ++c) lo[c] = hi[c] = n > 0 ? V[c] : 0.0;
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], V[3 * v + c]);
        hi[c] = std::max(hi[c], V[3 * v + c]);
      }
    // At most a few cells per vertex: a coarser grid only lengthens the blocks scanned.
    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.0});
    if (!(cell > 0) || !std::isfinite(cell)) cell = extent > 0 ? extent : 1.0;
    for (;;) {
      double cells = 1;
      for (int c = 0; c < 3; ++c) cells *= std::floor((hi[c] - lo[c]) / cell) + 1;
      if (cells <= 4.0 * n + 64) break;
      cell *= 1.25;
    }
    inv_cell = 1 / cell;
    for (int c = 0; c < 3; ++c) dim[c] = int(std::floor((hi[c] - lo[c]) * inv_cell)) + 1;
    const size_t cells = size_t(dim[0]) * size_t(dim[1]) * size_t(dim[2]);
    std::vector<int> of(n);
    start.assign(cells + 1, 0);
    for (int v = 0; v < n; ++v) {
      of[v] = cell_index(cell_of(V[3 * v], 0), cell_of(V[3 * v + 1], 1), cell_of(V[3 * v + 2], 2));
      ++start[size_t(of[v]) + 1];
    }
    for (size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
    records.resize(size_t(n));
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int v = 0; v < n; ++v) {
      Record& r = records[size_t(fill[size_t(of[v])]++)];
      for (int c = 0; c < 3; ++c) {
        r.p[c] = V[3 * v + c];
        r.n[c] = N[3 * v + c];
      }
      r.vertex = v;
    }
  }
  int cell_index(int i, int j, int k) const { return (k * dim[1] + j) * dim[0] + i; }

  // Appends to out every vertex p with |p - x|^2 <= r2 and n_p . n_x >= min_cos (in_walk_ball,
  // as TiMarch::walk_by_rows tests them).
  void query(const double* x, const double* nx, double r2, double min_cos,
             std::vector<int>& out) const {
    const double R = std::sqrt(r2);
    int a[3], b[3];
    for (int c = 0; c < 3; ++c) {
      // A margin far above the rounding of x +- R, so that no vertex within R is in a cell
      // outside the range; the distance test below decides.
      const double m = R * (1 + 1e-6) + 1e-9 * (std::abs(x[c]) + std::abs(lo[c]));
      a[c] = cell_of(x[c] - m, c);
      b[c] = cell_of(x[c] + m, c);
    }
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j) {
        const Record* r = records.data() + start[size_t(cell_index(a[0], j, k))];
        const Record* end = records.data() + start[size_t(cell_index(b[0], j, k)) + 1];
        for (; r != end; ++r) {
          if (in_walk_ball(r->p, r->n, x, nx, r2, min_cos)) out.push_back(r->vertex);
        }
      }
  }
};

struct TiMarch : March {
  const Neighbourhoods& nb;
  const FrontChords& chords;
  double gamma;
  std::vector<Segment> segments;
  std::vector<Entry> entries;
  std::vector<int> head;  // first entry of each vertex, -1: none
  long live_segments = 0, created_segments = 0;
  size_t compact_at = 8192;     // compact() when entries grow past this
  std::vector<int> cand_count;  // live candidate sets holding the vertex: Considered iff > 0
  std::vector<int> stamp;       // scratch marks, compared with `epoch`
  int epoch = 0;
  std::vector<unsigned char> walk_mark;  // collect_region's walk, compared with walk_epoch
  unsigned char walk_epoch = 0;
  std::vector<int> evaluated_in;  // the acceptance (`accepted`) whose region held the vertex
  // walk_by_ball: SolverTuning::ball_walk, its grid and one-way rows (built at the first walk),
  // and marks of the ball's members (with walk_epoch)
  bool ball_walk = true;
  WalkGrid grid;
  std::vector<int> one_way_start, one_way;  // build_walk_grid
  // SolverTuning::coarse_pairs: coarse(x), the v whose row holds x beyond x's eq. (4) ball
  // (build_coarse_pairs); empty: off.
  std::vector<int> coarse_start, coarse;
  const int* coarse_begin(int v) const { return coarse.data() + coarse_start[size_t(v)]; }
  const int* coarse_end(int v) const { return coarse.data() + coarse_start[size_t(v) + 1]; }
  std::vector<unsigned char> ball_mark;
  std::vector<int> ball, pending;
  long long walk_row_entries = 0, walk_fallbacks = 0;
  // scratch, reused so the inner loop allocates nothing once warm
  std::vector<int> region, gathered, new_cands, live_chords;
  std::vector<std::pair<double, int>> outer;
  std::vector<double> xyz;   // positions of `outer`, contiguous
  std::vector<int> touched;  // vertices with a finite u that are not yet accepted (fallback)
  long long fallback = 0, candidate_total = 0, region_total = 0, accepted = 0, chord_total = 0;
  long long rejected = 0;  // updates settled by cannot_lower
  // What the region's eq. (5) updates count, one per thread while they run on several
  // (evaluate_region); the serial updates count into `serial`. Summed into updates, pruned and
  // rejected at the end.
  struct Tally {
    long long updates = 0, pruned = 0, rejected = 0, repeats = 0;
  };
  Tally serial;
  tbb::enumerable_thread_specific<Tally> tallies;
  bool parallel_region = false;  // SolverTuning::parallel_updates
  struct Outcome {
    double before;
    bool better;
  };
  std::vector<Outcome> outcomes;  // evaluate_region's, one per region member
  long long parallel_regions = 0;
  // evaluate_region after a stall (SolverTuning::serial_after_stall): acceptances before which
  // regions are evaluated serially, and the regions whose join waited on a worker.
  bool serial_after_stall = true;
  std::chrono::steady_clock::duration stall{std::chrono::milliseconds(1)};  // stall_seconds
  long long serial_until = 0, stalled_regions = 0;
  bool short_segments = true;  // SolverOptions::short_segments
  double chord_min_cos = -1;   // cos of FrontChordOptions::max_normal_angle (-1: any v)
  double candidate_reach =
      0;  // SolverOptions::candidate_reach where it applies (0: the whole rows)
  double chord_min_parallel = -1;     // cos of FrontChordOptions::max_characteristic_angle
  double max_segment_spacings = 2.0;  // SolverOptions::max_segment_spacings
  double near_front_min_cos = -2;     // cos of SolverOptions::near_front_normal_angle (-2: any)
  // NearFront::local (local_bounds): per-vertex near-front factors and per-x* walk factors;
  // empty: the global gamma for both.
  std::vector<double> nf_gamma, nf_walk;

  TiMarch(const Surface& s, const SpeedField& f, const Neighbourhoods& n, const FrontChords& c,
          double g, TangentProjection projection, AGMap& out)
      : March(s, f, projection, out),
        nb(n),
        chords(c),
        gamma(g),
        head(this->n, -1),
        cand_count(this->n, 0),
        stamp(this->n, 0),
        walk_mark(this->n, 0),
        evaluated_in(this->n, -1),
        ball_mark(this->n, 0) {
    // A mesh's geodesics run over its polyhedron, a cloud's over the smooth surface it samples.
    if (s.F.rows() > 0 && nb.spacing.size() == size_t(this->n)) spacing = nb.spacing.data();
  }

  int next_epoch() {
    if (++epoch == std::numeric_limits<int>::max()) {
      std::fill(stamp.begin(), stamp.end(), 0);
      epoch = 1;
    }
    return epoch;
  }

  // Whether a and b are in each other's rows (either way: per-vertex rows are not symmetric).
  bool row_neighbours(int a, int b) const {
    return std::find(nb.begin(a), nb.end(a), b) != nb.end(a) ||
           std::find(nb.begin(b), nb.end(b), a) != nb.end(b);
  }

  // Near the boundary rows may lack the neighbours it hides (Neighbourhoods::near_boundary);
  // elsewhere every pair within reach sees each other.
  bool sees(int a, int b) const {
    return !short_segments || nb.near_boundary.empty() || !nb.near_boundary[a] ||
           row_neighbours(a, b);
  }

  void note_finite(int v, double before) {
    if (!std::isfinite(before)) touched.push_back(v);
  }

  // Remove a segment from AF: its candidates leave Considered unless another live set holds them.
  void kill(int sid) {
    Segment& s = segments[sid];
    s.live = false;
    --live_segments;
    for (int e = s.cand_begin; e < s.cand_end; ++e) {
      const int v = entries[e].vertex;
      if (--cand_count[v] == 0 && state[v] == kConsidered) state[v] = kFar;
    }
  }

  // Add x_a x_b to AF and build C_ab (Section 4.2, "Proximity-based construction of
  // Considered"): the non-accepted vertices x among the neighbours of x_a and x_b, on the
  // segment's outer side, for which the triangle x x_a x_b projected to x's tangent plane
  // contains none of those neighbours. New members are appended to new_cands.
  void add_segment(int a, int b, const double* outward) {
    const int sid = int(segments.size());
    Segment s{a, b, {0, 0, 0}, int(entries.size()), int(entries.size()), true};
    if (outward)
      for (int c = 0; c < 3; ++c) s.outward[c] = outward[c];
    auto join = [&](int v) {
      entries.push_back({v, sid, head[v]});
      head[v] = int(entries.size()) - 1;
      ++cand_count[v];
      new_cands.push_back(v);
    };
    if (a == b) {
      for (const int* p = nb.begin(a); p != nb.end(a); ++p)
        if (state[*p] != kAccepted) join(*p);
      if (!coarse_start.empty())
        for (const int* p = coarse_begin(a); p != coarse_end(a); ++p)
          if (state[*p] != kAccepted) join(*p);
    } else {
      // The union of both rows; vertices are ordered by their distance beyond the segment's
      // line, because only a vertex nearer the segment than x can lie inside x x_a x_b.
      const int ep = next_epoch();
      stamp[a] = stamp[b] = ep;
      outer.clear();
      const double mid[3] = {0.5 * (V[3 * a] + V[3 * b]), 0.5 * (V[3 * a + 1] + V[3 * b + 1]),
                             0.5 * (V[3 * a + 2] + V[3 * b + 2])};
      const double eps = 1e-9 * std::sqrt(dist2(a, b));
      // Only the band within candidate_reach spacings beyond the segment: a vertex farther out
      // would need an empty triangle several spacings tall, and testing the far ones was most
      // of the O(k^2) cost. Nothing nearer is lost, as only a vertex nearer the segment than a
      // candidate can block it.
      const double wmax = candidate_reach > 0 && nb.spacing.size() == size_t(n)
                              ? candidate_reach * std::max(nb.spacing[a], nb.spacing[b])
                              : std::numeric_limits<double>::infinity();
      // p, once, if it lies beyond the segment's line and within `band` of it.
      auto consider = [&](int p, double band) {
        if (stamp[p] == ep) return;
        stamp[p] = ep;
        const double w = (V[3 * p] - mid[0]) * outward[0] + (V[3 * p + 1] - mid[1]) * outward[1] +
                         (V[3 * p + 2] - mid[2]) * outward[2];
        if (w > eps && w <= band) outer.emplace_back(w, p);
      };
      for (int end : {a, b})
        for (const int* p = nb.begin(end); p != nb.end(end); ++p) consider(*p, wmax);
      // The ends' coarse pairs (collect_region says why), with the band in their own spacing too:
      // a coarse candidate's empty triangle is a few of its own spacings tall, and a band sized
      // by the dense ends' spacing left the coarse side beside a density jump out of Considered.
      if (!coarse_start.empty())
        for (int end : {a, b})
          for (const int* p = coarse_begin(end); p != coarse_end(end); ++p)
            consider(*p,
                     std::isfinite(wmax) ? std::max(wmax, candidate_reach * nb.spacing[*p]) : wmax);
      std::sort(outer.begin(), outer.end());
      // Coordinates in one contiguous block: the triangle test below reads them O(k^2) times.
      xyz.resize(3 * outer.size());
      for (size_t i = 0; i < outer.size(); ++i)
        for (int c = 0; c < 3; ++c) xyz[3 * i + c] = V[3 * outer[i].second + c];
      for (size_t i = 0; i < outer.size(); ++i) {
        const int x = outer[i].second;
        if (state[x] == kAccepted) continue;
        double A[2], B[2];
        project_plane(x, a, A);
        project_plane(x, b, B);
        // x at the origin; orientation of (0, A, B) and a tolerance relative to its size
        const double area = A[0] * B[1] - A[1] * B[0];
        const double tol = 1e-12 * (A[0] * A[0] + A[1] * A[1] + B[0] * B[0] + B[1] * B[1]);
        if (std::abs(area) <= tol) continue;  // x on the segment's line: no triangle
        const double sg = area > 0 ? 1.0 : -1.0;
        const double* px = &xyz[3 * i];
        const double f1[3] = {e1[3 * x], e1[3 * x + 1], e1[3 * x + 2]};
        const double f2[3] = {e2[3 * x], e2[3 * x + 1], e2[3 * x + 2]};
        // Only a vertex nearer the segment than x (earlier in `outer`) can lie in x x_a x_b;
        // the test is orthogonal projection (containment does not depend on lengths).
        bool empty = true;
        for (size_t k = 0; k < i; ++k) {
          const double* pq = &xyz[3 * k];
          const double r0 = pq[0] - px[0], r1 = pq[1] - px[1], r2 = pq[2] - px[2];
          const double q0 = r0 * f1[0] + r1 * f1[1] + r2 * f1[2];
          const double q1 = r0 * f2[0] + r1 * f2[1] + r2 * f2[2];
          // strictly inside (0, A, B): left of all three edges in the triangle's orientation
          if (sg * (A[0] * q1 - A[1] * q0) <= tol) continue;
          if (sg * (q0 * B[1] - q1 * B[0]) <= tol) continue;
          if (sg * ((B[0] - A[0]) * (q1 - A[1]) - (B[1] - A[1]) * (q0 - A[0])) <= tol) continue;
          empty = false;
          break;
        }
        if (empty) join(x);
      }
    }
    s.cand_end = int(entries.size());
    candidate_total += s.cand_end - s.cand_begin;
    ++created_segments;
    // Only accepting one of its candidates splits a segment; with none it has done all it can
    // (its eq. (5) updates were applied when it was created) and leaves AF at once.
    if (s.cand_end == s.cand_begin) return;
    segments.push_back(s);
    ++live_segments;
  }

  // Dead segments and the entries of accepted vertices are garbage; once they outnumber the
  // live ones, copy the live front into fresh arrays so that memory follows the front's size,
  // not the surface's (amortised O(1) per segment).
  void compact() {
    for (const Entry& e : entries) head[e.vertex] = -1;
    std::vector<Segment> live;
    std::vector<Entry> kept;
    live.reserve(size_t(live_segments) * 2 + 64);
    kept.reserve(entries.size() / 2 + 64);
    for (const Segment& old : segments) {
      if (!old.live) continue;
      bool open = false;  // a non-accepted candidate remains, so it can still be split
      for (int e = old.cand_begin; e < old.cand_end && !open; ++e)
        open = state[entries[e].vertex] != kAccepted;
      if (!open) {
        --live_segments;
        continue;
      }
      Segment s = old;
      const int sid = int(live.size());
      s.cand_begin = int(kept.size());
      for (int e = old.cand_begin; e < old.cand_end; ++e) {
        const int v = entries[e].vertex;
        if (state[v] == kAccepted) continue;
        kept.push_back({v, sid, head[v]});
        head[v] = int(kept.size()) - 1;
      }
      s.cand_end = int(kept.size());
      live.push_back(s);
    }
    segments.swap(live);
    entries.swap(kept);
  }

  // Unit vector in the tangent plane (normal n_a + n_b) perpendicular to a -> b, on the side
  // away from `away` (or either side when away < 0). Falls back to `fallback` when degenerate.
  void perpendicular(int a, int b, int away, const double* fallback, double out[3]) const {
    const double* N = field->normal.data();
    const double n[3] = {N[3 * a] + N[3 * b], N[3 * a + 1] + N[3 * b + 1],
                         N[3 * a + 2] + N[3 * b + 2]};
    const double d[3] = {V[3 * b] - V[3 * a], V[3 * b + 1] - V[3 * a + 1],
                         V[3 * b + 2] - V[3 * a + 2]};
    double p[3] = {n[1] * d[2] - n[2] * d[1], n[2] * d[0] - n[0] * d[2], n[0] * d[1] - n[1] * d[0]};
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (!(len > 0)) {
      for (int c = 0; c < 3; ++c) out[c] = fallback ? fallback[c] : 0.0;
      return;
    }
    double side = 0;
    if (away >= 0)
      for (int c = 0; c < 3; ++c) side += p[c] * (V[3 * away + c] - V[3 * a + c]);
    const double s = (side > 0 ? -1.0 : 1.0) / len;
    for (int c = 0; c < 3; ++c) out[c] = p[c] * s;
  }

  // The vertices x's new segments update (x's share of their near fronts): x's row, and for
  // gamma > 1 a breadth-first walk over rows within gamma times the row's reach of x.
  //
  // Along the surface, not through it. eq. (5) at v measures the segment in v's tangent plane,
  // which is only a faithful chart of the surface while the normal turns little between them:
  // across a crease or round a tight bend the projected distance is the chord through the solid,
  // shorter than any path on the surface, and v comes out below its neighbours. The rows already
  // stop where the normal turns max_normal_angle (neighbourhood.h) for that reason; the walk
  // keeps to vertices whose normal is within near_front_normal_angle of x's, and the radius is
  // gamma times the row's reach (its farthest member), not eq. (4)'s h_x, so that as gamma -> 1
  // the region becomes the row, the euclidean march's region. The walk through the surface made
  // most of the f1 map's spurious minima, even with a speed constant to 2e-4: the chart, not the
  // anisotropy, made them (tools/bench/README.md, "Curvature maps (issue 14)").
  // Beyond the normal limit a characteristic is relayed by the vertices in between, as it is on
  // any curved patch: the sphere and cylinder closed forms stay within their tolerances.
  //
  // The radius stays the paper's gamma times the reach for f1 and f2: a smaller one (2 or 3
  // reaches, SolverTuning::gamma_override) takes a third to two thirds of the evaluations, but
  // against a finer solve of the same speed it was less accurate on 12 of 18 maps (Nefertiti +30%
  // error at 2) and more only on the rocker arm f1, whose default map underprices a long update
  // across a step there; and its error does not shrink with the mesh: characteristics whose foot
  // lies beyond the cut are missed at every resolution (tools/bench/README.md, "Measurements behind
  // code choices"; `bench curvature --refined-reference`).
  //
  // The walk's vertex set is found from the ball's side (walk_by_ball) unless
  // SolverTuning::ball_walk is off; walk_by_rows is the definition, and both give the same set.
  //
  // And x's coarse pairs (SolverTuning::coarse_pairs): the v whose row holds x although x's
  // eq. (4) ball does not reach v. The paper's NF(v) is the front within v's own radius, and with
  // one global h that is the same as v in x's row; with per-vertex h it is not: beside a density
  // jump a coarse v (h_v up to 10 times h_x) holds the dense x in its row, x does not hold v, and v
  // missed every update from the dense side, so it took its time from round the surface (the
  // flat base of Nefertiti, up to 3.5 times the edge-graph distance; on a plane with a dense and a
  // coarse half the coarse half was never reached). Only the pairs beyond h_x: a v within h_x that
  // x's row lacks was dropped by x's own refinements (the normal-turn cut, boundary visibility),
  // because the chord from x to v leaves the surface; from v's side that chord is the same
  // shortcut (all of one_way(x) took the Fox's map 25% below the exact geodesic at a vertex, and
  // its MRE from 2.80% to 3.28%). Beyond h_x the asymmetry comes from the densities alone, and
  // only v's row, whose refinements did keep x, judges the pair.
  void collect_region(int x) {
    // (before x's row is stamped: the build uses the stamps too)
    if (ball_walk && grid.records.empty() && gamma > 1 + 1e-12) build_walk_grid();
    region.clear();
    const int ep = next_epoch();
    stamp[x] = ep;
    double reach2 = 0;
    for (const int* p = nb.begin(x); p != nb.end(x); ++p) {
      stamp[*p] = ep;
      if (state[*p] != kAccepted) region.push_back(*p);
      reach2 = std::max(reach2, dist2(*p, x));
    }
    // (disjoint from the row; the walk below skips them by their stamp, join_region)
    if (!coarse_start.empty())
      for (const int* p = coarse_begin(x); p != coarse_end(x); ++p) {
        stamp[*p] = ep;
        if (state[*p] != kAccepted) region.push_back(*p);
      }
    const double g_walk = nf_walk.empty() ? gamma : nf_walk[x];
    if (!(g_walk > 1 + 1e-12)) return;
    const double r2 = g_walk * g_walk * reach2;
    next_walk_epoch();
    if (ball_walk) {
      if (walk_by_ball(x, r2, reach2)) return;
      // Settling the ball's leftovers one by one grew too long: walk the rows after all, from
      // x's row again.
      ++walk_fallbacks;
      region.clear();
      for (const int* p = nb.begin(x); p != nb.end(x); ++p)
        if (state[*p] != kAccepted) region.push_back(*p);
      next_walk_epoch();
    }
    walk_by_rows(x, r2, reach2);
  }

  void next_walk_epoch() {
    if (++walk_epoch == 0) {
      std::fill(walk_mark.begin(), walk_mark.end(), 0);
      std::fill(ball_mark.begin(), ball_mark.end(), 0);
      walk_epoch = 1;
    }
  }

  // A vertex the walk reaches beyond x's row joins the region unless it is accepted, or (local
  // bound) beyond its own radius: x*'s segments are in v's near front only within v's own radius.
  void join_region(int p, int x, double reach2) {
    if (state[p] != kAccepted && stamp[p] != epoch &&  // (a coarse pair of x: already in)
        (nf_gamma.empty() || dist2(p, x) <= nf_gamma[p] * nf_gamma[p] * reach2)) {
      region.push_back(p);
      // What accept() reads of a region member; its position and normal only the walk over rows
      // has already loaded (walk_by_ball reads them from the grid's records).
      __builtin_prefetch(V + 3 * size_t(p));
      __builtin_prefetch(field->normal.data() + 3 * size_t(p));
      __builtin_prefetch(e1 + 3 * size_t(p));
      __builtin_prefetch(e2 + 3 * size_t(p));
      __builtin_prefetch(&u[p]);
      __builtin_prefetch(&f_top[p]);
    }
  }

  // The walk as defined: breadth first over whole rows from x's row, through every vertex within
  // r2 of x whose normal is within near_front_normal_angle of x's. It reads a mark of every
  // member of every row it passes: bytes, not `stamp`'s ints, so that the marks of a whole mesh
  // stay in cache. Only x's row keeps `stamp` (accept() reads it for the row).
  static constexpr size_t kWalkAhead = 4;
  void walk_by_rows(int x, double r2, double reach2) {
    const double* N = field->normal.data();
    const unsigned char wep = walk_epoch;
    unsigned char* mark = walk_mark.data();
    mark[x] = wep;
    for (const int* p = nb.begin(x); p != nb.end(x); ++p) mark[*p] = wep;
    gathered.assign(nb.begin(x), nb.end(x));
    for (size_t i = 0; i < gathered.size(); ++i) {
      const int q = gathered[i];
      // The rows of a mesh are megabytes, and each row is read once per walk that passes it:
      // fetch a few rows ahead of the scan.
      if (i + kWalkAhead < gathered.size()) __builtin_prefetch(nb.begin(gathered[i + kWalkAhead]));
      walk_row_entries += nb.count(q);
      for (const int* p = nb.begin(q); p != nb.end(q); ++p) {
        if (mark[*p] == wep) continue;
        mark[*p] = wep;
        if (!in_walk_ball(V + 3 * size_t(*p), N + 3 * size_t(*p), V + 3 * size_t(x),
                          N + 3 * size_t(x), r2, near_front_min_cos))
          continue;
        gathered.push_back(*p);
        __builtin_prefetch(&nb.offsets[*p]);
        join_region(*p, x, reach2);
      }
    }
  }

  // The same vertex set as walk_by_rows, found from the ball's side. Let W be the walk's set
  // beyond x's row: the closure of x's row under "p in row(q), q walked, p in B", with B the
  // vertices within r2 of x whose normal passes the walk's test. The grid lists B, tested with
  // walk_by_rows' own expressions on the same doubles (so the same decisions), streamed from
  // packed records. Grown from x's row over only the first kWalkPrefix members of each row (rows
  // are nearest first: the closest vertices, which carry nearly all of the connectivity), every
  // step is a walk step, so the grown set G is inside W. The rest of B is then settled vertex by
  // vertex: m is in W iff a walked r holds m in its row, i.e. iff a member of G is in m's
  // reverse row: r in row(m) with m in row(r), or r in one_way(m). Each m that joins grows G
  // again; when a pass over the rest adds none, G = W: were some w in W left out, the first
  // vertex outside G on w's walk from x's row would be in B and in the row of a member of G,
  // and the last pass would have added it. Only the region's order differs from walk_by_rows,
  // and eq. (5) at one vertex does not read the others (the heap pops by time, then vertex), so
  // the maps are bit for bit the same (tests/solver/pruning.cpp compares them). Returns false,
  // for the caller to walk the rows instead, after kWalkPasses passes that each added some.
  static constexpr int kWalkPrefix = 8;
  static constexpr int kWalkPasses = 8;
  bool walk_by_ball(int x, double r2, double reach2) {
    const unsigned char wep = walk_epoch;
    unsigned char* mark = walk_mark.data();
    unsigned char* in_ball = ball_mark.data();
    ball.clear();
    grid.query(V + 3 * size_t(x), field->normal.data() + 3 * size_t(x), r2, near_front_min_cos,
               ball);
    for (int p : ball) in_ball[p] = wep;
    mark[x] = wep;
    for (const int* p = nb.begin(x); p != nb.end(x); ++p) mark[*p] = wep;
    gathered.assign(nb.begin(x), nb.end(x));
    size_t grown = 0;
    auto grow = [&]() {
      for (; grown < gathered.size(); ++grown) {
        const int q = gathered[grown];
        if (grown + kWalkAhead < gathered.size())
          __builtin_prefetch(nb.begin(gathered[grown + kWalkAhead]));
        const int* end = std::min(nb.end(q), nb.begin(q) + kWalkPrefix);
        walk_row_entries += end - nb.begin(q);
        for (const int* p = nb.begin(q); p != end; ++p) {
          if (mark[*p] == wep || in_ball[*p] != wep) continue;
          mark[*p] = wep;
          gathered.push_back(*p);
          __builtin_prefetch(&nb.offsets[*p]);
          join_region(*p, x, reach2);
        }
      }
    };
    grow();
    pending.clear();
    for (int p : ball)
      if (mark[p] != wep) pending.push_back(p);
    // A walked vertex holds m in its row (x is marked but not walked; its row is).
    auto reached = [&](int m) {
      walk_row_entries += nb.count(m) + (one_way_start[size_t(m) + 1] - one_way_start[size_t(m)]);
      for (const int* r = nb.begin(m); r != nb.end(m); ++r)
        if (mark[*r] == wep && *r != x && std::find(nb.begin(*r), nb.end(*r), m) != nb.end(*r))
          return true;
      for (int e = one_way_start[size_t(m)]; e < one_way_start[size_t(m) + 1]; ++e)
        if (mark[one_way[size_t(e)]] == wep && one_way[size_t(e)] != x) return true;
      return false;
    };
    for (int pass = 0; !pending.empty(); ++pass) {
      if (pass == kWalkPasses) return false;
      bool joined = false;
      size_t keep = 0;
      for (size_t i = 0; i < pending.size(); ++i) {
        const int m = pending[i];
        if (mark[m] == wep) continue;  // grown from an earlier m of this pass
        if (!reached(m)) {
          pending[keep++] = m;
          continue;
        }
        mark[m] = wep;
        gathered.push_back(m);
        join_region(m, x, reach2);
        grow();
        joined = true;
      }
      pending.resize(keep);
      if (!joined) break;
    }
    return true;
  }

  // The grid (its cell kWalkCell times the median walk radius) and the one-way half of the rows
  // for walk_by_ball, built at the first walk.
  static constexpr double kWalkCell = 0.5;
  void build_walk_grid() {
    std::vector<double> radius;
    radius.reserve(size_t(n));
    for (int x = 0; x < n; ++x) {
      double r2 = 0;
      for (const int* p = nb.begin(x); p != nb.end(x); ++p) r2 = std::max(r2, dist2(*p, x));
      const double g = nf_walk.empty() ? gamma : nf_walk[x];
      if (r2 > 0) radius.push_back(g * std::sqrt(r2));
    }
    double cell = 0;
    if (!radius.empty()) {
      std::nth_element(radius.begin(), radius.begin() + radius.size() / 2, radius.end());
      cell = kWalkCell * radius[radius.size() / 2];
    }
    grid.build(V, field->normal.data(), n, cell);
    // Per-vertex h makes the rows asymmetric: one_way(m) lists the r whose row holds m while m's
    // row does not hold r, found through a transpose of the rows that lives only here. The
    // transpose is built a block of m at a time: whole, it is as large as the rows (195 MB of a
    // 1M-vertex f1 bake, whose peak it made, heaptrack), while a block holds at most an eighth of
    // them (or 16K entries) for one more scan of the rows per block. The blocks fill one_way in
    // the same order as one whole transpose would.
    std::vector<int> holders(size_t(n), 0);  // how many rows hold m
    for (int r = 0; r < n; ++r)
      for (const int* m = nb.begin(r); m != nb.end(r); ++m) ++holders[size_t(*m)];
    const size_t budget = std::max<size_t>(size_t(1) << 14, nb.index.size() / 8);
    one_way_start.assign(size_t(n) + 1, 0);
    one_way.clear();
    std::vector<int> t_start, t_index, fill;
    for (int m0 = 0; m0 < n;) {
      int m1 = m0 + 1;  // the block [m0, m1): at least one m, then as many as the budget holds
      size_t entries = size_t(holders[size_t(m0)]);
      for (; m1 < n && entries + size_t(holders[size_t(m1)]) <= budget; ++m1)
        entries += size_t(holders[size_t(m1)]);
      t_start.assign(size_t(m1 - m0) + 1, 0);
      for (int m = m0; m < m1; ++m)
        t_start[size_t(m - m0) + 1] = t_start[size_t(m - m0)] + holders[size_t(m)];
      t_index.resize(entries);
      fill.assign(t_start.begin(), t_start.end() - 1);
      for (int r = 0; r < n; ++r)
        for (const int* m = nb.begin(r); m != nb.end(r); ++m)
          if (*m >= m0 && *m < m1) t_index[size_t(fill[size_t(*m - m0)]++)] = r;
      for (int m = m0; m < m1; ++m) {
        const int ep = next_epoch();
        for (const int* r = nb.begin(m); r != nb.end(m); ++r) stamp[*r] = ep;
        for (int e = t_start[size_t(m - m0)]; e < t_start[size_t(m - m0) + 1]; ++e)
          if (stamp[t_index[size_t(e)]] != ep) one_way.push_back(t_index[size_t(e)]);
        one_way_start[size_t(m) + 1] = int(one_way.size());
      }
      m0 = m1;
    }
  }

  // coarse(m) for SolverTuning::coarse_pairs: every r whose row holds m with |r - m| > h_m, in
  // increasing r. Such an r cannot be in m's row, which lies within h_m (join_coarse_fans grows
  // h_m with the members it adds); the row is searched all the same, so that a distance rounded
  // onto the radius cannot make a pair twice. One pass over the rows, and the list is small: only
  // density jumps make such pairs. The pass runs over blocks of rows on TBB's threads, each block
  // into its own list, joined in block order: the same lists for any thread count.
  // min_cos > -1 (point clouds): only pairs whose normals are within that angle. A cloud's rows
  // are plain balls, with no cut where the normal turns, so a coarse point's ball reaches through
  // space to the other side of a thin part, and its pairs there were chords off the surface (the
  // Fox as a cloud went from 18.3% to 34.4% MRE against exact geodesics). The rows' own angle
  // (NeighbourhoodOptions::max_normal_angle) is the test a mesh row makes from its centre.
  //
  // min_ratio (SolverTuning::coarse_pair_ratio): only pairs with h_r > min_ratio h_m. Random
  // sampling makes mild asymmetries everywhere: on the random 100K sphere 255,274 pairs (5% of
  // the row entries), all but 712 with h_r <= 1.25 h_m, which cost the 1M sphere's euclidean solve
  // about 17% and moved its map by 0.001 points of MRE. A density jump has larger ratios
  // (Nefertiti's base up to 4.3, the split plane 10).
  void build_coarse_pairs(double min_cos, double min_ratio) {
    if (nb.radius.size() != size_t(n)) return;
    constexpr int kBlock = 4096;
    std::vector<std::vector<std::pair<int, int>>> blocks(size_t(n / kBlock + 1));  // (m, r)
    auto pairs_of = [&](size_t b) {  // the pairs of block b's rows, into blocks[b]
      for (int r = int(b) * kBlock; r < std::min(n, int(b + 1) * kBlock); ++r)
        for (const int* m = nb.begin(r); m != nb.end(r); ++m) {
          const double h = nb.radius[size_t(*m)];
          if (dist2(r, *m) > h * h && nb.radius[size_t(r)] > min_ratio * h &&
              (min_cos < -1 || facing(r, *m) >= min_cos) &&
              std::find(nb.begin(*m), nb.end(*m), r) == nb.end(*m))
            blocks[b].emplace_back(*m, r);
        }
    };
    tbb::parallel_for(tbb::blocked_range<size_t>(0, blocks.size()),
                      [&](const tbb::blocked_range<size_t>& range) {
                        for (size_t b = range.begin(); b != range.end(); ++b) pairs_of(b);
                      });
    coarse_start.assign(size_t(n) + 1, 0);
    for (const auto& block : blocks)
      for (const auto& pr : block) ++coarse_start[size_t(pr.first) + 1];
    for (int m = 0; m < n; ++m) coarse_start[size_t(m) + 1] += coarse_start[size_t(m)];
    coarse.resize(size_t(coarse_start[size_t(n)]));
    std::vector<int> fill(coarse_start.begin(), coarse_start.end() - 1);
    for (const auto& block : blocks)
      for (const auto& pr : block) coarse[size_t(fill[size_t(pr.first)]++)] = pr.second;
  }

  // Whether eq. (5) at v through the segment x y (y == x: x's point update) provably cannot
  // lower u[v], decided from P, x's plain projection to v's plane (project_plane), before the
  // rescaled projections and segment_update's own bound are computed; such an update is counted
  // as one settled by a bound (updates, pruned, nf_count), as segment_update's first test would.
  // Why it is safe under every TangentProjection: project() is the plain projection Pi (the
  // linear map onto v's frame) times a factor s >= 1 (chord over projected length, times an arc
  // factor >= 1), so with A = s_x Pi(x - v) and B = s_y Pi(y - v) every front point is
  // p(t) = t A + (1 - t) B = c Pi(q), c = t s_x + (1 - t) s_y >= 1 and q = lam (x - v) +
  // (1 - lam) (y - v) for lam = t s_x / c in [0, 1]: a positive multiple (>= 1) of a point of
  // the plain projected segment. Hence |p(t)| >= D, the distance from v (the origin) to the
  // segment [Pi(x - v), Pi(y - v)], however far s stretches the segment near v's normal (the
  // reason no 3-D bound is used, above). segment_update's values are g(t) = |p(t)| / f(v, a) +
  // t u_x + (1 - t) u_y at the t it evaluates, with f <= f_top[v], so each is at least
  // min(u_x, u_y) + D / f_top[v]; where that is >= u[v] no value can be kept. The margins
  // (1e-12 relative on u, 1e-12 of the squared end lengths on D^2) cover rounding: s and the
  // products are computed to a few ulps, so they only lose a few rejections at the edge.
  bool cannot_lower(int v, int x, int y, const double P[2], Tally& tally) {
    if (!prune) return false;
    const double need = (u[v] * (1 + 1e-12) - std::min(u[x], u[y])) * f_top[v];
    if (!(need > 0)) return need <= 0 && settle(v, tally);  // every value >= min(u_x, u_y) >= u[v]
    double Q[2] = {P[0], P[1]};
    if (y != x) project_plane(v, y, Q);
    const double d0 = P[0] - Q[0], d1 = P[1] - Q[1], dd = d0 * d0 + d1 * d1;
    const double t = dd > 0 ? std::clamp(-(Q[0] * d0 + Q[1] * d1) / dd, 0.0, 1.0) : 0.0;
    const double q0 = Q[0] + t * d0, q1 = Q[1] + t * d1;
    const double D2 =
        q0 * q0 + q1 * q1 - 1e-12 * (P[0] * P[0] + P[1] * P[1] + Q[0] * Q[0] + Q[1] * Q[1]);
    return D2 >= need * need && settle(v, tally);
  }
  bool settle(int v, Tally& tally) {
    ++tally.updates;
    ++tally.pruned;
    ++nf_count[v];
    ++tally.rejected;
    return true;
  }

  // Accept x (Algorithm 1, steps 7-9): split the nearest live AF segment whose candidate set
  // holds x into x x_j and x x_k, drop C_jk, add C_xj and C_xk, and re-evaluate eq. (5) with the
  // new segments on the vertices they can reach.
  void accept(int x) {
    if (entries.size() > compact_at) {
      compact();
      // Doubling the threshold over what survived keeps compaction amortised O(1) per entry.
      compact_at = std::max<size_t>(8192, 2 * entries.size());
    }
    state[x] = kAccepted;
    ++accepted;
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int e = head[x]; e != -1; e = entries[e].next) {
      const Segment& s = segments[entries[e].seg];
      if (!s.live) continue;
      // euclidean distance from x to the segment
      double d[3], p[3], dd = 0, dp = 0;
      for (int c = 0; c < 3; ++c) {
        d[c] = V[3 * s.b + c] - V[3 * s.a + c];
        p[c] = V[3 * x + c] - V[3 * s.a + c];
        dd += d[c] * d[c];
        dp += d[c] * p[c];
      }
      const double t = dd > 0 ? std::clamp(dp / dd, 0.0, 1.0) : 0.0;
      double dist = 0;
      for (int c = 0; c < 3; ++c) dist += (p[c] - t * d[c]) * (p[c] - t * d[c]);
      if (dist < best_d) {
        best_d = dist;
        best = entries[e].seg;
      }
    }
    int pairs[2][2];
    double outs[2][3];
    int npairs = 0;
    bool point = false;
    if (best >= 0) {
      const int j = segments[best].a, k = segments[best].b;
      double old_out[3] = {segments[best].outward[0], segments[best].outward[1],
                           segments[best].outward[2]};
      kill(best);
      if (j == k) {
        // A point front becomes a two-sided segment: one candidate set on each side.
        perpendicular(x, j, -1, nullptr, outs[0]);
        for (int c = 0; c < 3; ++c) outs[1][c] = -outs[0][c];
        pairs[0][0] = pairs[1][0] = x;
        pairs[0][1] = pairs[1][1] = j;
        npairs = 2;
      } else {
        perpendicular(x, j, k, old_out, outs[0]);
        perpendicular(x, k, j, old_out, outs[1]);
        pairs[0][0] = x, pairs[0][1] = j;
        pairs[1][0] = x, pairs[1][1] = k;
        npairs = 2;
      }
    } else {
      point = true;  // a fallback acceptance or an isolated front: a degenerate segment
    }

    // eq. (5) with the new segments (or the point x) on the region around x. The two halves of a
    // two-sided segment are one segment for eq. (5).
    const bool same = npairs == 2 && pairs[0][1] == pairs[1][1];
    // eq. (5) interpolates u linearly along a segment, which is only accurate while the segment
    // is short against the curvature: a segment whose ends are not in each other's rows (AF
    // segments keep one end when they split, so they can stretch far past h) is not used for
    // eq. (5); x's point update stands in for it. Its candidate set still shapes Considered.
    // Nor is one longer than max_segment_spacings local sample spacings (Neighbourhoods::spacing):
    // both rules lowered the euclidean error of the shared meshes, most on the low-poly ones
    // (tools/bench/README.md, "Solver refinements").
    collect_region(x);
    region_total += long(region.size());
    const int ep = epoch;  // x's row (and for gamma > 1 the walk beyond it) is stamped with it
    // With gamma 1 the stamps are exactly x's row, so membership needs no search of it.
    const bool stamps_are_row = !(gamma > 1 + 1e-12);
    bool usable[2] = {true, true};
    if (short_segments)
      for (int i = 0; i < npairs; ++i) {
        const int j = pairs[i][1];
        if (max_segment_spacings > 0 && nb.spacing.size() == size_t(n)) {
          const double r = max_segment_spacings * std::max(nb.spacing[x], nb.spacing[j]);
          if (r > 0 && dist2(x, j) > r * r) {
            usable[i] = false;
            continue;
          }
        }
        usable[i] = (stamps_are_row && stamp[j] == ep) || row_neighbours(x, j);
      }
    // The accepted ends of x's front chords, other than the ends of the halves just made.
    // Not across a shock: where two fronts meet (other sources, or one front round an obstacle)
    // u has a ridge, and interpolating along a chord over it undercuts the vertices beyond (on a
    // sphere cloud with sources at both poles the medial axis moved twice as far off the equator).
    // The two ends must share x's source and their characteristics must be nearly parallel.
    live_chords.clear();
    if (!chords.empty()) {
      const double* ax = dir + 3 * size_t(x);
      for (const int* c = chords.begin(x); c != chords.end(x); ++c) {
        const int y = *c;
        if (state[y] != kAccepted || label[y] != label[x]) continue;
        if (!point && (y == pairs[0][1] || y == pairs[1][1])) continue;
        const double* ay = dir + 3 * size_t(y);
        const double cs = ax[0] * ay[0] + ax[1] * ay[1] + ax[2] * ay[2];
        const bool at_source = ax[0] == 0 && ax[1] == 0 && ax[2] == 0;
        if (!at_source && !(ay[0] == 0 && ay[1] == 0 && ay[2] == 0) && cs < chord_min_parallel)
          continue;
        live_chords.push_back(y);
      }
    }
    chord_total += long(live_chords.size());
    // No chord bound here: on curved surfaces the projection to v's plane can stretch the
    // segment x x_j far beyond 2 |x_j - x| (vectors near v's normal), so a bound from 3-D
    // lengths alone wrongly skipped updates (tests/solver/pruning.cpp caught it on a torus).
    // segment_update's speed_max bound works on the projected segment itself, and so does
    // cannot_lower below, on the plain projection, before the rescaled one is made.
    // Whether x's new segments lowered u[v]; it writes only v's own values and the tally, so
    // the region's members can be evaluated on several threads (evaluate_region).
    auto evaluate = [&](int v, bool with_chords, Tally& tally) {
      bool better = false;
      // Near the boundary the rows leave out what the boundary hides (neighbourhood.h); a
      // segment x x_j is applied to v only if v sees x and x_j, or the triangle v x x_j would
      // reach round a reflex corner (candidates of the new segments come from x_j's row too).
      const bool vx = sees(v, x);
      if (!vx) return false;
      double P[2];  // x in v's plane, plain (cannot_lower)
      project_plane(v, x, P);
      double X[2];  // x in v's plane, rescaled (project), shared by all of x's segments
      bool projected = false;
      auto update = [&](int y) {
        if (cannot_lower(v, x, y, P, tally)) return false;
        if (!projected) project(v, x, X), projected = true;
        return improve_from(v, x, X, y, tally.updates, tally.pruned, tally.repeats);
      };
      if (point) {
        better = update(x);
      } else {
        const bool u0 = usable[0] && sees(v, pairs[0][1]);
        const bool u1 = !same && usable[1] && sees(v, pairs[1][1]);
        if (!u0 || (!same && !u1)) better = update(x);
        if (u0) better = update(pairs[0][1]) || better;
        if (u1) better = update(pairs[1][1]) || better;
      }
      if (with_chords)
        for (int y : live_chords)
          if (sees(v, y)) better = update(y) || better;
      return better;
    };
    // What a lowered u[v] changes beyond v: the safety net's list and the heap.
    auto lowered = [&](int v, double before) {
      note_finite(v, before);
      if (state[v] == kConsidered) push(v);
    };
    // Chords only where v's normal is as close to x's as the chord ends' are (front_chords.h):
    // an anisotropic speed's near front reaches gamma h_x, and a chord projected to a far tangent
    // plane on a curved surface is a shortcut (with chords on every v, the f1 path on spot of
    // tests/pipeline/curvature_paths.cpp came out shorter than the euclidean one). Rows cut at
    // the curvature (isotropic speeds) keep v near enough; there the test is off: it made spot's
    // euclidean map worse (tools/bench/README.md).
    const double* N = field->normal.data();
    auto with_chords = [&](int v) {
      return !live_chords.empty() &&
             N[3 * v] * N[3 * x] + N[3 * v + 1] * N[3 * x + 1] + N[3 * v + 2] * N[3 * x + 2] >=
                 chord_min_cos;
    };
    for (int v : region) evaluated_in[v] = int(accepted);
    if (!evaluate_region(evaluate, with_chords, lowered))
      for (int v : region) {
        const double before = u[v];
        if (evaluate(v, with_chords(v), serial)) lowered(v, before);
      }

    new_cands.clear();
    if (point) {
      add_segment(x, x, nullptr);
    } else {
      for (int i = 0; i < npairs; ++i) add_segment(pairs[i][0], pairs[i][1], outs[i]);
    }
    for (int v : new_cands) {
      if (stamp[v] != ep) {  // a neighbour of x_j or x_k beyond x's region: evaluate it too
        stamp[v] = ep;
        // add_segment's own marks overwrite the region's, so this also meets vertices of the
        // region (most of these evaluations; tools/bench/README.md, "Measurements behind code
        // choices"): those are skipped, as evaluating them again can change nothing. The same
        // segments (without the chords), the same u of x and the segment ends, and u[v] is now at
        // most every value below its cutoff that each of them gave (segment_update is exact below
        // the cutoff; path_time is a function of the segment and the minimiser's result), so none
        // of them can give a value below it.
        if (evaluated_in[v] != int(accepted) && in_walk_angle(x, v)) {
          const double before = u[v];
          if (evaluate(v, false, serial)) lowered(v, before);
        }
      }
      if (state[v] == kFar && cand_count[v] > 0) {
        state[v] = kConsidered;
        if (std::isfinite(u[v])) push(v);
      }
    }
  }

  // SolverTuning::candidate_updates_in_walk: whether a new candidate v of x's segments beyond
  // x's region gets their updates. For gamma > 1 the region is x's row and the walk beyond it,
  // which keeps to normals within near_front_normal_angle of x's, because eq. (5) in a tangent
  // plane turned further from the segment's shortcuts the surface (collect_region). A candidate
  // comes from the rows of the segment's ends, not from the walk, and was updated whatever its
  // normal: the same chart, unguarded. Measured (tools/bench/README.md, "Roughness"): the Duck f2
  // map's deepest minimum (1940) took its value so, from a segment whose ends are 46 and 61
  // degrees from its normal, 1.1 edges away in space but projected 0.04 edges from it, and came
  // out below the exact geodesic distance (a bound, as f2 <= 1); a second minimum took its value
  // from that one. Left out, v is still a candidate and takes its time from the acceptances whose
  // region holds it (its own ring's, at least). The euclidean and gamma-1 marches keep every
  // candidate: their region is the row alone, and their maps do not change.
  bool candidate_updates_in_walk = false;
  bool in_walk_angle(int x, int v) const {
    return !candidate_updates_in_walk || !(gamma > 1 + 1e-12) || near_front_min_cos < -1 ||
           !(facing(x, v) < near_front_min_cos);
  }

  // The region's eq. (5) updates on every thread TBB has, when the region is large enough to
  // pay for the fork: each member's updates read only accepted values (x, the segment ends, the
  // chords' ends) and write only the member's own u, label, dir and nf_count, so they are
  // independent; what a lowered value changes beyond the member (the heap, the safety net's
  // list) is applied afterwards in region order, as the serial loop does it. The map is
  // therefore bit for bit the serial one for any thread count (tests/solver/ti.cpp compares 1
  // and 2 threads). Returns false, for the caller to evaluate serially, below the size or with
  // one thread, and with the path quadrature, whose scan_slot_row keeps shared scratch.
  // The cost (tools/bench/README.md, "Measurements behind code choices"): a join waits for its
  // slowest chunk, so on a loaded machine a worker descheduled mid-chunk stalls it for a time
  // slice, and between regions the spinning worker raises the process CPU by a quarter to a
  // half. With a core free the march's wall still fell to 0.64-0.78x on the big meshes; 64
  // members paid best of 64, 128 and 256.
  static constexpr size_t kParallelRegion = 64, kParallelGrain = 16;
  static constexpr long long kSerialAfterStall = 256;
  template <class Evaluate, class WithChords, class Lowered>
  bool evaluate_region(const Evaluate& evaluate, const WithChords& with_chords,
                       const Lowered& lowered) {
    if (!parallel_region || region.size() < kParallelRegion || path_rows ||
        accepted < serial_until ||
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism) < 2)
      return false;
    // upwind_time reads each member's own row, stored here, not from several threads.
    if (upwind_rows)
      for (int v : region) own_row(v);
    outcomes.resize(region.size());
    ++parallel_regions;
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    const std::thread::id caller = std::this_thread::get_id();
    std::atomic<Clock::rep> caller_done{start.time_since_epoch().count()};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, region.size(), kParallelGrain),
                      [&](const tbb::blocked_range<size_t>& range) {
                        Tally& tally = tallies.local();
                        for (size_t i = range.begin(); i != range.end(); ++i) {
                          const int v = region[i];
                          outcomes[i].before = u[v];
                          outcomes[i].better = evaluate(v, with_chords(v), tally);
                        }
                        if (std::this_thread::get_id() == caller)
                          caller_done = Clock::now().time_since_epoch().count();
                      });
    // A join that waited far longer than a chunk takes after this thread's last chunk waited on
    // a worker that lost its core mid-chunk; while the machine is that busy there is no core to
    // gain and every region risks such a wait, so the next regions run on this thread alone. The
    // map is the same either way (above), only the time differs.
    const Clock::duration waited =
        Clock::now() - Clock::time_point(Clock::duration(caller_done.load()));
    if (waited > stall) {
      ++stalled_regions;
      if (serial_after_stall) serial_until = accepted + kSerialAfterStall;
    }
    for (size_t i = 0; i < region.size(); ++i)
      if (outcomes[i].better) lowered(region[i], outcomes[i].before);
    return true;
  }

  void run(const std::vector<int>& sources) {
    const std::vector<int> unique = seed(sources);
    for (int s : unique) {
      // Each source is a point front; its neighbours get the point update and become candidates.
      collect_region(s);
      for (int v : region) {
        const double before = u[v];
        if (improve(v, s, s)) note_finite(v, before);
      }
      new_cands.clear();
      add_segment(s, s, nullptr);
      for (int v : new_cands)
        if (state[v] == kFar && cand_count[v] > 0) state[v] = kConsidered;
    }
    for (int v = 0; v < n; ++v)
      if (state[v] == kConsidered && std::isfinite(u[v])) push(v);
    for (;;) {
      for (int v = pop(); v >= 0; v = pop()) accept(v), accepted_one();
      // Safety net: a vertex with a tentative time that no live candidate set holds (a pocket
      // left where fronts met) is made Considered so that it is accepted rather than lost.
      size_t keep = 0;
      int added = 0;
      for (int v : touched) {
        if (state[v] == kAccepted) continue;
        touched[keep++] = v;
        if (state[v] == kFar) {
          state[v] = kConsidered;
          push(v);
          ++added;
        }
      }
      touched.resize(keep);
      if (added == 0) break;
      fallback += added;
    }
  }
};

}  // namespace

void march_ti(const Surface& surface, const SpeedField& field, const Neighbourhoods& nb,
              const FrontChords& chords, const std::vector<int>& sources, double gamma,
              const SolverOptions& options, AGMap& out) {
  TiMarch m(surface, field, nb, chords, gamma, options.detail.projection, out);
  m.prune = options.detail.prune;
  m.minimiser = options.detail.minimiser;
  // Not for l1: its map is piecewise linear on a plane, so eq. (5)'s interpolation is exact on a
  // segment of any length, and with the rule its TI error on the random plane of
  // tests/solver/validation_l1.cpp rose past TS's. On curved maps it is needed: without it the f1
  // map has twice the spurious minima (tools/bench/README.md, "Solver refinements").
  m.short_segments = options.detail.short_segments && field.metric != Metric::l1;
  // Meshes only: on a sphere cloud the band raised the map's error (tools/bench/README.md).
  m.candidate_reach = surface.F.rows() > 0 ? options.detail.candidate_reach : 0.0;
  if (options.detail.near_front_normal_angle > 0)
    m.near_front_min_cos = std::cos(options.detail.near_front_normal_angle);
  // The near front of an isotropic speed is x's row, whose chords already passed the normal test.
  m.chord_min_parallel = std::cos(options.detail.chords.max_characteristic_angle);
  if (options.detail.chords.max_normal_angle > 0 && gamma > kNearlyIsotropic)
    m.chord_min_cos = std::cos(options.detail.chords.max_normal_angle);
  // Meshes only: on a random sphere cloud the limit made the map depend on acceptance order (the
  // f1 and euclidean maps of tests/pipeline/cloud_curvature.cpp, which must agree up to a
  // constant, did not; tools/bench/README.md).
  m.max_segment_spacings = surface.F.rows() > 0 ? options.detail.max_segment_spacings : 0.0;
  // The curvature speeds change from vertex to vertex; the other speeds are the same at every
  // vertex in a given direction (euclidean, l1 on a plane), where the quadrature (or the upwind
  // node) would only cost.
  // Nor for a nearly isotropic one (f1 on a sphere): a vertex can only undercut a neighbour
  // upwind of it on its own path if it is faster by more than their distances' ratio.
  if (gamma > kNearlyIsotropic &&
      (field.metric == Metric::curvature || field.metric == Metric::curvature_variation)) {
    if (options.path_quadrature)
      m.path_rows = &nb;
    else if (options.detail.upwind_node)
      m.upwind_rows = &nb;
    m.upwind_hops = options.detail.upwind_hops;
    m.transport_directions = options.detail.transport_directions;
  }
  // Every speed on a mesh: the fold breaks x's tangent-plane chart whatever the speed (march.h
  // improve_from). The euclidean maps came nearer exact geodesics with it too
  // (tools/bench/README.md, "Folded segments skipped").
  if (options.detail.skip_folded_segments && surface.F.rows() > 0) m.skip_folded_segments(surface);
  m.candidate_updates_in_walk = options.detail.candidate_updates_in_walk;
  m.skip_repeated_charges = options.detail.skip_repeated_charges;
  m.charge_samples = options.detail.charge_samples;
  m.max_unpriced_edges = options.detail.max_unpriced_edges;
  if (m.upwind_rows) m.build_node_records();
  if (options.near_front == NearFront::local && gamma > 1 + 1e-12 &&
      !(options.detail.gamma_override > 0))
    local_bounds(field, nb, gamma, m.nf_gamma, m.nf_walk);
  m.ball_walk = options.detail.ball_walk;
  if (options.detail.coarse_pairs)
    m.build_coarse_pairs(surface.F.rows() == 0 && options.neighbourhood.max_normal_angle > 0
                             ? std::cos(options.neighbourhood.max_normal_angle)
                             : -2.0,
                         options.detail.coarse_pair_ratio);
  m.parallel_region = options.detail.parallel_updates;
  m.serial_after_stall = options.detail.serial_after_stall;
  m.stall = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(std::max(0.0, options.detail.stall_seconds)));
  m.watch_progress(options.progress);
  m.run(sources);
  for (const TiMarch::Tally& t : m.tallies) {
    m.serial.updates += t.updates;
    m.serial.pruned += t.pruned;
    m.serial.rejected += t.rejected;
    m.serial.repeats += t.repeats;
  }
  m.updates += m.serial.updates;
  m.pruned += m.serial.pruned;
  m.rejected += m.serial.rejected;
  m.repeated_charges += m.serial.repeats;
  out.stats.fallback_accepts = m.fallback;
  out.stats.mean_candidates =
      m.created_segments ? double(m.candidate_total) / double(m.created_segments) : 0.0;
  out.stats.mean_update_region = m.accepted ? double(m.region_total) / double(m.accepted) : 0.0;
  out.stats.mean_chords = m.accepted ? double(m.chord_total) / double(m.accepted) : 0.0;
  out.stats.front_segments = m.created_segments;
  out.stats.mean_near_front_gamma = gamma;
  if (!m.nf_gamma.empty()) {
    double sum = 0;
    for (double g : m.nf_gamma) sum += g;
    out.stats.mean_near_front_gamma = sum / double(m.nf_gamma.size());
  }
  m.finish(out);
  out.stats.rejected_updates = m.rejected;
  out.stats.walk_row_entries = m.walk_row_entries;
  out.stats.parallel_regions = m.parallel_regions;
  out.stats.stalled_regions = m.stalled_regions;
}

}  // namespace agmap::detail
