// bench normals: point-cloud normal estimation (geometry/point_normals.h) on the bunny's welded
// vertices, CGAL's Sequential_tag against its Parallel_tag on TBB, estimation alone and with the
// (sequential) MST orientation; medians of --repeat runs, ratios to the sequential run of the
// same session.
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "agmap/geometry/point_normals.h"
#include "agmap/io/asset.h"

namespace agmap {

void point_normal_timing(const std::string& data, int repeat) {
  const std::string path = data + "/meshes/stanford-bunny.obj";
  const RowMatrixX3d P = load_asset(path).meshes.at(0).surface.V;
  auto median_seconds = [&](bool parallel, bool orient) {
    std::vector<double> t;
    for (int r = 0; r < repeat; ++r) {
      PointNormalOptions opt;
      opt.parallel = parallel;
      opt.orient = orient;
      const auto t0 = std::chrono::steady_clock::now();
      const PointNormals pn = point_normals(P, opt);
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (pn.normal.rows() != P.rows()) std::fprintf(stderr, "bench normals: wrong row count\n");
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
  };
  std::printf("bunny: %ld points, k = %d, %d TBB threads, median of %d\n\n",
              static_cast<long>(P.rows()), PointNormalOptions().neighbors,
              tbb::info::default_concurrency(), repeat);
  std::printf(
      "| stage | sequential s | parallel s | sequential / parallel |\n|---|---:|---:|---:|\n");
  for (bool orient : {false, true}) {
    const double seq = median_seconds(false, orient), par = median_seconds(true, orient);
    std::printf("| %s | %.3f | %.3f | %.2f |\n",
                orient ? "jet estimation + MST orientation" : "jet estimation", seq, par,
                seq / par);
    std::fflush(stdout);
  }
}

}  // namespace agmap
