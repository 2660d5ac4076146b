// The anisotropic geodesic (AG) map: arrival times u(x) from a set of source vertices under a
// speed f(x, a), by the ordered upwind method (paper Sections 3-4, Algorithm 1).
//   ti: the triangulation-invariant solver: geodesic neighbourhoods of radius h (eq. 4), candidate
//       sets of empty triangles on tangent planes, the near front within h * gamma, update eq. (5).
//   ts: the same OUM on the mesh's own triangles (Sethian and Vladimirsky), the paper's baseline.
#pragma once
#include <functional>
#include <memory>
#include <vector>

#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/surface.h"
#include "agmap/solver/front_chords.h"
#include "agmap/speed/speed.h"

namespace agmap {

enum class SolverKind { ti, ts };

// The near-front radius of the TI march (Section 4.2): NF(x) holds the AF segments within
// gamma h of x.
//   global: the paper's gamma = f_max / f_min over the whole surface (eq. 3).
//   local: per vertex, the anisotropy ratio of f over the ball the characteristic into x and the
//     front piece it leaves from can lie in (ti.cpp local_bounds says why that is safe); never
//     more than the global one, and 1 where f is isotropic all around x.
enum class NearFront { local, global };

// How eq. (5) maps a front vertex x_j to x's tangent plane. All keep the projected direction.
//   orthogonal: the paper's plain projection; it shortens a chord spanning geodesic distance d at
//     curvature radius R by about d^2 / (6 R^2), and TI's segments reach h, several spacings.
//   chord_length: the projected direction at the chord length |x_j - x|.
//   arc_length (default): the chord lengthened to the circular arc between the two vertices'
//     normals, (theta / 2) / sin(theta / 2) for the angle theta between them: exact on spheres
//     and on a plane, where all three agree.
enum class TangentProjection {
  arc_length,
  chord_length,
  orthogonal,
  length_preserving = chord_length
};

namespace detail {
struct SegmentUpdate;
}
// eq. (5) on one segment: x, the ends' tangent-plane coordinates A and B, their times uj and uk,
// the cutoff and the speed bound f_top (solver/segment_update.h).
using SegmentMinimiser = detail::SegmentUpdate (*)(const SpeedField& field, int x,
                                                   const double A[2], const double B[2], double uj,
                                                   double uk, double cutoff, double f_top);

// Tuning of the TI and TS marches: the defaults are what the library is measured and tested with
// (tools/bench/README.md); the bench and the tests change them to compare, a caller need not.
struct SolverTuning {
  // The near-front radius is h * gamma (Section 4.2); gamma = speed.anisotropy() unless this is
  // positive, when it replaces it (an experiment knob: a gamma below f2/f1 is not upwind-safe).
  double gamma_override = 0;
  TangentProjection projection = TangentProjection::arc_length;
  // Lower bounds that skip eq. (5) work which cannot lower a tentative time (the chord bound in
  // ti.cpp and the speed_max bound in segment_update.h). They leave the map unchanged; false
  // evaluates everything in full (for tests and the bench's before/after).
  bool prune = true;
  // Replaces eq. (5)'s minimiser (solver/segment_update.h segment_update, whose arguments it
  // takes) for every segment; null: that one. For comparisons: the bench keeps the previous
  // minimiser of the curvature speeds (tools/bench/segment_update_scan.h).
  SegmentMinimiser minimiser = nullptr;
  // ti: eq. (5) only on AF segments whose ends are in each other's rows (ti.cpp says why);
  // false: on every AF segment, as the paper does. Not applied to l1 (ti.cpp says why).
  bool short_segments = true;
  // With short_segments, on meshes: nor on segments longer than this many local sample spacings
  // (Neighbourhoods::spacing; 0: row membership only). Point clouds use row membership only.
  double max_segment_spacings = 2.0;
  // ti on meshes: a candidate set C_jk holds only vertices at most this many local sample
  // spacings beyond the segment's line (0: all of both rows, as the paper): most of the candidate
  // sets' cost for almost no change in the maps (tools/bench/README.md).
  double candidate_reach = 2.0;
  // ti: the rows' coarse pairs join the region a newly accepted x updates and the candidate sets
  // of its segments (false: x's own row alone, as before session 12). A coarse pair
  // is a vertex v whose row holds x while x's eq. (4) ball (h_x) does not reach v: per-vertex h
  // makes the rows asymmetric beside a density jump, and there the paper's NF(v), the front within
  // v's own radius, holds x's segments although x's row does not hold v. Without them a coarse
  // region beside a dense one got its times from round the surface (ti.cpp collect_region says
  // why; tools/bench/README.md, "Coarse pairs"). On point clouds only the pairs whose normals
  // are within neighbourhood.max_normal_angle (ti.cpp build_coarse_pairs says why).
  bool coarse_pairs = true;
  // ... and only the pairs whose radii differ by more than this factor, h_v > ratio * h_x: a
  // density jump, not the mild asymmetries of random sampling, which were 99.7% of a random
  // sphere's pairs and 17% of its 1M solve (ti.cpp build_coarse_pairs; 0: every pair).
  double coarse_pair_ratio = 1.25;
  // ti, gamma > 1: the near front of x* (the vertices its new segments update) reaches
  // gamma times x*'s row along the surface, over rows, and only vertices whose normal turns at
  // most this many radians from x*'s (0: any; ti.cpp says why: through the surface, eq. (5)'s
  // tangent-plane chart shortcuts the geodesic and makes the f1 map's local minima). 10 degrees
  // since session 11 (20 before): the chart's error grows with the turn, and against a
  // cylinder's closed form the map is 0.28% low at 10 degrees, 0.83% at 20, 1.45% uncut, with
  // fewer minima and a smaller near front (tools/bench/README.md, "The near front's normal angle").
  double near_front_normal_angle = 0.175;
  // ti with SolverOptions::front_chords: which chords (front_chords.h). Its clearance = 0 turns
  // them off as front_chords = false does.
  FrontChordOptions chords;
  // ti on meshes, curvature speeds with gamma > 1.05, without path_quadrature: eq. (5)'s travel
  // time as the trapezoid integral of 1 / f along the path over the members of x's row that lie
  // on it, the rest at the slower of the last of them and the front point (march.h upwind_time
  // says why), instead of 1 / f at x alone (false: the paper's eq. (5), as before session 7).
  bool upwind_node = true;
  // With upwind_node: the strip carried on to the front point through the rows of the vertices
  // along the path (hops), where a long update's middle was unpriced (false: x's row only, as in
  // session 8; the hops cost CPU, tools/bench/README.md "Roughness").
  bool upwind_hops = true;
  // With upwind_node or path_quadrature: a node's speed toward the update's direction (a tangent
  // at x) reads that direction turned by the least rotation taking x's normal to the node's,
  // not projected to the node's plane: the projection tilts it toward the bend's axis, f1's
  // fast direction on a cylinder, and the charge came out low (march.h toward_in_frame says
  // why; false: the projection, as before session 11).
  bool transport_directions = true;
  // ti and ts on meshes, every speed: eq. (5) skips a segment one of whose ends has a normal more
  // than 90 degrees from x's: x's tangent plane is no chart of the surface there (march.h
  // improve_from says why; false: every segment, as before session 10, and for ts before session
  // 14). On the curvature speeds first; on the euclidean maps too since they came nearer exact
  // geodesics with it (tools/bench/README.md, "Folded segments skipped"; ts: "The TS march across
  // folds").
  bool skip_folded_segments = true;
  // ti, gamma > 1: a new candidate of x*'s segments beyond x*'s update region (a member of the
  // ends' rows) gets their eq. (5) updates only where the near front's walk would have taken it,
  // its normal within near_front_normal_angle of x*'s (ti.cpp accept says why; false: every such
  // candidate, as before session 13).
  bool candidate_updates_in_walk = true;
  // ti, gamma > 1: the near front's walk (ti.cpp collect_region) finds its vertices from a grid
  // of the ball it keeps to, reading only the nearest members of the rows it passes, instead of
  // every member of every row (false: over whole rows). The same vertices, so the same maps.
  bool ball_walk = true;
  // ti: a large region's eq. (5) updates on every thread TBB allows (so `minimiser` must keep no
  // state); the map is the serial one bit for bit, and one thread (the CLI's -t 1) is the serial
  // march. On by default: with a core free it takes the f1 march's wall to 0.64-0.78x on the
  // big meshes, and two bakes sharing two cores lost 2-5% (tools/bench/README.md, "Measurements
  // behind code choices").
  bool parallel_updates = true;
  // With upwind_node: a charge with its front point at a segment end that repeats one of x's
  // last 8 bit for bit is settled without being priced again: it cannot lower u[x] (march.h
  // upwind_time says why), so the maps are the same either way (false: every charge priced).
  bool skip_repeated_charges = true;
  // With upwind_node, segment updates: the charge is also priced with its front point at this
  // many evenly spaced points of the segment (t = 0, 1 / (n - 1), ..., 1) and the least kept,
  // instead of at eq. (5)'s front point alone, which minimises the time at x's speed, not the
  // charge (march.h charge_along says why; 0 or 1: eq. (5)'s alone, the default). Experimental:
  // it lowers the smooth meshes' high f1 bias against finer solves, but also the sharp ones'
  // low one, at more CPU (tools/bench/README.md, "The f1 maps' bias (session 14)").
  int charge_samples = 0;
  // With upwind_node: a charge whose hops stall with more than this many expected edges of the
  // path beyond the strip's reach (priced at the slower of its ends) cannot lower u (0: off, the
  // default). Experimental, with charge_samples: the rocker arm's low patch came from such a
  // charge across a wall with no vertex of its own (march.h upwind_time; tools/bench/README.md,
  // "The f1 maps' bias (session 14)").
  double max_unpriced_edges = 0;
  // With parallel_updates: after a region whose join waited more than stall_seconds on a
  // worker (one that lost its core mid-chunk: the machine is busy), the next 256 acceptances'
  // regions run on the calling thread alone (ti.cpp evaluate_region); the maps are the same
  // either way (false: every large region in parallel). A chunk takes tens of microseconds, a
  // descheduled worker a time slice; tests set 0 to take the serial path after every region.
  bool serial_after_stall = true;
  double stall_seconds = 1e-3;
};

// What a caller chooses: the solver, its neighbourhoods, the front chords, the near front and the
// path quadrature (the CLI's --solver, --sigma, --neighbors, --global-h, --no-front-chords,
// --near-front), and a progress callback. `detail` holds the marches' tuning (SolverTuning).
struct SolverOptions {
  SolverKind kind = SolverKind::ti;
  NeighbourhoodOptions neighbourhood;  // ti only: n_i, sigma, per-vertex h_i
  // ti: eq. (5) also runs on chords x y from each newly accepted x to the accepted ends y of its
  // front chords (front_chords.h says why), for every speed. false: the paper's NF, the AF
  // segments alone.
  bool front_chords = true;
  // ti, gamma > 1: the near-front radius (NearFront above; --near-front).
  NearFront near_front = NearFront::global;
  // ti, curvature speeds: eq. (5)'s travel time as the mean of 1 / f along the path to the front
  // point (interior nodes from the rows; march.h path_time says why) instead of 1 / f at x alone
  // (false: eq. (5), with SolverTuning::upwind_node). It removes most of the f1 and f2 maps'
  // spurious minima but costs more solve time than issue 14's budget of 3x the euclidean solve
  // allows (figures: tools/bench/README.md, "Roughness"), so it is off by default until it is
  // cheaper.
  bool path_quadrature = false;
  // Called with the fraction of the surface's vertices accepted so far, about every 1/200 of
  // them, from the thread that solves (empty: none). For progress bars; it must not throw.
  std::function<void(double accepted_fraction)> progress;
  SolverTuning detail;
};

// The options the TI solver gathers its rows with (options.neighbourhood without the distances,
// which the march never reads): rows gathered elsewhere for the given-rows constructor below, with
// the speed field's normals, are the solver's own only with these.
NeighbourhoodOptions solver_row_options(const SolverOptions& options);

struct SolveStats {
  double h_max = 0, h_min = 0;       // neighbourhood radii (eq. 4)
  double gamma = 1;                  // anisotropy ratio f2 / f1 used for the near front
  double mean_near_front_gamma = 1;  // ti: the near-front bound's ratio, mean over vertices
                                     // (gamma with NearFront::global)
  double mean_neighbours = 0;
  int max_neighbours = 0;
  double mean_near_front = 0;      // segments evaluated per update: eq. (5) evaluations a
                                   // reached vertex received before acceptance (its |NF(x)|
                                   // accumulated over the march), mean over vertices
  int max_near_front = 0;          // the same, maximum over vertices
  double preprocess_seconds = 0;   // neighbourhoods and other per-surface work
  double solve_seconds = 0;        // the Dijkstra-shaped main loop
  long long updates = 0;           // eq. (5) evaluations
  long long pruned_updates = 0;    // of those, settled by the f2 lower bound (segment_update.h)
                                   // without the full minimiser: they could not lower u
  double mean_update_region = 0;   // non-accepted vertices re-evaluated per acceptance
  double mean_candidates = 0;      // ti: vertices per candidate set C_jk
  long front_segments = 0;         // ti: AF segments created; ts: AF edges used
  double mean_chords = 0;          // ti: front chords applied per acceptance (front_chords.h)
  long long fallback_accepts = 0;  // ti: vertices accepted with a tentative time that no
                                   // live candidate set held (pockets where fronts met)
  long long rejected_updates = 0;  // ti: of pruned_updates, those settled before any rescaled
                                   // projection by the plain-projection bound (ti.cpp
                                   // cannot_lower)
  long long walk_row_entries = 0;  // ti: row members the near front's walks read
                                   // (SolverTuning::ball_walk reads fewer)
  long long parallel_regions = 0;  // ti: acceptances whose region's updates ran on several
                                   // threads (SolverTuning::parallel_updates)
  long long stalled_regions = 0;   // ti: of those, the ones whose join waited on a worker
                                   // (SolverTuning::serial_after_stall, stall_seconds)
  long long repeated_charges = 0;  // ti: upwind charges settled as repeats
                                   // (SolverTuning::skip_repeated_charges)
};

struct AGMap {
  std::vector<double> distance;   // #V arrival times; +inf where no source reaches
  RowMatrixX3d direction;         // #V x 3 characteristic direction: the unit tangent a at x
                                  // pointing back upwind (toward the source side); 0 at sources
                                  // and unreached vertices
  std::vector<int> source_label;  // #V index into `sources` of the source whose front reached
                                  // the vertex (for the medial axis); -1 where unreached
  SolveStats stats;
};

// Keeps the per-surface precomputation (neighbourhoods, adjacency) so several source sets can be
// solved on one surface (ridges and valleys need a second map). It keeps references to `surface`
// and `speed`, which must outlive it. The constructor throws agmap::Error when the speed field's
// arrays do not have #V rows, its bounds are not 0 < f_min <= f_max < inf, or F indexes outside V.
// ti: NF(x) holds the segments created by accepting a vertex x* with x within gamma * r_{x*} of
// x* along the surface (r_{x*} the reach of x*'s row: its farthest member; the rows follow the
// surface, see ti.cpp collect_region), x's normal within near_front_normal_angle of x*'s; with
// NearFront::local, gamma is x's own factor g_x (ti.cpp local_bounds).
// ts: h is the longest mesh edge.
//
// Precomputed neighbourhoods (the second constructor; ti only). For point clouds (surface.F
// empty) and so that one neighbourhood computation serves curvature fitting and solving. The
// contract on `neighbourhoods`, checked (agmap::Error otherwise) except where said:
//   offsets: #V+1, offsets[0] = 0, non-decreasing, offsets[#V] = index.size();
//   index: each row's neighbour ids in [0, #V), the vertex itself excluded, nearest first (not
//     checked: the march only relies on rows being the vertices within radius[v]);
//   radius: #V, radius[v] >= 0 the radius row v was gathered to (it sets the near-front radius
//     gamma * radius[v]). Left empty, it is filled with each row's largest straight-line
//     distance; h_max / h_min are recomputed from it over the vertices with edges and the
//     non-empty rows (geodesic_neighbourhoods' rule, so its rows give what the first constructor
//     gets);
//   distance and spacing: not read.
// Neighbourhoods should be symmetric-ish balls (all vertices within a radius); asymmetric k-NN
// rows work but may leave pockets the fallback accepts (SolveStats::fallback_accepts).
// The TI march reads no faces: with F empty the normals and tangent frames come from the speed
// field alone (it must have #V rows). options.neighbourhood is ignored. kind == ts with this
// constructor, or ts with F empty, throws agmap::Error (TS needs triangles).
class AGMapSolver {
 public:
  AGMapSolver(const Surface& surface, const SpeedField& speed, const SolverOptions& options = {});
  AGMapSolver(const Surface& surface, const SpeedField& speed, Neighbourhoods neighbourhoods,
              const SolverOptions& options = {});
  ~AGMapSolver();
  AGMapSolver(AGMapSolver&&) noexcept;
  // sources: welded vertex ids (duplicates allowed); throws agmap::Error if empty or out of range.
  AGMap solve(const std::vector<int>& sources) const;
  const Neighbourhoods& neighbourhoods() const;  // empty for ts; its `distance` is left empty

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot form.
AGMap ag_map(const Surface& surface, const SpeedField& speed, const std::vector<int>& sources,
             const SolverOptions& options = {});
// One-shot form with precomputed neighbourhoods (see the second AGMapSolver constructor).
AGMap ag_map(const Surface& surface, const SpeedField& speed, Neighbourhoods neighbourhoods,
             const std::vector<int>& sources, const SolverOptions& options = {});

}  // namespace agmap
