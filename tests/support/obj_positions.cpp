#include "support/obj_positions.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include <vector>

namespace agmap::test {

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

}  // namespace agmap::test
