// The triangulation-specific march: Sethian and Vladimirsky's ordered upwind method on the mesh's
// own edges, the paper's baseline (Section 6.1). AF is the set of mesh edges between accepted
// vertices, Considered the non-accepted mesh neighbours of accepted vertices, and NF(x) the new
// AF edges within h * gamma of x, h the longest mesh edge. Segments ending across a fold from the
// updated vertex are skipped as in the TI march (SolverTuning::skip_folded_segments): with h the
// longest edge the radius reaches the far side of any part thinner than that edge.
#include <cmath>
#include <vector>

#include "agmap/solver/march.h"

namespace agmap::detail {
namespace {

struct TsMarch : March {
  const Adjacency& adj;
  double radius2;
  std::vector<int> stamp, region, gathered;
  int epoch = 0;
  long long region_total = 0, accepted = 0, segment_total = 0;

  TsMarch(const Surface& s, const SpeedField& f, const Adjacency& a, double radius,
          TangentProjection projection, AGMap& out)
      : March(s, f, projection, out), adj(a), radius2(radius * radius), stamp(this->n, 0) {}

  // Non-accepted vertices within the NF radius of x, by a walk over mesh edges.
  void collect_region(int x) {
    region.clear();
    gathered.assign(1, x);
    if (++epoch == std::numeric_limits<int>::max()) {
      std::fill(stamp.begin(), stamp.end(), 0);
      epoch = 1;
    }
    stamp[x] = epoch;
    for (size_t i = 0; i < gathered.size(); ++i) {
      const int q = gathered[i];
      for (const int* p = adj.begin(q); p != adj.end(q); ++p) {
        if (stamp[*p] == epoch) continue;
        stamp[*p] = epoch;
        if (dist2(*p, x) > radius2) continue;
        gathered.push_back(*p);
        if (state[*p] != kAccepted) region.push_back(*p);
      }
    }
  }

  void accept(int x, bool is_source) {
    if (!is_source) state[x] = kAccepted;
    ++accepted;
    collect_region(x);
    region_total += long(region.size());
    // The new AF segments: mesh edges from x to accepted neighbours; none (a source with no
    // accepted neighbour) makes x a point front.
    int first = -1;
    for (const int* p = adj.begin(x); p != adj.end(x); ++p)
      if (state[*p] == kAccepted) {
        first = *p;
        ++segment_total;
      }
    for (int v : region) {
      bool better = false;
      if (first < 0) {
        better = improve(v, x, x);
      } else {
        // A segment whose far end lies across a fold from v is skipped whole (improve_from), and
        // with it the path to x itself: x's point update stands in, as in the TI march. Without
        // it a ring vertex of a thin 8-sided cylinder, 90 degrees round from its source, took
        // 6.8 times the geodesic (its only segment reached back to the source).
        bool skipped = false;
        for (const int* p = adj.begin(x); p != adj.end(x); ++p)
          if (state[*p] == kAccepted) {
            skipped = skipped || (skip_folded && folded(v, *p));
            better = improve(v, x, *p) || better;
          }
        if (skipped) better = improve(v, x, x) || better;
      }
      if (better && state[v] == kConsidered) push(v);
    }
    for (const int* p = adj.begin(x); p != adj.end(x); ++p)
      if (state[*p] == kFar) {
        state[*p] = kConsidered;
        if (std::isfinite(u[*p])) push(*p);
      }
  }

  void run(const std::vector<int>& sources) {
    const std::vector<int> unique = seed(sources);
    for (int s : unique) accept(s, true);
    for (int v = pop(); v >= 0; v = pop()) accept(v, false), accepted_one();
  }
};

}  // namespace

void march_ts(const Surface& surface, const SpeedField& field, const Adjacency& adjacency, double h,
              const std::vector<int>& sources, double gamma, const SolverOptions& options,
              AGMap& out) {
  TsMarch m(surface, field, adjacency, h * gamma, options.detail.projection, out);
  m.prune = options.detail.prune;
  m.minimiser = options.detail.minimiser;
  if (options.detail.skip_folded_segments && surface.F.rows() > 0) m.skip_folded_segments(surface);
  m.watch_progress(options.progress);
  m.run(sources);
  out.stats.mean_update_region = m.accepted ? double(m.region_total) / double(m.accepted) : 0.0;
  out.stats.front_segments = long(m.segment_total);
  m.finish(out);
}

}  // namespace agmap::detail
