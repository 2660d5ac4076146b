#include "agmap/extract/isocontour.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "agmap/error.h"

namespace agmap {
namespace {

// One crossing point per crossed edge, keyed by the edge's sorted endpoints.
struct Node {
  Eigen::Vector3d position;
  int segments[2] = {-1, -1};
  int degree = 0;  // segments at this node; > 2 only at non-manifold edges
};

struct Segment {
  int from, to;  // nodes, oriented so that larger u is to the left
};

long long edge_key(int a, int b, long long nv) { return a < b ? a * nv + b : b * nv + a; }

// Appends `p` unless it repeats the previous point: crossings at a vertex on the level coincide.
void append_distinct(Curve& curve, const Eigen::Vector3d& p, double level) {
  if (!curve.points.empty() && curve.points.back() == p) return;
  curve.points.push_back(p);
  curve.values.push_back(level);
}

}  // namespace

std::vector<double> evenly_spaced_levels(const std::vector<double>& u, int count) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : u)
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  std::vector<double> levels;
  if (count < 1 || !(hi > lo)) return levels;
  for (int k = 1; k <= count; ++k) levels.push_back(lo + (hi - lo) * k / (count + 1));
  return levels;
}

std::vector<Curve> isocontour(const Surface& surface, const std::vector<double>& u, double level,
                              CurveKind kind) {
  const long long nv = surface.V.rows();
  if (static_cast<long long>(u.size()) != nv)
    throw Error("isocontour: " + std::to_string(u.size()) + " values for " + std::to_string(nv) +
                " vertices");
  std::vector<Curve> curves;
  if (!std::isfinite(level)) return curves;

  std::unordered_map<long long, int> node_of_edge;
  std::vector<Node> nodes;
  std::vector<Segment> segments;
  // The crossing of edge (a above, b below): u_a >= level > u_b, so the denominator is nonzero
  // and t in [0, 1); t is computed from the same ordered pair in both triangles.
  auto node = [&](int a, int b) {
    const long long key = edge_key(a, b, nv);
    auto it = node_of_edge.find(key);
    if (it != node_of_edge.end()) return it->second;
    const double t = (level - u[a]) / (u[b] - u[a]);
    Node n;
    n.position =
        surface.V.row(a).transpose() + t * (surface.V.row(b) - surface.V.row(a)).transpose();
    nodes.push_back(n);
    node_of_edge.emplace(key, static_cast<int>(nodes.size()) - 1);
    return static_cast<int>(nodes.size()) - 1;
  };

  for (int f = 0; f < surface.F.rows(); ++f) {
    const int c[3] = {surface.F(f, 0), surface.F(f, 1), surface.F(f, 2)};
    if (!std::isfinite(u[c[0]]) || !std::isfinite(u[c[1]]) || !std::isfinite(u[c[2]])) continue;
    const bool above[3] = {u[c[0]] >= level, u[c[1]] >= level, u[c[2]] >= level};
    const int n_above = above[0] + above[1] + above[2];
    if (n_above == 0 || n_above == 3) continue;
    // The odd corner o differs from the other two; (o, p, q) keeps the face's cyclic order.
    int k = 0;
    for (; k < 3; ++k)
      if (above[k] != above[(k + 1) % 3] && above[k] != above[(k + 2) % 3]) break;
    const int o = c[k], p = c[(k + 1) % 3], q = c[(k + 2) % 3];
    const int on_op = above[k] ? node(o, p) : node(p, o);
    const int on_oq = above[k] ? node(o, q) : node(q, o);
    // With o above, walking from edge op to edge oq keeps o (larger u) on the left.
    Segment s = above[k] ? Segment{on_op, on_oq} : Segment{on_oq, on_op};
    const int id = static_cast<int>(segments.size());
    segments.push_back(s);
    for (int end : {s.from, s.to}) {
      Node& n = nodes[end];
      if (n.degree < 2) n.segments[n.degree] = id;
      ++n.degree;
    }
  }

  // Walk strips: first from nodes that are not interior to a strip (ends, non-manifold nodes),
  // then the remaining cycles. A strip only passes through nodes of degree 2.
  std::vector<char> used(segments.size(), 0);
  auto walk = [&](int start_node, int first_segment) {
    std::vector<int> chain{start_node};
    int at = start_node, seg = first_segment;
    bool closed = false;
    int forward = 0;  // segments walked in their own orientation
    while (seg >= 0 && !used[seg]) {
      used[seg] = 1;
      const Segment& s = segments[seg];
      const int next = s.from == at ? s.to : s.from;
      forward += s.from == at;
      chain.push_back(next);
      at = next;
      if (at == start_node) {
        closed = true;
        break;
      }
      const Node& n = nodes[at];
      if (n.degree != 2) break;
      seg = n.segments[0] == seg ? n.segments[1] : n.segments[0];
    }
    if (closed) chain.pop_back();
    // Orient the strip as most of its segments are (all of them on an oriented manifold).
    if (2 * forward < static_cast<int>(chain.size()) - (closed ? 0 : 1))
      std::reverse(chain.begin(), chain.end());
    Curve curve;
    curve.kind = kind;
    curve.level = level;
    curve.closed = closed;
    for (int id : chain) append_distinct(curve, nodes[id].position, level);
    if (closed && curve.points.size() > 1 && curve.points.front() == curve.points.back()) {
      curve.points.pop_back();
      curve.values.pop_back();
    }
    if (curve.points.size() < 2 || (closed && curve.points.size() < 3)) {
      if (curve.points.size() == 2)
        curve.closed = false;  // a closed strip collapsed to one segment
      else
        return;
    }
    curves.push_back(std::move(curve));
  };
  for (int id = 0; id < static_cast<int>(nodes.size()); ++id) {
    if (nodes[id].degree == 2) continue;
    // Non-manifold nodes keep only two segment slots; strips through the others start from their
    // far ends instead, which still covers every segment once.
    for (int k = 0; k < std::min(nodes[id].degree, 2); ++k)
      if (!used[nodes[id].segments[k]]) walk(id, nodes[id].segments[k]);
  }
  for (int seg = 0; seg < static_cast<int>(segments.size()); ++seg)
    if (!used[seg]) walk(segments[seg].from, seg);
  return curves;
}

std::vector<Curve> isocontours(const Surface& surface, const std::vector<double>& u,
                               const IsocontourOptions& options) {
  if (static_cast<long long>(u.size()) != surface.V.rows())
    throw Error("isocontours: " + std::to_string(u.size()) + " values for " +
                std::to_string(surface.V.rows()) + " vertices");
  const std::vector<double> levels =
      options.levels.empty() ? evenly_spaced_levels(u, options.count) : options.levels;
  std::vector<Curve> out;
  for (double level : levels)
    for (Curve& c : isocontour(surface, u, level, options.kind))
      if (curve_length(c) > 0 && curve_length(c) >= options.min_length) out.push_back(std::move(c));
  return out;
}

}  // namespace agmap
