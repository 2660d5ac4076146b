#include "agmap/extract/cloud_triangulation.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "agmap/error.h"
#include "agmap/mesh/point_neighbourhood.h"

namespace agmap {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;

constexpr double kPi = 3.14159265358979323846;

// An oriented triangle (i, a, b), counter-clockwise seen from the side its normals point to.
using Tri = std::array<int, 3>;

void tangent_frame(const Eigen::Vector3d& n, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  const Eigen::Vector3d t =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  e1 = (t - t.dot(n) * n).normalized();
  e2 = n.cross(e1);
}

// The umbrella of point i (step 1 of the header): triangles (i, a, b) of the local Delaunay
// triangulation whose circumcircle stays inside the trusted disc.
std::vector<Tri> umbrella(int i, const RowMatrixX3d& P, const RowMatrixX3d& N,
                          const std::vector<int>& near, double cos_normal, double circle_reach,
                          bool unfold) {
  std::vector<Tri> out;
  if (near.size() < 2) return out;
  const Eigen::Vector3d p = P.row(i), n = N.row(i);
  if (!(n.squaredNorm() > 0.5)) return out;
  Eigen::Vector3d e1, e2;
  tangent_frame(n, e1, e2);
  const double R = (P.row(near.back()).transpose() - p).norm();  // the k-th neighbour
  const double trusted = circle_reach * R;
  Delaunay dt;
  Delaunay::Vertex_handle centre = dt.insert(K::Point_2(0, 0));
  centre->info() = i;
  for (int j : near) {
    if (N.row(j).dot(n) < cos_normal) continue;  // another sheet, or a normal flipped wrongly
    const Eigen::Vector3d d = P.row(j).transpose() - p;
    Eigen::Vector2d q(d.dot(e1), d.dot(e2));
    if (unfold && q.norm() > 0) q *= d.norm() / q.norm();
    const std::size_t before = dt.number_of_vertices();
    Delaunay::Vertex_handle v = dt.insert(K::Point_2(q.x(), q.y()));
    if (dt.number_of_vertices() > before)
      v->info() = j;  // a point projected onto another is skipped
  }
  if (dt.dimension() < 2) return out;
  Delaunay::Face_circulator f = dt.incident_faces(centre), end = f;
  do {
    if (dt.is_infinite(f)) continue;
    const int c = f->index(centre);
    Delaunay::Vertex_handle a = f->vertex(Delaunay::ccw(c)), b = f->vertex(Delaunay::cw(c));
    // The circumcircle passes through the centre (the origin), so it stays within the disc of
    // radius `trusted` exactly when its diameter does.
    const K::Point_2 cc = CGAL::circumcenter(K::Point_2(0, 0), a->point(), b->point());
    const double radius = std::sqrt(CGAL::to_double(cc.x() * cc.x() + cc.y() * cc.y()));
    if (2 * radius > trusted) continue;
    out.push_back({i, a->info(), b->info()});
  } while (++f != end);
  return out;
}

// 4 sqrt(3) area / (sum of squared edges): 1 for an equilateral triangle, 0 for a degenerate one.
double shape_quality(const RowMatrixX3d& P, const Tri& t) {
  const Eigen::Vector3d a = P.row(t[0]), b = P.row(t[1]), c = P.row(t[2]);
  const double l2 = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  if (!(l2 > 0)) return 0;
  return 2 * std::sqrt(3.0) * (b - a).cross(c - a).norm() / l2;
}

struct Candidate {
  Tri sorted;  // ascending ids
  int votes = 0;
  int orientation = 0;  // sum over votes of +1 (even permutation of `sorted`) / -1
  double quality = 0;
  Tri oriented() const { return orientation >= 0 ? sorted : Tri{sorted[0], sorted[2], sorted[1]}; }
};

// Directed edges in use: a -> b at most once each, so every undirected edge lies on at most two
// triangles, and those agree on the orientation.
class EdgeSet {
 public:
  explicit EdgeSet(long long np) : np_(np) {}
  bool fits(const Tri& t) const {
    for (int k = 0; k < 3; ++k)
      if (used_.count(key(t[k], t[(k + 1) % 3]))) return false;
    return true;
  }
  void add(const Tri& t) {
    for (int k = 0; k < 3; ++k) used_.insert(key(t[k], t[(k + 1) % 3]));
  }
  bool has(int a, int b) const { return used_.count(key(a, b)) > 0; }

 private:
  long long key(int a, int b) const { return a * np_ + b; }
  long long np_;
  std::unordered_set<long long> used_;
};

// Ear clipping of a hole (step 3) given in the order its triangles go round it (counter-clockwise
// seen from the normals' side); empty when the loop does not project to a simple polygon.
std::vector<Tri> fill_loop(const std::vector<int>& loop, const RowMatrixX3d& P,
                           const RowMatrixX3d& N, const EdgeSet& edges) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero(), centre = Eigen::Vector3d::Zero();
  for (int v : loop) n += N.row(v).transpose(), centre += P.row(v).transpose();
  if (!(n.norm() > 1e-9)) return {};
  n.normalize();
  centre /= static_cast<double>(loop.size());
  Eigen::Vector3d e1, e2;
  tangent_frame(n, e1, e2);
  std::vector<int> poly = loop;
  std::vector<Eigen::Vector2d> q;
  for (int v : poly) {
    const Eigen::Vector3d d = P.row(v).transpose() - centre;
    q.emplace_back(d.dot(e1), d.dot(e2));
  }
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  std::vector<Tri> out;
  EdgeSet added(P.rows());
  while (poly.size() > 3) {
    int best = -1;
    double best_quality = -1;
    const int m = static_cast<int>(poly.size());
    for (int k = 0; k < m; ++k) {
      const int a = (k + m - 1) % m, c = (k + 1) % m;
      if (cross(q[a], q[k], q[c]) <= 0) continue;  // reflex or flat: not an ear
      bool empty = true;
      for (int j = 0; j < m && empty; ++j) {
        if (j == a || j == k || j == c) continue;
        empty = !(cross(q[a], q[k], q[j]) >= 0 && cross(q[k], q[c], q[j]) >= 0 &&
                  cross(q[c], q[a], q[j]) >= 0);
      }
      // The new diagonal c -> a must not be an edge already (it would become non-manifold).
      if (!empty || edges.has(poly[c], poly[a]) || edges.has(poly[a], poly[c])) continue;
      const double quality = shape_quality(P, {poly[a], poly[k], poly[c]});
      if (quality > best_quality) best_quality = quality, best = k;
    }
    if (best < 0) return {};
    const int a = (best + m - 1) % m, c = (best + 1) % m;
    out.push_back({poly[a], poly[best], poly[c]});
    poly.erase(poly.begin() + best);
    q.erase(q.begin() + best);
  }
  if (cross(q[0], q[1], q[2]) <= 0) return {};
  out.push_back({poly[0], poly[1], poly[2]});
  for (const Tri& t : out) {
    if (!edges.fits(t) || !added.fits(t)) return {};
    added.add(t);
  }
  return out;
}

}  // namespace

CloudTriangulation cloud_triangulation(const RowMatrixX3d& P, const RowMatrixX3d& N,
                                       const CloudTriangulationOptions& options) {
  const int np = static_cast<int>(P.rows());
  if (N.rows() != np)
    throw Error("cloud_triangulation: " + std::to_string(N.rows()) + " normals for " +
                std::to_string(np) + " points");
  if (options.neighbors < 3) throw Error("cloud_triangulation: neighbors must be at least 3");
  if (options.min_votes < 1 || options.min_votes > 3)
    throw Error("cloud_triangulation: min_votes must be 1, 2 or 3");
  CloudTriangulation result;
  result.surface.V = P;
  if (np < 3) {
    result.isolated_points = np;
    return result;
  }

  const std::vector<std::vector<int>> near = nearest_points(P, options.neighbors);
  const double cos_normal = std::cos(options.max_normal_angle_degrees * kPi / 180);
  std::vector<std::vector<Tri>> umbrellas(np);
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 256), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i)
      umbrellas[i] = umbrella(i, P, N, near[i], cos_normal, options.circle_reach, options.unfold);
  });

  // Votes: one per corner whose umbrella holds the triangle (step 2).
  struct Vote {
    Tri sorted;
    int sign;
  };
  std::vector<Vote> votes;
  for (const auto& u : umbrellas)
    for (const Tri& t : u) {
      Tri s = t;
      std::sort(s.begin(), s.end());
      // (t0, t1, t2) is an even permutation of the sorted triple when it is one of its rotations.
      const bool even = (t == s) || (t == Tri{s[1], s[2], s[0]}) || (t == Tri{s[2], s[0], s[1]});
      votes.push_back({s, even ? 1 : -1});
    }
  umbrellas.clear();
  umbrellas.shrink_to_fit();
  std::sort(votes.begin(), votes.end(),
            [](const Vote& a, const Vote& b) { return a.sorted < b.sorted; });
  std::vector<Candidate> candidates;
  for (size_t k = 0; k < votes.size();) {
    Candidate c;
    c.sorted = votes[k].sorted;
    for (; k < votes.size() && votes[k].sorted == c.sorted; ++k)
      ++c.votes, c.orientation += votes[k].sign;
    if (c.orientation == 0)
      c.orientation = 1;  // umbrellas disagree: rare, and the manifold rule decides
    c.quality = shape_quality(P, c.sorted);
    candidates.push_back(c);
  }
  result.candidates = static_cast<int>(candidates.size());
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    if (a.votes != b.votes) return a.votes > b.votes;
    if (a.quality != b.quality) return a.quality > b.quality;
    return a.sorted < b.sorted;
  });

  EdgeSet edges(np);
  std::vector<Tri> faces;
  for (const Candidate& c : candidates) {
    if (c.votes < options.min_votes) break;
    const Tri t = c.oriented();
    if (!edges.fits(t)) {
      ++result.rejected;
      continue;
    }
    edges.add(t);
    faces.push_back(t);
  }

  // Step 3: boundary loops. A face's edge a -> b without its twin b -> a borders a hole on its
  // right; the hole's own triangles go round it the other way, b -> a, so the loop is collected
  // by walking the twins backwards.
  if (options.max_hole_edges >= 3) {
    std::unordered_map<int, std::vector<int>>
        boundary_from;  // b -> the a of every border edge a -> b
    for (const Tri& t : faces)
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        if (!edges.has(b, a)) boundary_from[b].push_back(a);
      }
    std::unordered_set<long long> walked;
    std::vector<int> starts;
    for (const auto& [b, as] : boundary_from) starts.push_back(b);
    std::sort(starts.begin(), starts.end());
    for (int start : starts) {
      for (int first : boundary_from[start]) {
        if (walked.count(static_cast<long long>(start) * np + first)) continue;
        // Hole edges start -> first -> ...: each step follows a border edge a -> b backwards.
        std::vector<int> loop{start};
        int at = start, next = first;
        bool closed = false, simple = true;
        std::unordered_set<int> seen{start};
        while (static_cast<int>(loop.size()) <= options.max_hole_edges) {
          walked.insert(static_cast<long long>(at) * np + next);
          if (next == start) {
            closed = true;
            break;
          }
          if (!seen.insert(next).second) {
            simple = false;
            break;
          }
          loop.push_back(next);
          const auto it = boundary_from.find(next);
          if (it == boundary_from.end() || it->second.size() != 1) {
            simple = false;  // a vertex on two borders: leave it
            break;
          }
          at = next;
          next = it->second[0];
        }
        if (!closed || !simple || loop.size() < 3) continue;
        const std::vector<Tri> fill = fill_loop(loop, P, N, edges);
        if (fill.empty()) continue;
        for (const Tri& t : fill) {
          edges.add(t);
          faces.push_back(t);
        }
        ++result.filled_holes;
      }
    }
  }

  result.surface.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  std::vector<char> used(np, 0);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      result.surface.F(static_cast<Eigen::Index>(f), k) = faces[f][k];
      used[faces[f][k]] = 1;
      if (!edges.has(faces[f][(k + 1) % 3], faces[f][k])) ++result.boundary_edges;
    }
  for (char u : used) result.isolated_points += !u;
  return result;
}

}  // namespace agmap
