// Building the corner arrays the rasteriser reads.
#include "agmap/bake/texture.h"

#include <string>

#include "agmap/error.h"

namespace agmap {

UVTriangles uv_triangles(const RowMatrixX3i& F, const Eigen::MatrixX2d& corner_uv,
                         const std::vector<double>& vertex_value) {
  if (corner_uv.rows() != 3 * F.rows())
    throw Error("uv_triangles: " + std::to_string(corner_uv.rows()) + " corner UVs for " +
                std::to_string(F.rows()) + " faces (need 3 per face)");
  UVTriangles out;
  out.uv = corner_uv;
  out.value.resize(3 * static_cast<size_t>(F.rows()));
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (v < 0 || static_cast<size_t>(v) >= vertex_value.size())
        throw Error("uv_triangles: face " + std::to_string(f) + " names vertex " +
                    std::to_string(v) + " but the map has " + std::to_string(vertex_value.size()) +
                    " values");
      out.value[3 * static_cast<size_t>(f) + k] = vertex_value[v];
    }
  return out;
}

void append_uv_triangles(UVTriangles& into, const UVTriangles& more) {
  if (static_cast<Eigen::Index>(more.value.size()) != more.uv.rows())
    throw Error("append_uv_triangles: " + std::to_string(more.uv.rows()) + " corner UVs but " +
                std::to_string(more.value.size()) + " corner values");
  const Eigen::Index old_rows = into.uv.rows();
  into.uv.conservativeResize(old_rows + more.uv.rows(), 2);
  into.uv.bottomRows(more.uv.rows()) = more.uv;
  into.value.insert(into.value.end(), more.value.begin(), more.value.end());
}

}  // namespace agmap
