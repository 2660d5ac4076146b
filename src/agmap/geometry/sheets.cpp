#include "agmap/geometry/sheets.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <string>

#include "agmap/error.h"

namespace agmap {

SheetReport two_sheet_points(const RowMatrixX3d& points, const RowMatrixX3d& normal,
                             const Neighbourhoods& neighbourhoods, const SheetOptions& options) {
  const int np = static_cast<int>(points.rows());
  if (normal.rows() != np)
    throw Error("two-sheet check: " + std::to_string(normal.rows()) + " normals for " + std::to_string(np) + " points");
  if (static_cast<int>(neighbourhoods.offsets.size()) != np + 1 || static_cast<int>(neighbourhoods.spacing.size()) != np)
    throw Error("two-sheet check: the neighbourhoods do not belong to these points");
  SheetReport out;
  out.two_sheets.assign(np, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 256), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v) {
      const Eigen::RowVector3d p = points.row(v), n = normal.row(v);
      const double near = options.min_distance * neighbourhoods.spacing[v];
      int off = 0;
      for (const int* w = neighbourhoods.begin(v); w != neighbourhoods.end(v) && off < options.min_neighbours; ++w) {
        const Eigen::RowVector3d d = points.row(*w) - p;
        const double len = d.norm();
        if (!(len > near)) continue;
        if (std::abs(d.dot(n)) > options.out_of_plane * len && std::abs(normal.row(*w).dot(n)) > options.parallel) ++off;
      }
      if (off >= options.min_neighbours) out.two_sheets[v] = 1;
    }
  });
  for (char c : out.two_sheets) out.count += c;
  return out;
}

}  // namespace agmap
