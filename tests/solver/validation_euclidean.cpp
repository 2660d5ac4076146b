// Validation of the euclidean map against exact answers: CGAL's exact polyhedral geodesics on a
// real mesh (spot, 2930 vertices), where TI must be no worse than CGAL's heat method, and great
// circles on refined icospheres, where the error must fall with refinement.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "agmap/geometry/reference_geodesic.h"
#include "agmap/mesh/shapes.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "support/accuracy.h"
#include "support/paths.h"

using namespace agmap;
using agmap::test::mean_relative_error;

namespace {

// The solver stage cannot use io/, so a minimal reader of `v` and `f` lines (v, v/vt, v/vt/vn,
// fans for polygons); spot.obj shares positions across its UV seams, so no welding is needed.
Surface read_obj_positions(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::vector<Eigen::RowVector3d> v;
  std::vector<Eigen::RowVector3i> f;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      Eigen::RowVector3d p;
      ss >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (tag == "f") {
      std::vector<int> ids;
      std::string corner;
      while (ss >> corner) ids.push_back(std::stoi(corner.substr(0, corner.find('/'))) - 1);
      for (size_t k = 2; k < ids.size(); ++k) f.emplace_back(ids[0], ids[k - 1], ids[k]);
    }
  }
  Surface s;
  s.V.resize(static_cast<int>(v.size()), 3);
  s.F.resize(static_cast<int>(f.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) s.V.row(i) = v[i];
  for (size_t i = 0; i < f.size(); ++i) s.F.row(i) = f[i];
  return s;
}

}  // namespace

TEST_CASE("validation: euclidean TI on spot is no worse than the heat method against exact geodesics") {
  const Surface spot = read_obj_positions(test::shared_data("meshes/spot/spot.obj"));
  REQUIRE(spot.V.rows() == 2930);
  const int source = 0;
  const std::vector<double> exact = exact_geodesic_distance(spot, {source});
  const double heat = mean_relative_error(heat_method_distance(spot, {source}), exact);
  const double ti = mean_relative_error(ag_map(spot, euclidean_speed(spot), {source}).distance, exact);
  INFO("MRE: TI " << ti << ", heat method " << heat);
  REQUIRE(heat < 0.05);  // the reference itself is sane
  REQUIRE(ti <= heat);
}

TEST_CASE("validation: euclidean TI converges to great circles as the icosphere is refined") {
  std::vector<double> errors;
  for (int level : {3, 4, 5}) {  // 642, 2562, 10242 vertices
    const Surface s = icosphere(level);
    const int source = 0;
    std::vector<double> exact(s.V.rows());
    for (int v = 0; v < s.V.rows(); ++v)
      exact[v] = std::acos(std::clamp(s.V.row(v).dot(s.V.row(source)), -1.0, 1.0));
    errors.push_back(mean_relative_error(ag_map(s, euclidean_speed(s), {source}).distance, exact));
  }
  INFO("MRE at 642, 2562, 10242 vertices: " << errors[0] << ", " << errors[1] << ", " << errors[2]);
  REQUIRE(errors[1] < errors[0]);
  REQUIRE(errors[2] < errors[1]);
  // Each level halves the edge length; a first-order method would cut the error by 2 per level.
  REQUIRE(errors[2] < 0.7 * errors[0]);
}
