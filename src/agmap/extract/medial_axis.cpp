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

// Union-find over graph nodes (path halving): the pieces that contraction and gap closing merge.
struct DisjointSets {
  std::vector<int> root;
  explicit DisjointSets(int n) : root(n) {
    for (int v = 0; v < n; ++v) root[v] = v;
  }
  int find(int v) {
    while (root[v] != v) v = root[v] = root[root[v]];
    return v;
  }
  void join(int a, int b) { root[find(a)] = find(b); }
};

// The graph with every chain shorter than `length` between two junctions (and every closed chain
// that short) contracted to one node at its nodes' mean, repeatedly: where three fronts meet, or
// a branch breaks and restarts beside itself, the detector leaves a tangle of small loops, which
// the skeleton has as one junction.
Graph contract_short_chains(Graph g, double length) {
  for (bool changed = true; changed;) {
    changed = false;
    const int n = static_cast<int>(g.position.size());
    DisjointSets sets(n);
    for (const Branch& b : branches(g)) {
      if (b.length >= length) continue;
      if (!b.closed && (g.degree(b.nodes.front()) < 3 || g.degree(b.nodes.back()) < 3)) continue;
      for (int v : b.nodes) sets.join(v, b.nodes.front());
      changed = true;
    }
    if (!changed) break;
    Graph out;
    std::vector<int> id(n, -1), members(n, 0);
    std::vector<Eigen::Vector3d> sum(n, Eigen::Vector3d::Zero());
    std::vector<double> value(n, 0.0);
    for (int v = 0; v < n; ++v) {
      if (g.degree(v) == 0) continue;
      const int r = sets.find(v);
      sum[r] += g.position[v];
      value[r] += g.value[v];
      ++members[r];
    }
    for (int v = 0; v < n; ++v)
      if (members[v] > 0) id[v] = out.add_node(sum[v] / members[v], value[v] / members[v]);
    std::unordered_map<long long, char> made;
    for (size_t s = 0; s < g.ends.size(); ++s) {
      if (!g.alive[s]) continue;
      int a = id[sets.find(g.ends[s].first)], b = id[sets.find(g.ends[s].second)];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      if (made.emplace(static_cast<long long>(a) * n + b, 1).second) out.add_segment(a, b);
    }
    g = std::move(out);
  }
  return g;
}

// Joins each free end of the graph (a node of degree 1) to the nearest node of another piece
// within `reach` and within half the end's distance u that lies ahead of it (within 60 degrees of
// the direction its branch ends in), the shortest gaps first. The detector leaves gaps of one or
// two edges in a branch (measured on the TI maps of a rectangle); a gap is only bridged where it
// is small against u, the scale at which the two fronts are resolved (on a coarse mesh near the
// source set, woody.obj, wider bridges joined pieces that are not on the skeleton). Nodes of
// one piece are never joined (no loops).
void close_gaps(Graph& g, double reach) {
  const int n = static_cast<int>(g.position.size());
  DisjointSets sets(n);
  for (size_t s = 0; s < g.ends.size(); ++s)
    if (g.alive[s]) sets.join(g.ends[s].first, g.ends[s].second);
  // Nodes by cell of side `reach`: the candidates of a free end are in the 27 cells around it.
  auto cell = [&](const Eigen::Vector3d& p, int dx, int dy, int dz) {
    const long long x = static_cast<long long>(std::floor(p.x() / reach)) + dx;
    const long long y = static_cast<long long>(std::floor(p.y() / reach)) + dy;
    const long long z = static_cast<long long>(std::floor(p.z() / reach)) + dz;
    return (x * 73856093) ^ (y * 19349663) ^ (z * 83492791);
  };
  std::unordered_map<long long, std::vector<int>> cells;
  for (int v = 0; v < n; ++v)
    if (g.degree(v) > 0) cells[cell(g.position[v], 0, 0, 0)].push_back(v);
  struct Gap {
    double length;
    int from, to;
  };
  std::vector<Gap> gaps;
  for (int a = 0; a < n; ++a) {
    if (g.degree(a) != 1) continue;
    // The direction the branch ends in: from a node about two edges back along it.
    int at = a, seg = -1;
    for (int s : g.segments[a])
      if (g.alive[s]) seg = s;
    for (int steps = 0; steps < 4 && seg >= 0; ++steps) {
      at = g.other(seg, at);
      if (g.degree(at) != 2) break;
      int next = -1;
      for (int s : g.segments[at])
        if (g.alive[s] && s != seg) next = s;
      seg = next;
    }
    const Eigen::Vector3d back = g.position[a] - g.position[at];
    if (!(back.norm() > 0)) continue;  // no direction to continue in
    const Eigen::Vector3d tangent = back / back.norm();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells.find(cell(g.position[a], dx, dy, dz));
          if (it == cells.end()) continue;
          for (int b : it->second) {
            if (sets.find(b) == sets.find(a)) continue;
            const Eigen::Vector3d gap = g.position[b] - g.position[a];
            const double length = gap.norm();
            if (length > std::min(reach, 0.5 * g.value[a]) || gap.dot(tangent) < 0.5 * length)
              continue;
            gaps.push_back({length, a, b});
          }
        }
  }
  std::sort(gaps.begin(), gaps.end(), [](const Gap& x, const Gap& y) {
    return x.length != y.length ? x.length < y.length
                                : std::make_pair(x.from, x.to) < std::make_pair(y.from, y.to);
  });
  std::vector<char> joined(n, 0);
  for (const Gap& gap : gaps) {
    if (joined[gap.from] || sets.find(gap.from) == sets.find(gap.to)) continue;
    g.add_segment(gap.from, gap.to);
    joined[gap.from] = 1;
    if (g.degree(gap.to) == 2) joined[gap.to] = 1;  // a free end joined by another's gap
    sets.join(gap.from, gap.to);
  }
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
  const double edge_length = mean_edge_length(surface, adjacency);
  const double prune_length = options.prune_length >= 0 ? options.prune_length : 3 * edge_length;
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

  // A vertex where the two fronts arrived at once: the TI solver's update there spans segments of
  // both fronts, so its direction lies between theirs (on a right angle's bisector about 45 degrees
  // from each), close enough to both neighbours that no edge at it jumps, while two of its
  // neighbours' directions do jump. The axis passes through the vertex itself; without it the
  // bisector breaks into pieces wherever such vertices lie (every second to fourth one there).
  // Only neighbours within u / 2 count: nearer the source set than two ring widths the two
  // directions are not resolved (on coarse meshes, woody.obj, such vertices were off the axis).
  std::vector<char> shock(nv, 0);
  if (options.criterion == MedialCriterion::direction_angle) {
    std::vector<int> close;
    for (int v = 0; v < nv; ++v) {
      if (is_source[v] || !std::isfinite(u[v]) || label[v] < 0) continue;
      close.clear();
      for (const int* w = adjacency.begin(v); w != adjacency.end(v); ++w)
        if (std::isfinite(u[*w]) && label[*w] >= 0 && !is_source[*w] &&
            direction.row(v).dot(direction.row(*w)) >= cos_min &&
            (surface.V.row(*w) - surface.V.row(v)).norm() <= 0.5 * u[v])
          close.push_back(*w);
      for (size_t a = 0; a < close.size() && !shock[v]; ++a)
        for (size_t b = a + 1; b < close.size() && !shock[v]; ++b)
          shock[v] = jumps(close[a], close[b]);  // as an edge would: labels and angle
    }
  }

  Graph g;
  std::unordered_map<long long, int> node_of_edge;
  std::unordered_map<int, int> node_of_vertex;
  auto vertex_node = [&](int v) {
    auto it = node_of_vertex.find(v);
    if (it != node_of_vertex.end()) return it->second;
    const int id = g.add_node(surface.V.row(v).transpose(), u[v]);
    node_of_vertex.emplace(v, id);
    return id;
  };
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
  // A triangle joins the places the axis crosses it: its jump edges and its shock corners. Two
  // are joined straight (a shock corner's segment to a neighbouring one is made by both
  // triangles of their edge, once); one jump edge alone is a branch end, joined to the centre;
  // a shock corner alone says only that the axis passes through that corner.
  std::unordered_map<long long, char> made;  // segments between two nodes, keyed by the pair
  auto segment = [&](int a, int b) {
    const long long key = a < b ? (long long)a * (1LL << 32) + b : (long long)b * (1LL << 32) + a;
    if (made.emplace(key, 1).second) g.add_segment(a, b);
  };
  for (int f = 0; f < surface.F.rows(); ++f) {
    int jump_nodes[6], n = 0, edges = 0;
    for (int k = 0; k < 3; ++k) {
      const int i = surface.F(f, k), j = surface.F(f, (k + 1) % 3);
      if (jumps(i, j)) jump_nodes[n++] = edge_node(i, j), ++edges;
    }
    for (int k = 0; k < 3; ++k)
      if (shock[surface.F(f, k)]) jump_nodes[n++] = vertex_node(surface.F(f, k));
    if (n == 2) {
      segment(jump_nodes[0], jump_nodes[1]);
    } else if (n == 1 && edges == 0) {
      continue;
    } else if (n >= 1) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      double value = 0;
      for (int k = 0; k < 3; ++k) {
        centre += surface.V.row(surface.F(f, k)).transpose() / 3;
        value += u[surface.F(f, k)] / 3;
      }
      const int c = g.add_node(centre, value);
      for (int k = 0; k < n; ++k) segment(jump_nodes[k], c);
    }
  }

  // Pruning: spurs, repeatedly (removing one can turn its junction into a plain chain node and
  // expose a spur of the spur); then the gaps are closed (the short dangling ends at a gap are gone
  // by then), spurs pruned again (a joined junction may expose more), and short isolated pieces go.
  auto prune_spurs = [&] {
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
  };
  g = contract_short_chains(std::move(g), prune_length);
  prune_spurs();
  close_gaps(g, 2.5 * edge_length);
  prune_spurs();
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
