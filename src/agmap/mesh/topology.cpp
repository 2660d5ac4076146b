// Edge counts come from the undirected face edges in order (mesh/face_edges.h); fans around
// vertices from a union-find over the faces of each vertex.
#include "agmap/mesh/topology.h"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "agmap/mesh/face_edges.h"
#include "agmap/mesh/union_find.h"

namespace agmap {

namespace {

// The vertex count an index list implies (boundary_edges takes none).
int implied_vertex_count(const RowMatrixX3i& F) { return F.size() ? F.maxCoeff() + 1 : 0; }

}  // namespace

std::vector<int> face_components(const RowMatrixX3i& F, int vertex_count, int* count) {
  const int nf = static_cast<int>(F.rows());
  UnionFind uf(vertex_count);
  for (int f = 0; f < nf; ++f) {
    uf.unite(F(f, 0), F(f, 1));
    uf.unite(F(f, 1), F(f, 2));
  }
  std::vector<int> id_of_root(vertex_count, -1), comp(nf);
  int c = 0;
  for (int f = 0; f < nf; ++f) {
    const int r = uf.find(F(f, 0));
    if (id_of_root[r] < 0) id_of_root[r] = c++;
    comp[f] = id_of_root[r];
  }
  if (count) *count = c;
  return comp;
}

std::vector<std::pair<int, int>> boundary_edges(const RowMatrixX3i& F) {
  const std::vector<FaceEdge> e = sorted_face_edges(F, implied_vertex_count(F));
  std::vector<std::pair<int, int>> bnd;
  for_each_edge(e, [&](size_t i, size_t j) {
    if (j - i == 1) bnd.emplace_back(e[i].lo, e[i].hi);
  });
  return bnd;
}

std::vector<std::vector<int>> boundary_loops(const RowMatrixX3i& F, int vertex_count) {
  const std::vector<std::pair<int, int>> bnd = boundary_edges(F);
  // Vertex -> incident boundary edges in compressed rows.
  std::vector<int> offsets(vertex_count + 1, 0);
  for (const auto& be : bnd) ++offsets[be.first + 1], ++offsets[be.second + 1];
  for (int v = 0; v < vertex_count; ++v) offsets[v + 1] += offsets[v];
  std::vector<int> incident(offsets.back()), fill(offsets.begin(), offsets.end() - 1);
  for (int i = 0; i < static_cast<int>(bnd.size()); ++i) {
    incident[fill[bnd[i].first]++] = i;
    incident[fill[bnd[i].second]++] = i;
  }
  std::vector<char> used(bnd.size(), 0);
  std::vector<int> cursor(offsets.begin(), offsets.end() - 1);
  auto next_unused = [&](int v) {
    while (cursor[v] < offsets[v + 1]) {
      const int edge = incident[cursor[v]];
      if (!used[edge]) return edge;
      ++cursor[v];
    }
    return -1;
  };
  std::vector<std::vector<int>> loops;
  for (int start = 0; start < static_cast<int>(bnd.size()); ++start) {
    if (used[start]) continue;
    std::vector<int> loop{bnd[start].first};
    used[start] = 1;
    int v = bnd[start].second;
    while (v != loop.front()) {
      loop.push_back(v);
      const int edge = next_unused(v);
      if (edge < 0) break;  // an open chain (possible only at non-manifold vertices)
      used[edge] = 1;
      v = bnd[edge].first == v ? bnd[edge].second : bnd[edge].first;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

Topology surface_topology(const RowMatrixX3i& F, int vertex_count) {
  Topology t;
  const int nf = static_cast<int>(F.rows());
  face_components(F, vertex_count, &t.components);

  std::vector<char> referenced(vertex_count, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) referenced[F(f, k)] = 1;
  t.isolated_vertices = static_cast<int>(std::count(referenced.begin(), referenced.end(), 0));

  const std::vector<FaceEdge> e = sorted_face_edges(F, vertex_count);
  for_each_edge(e, [&](size_t i, size_t j) {
    if (j - i == 1) ++t.boundary_edges;
    if (j - i > 2) ++t.nonmanifold_edges;
  });
  t.boundary_loops = static_cast<int>(boundary_loops(F, vertex_count).size());

  // Fans: faces around v are joined when they share an edge (v, w). More than one group means the
  // surface is pinched at v (a bowtie).
  std::vector<int> offsets(vertex_count + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++offsets[F(f, k) + 1];
  for (int v = 0; v < vertex_count; ++v) offsets[v + 1] += offsets[v];
  std::vector<int> faces_of(offsets.back()), fill(offsets.begin(), offsets.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) faces_of[fill[F(f, k)]++] = f;

  std::vector<std::pair<int, int>> spokes;  // (other vertex w, slot of the face in v's row)
  for (int v = 0; v < vertex_count; ++v) {
    const int n = offsets[v + 1] - offsets[v];
    if (n <= 1) continue;
    spokes.clear();
    for (int s = 0; s < n; ++s) {
      const int f = faces_of[offsets[v] + s];
      for (int k = 0; k < 3; ++k)
        if (F(f, k) != v) spokes.emplace_back(F(f, k), s);
    }
    std::sort(spokes.begin(), spokes.end());
    UnionFind uf(n);
    for (size_t i = 1; i < spokes.size(); ++i)
      if (spokes[i].first == spokes[i - 1].first) uf.unite(spokes[i].second, spokes[i - 1].second);
    int groups = 0;
    for (int s = 0; s < n; ++s)
      if (uf.find(s) == s) ++groups;
    if (groups > 1) ++t.nonmanifold_vertices;
  }
  return t;
}

}  // namespace agmap
