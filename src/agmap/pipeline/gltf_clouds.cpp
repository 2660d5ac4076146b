#include "agmap/pipeline/gltf_clouds.h"

#include <Eigen/LU>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "agmap/error.h"
#include "agmap/pipeline/bake_points.h"
#include "agmap/pipeline/cloud_curves.h"
#include "agmap/pipeline/curves.h"
#include "agmap/pipeline/report.h"

namespace agmap {
namespace {

std::string mesh_label(const PointPrimitive& pp) {
  const std::string::size_type cut = pp.name.rfind(" primitive ");
  return cut == std::string::npos ? pp.name : pp.name.substr(0, cut);
}

}  // namespace

std::vector<GltfCloud> gltf_clouds(const Asset& asset, PointCloudGrouping grouping,
                                   const std::string& file) {
  const auto& prims = asset.point_primitives;
  std::vector<GltfCloud> clouds;
  for (size_t p = 0; p < prims.size(); ++p) {
    const PointPrimitive& pp = prims[p];
    const bool new_cloud = clouds.empty() || grouping == PointCloudGrouping::primitive ||
                           (grouping == PointCloudGrouping::mesh &&
                            prims[clouds.back().members.back()].mesh != pp.mesh);
    if (new_cloud) {
      clouds.emplace_back();
      clouds.back().name = grouping == PointCloudGrouping::primitive ? pp.name
                           : grouping == PointCloudGrouping::mesh    ? mesh_label(pp) + " POINTS"
                                                                     : "scene POINTS";
      clouds.back().world = grouping == PointCloudGrouping::scene;
    }
    clouds.back().members.push_back(static_cast<int>(p));
  }
  for (GltfCloud& c : clouds) {
    int rows = 0;
    bool normals = true;
    for (int p : c.members) {
      c.first_row.push_back(rows);
      rows += static_cast<int>(prims[p].positions.rows());
      normals = normals && prims[p].normals.rows() == prims[p].positions.rows();
    }
    c.P.resize(rows, 3);
    if (normals) c.N.resize(rows, 3);
    for (size_t k = 0; k < c.members.size(); ++k) {
      const PointPrimitive& pp = prims[c.members[k]];
      const int r0 = c.first_row[k], np = static_cast<int>(pp.positions.rows());
      if (!c.world || pp.instances == 0) {
        c.P.middleRows(r0, np) = pp.positions;
        if (normals) c.N.middleRows(r0, np) = pp.normals;
        continue;
      }
      if (pp.instances > 1)
        throw Error(file + ": " + mesh_label(pp) + " (POINTS) is instanced by " +
                    std::to_string(pp.instances) +
                    " nodes, so one cloud of the scene would hold its points twice: use "
                    "--point-clouds mesh or primitive");
      const Eigen::Matrix3d A = pp.world.topLeftCorner<3, 3>();
      const Eigen::Vector3d t = pp.world.topRightCorner<3, 1>();
      if (!(std::abs(A.determinant()) > 1e-300) || !A.allFinite())
        throw Error(file + ": the node instancing " + mesh_label(pp) +
                    " (POINTS) has a singular transform");
      c.P.middleRows(r0, np) = (pp.positions * A.transpose()).rowwise() + t.transpose();
      if (normals) {
        const Eigen::Matrix3d normal_matrix = A.inverse().transpose();
        for (int i = 0; i < np; ++i) {
          const Eigen::RowVector3d n = (normal_matrix * pp.normals.row(i).transpose()).transpose();
          c.N.row(r0 + i) = n / n.norm();
        }
      }
    }
  }
  return clouds;
}

CloudRow cloud_row(const Asset& asset, const std::vector<GltfCloud>& clouds, long long point) {
  for (size_t c = 0; c < clouds.size(); ++c)
    for (size_t k = 0; k < clouds[c].members.size(); ++k) {
      const PointPrimitive& pp = asset.point_primitives[clouds[c].members[k]];
      const long long local = point - pp.first_point;
      if (local >= 0 && local < pp.positions.rows())
        return {static_cast<int>(c), clouds[c].first_row[k] + static_cast<int>(local)};
    }
  return {};
}

}  // namespace agmap
