#include "agmap/api/options.h"

#include <cmath>
#include <sstream>

#include "agmap/error.h"

namespace agmap::api {
namespace {

std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

void check_range(const char* name, double x, double lo, double hi) {
  if (!std::isfinite(x)) throw Error(std::string(name) + ": must be a finite number");
  if (x < lo || x > hi)
    throw Error(std::string(name) + ": " + number_text(x) + " is out of range (must be " +
                number_text(lo) + " to " + number_text(hi) + ")");
}

}  // namespace

Setup setup(const DistanceOptions& o) {
  Setup s;
  s.metric = parse_metric(o.metric);
  if (o.frame_axis != 'x' && o.frame_axis != 'y' && o.frame_axis != 'z')
    throw Error(std::string("frame_axis: '") + o.frame_axis + "' is not one of x, y, z");
  s.frame_axis = o.frame_axis - 'x';
  if (o.solver == "ti")
    s.solver.kind = SolverKind::ti;
  else if (o.solver == "ts")
    s.solver.kind = SolverKind::ts;
  else
    throw Error("solver: '" + o.solver + "' is not one of ti, ts");
  if (o.B) check_range("B", *o.B, 0, 1e6);
  if (o.anisotropy) check_range("anisotropy", *o.anisotropy, 1, 1000);
  if (!(o.sigma > 0) || !std::isfinite(o.sigma)) throw Error("sigma: must be positive");
  if (o.neighbors < 3) throw Error("neighbors: must be at least 3");
  if (!(o.weld_tolerance >= 0) || !std::isfinite(o.weld_tolerance))
    throw Error("weld_tolerance: must be >= 0");
  // As the CLI's bake sets them (pipeline/bake.cpp).
  s.solver.neighbourhood.sigma = o.sigma;
  s.solver.neighbourhood.target_count = o.neighbors;
  s.solver.neighbourhood.per_vertex = !o.global_h;
  s.solver.front_chords = o.front_chords;
  s.curvature.B = o.B;
  s.curvature.anisotropy = o.anisotropy;
  return s;
}

RowMatrixX3d positions(const Eigen::MatrixXd& X, const char* name) {
  if (X.cols() != 3)
    throw Error(std::string(name) + ": " + std::to_string(X.cols()) + " columns, expected 3 (#" +
                name + " x 3 positions)");
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    if (!X.row(i).allFinite())
      throw Error(std::string(name) + ": row " + std::to_string(i) + " is not finite");
  return X;
}

RowMatrixX3i triangles(const Eigen::MatrixXi& F, int rows) {
  if (F.cols() != 3)
    throw Error("F: " + std::to_string(F.cols()) + " columns, expected 3 (#F x 3 triangles)");
  if (F.rows() == 0) throw Error("F: no triangles");
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= rows)
        throw Error("F: triangle " + std::to_string(f) + " refers to vertex " +
                    std::to_string(F(f, k)) + " (V has " + std::to_string(rows) + " rows)");
  return F;
}

void check_sources(const std::vector<int>& sources, int rows) {
  if (sources.empty()) throw Error("sources: no source vertex given");
  for (int s : sources)
    if (s < 0 || s >= rows)
      throw Error("sources: vertex " + std::to_string(s) + " is out of range (there are " +
                  std::to_string(rows) + " rows, numbered from 0)");
}

std::vector<double> public_values(std::vector<double> u) {
  for (double& x : u)
    if (!std::isfinite(x)) x = -1;
  return u;
}

}  // namespace agmap::api
