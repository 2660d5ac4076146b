#include "agmap/extract/medial_axis.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <unordered_map>

#include "agmap/error.h"
#include "agmap/extract/surface_query.h"
#include "agmap/mesh/adjacency.h"

namespace agmap {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Graph {
  std::vector<Eigen::Vector3d> position;
  std::vector<double> value;
  std::vector<std::vector<int>> segments;  // per node: incident segment ids
  std::vector<std::pair<int, int>> ends;   // per segment: its two nodes
  std::vector<char> alive;                 // per segment

  int add_node(const Eigen::Vector3d& p, double u) {
    position.push_back(p);
    value.push_back(u);
    segments.emplace_back();
    return static_cast<int>(position.size()) - 1;
  }
  void add_segment(int a, int b) {
    if (a == b) return;
    ends.emplace_back(a, b);
    alive.push_back(1);
    segments[a].push_back(static_cast<int>(ends.size()) - 1);
    segments[b].push_back(static_cast<int>(ends.size()) - 1);
  }
  int degree(int n) const {
    int d = 0;
    for (int s : segments[n]) d += alive[s];
    return d;
  }
  int other(int s, int n) const { return ends[s].first == n ? ends[s].second : ends[s].first; }
};

struct Branch {
  std::vector<int> nodes;
  std::vector<int> segs;
  bool closed = false;
  double length = 0;
};

// Maximal chains through nodes of degree 2, then the cycles left over.
std::vector<Branch> branches(const Graph& g) {
  std::vector<Branch> out;
  std::vector<char> used(g.ends.size(), 0);
  auto walk = [&](int start, int first) {
    Branch b;
    b.nodes.push_back(start);
    int at = start, seg = first;
    while (seg >= 0 && !used[seg]) {
      used[seg] = 1;
      b.segs.push_back(seg);
      const int next = g.other(seg, at);
      b.length += (g.position[next] - g.position[at]).norm();
      at = next;
      if (at == start) {
        b.closed = true;
        break;
      }
      b.nodes.push_back(at);
      if (g.degree(at) != 2) break;
      int following = -1;
      for (int s : g.segments[at])
        if (g.alive[s] && s != seg) following = s;
      seg = following;
    }
    out.push_back(std::move(b));
  };
  const int n = static_cast<int>(g.position.size());
  for (int v = 0; v < n; ++v)
    if (g.degree(v) != 2)
      for (int s : g.segments[v])
        if (g.alive[s] && !used[s]) walk(v, s);
  for (int s = 0; s < static_cast<int>(g.ends.size()); ++s)
    if (g.alive[s] && !used[s]) walk(g.ends[s].first, s);
  return out;
}

// Shortest path over mesh edges between two source vertices through source vertices only, or
// +inf if it is longer than `limit` (the search stops there: only "farther than" matters).
double separation(const Surface& s, const Adjacency& adjacency, const std::vector<char>& is_source,
                  int from, int to, double limit) {
  if (from == to) return 0;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  std::unordered_map<int, double> distance{{from, 0.0}};
  queue.emplace(0.0, from);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (v == to) return d;
    if (d > distance[v]) continue;
    for (const int* w = adjacency.begin(v); w != adjacency.end(v); ++w) {
      if (!is_source[*w]) continue;
      const double nd = d + (s.V.row(*w) - s.V.row(v)).norm();
      if (nd > limit) continue;
      auto it = distance.find(*w);
      if (it == distance.end() || nd < it->second) {
        distance[*w] = nd;
        queue.emplace(nd, *w);
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

std::vector<Curve> medial_axis(const Surface& surface, const std::vector<double>& u,
                               const RowMatrixX3d& direction, const std::vector<int>& label,
                               const std::vector<int>& sources, const MedialAxisOptions& options) {
  const long long nv = surface.V.rows();
  if (static_cast<long long>(u.size()) != nv || direction.rows() != nv ||
      static_cast<long long>(label.size()) != nv)
    throw Error("medial_axis: the map's arrays (" + std::to_string(u.size()) + " values, " +
                std::to_string(direction.rows()) + " directions, " + std::to_string(label.size()) +
                " labels) do not match " + std::to_string(nv) + " vertices");
  const int n_sources = static_cast<int>(sources.size());
  std::vector<char> is_source(nv, 0);
  for (int s : sources) {
    if (s < 0 || s >= nv)
      throw Error("medial_axis: source vertex " + std::to_string(s) + " out of range");
    is_source[s] = 1;
  }
  for (int l : label)
    if (l < -1 || l >= n_sources)
      throw Error("medial_axis: label " + std::to_string(l) + " is not a source index");

  const Adjacency adjacency = vertex_adjacency(surface);
  const double prune_length =
      options.prune_length >= 0 ? options.prune_length : 3 * mean_edge_length(surface, adjacency);
  const double cos_min = std::cos(options.min_angle_degrees * kPi / 180);
  std::unordered_map<long long, double> separation_cache;  // keyed by the ordered source pair

  auto jumps = [&](int i, int j) {
    if (!std::isfinite(u[i]) || !std::isfinite(u[j]) || label[i] < 0 || label[j] < 0) return false;
    if (label[i] == label[j] || is_source[i] || is_source[j]) return false;
    if (options.criterion == MedialCriterion::direction_angle)
      return direction.row(i).dot(direction.row(j)) < cos_min;
    int a = sources[label[i]], b = sources[label[j]];
    if (a == b) return false;
    if (a > b) std::swap(a, b);
    const double limit = options.separation_ratio * std::max(u[i], u[j]);
    const long long key = a * nv + b;
    auto it = separation_cache.find(key);
    // A cached "farther than a smaller limit" is only reused when it answers this limit too.
    if (it != separation_cache.end() && (std::isfinite(it->second) || it->second > limit))
      return it->second > limit;
    const double d = separation(surface, adjacency, is_source, a, b, limit);
    separation_cache[key] = d;
    return d > limit;
  };

  Graph g;
  std::unordered_map<long long, int> node_of_edge;
  auto edge_node = [&](int i, int j) {
    const long long key = i < j ? i * nv + j : j * nv + i;
    auto it = node_of_edge.find(key);
    if (it != node_of_edge.end()) return it->second;
    if (i > j) std::swap(i, j);
    // Where the fronts meet on x_i + t e: u_i - t W_i.e = u_j + (1 - t) W_j.e (each end's distance
    // continued along its own characteristic).
    const Eigen::Vector3d e = surface.V.row(j) - surface.V.row(i);
    const double wi = direction.row(i).dot(e), wj = direction.row(j).dot(e);
    double t = 0.5;
    if (std::abs(wj - wi) > 1e-12 * e.norm())
      t = std::clamp((u[j] - u[i] + wj) / (wj - wi), 0.0, 1.0);
    const Eigen::Vector3d p = surface.V.row(i).transpose() + t * e;
    const int id = g.add_node(p, (1 - t) * u[i] + t * u[j]);
    node_of_edge.emplace(key, id);
    return id;
  };
  // Skeleton edges only where the map is known: a triangle with an unreached corner gives nothing.
  for (int f = 0; f < surface.F.rows(); ++f) {
    int jump_nodes[3], n = 0;
    for (int k = 0; k < 3; ++k) {
      const int i = surface.F(f, k), j = surface.F(f, (k + 1) % 3);
      if (jumps(i, j)) jump_nodes[n++] = edge_node(i, j);
    }
    if (n == 2) {
      g.add_segment(jump_nodes[0], jump_nodes[1]);
    } else if (n == 1 || n == 3) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      double value = 0;
      for (int k = 0; k < 3; ++k) {
        centre += surface.V.row(surface.F(f, k)).transpose() / 3;
        value += u[surface.F(f, k)] / 3;
      }
      const int c = g.add_node(centre, value);
      for (int k = 0; k < n; ++k) g.add_segment(jump_nodes[k], c);
    }
  }

  // Pruning: spurs first, repeatedly (removing one can turn its junction into a plain chain node
  // and expose a spur of the spur), then short isolated pieces.
  for (bool changed = true; changed;) {
    changed = false;
    // Decided on the degrees at the start of the pass: removing one of two spurs at a junction
    // first would merge the other into a longer chain and save it.
    std::vector<int> degree(g.position.size());
    for (size_t n = 0; n < degree.size(); ++n) degree[n] = g.degree(static_cast<int>(n));
    std::vector<int> remove;
    for (const Branch& b : branches(g)) {
      if (b.closed) continue;
      const int d0 = degree[b.nodes.front()], d1 = degree[b.nodes.back()];
      const bool spur = (d0 == 1 && d1 >= 3) || (d1 == 1 && d0 >= 3);
      if (!spur) continue;
      const double junction_u = g.value[d0 >= 3 ? b.nodes.front() : b.nodes.back()];
      if (b.length < std::max(prune_length, options.prune_radius_ratio * junction_u)) {
        remove.insert(remove.end(), b.segs.begin(), b.segs.end());
        changed = true;
      }
    }
    for (int seg : remove) g.alive[seg] = 0;
  }
  std::vector<Curve> out;
  for (const Branch& b : branches(g)) {
    if (b.length < prune_length || b.length <= 0) continue;
    Curve c;
    c.kind = CurveKind::medial_axis;
    c.closed = b.closed;
    for (int n : b.nodes) {
      c.points.push_back(g.position[n]);
      c.values.push_back(g.value[n]);
    }
    out.push_back(std::move(c));
  }
  // Branches share their junction nodes exactly; the tolerance only absorbs rounding.
  return join_curves(std::move(out), 1e-9 * std::max(prune_length, 1e-300));
}

}  // namespace agmap
