#include "agmap/pipeline/sources.h"

#include <algorithm>
#include <limits>
#include <string>

#include "agmap/error.h"
#include "agmap/extract/sources.h"
#include "agmap/io/attribute.h"
#include "agmap/pipeline/parts.h"

namespace agmap {

WeldedVertex welded_vertex(const Asset& asset, long long input_vertex) {
  WeldedVertex w;
  for (size_t m = 0; m < asset.meshes.size(); ++m) {
    const MeshSurface& mesh = asset.meshes[m];
    const long long local = input_vertex - mesh.first_input_vertex;
    if (local >= 0 && local < static_cast<long long>(mesh.welded_of_input.size())) {
      w.mesh = static_cast<int>(m);
      w.vertex = mesh.welded_of_input[local];
      return w;
    }
  }
  return w;
}

SourceSets resolve_sources(const Asset& asset, const BakeSettings& settings,
                           const std::vector<GltfCloud>* clouds) {
  SourceSets sets;
  sets.per_mesh.resize(asset.meshes.size());
  if (clouds) sets.per_cloud.resize(clouds->size());
  const std::string& file = settings.input;
  long long points = 0;
  if (clouds)
    for (const GltfCloud& c : *clouds) points += c.P.rows();
  for (long long i : settings.source_vertex) {
    if (clouds && i >= asset.input_vertex_count && i < asset.input_vertex_count + points) {
      const CloudRow r = cloud_row(asset, *clouds, i - asset.input_vertex_count);
      sets.per_cloud[r.cloud].push_back(r.row);
      continue;
    }
    if (i < 0 || i >= asset.input_vertex_count) {
      if (points > 0)
        throw Error(file + ": --source-vertex " + std::to_string(i) +
                    " is out of range (the asset has " + std::to_string(asset.input_vertex_count) +
                    " triangle vertices, then " + std::to_string(points) +
                    " points, numbered from 0)");
      throw Error(file + ": --source-vertex " + std::to_string(i) +
                  " is out of range (the asset has " + std::to_string(asset.input_vertex_count) +
                  " vertices, numbered from 0)");
    }
    const WeldedVertex w = welded_vertex(asset, i);
    if (w.mesh < 0 || w.vertex < 0)
      throw Error(file + ": --source-vertex " + std::to_string(i) + " belongs to no triangle");
    sets.per_mesh[w.mesh].push_back(w.vertex);
  }
  for (const Eigen::Vector3d& p : settings.source_point) {
    double best = std::numeric_limits<double>::infinity();
    int best_mesh = -1, best_vertex = -1;
    for (size_t m = 0; m < asset.meshes.size(); ++m) {
      const Surface& s = asset.meshes[m].surface;
      std::vector<char> used(s.V.rows(), 0);
      for (int f = 0; f < s.F.rows(); ++f)
        for (int c = 0; c < 3; ++c) used[s.F(f, c)] = 1;
      for (int v = 0; v < s.V.rows(); ++v) {
        if (!used[v]) continue;
        const double d = (s.V.row(v).transpose() - p).squaredNorm();
        if (d < best) {
          best = d;
          best_mesh = static_cast<int>(m);
          best_vertex = v;
        }
      }
    }
    int best_cloud = -1, best_row = -1;
    if (clouds)
      for (size_t c = 0; c < clouds->size(); ++c) {
        const RowMatrixX3d& P = (*clouds)[c].P;
        if (P.rows() == 0) continue;
        Eigen::Index k = 0;
        const double d = (P.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&k);
        if (d < best) best = d, best_cloud = static_cast<int>(c), best_row = static_cast<int>(k);
      }
    if (best_cloud >= 0) {
      sets.per_cloud[best_cloud].push_back(best_row);
      continue;
    }
    if (best_mesh < 0)
      throw Error(file + ": --source-point: the asset has no vertex on a triangle");
    sets.per_mesh[best_mesh].push_back(best_vertex);
  }
  if (settings.source_boundary) {
    bool boundary = false;
    for (size_t m = 0; m < asset.meshes.size(); ++m) {
      const std::vector<int> b = boundary_vertices(asset.meshes[m].surface);
      sets.per_mesh[m].insert(sets.per_mesh[m].end(), b.begin(), b.end());
      boundary = boundary || !b.empty();
    }
    if (!boundary)
      throw Error(file +
                  ": --source-boundary: the surface is closed (it has no boundary vertices)");
  }
  if (!settings.source_attribute.empty()) {
    // On triangle primitives and, with clouds, on POINTS primitives (a painted mask on a scan).
    bool on_meshes = false, on_points = false;
    const auto values = vertex_attribute(asset, settings.source_attribute, &on_meshes);
    std::vector<std::vector<double>> point_values;
    if (clouds) point_values = point_attribute(asset, settings.source_attribute, on_points);
    if (!on_meshes && !on_points)
      throw Error(file + ": --source-attribute " + settings.source_attribute + ": no " +
                  (clouds ? "triangle or POINTS" : "triangle") + " primitive has the attribute");
    bool marked = false;
    for (size_t m = 0; m < asset.meshes.size(); ++m)
      for (size_t i = 0; i < values[m].size(); ++i) {
        const int w = asset.meshes[m].welded_of_input[i];
        if (values[m][i] > 0.5 && w >= 0) {
          sets.per_mesh[m].push_back(w);
          marked = true;
        }
      }
    for (size_t c = 0; clouds && c < clouds->size(); ++c) {
      const GltfCloud& cloud = (*clouds)[c];
      for (size_t k = 0; k < cloud.members.size(); ++k) {
        const std::vector<double>& pv = point_values[cloud.members[k]];
        for (size_t i = 0; i < pv.size(); ++i)
          if (pv[i] > 0.5) {
            sets.per_cloud[c].push_back(cloud.first_row[k] + static_cast<int>(i));
            marked = true;
          }
      }
    }
    if (!marked)
      throw Error(file + ": --source-attribute " + settings.source_attribute +
                  ": no vertex has a value above 0.5");
  }
  if (settings.source_per_part && !settings.as_points) {
    // Clouds get theirs from their neighbourhoods (cloud_ag_map), which are not built yet.
    std::optional<Eigen::Vector3d> point;
    if (!settings.source_point.empty()) point = settings.source_point.front();
    for (size_t m = 0; m < asset.meshes.size(); ++m) {
      const Surface& s = asset.meshes[m].surface;
      add_part_sources(mesh_parts(s.F, static_cast<int>(s.V.rows())), s.V, point, sets.per_mesh[m]);
    }
  }
  bool any = settings.source_per_part;  // every part gets one
  for (auto& list : sets.per_cloud) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    any = any || !list.empty();
  }
  for (auto& list : sets.per_mesh) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    any = any || !list.empty();
  }
  if (!any)
    throw Error(file +
                ": no source vertex: give --source-vertex, --source-point, --source-boundary, "
                "--source-attribute or --source-per-part");
  return sets;
}

PathQueries resolve_path_queries(const Asset& asset, const BakeSettings& settings,
                                 const SourceSets& sources, const std::vector<GltfCloud>& clouds) {
  PathQueries q;
  q.per_mesh.resize(asset.meshes.size());
  q.per_cloud.resize(clouds.size());
  const std::string& file = settings.input;
  long long points = 0;
  for (const GltfCloud& c : clouds) points += c.P.rows();
  for (long long i : settings.path_from) {
    if (i >= asset.input_vertex_count && i < asset.input_vertex_count + points) {
      const CloudRow r = cloud_row(asset, clouds, i - asset.input_vertex_count);
      if (r.cloud < 0 || sources.per_cloud.size() != clouds.size() ||
          sources.per_cloud[r.cloud].empty())
        throw Error(file + ": --path-from " + std::to_string(i) +
                    ": no source lies on its point cloud " +
                    (r.cloud < 0 ? std::string("?") : clouds[r.cloud].name));
      q.per_cloud[r.cloud].push_back(r.row);
      continue;
    }
    const WeldedVertex w = welded_vertex(asset, i);
    if (w.mesh < 0 || w.vertex < 0) {
      if (points > 0)
        throw Error(file + ": --path-from " + std::to_string(i) +
                    " is neither a vertex on a triangle nor a point (the asset has " +
                    std::to_string(asset.input_vertex_count) + " triangle vertices, then " +
                    std::to_string(points) + " points, numbered from 0)");
      throw Error(file + ": --path-from " + std::to_string(i) +
                  " is not a vertex on a triangle (the asset has " +
                  std::to_string(asset.input_vertex_count) + " vertices)");
    }
    if (sources.per_mesh[w.mesh].empty())
      throw Error(file + ": --path-from " + std::to_string(i) + ": no source lies on its mesh " +
                  asset.meshes[w.mesh].name);
    q.per_mesh[w.mesh].push_back(w.vertex);
  }
  return q;
}

}  // namespace agmap
