#include "agmap/pipeline/gltf_clouds.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include <Eigen/LU>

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

std::vector<GltfCloud> gltf_clouds(const Asset& asset, PointCloudGrouping grouping, const std::string& file) {
  const auto& prims = asset.point_primitives;
  std::vector<GltfCloud> clouds;
  for (size_t p = 0; p < prims.size(); ++p) {
    const PointPrimitive& pp = prims[p];
    const bool new_cloud = clouds.empty() || grouping == PointCloudGrouping::primitive ||
                           (grouping == PointCloudGrouping::mesh && prims[clouds.back().members.back()].mesh != pp.mesh);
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
        throw Error(file + ": " + mesh_label(pp) + " (POINTS) is instanced by " + std::to_string(pp.instances) +
                    " nodes, so one cloud of the scene would hold its points twice: use --point-clouds mesh or primitive");
      const Eigen::Matrix3d A = pp.world.topLeftCorner<3, 3>();
      const Eigen::Vector3d t = pp.world.topRightCorner<3, 1>();
      if (!(std::abs(A.determinant()) > 1e-300) || !A.allFinite())
        throw Error(file + ": the node instancing " + mesh_label(pp) + " (POINTS) has a singular transform");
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

GltfCloudsBake bake_gltf_clouds(const BakeSettings& settings, const Asset& asset, const std::vector<GltfCloud>& clouds,
                                const std::vector<std::vector<int>>& sources,
                                const std::vector<std::vector<int>>& path_queries, const ProgressCallback& progress) {
  GltfCloudsBake out;
  out.seconds.clouds = true;  // a cloud bake reports its cloud stages, solved or not
  const auto& prims = asset.point_primitives;
  // Ridges and valleys are meshes' alone (cloud_curves.h): a cloud gets the other kinds.
  BakeSettings cloud_settings = settings;
  cloud_settings.ridges = cloud_settings.valleys = false;
  const bool curves = wants_curves(cloud_settings);
  bool skipped_features = false;
  out.outputs.resize(prims.size());
  std::vector<std::vector<double>> per_prim(prims.size());
  for (size_t p = 0; p < prims.size(); ++p) {
    out.outputs[p].point_primitive = static_cast<int>(p);
    per_prim[p].assign(prims[p].positions.rows(), std::numeric_limits<double>::infinity());
  }
  int points = 0;
  double h = 0;
  for (size_t c = 0; c < clouds.size(); ++c) {
    const GltfCloud& cloud = clouds[c];
    nlohmann::json mj;
    const std::string label = "cloud '" + cloud.name + "'";
    size_t source_count = sources[c].size();
    if (!sources[c].empty() || settings.source_per_part) {
      skipped_features = skipped_features || settings.ridges || settings.valleys;
      if (progress) progress("solve", 0.1 + 0.8 * c / clouds.size());
      const CloudMap m = cloud_ag_map(cloud.P, cloud.N, sources[c], settings, settings.input + " (" + cloud.name + ")");
      out.seconds += m.seconds;
      out.two_sheet_points += m.two_sheet_points;
      points += static_cast<int>(cloud.P.rows());
      h = std::max(h, m.map.stats.h_max);
      mj = m.report;
      source_count = m.sources.size();
      out.coverage.push_back(map_coverage(label, m.map.distance, &m.parts));
      if (curves) {
        if (progress) progress("curves", 0.1 + 0.8 * (c + 0.5) / clouds.size());
        const auto t_curves = std::chrono::steady_clock::now();
        const std::vector<int> none;
        const std::vector<Curve> made =
            cloud_curves(cloud_settings, cloud.P, m, m.sources, c < path_queries.size() ? path_queries[c] : none, mj["curves"]);
        // The curves' frame is the cloud's: world clouds' curves are roots of the scene, mesh-local
        // ones (--point-clouds mesh or primitive, one glTF mesh each) children of the mesh's nodes.
        PointCurves pc;
        pc.mesh = cloud.world ? -1 : prims[cloud.members.front()].mesh;
        pc.node_extras = {{"agmap", {{"cloud", c}, {"cloud_name", cloud.name}}}};
        nlohmann::json doc = {{"curves", nlohmann::json::array()}};
        collect_curves(made, -1, cloud.name, pc.curves, doc);
        nlohmann::json primitives = nlohmann::json::array();
        for (int p : cloud.members) primitives.push_back({{"mesh", prims[p].mesh}, {"primitive", prims[p].primitive}});
        // "source" and "start" in the input numbering (triangle vertices, then points), as
        // --source-vertex and --path-from take them, rather than the cloud's rows.
        auto input_number = [&](int row) {
          size_t k = 0;
          while (k + 1 < cloud.members.size() && cloud.first_row[k + 1] <= row) ++k;
          return static_cast<long long>(asset.input_vertex_count) + prims[cloud.members[k]].first_point + row -
                 cloud.first_row[k];
        };
        for (nlohmann::json& j : doc["curves"]) {
          for (const char* key : {"source", "start"})
            if (j.contains(key)) j[key] = input_number(j[key].get<int>());
          j.erase("mesh");
          j.erase("mesh_name");
          j["cloud"] = c;
          j["cloud_name"] = cloud.name;
          j["coordinates"] = cloud.world ? "world" : "mesh-local";
          j["primitives"] = primitives;
          out.curves_json.push_back(std::move(j));
        }
        out.curves.push_back(std::move(pc));
        out.seconds.extract += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_curves).count();
      }
      for (size_t k = 0; k < cloud.members.size(); ++k) {
        const int p = cloud.members[k];
        const PointPrimitive& pp = prims[p];
        const int r0 = cloud.first_row[k], np = static_cast<int>(pp.positions.rows());
        std::copy(m.map.distance.begin() + r0, m.map.distance.begin() + r0 + np, per_prim[p].begin());
        PointOutputs& po = out.outputs[p];
        if (settings.write_curvature) {
          VertexAttribute kmin{"_AG_KMIN", 1, false, {}}, kmax{"_AG_KMAX", 1, false, {}};
          for (int i = 0; i < np; ++i)
            kmin.values.push_back(m.curvature(r0 + i, 0)), kmax.values.push_back(m.curvature(r0 + i, 1));
          po.attributes.push_back(std::move(kmin));
          po.attributes.push_back(std::move(kmax));
        }
        if (settings.direction_attribute) {
          // Back into the primitive's own frame: a direction d in the world is A d_local.
          const bool moved = cloud.world && pp.instances > 0;
          const Eigen::Matrix3d back = moved ? Eigen::Matrix3d(pp.world.topLeftCorner<3, 3>().inverse())
                                             : Eigen::Matrix3d::Identity();
          VertexAttribute dir{"_AG_DIRECTION", 3, false, {}};
          for (int i = 0; i < np; ++i) {
            Eigen::Vector3d d = back * m.map.direction.row(r0 + i).transpose();
            if (moved && d.norm() > 0) d.normalize();
            for (int a = 0; a < 3; ++a) dir.values.push_back(d[a]);
          }
          po.attributes.push_back(std::move(dir));
        }
      }
    } else {
      mj["reached_vertices"] = 0;
      mj["max_distance"] = 0.0;
      out.coverage.push_back(
          map_coverage(label, std::vector<double>(cloud.P.rows(), std::numeric_limits<double>::infinity()), nullptr));
    }
    mj["kind"] = "points";
    mj["cloud"] = c;
    mj["name"] = cloud.name;
    mj["coordinates"] = cloud.world ? "world" : "mesh-local";
    mj["primitives"] = nlohmann::json::array();
    for (int p : cloud.members) mj["primitives"].push_back({{"mesh", prims[p].mesh}, {"primitive", prims[p].primitive}});
    mj["mesh"] = prims[cloud.members.front()].mesh;
    if (cloud.members.size() == 1) mj["primitive"] = prims[cloud.members.front()].primitive;
    mj["vertices"] = cloud.P.rows();
    mj["welded_vertices"] = cloud.P.rows();
    mj["triangles"] = 0;
    mj["sources"] = source_count;
    report_coverage(mj, out.coverage.back());
    out.report.push_back(std::move(mj));
  }
  warn_two_sheets(settings.input, out.two_sheet_points, points, h);
  if (skipped_features)
    std::fprintf(stderr, "agmap: warning: %s: --ridges and --valleys are made on the meshes only, not on POINTS clouds\n",
                 settings.input.c_str());
  for (size_t p = 0; p < prims.size(); ++p) {
    const std::vector<double>& u = per_prim[p];
    VertexAttribute dist{"_AG_DISTANCE", 1, false, u};
    VertexAttribute reach{"_AG_REACHED", 1, true, std::vector<double>(u.size(), 0.0)};
    for (size_t v = 0; v < u.size(); ++v) reach.values[v] = std::isfinite(u[v]) ? 1.0 : 0.0;
    out.outputs[p].attributes.insert(out.outputs[p].attributes.begin(), {std::move(dist), std::move(reach)});
    out.values.insert(out.values.end(), u.begin(), u.end());
  }
  return out;
}

}  // namespace agmap
