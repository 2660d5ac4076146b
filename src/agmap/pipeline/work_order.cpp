#include "agmap/pipeline/work_order.h"

namespace agmap {
namespace {

RowMatrixX3d rows_to_input_order(const RowMatrixX3d& m, const VertexOrder& order) {
  if (m.rows() == 0) return m;
  RowMatrixX3d out(m.rows(), 3);
  for (Eigen::Index v = 0; v < m.rows(); ++v) out.row(v) = m.row(order.new_of_old[v]);
  return out;
}

int to_input_id(int id, const VertexOrder& order) { return id >= 0 ? order.old_of_new[id] : id; }

}  // namespace

VertexOrder work_order(const Surface& surface) {
  if (surface.V.rows() < kMinWorkOrderVertices || order_scatter(surface) <= kMaxWorkOrderScatter)
    return {};
  return spatial_order(surface.V);
}

std::vector<int> to_work_ids(const std::vector<int>& ids, const VertexOrder& order) {
  if (order.empty()) return ids;
  std::vector<int> out(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) out[i] = ids[i] >= 0 ? order.new_of_old[ids[i]] : ids[i];
  return out;
}

void to_input_order(PartBake& baked, const VertexOrder& order) {
  if (order.empty()) return;
  baked.distance = agmap::to_input_order(baked.distance, 1, order);
  baked.direction = rows_to_input_order(baked.direction, order);
  baked.curvature = rows_to_input_order(baked.curvature, order);
  baked.curvature_direction = rows_to_input_order(baked.curvature_direction, order);
  for (int& s : baked.sources) s = to_input_id(s, order);
  for (Curve& c : baked.curves) {
    c.source = to_input_id(c.source, order);
    c.start = to_input_id(c.start, order);
  }
}

}  // namespace agmap
