// CGAL's point set processing stays in this TU: its headers are heavy. The estimation runs on TBB
// (CGAL::Parallel_tag; CMakeLists.txt defines CGAL_LINKED_WITH_TBB for this file only).
#include "agmap/geometry/point_normals.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>

#ifndef CGAL_LINKED_WITH_TBB
#error "point_normals.cpp needs CGAL_LINKED_WITH_TBB (set in CMakeLists.txt) for CGAL::Parallel_tag"
#endif

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "agmap/error.h"
#include "agmap/mesh/point_neighbourhood.h"

namespace agmap {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Item = std::tuple<int, Point, Vector>;  // original index, position, normal
using IndexMap = CGAL::Nth_of_tuple_property_map<0, Item>;
using PointMap = CGAL::Nth_of_tuple_property_map<1, Item>;
using NormalMap = CGAL::Nth_of_tuple_property_map<2, Item>;

Vector unit(const Vector& v) {
  const double len = std::sqrt(v.squared_length());
  return len > 0 && std::isfinite(len) ? v / len : Vector(0, 0, 1);
}

// Hoppe et al.'s Riemannian graph, stored compactly: i ~ j when j is among i's k nearest other
// points and i < j (the rule of CGAL's mst_orient_normals, kept so the trees agree), weight
// 1 - |n_i . n_j| as a float. CSR rows hold both directions. About 8 (k + 1) bytes a point, where
// CGAL's boost adjacency_list took ~1.7 KB a point at k = 18 (bench README, clouds table).
struct RiemannianGraph {
  std::vector<int> offsets;  // #P + 1
  std::vector<int> target;
  std::vector<float> weight;
};

RiemannianGraph riemannian_graph(const RowMatrixX3d& P, const RowMatrixX3d& N, int k) {
  std::vector<std::vector<int>> near = nearest_points(P, k);
  const int np = static_cast<int>(P.rows());
  RiemannianGraph g;
  g.offsets.assign(np + 1, 0);
  for (int i = 0; i < np; ++i)
    for (int j : near[i])
      if (j > i) {
        ++g.offsets[i + 1];
        ++g.offsets[j + 1];
      }
  for (int i = 0; i < np; ++i) g.offsets[i + 1] += g.offsets[i];
  g.target.resize(g.offsets[np]);
  g.weight.resize(g.offsets[np]);
  std::vector<int> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (int i = 0; i < np; ++i) {
    for (int j : near[i]) {
      if (j <= i) continue;
      const float w = static_cast<float>(std::max(0.0, 1.0 - std::abs(N.row(i).dot(N.row(j)))));
      g.target[fill[i]] = j;
      g.weight[fill[i]++] = w;
      g.target[fill[j]] = i;
      g.weight[fill[j]++] = w;
    }
    std::vector<int>().swap(near[i]);  // free the rows as they are used: a lower peak
  }
  return g;
}

// A binary min-heap of point ids keyed by float, with decrease-key (pos[v] = slot or -1): Prim's
// queue in 12 bytes a point. Ties go to the smaller id, so the tree does not depend on the order
// of pushes.
class PrimQueue {
 public:
  explicit PrimQueue(int n) : pos_(n, -1), key_(n, 0.f) {}
  bool empty() const { return heap_.empty(); }
  bool contains(int v) const { return pos_[v] >= 0; }
  float key(int v) const { return key_[v]; }
  void push_or_decrease(int v, float key) {
    key_[v] = key;
    if (pos_[v] < 0) {
      pos_[v] = static_cast<int>(heap_.size());
      heap_.push_back(v);
    }
    up(pos_[v]);
  }
  int pop() {
    const int top = heap_.front();
    pos_[top] = -1;
    const int last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      heap_[0] = last;
      pos_[last] = 0;
      down(0);
    }
    return top;
  }

 private:
  bool less(int a, int b) const { return key_[a] < key_[b] || (key_[a] == key_[b] && a < b); }
  void place(int slot, int v) {
    heap_[slot] = v;
    pos_[v] = slot;
  }
  void up(int slot) {
    const int v = heap_[slot];
    while (slot > 0) {
      const int parent = (slot - 1) / 2;
      if (!less(v, heap_[parent])) break;
      place(slot, heap_[parent]);
      slot = parent;
    }
    place(slot, v);
  }
  void down(int slot) {
    const int v = heap_[slot], n = static_cast<int>(heap_.size());
    for (;;) {
      int child = 2 * slot + 1;
      if (child >= n) break;
      if (child + 1 < n && less(heap_[child + 1], heap_[child])) ++child;
      if (!less(heap_[child], v)) break;
      place(slot, heap_[child]);
      slot = child;
    }
    place(slot, v);
  }
  std::vector<int> heap_, pos_;
  std::vector<float> key_;
};

// One orientation pass (Hoppe et al. 1992, as CGAL's mst_orient_normals documents it): the seed
// is the first point of largest z, its normal turned toward +z; Prim's minimum spanning tree of
// the Riemannian graph grows from it, and each point, as the tree reaches it, takes the side of
// its tree parent (negated where n_parent . n < 0). A point counts as oriented when its parent
// is and the two normals are not perpendicular (CGAL's angle limit pi/2); what the tree never
// reaches is another part. Returns oriented[i].
std::vector<char> orient_part(const RowMatrixX3d& P, RowMatrixX3d& N, int k) {
  const int np = static_cast<int>(P.rows());
  int seed = 0;
  for (int i = 1; i < np; ++i)
    if (P(seed, 2) < P(i, 2)) seed = i;
  if (N(seed, 2) < 0) N.row(seed) = -N.row(seed);
  const RiemannianGraph g = riemannian_graph(P, N, k);
  const double cos_limit = std::cos(M_PI / 2);  // ~6e-17: only exactly perpendicular normals
  std::vector<char> oriented(np, 0), done(np, 0);
  std::vector<int> parent(np, -1);
  PrimQueue queue(np);
  queue.push_or_decrease(seed, 0.f);
  while (!queue.empty()) {
    const int v = queue.pop();
    done[v] = 1;
    if (parent[v] < 0) {
      oriented[v] = 1;  // the seed
    } else {
      const int p = parent[v];
      const double dot = N.row(p).dot(N.row(v));
      if (dot < 0) N.row(v) = -N.row(v);
      oriented[v] = oriented[p] && std::abs(dot) >= cos_limit;
    }
    for (int e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const int w = g.target[e];
      if (done[w]) continue;
      if (!queue.contains(w) || g.weight[e] < queue.key(w)) {
        parent[w] = v;
        queue.push_or_decrease(w, g.weight[e]);
      }
    }
  }
  return oriented;
}
}  // namespace

PointNormals point_normals(const RowMatrixX3d& points, const PointNormalOptions& options) {
  const int np = static_cast<int>(points.rows());
  if (options.neighbors < 3) throw Error("point normals: the neighbour count k must be at least 3");
  if (np < 3)
    throw Error("point normals: a cloud needs at least 3 points, got " + std::to_string(np));
  std::vector<Item> items;
  items.reserve(np);
  for (int i = 0; i < np; ++i) {
    if (!points.row(i).allFinite())
      throw Error("point normals: point " + std::to_string(i) + " is not finite");
    items.emplace_back(i, Point(points(i, 0), points(i, 1), points(i, 2)), Vector(0, 0, 0));
  }
  const unsigned k = static_cast<unsigned>(std::min(options.neighbors, np - 1));
  const auto params = CGAL::parameters::point_map(PointMap()).normal_map(NormalMap());
  // Each point's fit reads only its k nearest points and writes only its own normal, so the
  // parallel estimation gives the same normals whatever the number of threads.
  const bool jet =
      options.estimator == NormalEstimator::jet && k >= 6;  // a degree-2 jet needs 6 points
  if (options.parallel) {
    if (jet)
      CGAL::jet_estimate_normals<CGAL::Parallel_tag>(items, k, params);
    else
      CGAL::pca_estimate_normals<CGAL::Parallel_tag>(items, k, params);
  } else {
    if (jet)
      CGAL::jet_estimate_normals<CGAL::Sequential_tag>(items, k, params);
    else
      CGAL::pca_estimate_normals<CGAL::Sequential_tag>(items, k, params);
  }
  PointNormals out;
  out.normal.resize(np, 3);
  for (const Item& it : items) {
    const Vector n = unit(std::get<2>(it));
    out.normal.row(std::get<0>(it)) << n.x(), n.y(), n.z();
  }
  std::vector<Item>().swap(items);
  if (options.orient) {
    // A pass orients what the tree reaches from its seed; the rest (in input order, as CGAL's
    // mst_orient_normals leaves it) is oriented again as its own part, with its own k-nearest
    // graph, until nothing is left or the rest is too small for a k-nearest graph.
    std::vector<int> rest(np);
    for (int i = 0; i < np; ++i) rest[i] = i;
    while (!rest.empty()) {
      const int left = static_cast<int>(rest.size());
      if (left < static_cast<int>(k) + 1) {
        out.unoriented = left;
        break;
      }
      RowMatrixX3d P(left, 3), N(left, 3);
      for (int i = 0; i < left; ++i) {
        P.row(i) = points.row(rest[i]);
        N.row(i) = out.normal.row(rest[i]);
      }
      const std::vector<char> oriented = orient_part(P, N, static_cast<int>(k));
      ++out.parts;
      std::vector<int> next;
      for (int i = 0; i < left; ++i) {
        out.normal.row(rest[i]) = N.row(i);
        if (!oriented[i]) next.push_back(rest[i]);
      }
      if (static_cast<int>(next.size()) == left) {  // cannot happen: the seed always is oriented
        out.unoriented = left;
        break;
      }
      rest.swap(next);
    }
  }
  return out;
}

int align_curvature(Curvature& c, const RowMatrixX3d& normal) {
  const Eigen::Index nv = c.normal.rows();
  if (normal.rows() != nv)
    throw Error("align curvature: " + std::to_string(normal.rows()) + " normals for " +
                std::to_string(nv) + " vertices");
  int turned = 0;
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (c.normal.row(v).dot(normal.row(v)) >= 0) continue;
    ++turned;
    // n' = -n; k' = -k, so the new k_min is -k_max along the old e2 and e2' = n' x e2 = e1.
    c.normal.row(v) = -c.normal.row(v);
    const Eigen::RowVector3d e1 = c.e1.row(v), e2 = c.e2.row(v);
    c.e1.row(v) = e2;
    c.e2.row(v) = e1;
    const double kmin = c.k_min[v], kmax = c.k_max[v];
    c.k_min[v] = -kmax;
    c.k_max[v] = -kmin;
    const double N11 = c.N(v, 0), N12 = c.N(v, 1), N22 = c.N(v, 2);
    c.N(v, 0) = -N22;  // k'(x e1' + y e2') = -k(y e1 + x e2)
    c.N(v, 1) = -N12;
    c.N(v, 2) = -N11;
    // C'(x, y) = -C(y, x): (a, b, c, d) -> (-d, -c, -b, -a).
    const double a = c.C(v, 0), b = c.C(v, 1), cc = c.C(v, 2), d = c.C(v, 3);
    c.C(v, 0) = -d;
    c.C(v, 1) = -cc;
    c.C(v, 2) = -b;
    c.C(v, 3) = -a;
  }
  return turned;
}

}  // namespace agmap
