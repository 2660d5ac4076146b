// agmap_distance MESH.obj SOURCE [METRIC]: the AG map of an OBJ's `v`/`f` mesh from one source
// vertex, one value per `v` line as `agmap bake --dump-values` writes them (%.9g, inf where
// unreached), by <agmap/agmap.h>.
#include <agmap/agmap.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: agmap_distance MESH.obj SOURCE [METRIC]\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "agmap_distance: %s: cannot be opened\n", argv[1]);
    return 1;
  }
  std::vector<double> v;
  std::vector<int> f;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      double x, y, z;
      ss >> x >> y >> z;
      v.insert(v.end(), {x, y, z});
    } else if (tag == "f") {
      std::vector<int> ids;
      std::string corner;
      while (ss >> corner) ids.push_back(std::stoi(corner.substr(0, corner.find('/'))) - 1);
      for (size_t k = 2; k < ids.size(); ++k) f.insert(f.end(), {ids[0], ids[k - 1], ids[k]});
    }
  }
  const Eigen::MatrixXd V = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
      v.data(), v.size() / 3, 3);
  const Eigen::MatrixXi F =
      Eigen::Map<Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(f.data(), f.size() / 3, 3);
  agmap::DistanceOptions options;
  if (argc > 3) options.metric = argv[3];
  try {
    for (double u : agmap::distance(V, F, {std::stoi(argv[2])}, options)) {
      if (u < 0)
        std::printf("inf\n");
      else
        std::printf("%.9g\n", u);
    }
  } catch (const agmap::Error& e) {
    std::fprintf(stderr, "agmap_distance: %s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
