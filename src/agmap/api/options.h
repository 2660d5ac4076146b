// The public DistanceOptions and Eigen arguments of <agmap/agmap.h> turned into the stages' plain
// data, checked with one-line messages that name the argument.
#pragma once
#include <string>
#include <vector>

#include "agmap/agmap.h"
#include "agmap/mesh/surface.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/curvature_speed.h"
#include "agmap/speed/speed.h"

namespace agmap::api {

struct Setup {
  Metric metric = Metric::curvature;
  int frame_axis = 0;
  SolverOptions solver;
  CurvatureSpeedOptions curvature;
};

// Throws agmap::Error on an unknown metric, solver or frame axis, or a value out of the CLI's
// range.
Setup setup(const DistanceOptions& options);

// #N x 3 finite positions (name: "V" or "P" in messages).
RowMatrixX3d positions(const Eigen::MatrixXd& X, const char* name);
// #F x 3 indices into #V rows.
RowMatrixX3i triangles(const Eigen::MatrixXi& F, int rows);
// Checked source rows (at least one, each in [0, rows)).
void check_sources(const std::vector<int>& sources, int rows);
// u with +inf (unreached) as -1.
std::vector<double> public_values(std::vector<double> u);

}  // namespace agmap::api
