#include "agmap/pipeline/parts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "agmap/mesh/topology.h"
#include "agmap/mesh/union_find.h"

namespace agmap {
namespace {

// Part ids numbered by lowest vertex, for the vertices `member` says belong to a part.
Parts number_parts(UnionFind& sets, const std::vector<char>& member) {
  Parts p;
  const int n = static_cast<int>(sets.parent.size());
  p.of_vertex.assign(n, -1);
  std::vector<int> id_of_root(n, -1);
  for (int v = 0; v < n; ++v) {
    if (!member[v]) continue;
    const int r = sets.find(v);
    if (id_of_root[r] < 0) id_of_root[r] = p.count++;
    p.of_vertex[v] = id_of_root[r];
  }
  return p;
}

std::string plural(int n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// "2 of its 3 parts have no source", "it has no source", "its 3 parts all have a source".
std::string parts_phrase(const Coverage& c) {
  if (c.unreached == c.vertices && (c.parts <= 1 || c.parts_without_source == c.parts))
    return c.parts > 1 ? "its " + std::to_string(c.parts) + " parts have no source"
                       : "it has no source";
  if (c.parts < 0) return "some of its parts have no source";
  if (c.parts_without_source == 0) return "no neighbourhood joins them to a source";
  return std::to_string(c.parts_without_source) + " of its " + plural(c.parts, "part", "parts") +
         (c.parts_without_source == 1 ? " has" : " have") + " no source";
}

}  // namespace

Parts mesh_parts(const RowMatrixX3i& F, int vertex_count) {
  UnionFind sets(vertex_count);
  std::vector<char> member(vertex_count, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c) member[F(f, c)] = 1;
    sets.unite(F(f, 0), F(f, 1));
    sets.unite(F(f, 0), F(f, 2));
  }
  return number_parts(sets, member);
}

Parts cloud_parts(const Neighbourhoods& nb) {
  const int n = static_cast<int>(nb.offsets.size()) - 1;
  UnionFind sets(n);
  for (int v = 0; v < n; ++v)
    for (const int* j = nb.begin(v); j != nb.end(v); ++j) sets.unite(v, *j);
  return number_parts(sets, std::vector<char>(sets.parent.size(), 1));
}

int add_part_sources(const Parts& parts, const RowMatrixX3d& V,
                     const std::optional<Eigen::Vector3d>& point, std::vector<int>& sources) {
  std::vector<char> has(parts.count, 0);
  for (int s : sources)
    if (s >= 0 && s < static_cast<int>(parts.of_vertex.size()) && parts.of_vertex[s] >= 0)
      has[parts.of_vertex[s]] = 1;
  std::vector<int> pick(parts.count, -1);
  std::vector<double> best(parts.count, std::numeric_limits<double>::infinity());
  for (int v = 0; v < static_cast<int>(parts.of_vertex.size()); ++v) {
    const int p = parts.of_vertex[v];
    if (p < 0 || has[p]) continue;
    const double d = point ? (V.row(v).transpose() - *point).squaredNorm() : 0.0;
    if (pick[p] < 0 || d < best[p]) pick[p] = v, best[p] = d;
  }
  int added = 0;
  for (int v : pick)
    if (v >= 0) sources.push_back(v), ++added;
  return added;
}

Coverage map_coverage(const std::string& label, const std::vector<double>& distance,
                      const Parts* parts) {
  Coverage c;
  c.label = label;
  c.vertices = static_cast<int>(distance.size());
  for (double u : distance) c.unreached += !std::isfinite(u);
  if (!parts) return c;
  c.parts = parts->count;
  std::vector<char> reached(parts->count, 0);
  for (size_t v = 0; v < distance.size() && v < parts->of_vertex.size(); ++v)
    if (parts->of_vertex[v] >= 0 && std::isfinite(distance[v])) reached[parts->of_vertex[v]] = 1;
  for (char r : reached) c.parts_without_source += !r;
  return c;
}

std::string unreached_warning(const std::vector<Coverage>& surfaces) {
  std::vector<const Coverage*> partial;
  int vertices = 0, unreached = 0;
  for (const Coverage& c : surfaces) {
    vertices += c.vertices;
    unreached += c.unreached;
    if (c.unreached > 0) partial.push_back(&c);
  }
  if (partial.empty()) return {};
  // Only where a part has no source: within a part that has one, another source per part
  // changes nothing.
  const bool sourceless = std::any_of(partial.begin(), partial.end(), [](const Coverage* c) {
    return c->parts < 0 || c->parts_without_source > 0;
  });
  const std::string hint = sourceless ? " (--source-per-part puts one on each)" : "";
  if (partial.size() == 1 && surfaces.size() == 1) {
    const Coverage& c = *partial[0];
    return std::to_string(c.unreached) + " of " + std::to_string(c.vertices) + " vertices of " +
           c.label + " unreached: " + parts_phrase(c) + hint;
  }
  std::string line =
      std::to_string(unreached) + " of " + std::to_string(vertices) + " vertices unreached:";
  for (size_t k = 0; k < partial.size(); ++k) {
    const Coverage& c = *partial[k];
    line += (k ? "; " : " ") + c.label + " (" + std::to_string(c.unreached) + " of " +
            std::to_string(c.vertices) + "): " + parts_phrase(c);
  }
  return line + hint;
}

void warn_unreached(const std::string& file, const std::vector<Coverage>& surfaces,
                    std::vector<std::string>& warnings) {
  const std::string line = unreached_warning(surfaces);
  if (line.empty()) return;
  std::fprintf(stderr, "agmap: warning: %s: %s\n", file.c_str(), line.c_str());
  warnings.push_back(file + ": " + line);
}

}  // namespace agmap
