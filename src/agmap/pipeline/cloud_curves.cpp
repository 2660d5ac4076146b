#include "agmap/pipeline/cloud_curves.h"

#include <map>

#include "agmap/error.h"
#include "agmap/extract/cloud_triangulation.h"
#include "agmap/pipeline/curves.h"

namespace agmap {

void check_cloud_curves(const BakeSettings& s) {
  if (!wants_curves(s)) return;
  if (s.ridges || s.valleys)
    throw Error(
        s.input +
        ": --ridges and --valleys are not made on point clouds (their seeds need curvature "
        "derivatives along mesh edges); isocontours, offsets, paths and the medial axis are");
  if (is_ply_path(s.output) && s.curves_json.empty())
    throw Error(s.output +
                ": a PLY output holds only the points: add --curves-json PATH to get the curves");
}

std::vector<Curve> cloud_curves(const BakeSettings& s, const RowMatrixX3d& points,
                                const CloudMap& cloud, const std::vector<int>& sources,
                                const std::vector<int>& path_queries, CurveReport& report) {
  // The triangles exist only for extraction: the map was solved on the points, and the curves'
  // points are on these triangles, whose vertices are the cloud's points.
  const CloudTriangulation tri = cloud_triangulation(points, cloud.normal);
  TriangulationReport& t = report.triangulation.emplace();
  t.triangles = tri.surface.F.rows();
  t.boundary_edges = tri.boundary_edges;
  t.filled_holes = tri.filled_holes;
  t.isolated_points = tri.isolated_points;
  SolverOptions unused;  // only ridges and valleys solve again, and clouds refuse them
  return bake_curves(s, tri.surface, cloud.map, sources, path_queries, nullptr, unused, report);
}

void collect_curves(const std::vector<Curve>& curves, int mesh, const std::string& mesh_name,
                    std::vector<CurveSet>& sets, nlohmann::json& doc) {
  std::map<std::string, CurveSet> by_kind;
  for (const Curve& c : curves) {
    CurveSet& set = by_kind[curve_node_name(c.kind)];
    set.node_name = curve_node_name(c.kind);
    set.curves.push_back({c.points, c.values, c.closed});
    doc["curves"].push_back(curve_json(c, mesh, mesh_name));
  }
  for (auto& [name, set] : by_kind) sets.push_back(std::move(set));
}

}  // namespace agmap
