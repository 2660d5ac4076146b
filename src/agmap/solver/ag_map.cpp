// AGMapSolver: per-surface preprocessing (adjacency, neighbourhoods) and the dispatch to the TI
// or TS march (ti.cpp, ts.cpp).
#include "agmap/solver/ag_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "agmap/error.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/solver/march.h"

namespace agmap {

struct AGMapSolver::Impl {
  const Surface* surface;
  const SpeedField* speed;
  SolverOptions options;
  Adjacency adjacency;
  Neighbourhoods neighbourhoods;
  FrontChords chords;  // ti
  double h_edge = 0;   // ts: the longest mesh edge
  double gamma = 1;
  double preprocess_seconds = 0;
};

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check_rows(const char* what, long rows, long nv) {
  if (rows != nv)
    throw Error(std::string("solver: speed field ") + what + " has " + std::to_string(rows) +
                " rows, the surface " + std::to_string(nv) + " vertices");
}

}  // namespace

namespace {

// The chords the options ask for: none with front_chords off.
FrontChordOptions chord_options(const SolverOptions& options) {
  FrontChordOptions chords = options.detail.chords;
  if (!options.front_chords) chords.clearance = 0;
  return chords;
}

void check_speed(const Surface& surface, const SpeedField& speed) {
  const long nv = long(surface.V.rows());
  for (int f = 0; f < surface.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (surface.F(f, c) < 0 || surface.F(f, c) >= nv)
        throw Error("solver: face " + std::to_string(f) + " indexes a vertex outside V");
  check_rows("normal", long(speed.normal.rows()), nv);
  check_rows("e1", long(speed.e1.rows()), nv);
  check_rows("e2", long(speed.e2.rows()), nv);
  if (speed.metric == Metric::curvature) check_rows("N", long(speed.N.rows()), nv);
  if (speed.metric == Metric::curvature_variation) check_rows("C", long(speed.C.rows()), nv);
  if (!(speed.f_min > 0) || !(speed.f_max >= speed.f_min) || !std::isfinite(speed.f_max))
    throw Error("solver: speed bounds must satisfy 0 < f_min <= f_max < inf (eq. 3), got f_min = " +
                std::to_string(speed.f_min) + ", f_max = " + std::to_string(speed.f_max));
}

// The contract of ag_map.h's second constructor.
void check_neighbourhoods(const Surface& surface, Neighbourhoods& nb) {
  const long nv = long(surface.V.rows());
  if (long(nb.offsets.size()) != nv + 1)
    throw Error("solver: neighbourhoods have " + std::to_string(long(nb.offsets.size()) - 1) +
                " rows, the surface " + std::to_string(nv) + " vertices");
  if (nb.offsets[0] != 0 || size_t(nb.offsets[nv]) != nb.index.size())
    throw Error("solver: neighbourhood offsets do not span the index array");
  for (long v = 0; v < nv; ++v) {
    if (nb.offsets[v + 1] < nb.offsets[v])
      throw Error("solver: neighbourhood offsets decrease at row " + std::to_string(v));
    for (int k = nb.offsets[v]; k < nb.offsets[v + 1]; ++k)
      if (nb.index[k] < 0 || nb.index[k] >= nv || nb.index[k] == v)
        throw Error("solver: neighbourhood row " + std::to_string(v) + " holds " +
                    std::to_string(nb.index[k]) + " (out of range or the vertex itself)");
  }
  if (nb.radius.empty()) {
    nb.radius.assign(nv, 0.0);
    for (long v = 0; v < nv; ++v)
      for (int k = nb.offsets[v]; k < nb.offsets[v + 1]; ++k)
        nb.radius[v] =
            std::max(nb.radius[v], (surface.V.row(v) - surface.V.row(nb.index[k])).norm());
  }
  if (long(nb.radius.size()) != nv)
    throw Error("solver: neighbourhood radius has " + std::to_string(nb.radius.size()) +
                " entries, the surface " + std::to_string(nv) + " vertices");
  if (!nb.near_boundary.empty() && long(nb.near_boundary.size()) != nv)
    throw Error("solver: neighbourhood near_boundary has " +
                std::to_string(nb.near_boundary.size()) + " entries, the surface " +
                std::to_string(nv) + " vertices");
  // h_max and h_min by geodesic_neighbourhoods' rule (the first constructor's): over the vertices
  // that have edges (a given row may still be empty there) and over the non-empty rows, which are
  // all a point cloud has.
  std::vector<unsigned char> counted(nv, 0);
  for (int f = 0; f < surface.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = surface.F(f, c), b = surface.F(f, (c + 1) % 3);
      if (a != b) counted[a] = counted[b] = 1;  // an edge, as vertex_adjacency counts them
    }
  double h_max = 0, h_min = std::numeric_limits<double>::infinity();
  for (long v = 0; v < nv; ++v) {
    if (!(nb.radius[v] >= 0) || !std::isfinite(nb.radius[v]))
      throw Error("solver: neighbourhood radius of vertex " + std::to_string(v) +
                  " is not a finite non-negative number");
    if (nb.count(int(v)) == 0 && !counted[v]) continue;
    h_max = std::max(h_max, nb.radius[v]);
    h_min = std::min(h_min, nb.radius[v]);
  }
  nb.h_max = h_max;
  nb.h_min = std::isfinite(h_min) ? h_min : 0.0;
}

}  // namespace

NeighbourhoodOptions solver_row_options(const SolverOptions& options) {
  NeighbourhoodOptions rows = options.neighbourhood;
  rows.keep_distance = false;  // the march never reads it; it would be a third of the rows
  return rows;
}

AGMapSolver::AGMapSolver(const Surface& surface, const SpeedField& speed,
                         Neighbourhoods neighbourhoods, const SolverOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.kind != SolverKind::ti)
    throw Error(
        "solver: precomputed neighbourhoods are for the TI solver; TS needs the mesh's triangles");
  check_speed(surface, speed);
  check_neighbourhoods(surface, neighbourhoods);
  Impl& m = *impl_;
  m.surface = &surface;
  m.speed = &speed;
  m.options = options;
  m.gamma = options.detail.gamma_override > 0 ? options.detail.gamma_override : speed.anisotropy();
  m.neighbourhoods = std::move(neighbourhoods);
  m.chords = front_chords(surface, m.neighbourhoods, chord_options(options), &speed.normal);
  m.preprocess_seconds = seconds_since(t0);
}

AGMapSolver::AGMapSolver(const Surface& surface, const SpeedField& speed,
                         const SolverOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  const long nv = long(surface.V.rows());
  check_speed(surface, speed);
  if (options.kind == SolverKind::ts && surface.F.rows() == 0 && nv > 0)
    throw Error(
        "solver: the TS solver needs triangles; the surface has none (use ti for point clouds)");
  Impl& m = *impl_;
  m.surface = &surface;
  m.speed = &speed;
  m.options = options;
  m.gamma = options.detail.gamma_override > 0 ? options.detail.gamma_override : speed.anisotropy();
  m.adjacency = vertex_adjacency(surface);
  if (options.kind == SolverKind::ti) {
    const NeighbourhoodOptions nopt = solver_row_options(options);
    // The speed field's normals shape the rows (neighbourhood.h): rows stop at the boundary and
    // where the surface bends, for every speed. Anisotropic speeds used to keep eq. (4)'s plain
    // balls, because shrunken rows gave the f1 map local minima; the minima came from the near
    // front reaching through the surface instead (ti.cpp collect_region), and with the near front
    // kept on the surface the cut rows are what the f1 map needs (tools/bench/README.md).
    m.neighbourhoods = geodesic_neighbourhoods(surface, m.adjacency, nopt, &speed.normal);
    m.chords = front_chords(surface, m.neighbourhoods, chord_options(options), &speed.normal);
  } else {
    for (int v = 0; v < nv; ++v)
      for (const int* w = m.adjacency.begin(v); w != m.adjacency.end(v); ++w)
        m.h_edge = std::max(m.h_edge, (surface.V.row(v) - surface.V.row(*w)).norm());
  }
  m.preprocess_seconds = seconds_since(t0);
}

AGMapSolver::~AGMapSolver() = default;
AGMapSolver::AGMapSolver(AGMapSolver&&) noexcept = default;

const Neighbourhoods& AGMapSolver::neighbourhoods() const { return impl_->neighbourhoods; }

AGMap AGMapSolver::solve(const std::vector<int>& sources) const {
  const Impl& m = *impl_;
  const long nv = long(m.surface->V.rows());
  if (sources.empty()) throw Error("solver: no source vertices given");
  for (int s : sources)
    if (s < 0 || s >= nv)
      throw Error("solver: source vertex " + std::to_string(s) +
                  " is out of range (the surface has " + std::to_string(nv) + " vertices)");
  const auto t0 = std::chrono::steady_clock::now();
  AGMap out;
  if (m.options.kind == SolverKind::ti)
    detail::march_ti(*m.surface, *m.speed, m.neighbourhoods, m.chords, sources, m.gamma, m.options,
                     out);
  else
    detail::march_ts(*m.surface, *m.speed, m.adjacency, m.h_edge, sources, m.gamma, m.options, out);
  SolveStats& st = out.stats;
  st.solve_seconds = seconds_since(t0);
  st.preprocess_seconds = m.preprocess_seconds;
  st.gamma = m.gamma;
  if (m.options.kind == SolverKind::ts) st.mean_near_front_gamma = m.gamma;
  if (m.options.kind == SolverKind::ti) {
    const Neighbourhoods& nb = m.neighbourhoods;
    st.h_max = nb.h_max;
    st.h_min = nb.h_min;
    int mx = 0;
    for (int v = 0; v < nv; ++v) mx = std::max(mx, nb.count(v));
    st.max_neighbours = mx;
    st.mean_neighbours = nv ? double(nb.index.size()) / double(nv) : 0.0;
  } else {
    st.h_max = st.h_min = m.h_edge;
    int mx = 0;
    for (int v = 0; v < nv; ++v) mx = std::max(mx, m.adjacency.count(v));
    st.max_neighbours = mx;
    st.mean_neighbours = nv ? double(m.adjacency.neighbors.size()) / double(nv) : 0.0;
  }
  return out;
}

AGMap ag_map(const Surface& surface, const SpeedField& speed, const std::vector<int>& sources,
             const SolverOptions& options) {
  return AGMapSolver(surface, speed, options).solve(sources);
}

}  // namespace agmap

namespace agmap {

AGMap ag_map(const Surface& surface, const SpeedField& speed, Neighbourhoods neighbourhoods,
             const std::vector<int>& sources, const SolverOptions& options) {
  return AGMapSolver(surface, speed, std::move(neighbourhoods), options).solve(sources);
}

}  // namespace agmap
