// <agmap/agmap.h> on point clouds: Euclidean neighbourhoods -> normals (given or estimated) ->
// speed -> the TI solver on the points alone, as the CLI bakes a PLY cloud
// (pipeline/bake_points.cpp).
#include <algorithm>
#include <optional>

#include "agmap/agmap.h"
#include "agmap/api/options.h"
#include "agmap/geometry/point_normals.h"
#include "agmap/mesh/point_neighbourhood.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/cloud_speed.h"

namespace agmap {

struct PointDistanceSolver::Impl {
  Surface cloud;  // V only: the TI march reads no faces
  SpeedField speed;
  std::optional<AGMapSolver> solver;  // refers to cloud and speed
};

PointDistanceSolver::PointDistanceSolver(const Eigen::MatrixXd& P, const Eigen::MatrixXd& N,
                                         const DistanceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const api::Setup s = api::setup(options);
  if (s.solver.kind == SolverKind::ts)
    throw Error("solver: ts needs triangles; a point cloud has none");
  Impl& m = *impl_;
  m.cloud.V = api::positions(P, "P");
  const int np = static_cast<int>(P.rows());
  if (np < 3) throw Error("P: a point cloud needs at least 3 points, got " + std::to_string(np));
  RowMatrixX3d normal;
  if (N.size() != 0) {
    if (N.rows() != np || N.cols() != 3)
      throw Error("N: " + std::to_string(N.rows()) + " x " + std::to_string(N.cols()) +
                  " normals for " + std::to_string(np) + " points (expected #P x 3, or none)");
    normal = api::positions(N, "N");
    for (int i = 0; i < np; ++i) {
      const double len = normal.row(i).norm();
      if (!(len > 0)) throw Error("N: row " + std::to_string(i) + " is zero");
      normal.row(i) /= len;
    }
  } else {
    normal = point_normals(m.cloud.V).normal;
  }
  Neighbourhoods nb = point_neighbourhoods(m.cloud.V, solver_row_options(s.solver));
  m.speed = cloud_speed(m.cloud.V, normal, nb, s.metric, s.frame_axis, s.curvature).field;
  m.solver.emplace(m.cloud, m.speed, std::move(nb), s.solver);
}

PointDistanceSolver::~PointDistanceSolver() = default;
PointDistanceSolver::PointDistanceSolver(PointDistanceSolver&&) noexcept = default;
PointDistanceSolver& PointDistanceSolver::operator=(PointDistanceSolver&&) noexcept = default;

int PointDistanceSolver::rows() const { return static_cast<int>(impl_->cloud.V.rows()); }

Eigen::MatrixXd PointDistanceSolver::normals() const { return impl_->speed.normal; }

DistanceMap PointDistanceSolver::solve_map(const std::vector<int>& sources) const {
  api::check_sources(sources, rows());
  const AGMap map = impl_->solver->solve(sources);
  DistanceMap out;
  out.distance = api::public_values(map.distance);
  out.direction = map.direction;
  out.reached = static_cast<int>(
      std::count_if(out.distance.begin(), out.distance.end(), [](double x) { return x >= 0; }));
  return out;
}

std::vector<double> PointDistanceSolver::solve(const std::vector<int>& sources) const {
  api::check_sources(sources, rows());
  return api::public_values(impl_->solver->solve(sources).distance);
}

std::vector<double> distance_points(const Eigen::MatrixXd& P, const std::vector<int>& sources,
                                    const Eigen::MatrixXd& N, const DistanceOptions& options) {
  return PointDistanceSolver(P, N, options).solve(sources);
}

}  // namespace agmap
