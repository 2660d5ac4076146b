// <agmap/agmap.h> on meshes: weld -> curvature -> speed -> AGMapSolver, the CLI's bake of one
// mesh (pipeline/bake.cpp) without files; curves from extract/.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "agmap/agmap.h"
#include "agmap/api/options.h"
#include "agmap/extract/isocontour.h"
#include "agmap/extract/path.h"
#include "agmap/geometry/curvature.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/normals.h"
#include "agmap/mesh/weld.h"
#include "agmap/speed/basic.h"
#include "agmap/version.h"

namespace agmap {
namespace {

// A surface welded as the CLI's loader welds it, with the maps between input rows and welded
// vertices.
struct Welded {
  Surface surface;
  std::vector<int> welded_of_input;  // #V: -1 where no kept face uses the row
  std::vector<int> input_of_welded;
};

Welded weld(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double tolerance) {
  const RowMatrixX3d positions = api::positions(V, "V");
  const RowMatrixX3i faces = api::triangles(F, static_cast<int>(V.rows()));
  WeldOptions wo;
  wo.relative_tolerance = tolerance;
  WeldResult w = weld_vertices(positions, faces, wo);
  if (w.surface.F.rows() == 0) throw Error("F: every triangle is degenerate");
  return {std::move(w.surface), std::move(w.welded_of_input), std::move(w.input_of_welded)};
}

std::vector<int> welded_sources(const Welded& w, const std::vector<int>& sources) {
  api::check_sources(sources, static_cast<int>(w.welded_of_input.size()));
  std::vector<int> out;
  for (int s : sources) {
    if (w.welded_of_input[s] < 0)
      throw Error("sources: vertex " + std::to_string(s) + " belongs to no triangle");
    out.push_back(w.welded_of_input[s]);
  }
  return out;
}

// Welded values -> per input row (-1 where unreached or unused).
std::vector<double> per_row(const Welded& w, const std::vector<double>& welded) {
  std::vector<double> u(w.welded_of_input.size(), -1.0);
  for (size_t i = 0; i < u.size(); ++i)
    if (w.welded_of_input[i] >= 0 && std::isfinite(welded[w.welded_of_input[i]]))
      u[i] = welded[w.welded_of_input[i]];
  return u;
}

// Per input row -> welded (the first row merged into each vertex); -1 and non-finite -> +inf.
std::vector<double> per_welded(const Welded& w, const std::vector<double>& u, const char* name) {
  if (u.size() != w.welded_of_input.size())
    throw Error(std::string(name) + ": " + std::to_string(u.size()) + " values for " +
                std::to_string(w.welded_of_input.size()) + " rows of V");
  std::vector<double> out(w.input_of_welded.size());
  for (size_t v = 0; v < out.size(); ++v) {
    const double x = u[w.input_of_welded[v]];
    out[v] = std::isfinite(x) && x >= 0 ? x : std::numeric_limits<double>::infinity();
  }
  return out;
}

RowMatrixX3d welded_directions(const Welded& w, const Eigen::MatrixXd& direction) {
  RowMatrixX3d out = RowMatrixX3d::Zero(static_cast<Eigen::Index>(w.input_of_welded.size()), 3);
  if (direction.size() == 0) return out;  // zero: the tracer descends along -grad u
  if (direction.rows() != static_cast<Eigen::Index>(w.welded_of_input.size()) ||
      direction.cols() != 3)
    throw Error("direction: " + std::to_string(direction.rows()) + " x " +
                std::to_string(direction.cols()) + ", expected " +
                std::to_string(w.welded_of_input.size()) + " x 3 (#V x 3)");
  for (size_t v = 0; v < w.input_of_welded.size(); ++v) {
    const Eigen::RowVector3d d = direction.row(w.input_of_welded[v]);
    if (d.allFinite()) out.row(v) = d;
  }
  return out;
}

SurfaceCurve public_curve(const Curve& c, const Welded* w) {
  SurfaceCurve p;
  p.points.resize(static_cast<Eigen::Index>(c.points.size()), 3);
  for (size_t i = 0; i < c.points.size(); ++i) p.points.row(i) = c.points[i].transpose();
  p.values = c.values;
  p.closed = c.closed;
  p.level = std::isfinite(c.level) ? c.level : 0;
  p.source = c.source >= 0 && w ? w->input_of_welded[c.source] : c.source;
  return p;
}

SurfaceCurve trace(const Welded& w, const std::vector<double>& u, const RowMatrixX3d& direction,
                   int start, double upwind_reach) {
  if (start < 0 || start >= static_cast<int>(w.welded_of_input.size()))
    throw Error("start: vertex " + std::to_string(start) + " is out of range (there are " +
                std::to_string(w.welded_of_input.size()) + " rows, numbered from 0)");
  if (w.welded_of_input[start] < 0)
    throw Error("start: vertex " + std::to_string(start) + " belongs to no triangle");
  PathOptions o;
  o.upwind_reach = upwind_reach;
  MapView view{&u, &direction};
  const PathTracer tracer(w.surface, view, o);
  return public_curve(tracer.trace(w.welded_of_input[start]), &w);
}

std::vector<SurfaceCurve> contours(const Welded& w, const std::vector<double>& u,
                                   const std::vector<double>& levels) {
  if (levels.empty()) throw Error("levels: no level given");
  for (double l : levels)
    if (!std::isfinite(l)) throw Error("levels: must be finite numbers");
  IsocontourOptions o;
  o.levels = levels;
  std::vector<SurfaceCurve> out;
  for (const Curve& c : isocontours(w.surface, u, o)) out.push_back(public_curve(c, nullptr));
  return out;
}

}  // namespace

struct DistanceSolver::Impl {
  Welded welded;
  SpeedField speed;
  std::optional<AGMapSolver> solver;  // refers to welded.surface and speed
  double upwind_reach = 0;            // h_max * gamma, as the pipeline passes to the path tracer
};

DistanceSolver::DistanceSolver(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                               const DistanceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const api::Setup s = api::setup(options);
  Impl& m = *impl_;
  m.welded = weld(V, F, options.weld_tolerance);
  const Surface& surface = m.welded.surface;
  std::optional<Neighbourhoods> rows;  // the TI solver's, when the curvature fit gathered them
  switch (s.metric) {
    case Metric::euclidean:
      m.speed = euclidean_speed(surface);
      break;
    case Metric::l1:
      m.speed = l1_speed(surface, s.frame_axis);
      break;
    case Metric::curvature:
    case Metric::curvature_variation: {
      // One gathering for the jet fit's rows and the TI solver's, cut by the vertex normals the
      // speed takes too, as the CLI's bake does (pipeline/part.cpp bake_mesh).
      CurvatureOptions copt;
      copt.neighbourhood = s.solver.neighbourhood;
      const NeighbourhoodOptions row_options = solver_row_options(s.solver);
      std::vector<signed char> reversed;
      const RowMatrixX3d normals = vertex_normals(surface, &reversed);
      FitAndRows fit =
          fit_with_rows(surface, normals, copt,
                        s.solver.kind == SolverKind::ti ? &row_options : nullptr, &reversed);
      rows = std::move(fit.solver_rows);
      m.speed =
          s.metric == Metric::curvature
              ? curvature_speed(surface, std::move(fit.curvature), normals, s.curvature)
              : curvature_variation_speed(surface, std::move(fit.curvature), normals, s.curvature);
      break;
    }
  }
  if (rows)
    m.solver.emplace(surface, m.speed, std::move(*rows), s.solver);
  else
    m.solver.emplace(surface, m.speed, s.solver);
  double h = 0;
  if (s.solver.kind == SolverKind::ti) {
    for (double r : m.solver->neighbourhoods().radius) h = std::max(h, r);
  } else {
    for (Eigen::Index f = 0; f < surface.F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        h = std::max(
            h, (surface.V.row(surface.F(f, k)) - surface.V.row(surface.F(f, (k + 1) % 3))).norm());
  }
  m.upwind_reach = h * m.speed.anisotropy();
}

DistanceSolver::~DistanceSolver() = default;
DistanceSolver::DistanceSolver(DistanceSolver&&) noexcept = default;
DistanceSolver& DistanceSolver::operator=(DistanceSolver&&) noexcept = default;

int DistanceSolver::rows() const { return static_cast<int>(impl_->welded.welded_of_input.size()); }

std::vector<double> DistanceSolver::solve(const std::vector<int>& sources) const {
  const AGMap map = impl_->solver->solve(welded_sources(impl_->welded, sources));
  return per_row(impl_->welded, map.distance);
}

DistanceMap DistanceSolver::solve_map(const std::vector<int>& sources) const {
  const Welded& w = impl_->welded;
  const AGMap map = impl_->solver->solve(welded_sources(w, sources));
  DistanceMap out;
  out.distance = per_row(w, map.distance);
  out.direction = Eigen::MatrixXd::Zero(rows(), 3);
  for (int i = 0; i < rows(); ++i)
    if (w.welded_of_input[i] >= 0) out.direction.row(i) = map.direction.row(w.welded_of_input[i]);
  out.reached = static_cast<int>(
      std::count_if(out.distance.begin(), out.distance.end(), [](double x) { return x >= 0; }));
  return out;
}

SurfaceCurve DistanceSolver::trace_path(const DistanceMap& map, int start) const {
  const Welded& w = impl_->welded;
  return trace(w, per_welded(w, map.distance, "map.distance"), welded_directions(w, map.direction),
               start, impl_->upwind_reach);
}

std::vector<SurfaceCurve> DistanceSolver::isocontours(const std::vector<double>& u,
                                                      const std::vector<double>& levels) const {
  return contours(impl_->welded, per_welded(impl_->welded, u, "u"), levels);
}

std::vector<double> distance(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const std::vector<int>& sources, const DistanceOptions& options) {
  return DistanceSolver(V, F, options).solve(sources);
}

std::vector<SurfaceCurve> isocontours(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                      const std::vector<double>& u,
                                      const std::vector<double>& levels) {
  const Welded w = weld(V, F, DistanceOptions{}.weld_tolerance);
  return contours(w, per_welded(w, u, "u"), levels);
}

SurfaceCurve trace_path(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                        const std::vector<double>& u, int start, const Eigen::MatrixXd& direction) {
  const Welded w = weld(V, F, DistanceOptions{}.weld_tolerance);
  return trace(w, per_welded(w, u, "u"), welded_directions(w, direction), start, 0);
}

const char* version() { return AGMAP_VERSION; }

}  // namespace agmap
