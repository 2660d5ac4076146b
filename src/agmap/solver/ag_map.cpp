// AGMapSolver: per-surface preprocessing (adjacency, neighbourhoods) and the dispatch to the TI
// or TS march (ti.cpp, ts.cpp).
#include "agmap/solver/ag_map.h"

#include <chrono>
#include <cmath>
#include <string>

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
  double h_edge = 0;  // ts: the longest mesh edge
  double gamma = 1;
  double preprocess_seconds = 0;
};

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check_rows(const char* what, long rows, long nv) {
  if (rows != nv)
    throw Error(std::string("solver: speed field ") + what + " has " + std::to_string(rows) + " rows, the surface " +
                std::to_string(nv) + " vertices");
}

}  // namespace

AGMapSolver::AGMapSolver(const Surface& surface, const SpeedField& speed, const SolverOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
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
  Impl& m = *impl_;
  m.surface = &surface;
  m.speed = &speed;
  m.options = options;
  m.gamma = options.gamma_override > 0 ? options.gamma_override : speed.anisotropy();
  m.adjacency = vertex_adjacency(surface);
  if (options.kind == SolverKind::ti) {
    NeighbourhoodOptions nopt = options.neighbourhood;
    nopt.keep_distance = false;  // the march never reads it; it would be a third of the rows
    m.neighbourhoods = geodesic_neighbourhoods(surface, m.adjacency, nopt);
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
      throw Error("solver: source vertex " + std::to_string(s) + " is out of range (the surface has " +
                  std::to_string(nv) + " vertices)");
  const auto t0 = std::chrono::steady_clock::now();
  AGMap out;
  if (m.options.kind == SolverKind::ti)
    detail::march_ti(*m.surface, *m.speed, m.neighbourhoods, sources, m.gamma, m.options.projection, out);
  else
    detail::march_ts(*m.surface, *m.speed, m.adjacency, m.h_edge, sources, m.gamma, m.options.projection, out);
  SolveStats& st = out.stats;
  st.solve_seconds = seconds_since(t0);
  st.preprocess_seconds = m.preprocess_seconds;
  st.gamma = m.gamma;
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
