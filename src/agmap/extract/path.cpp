#include "agmap/extract/path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_set>

#include "agmap/error.h"
#include "agmap/extract/surface_query.h"

namespace agmap {

struct PathTracer::Impl {
  const Surface& surface;
  const std::vector<double>& u;
  const RowMatrixX3d& W;
  PathOptions options;
  Adjacency adjacency;
  VertexFaces faces;
  std::vector<char> is_source;
  double step = 0;

  Impl(const Surface& s, MapView map, const PathOptions& o)
      : surface(s), u(*map.distance), W(*map.direction), options(o) {}

  bool face_reached(int f) const {
    return std::isfinite(u[surface.F(f, 0)]) && std::isfinite(u[surface.F(f, 1)]) &&
           std::isfinite(u[surface.F(f, 2)]);
  }

  // The vertices near a point on face f: its corners and their one-rings.
  std::vector<int> ring(int f) const {
    std::vector<int> out;
    for (int k = 0; k < 3; ++k) {
      const int c = surface.F(f, k);
      out.push_back(c);
      out.insert(out.end(), adjacency.begin(c), adjacency.end(c));
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // Closest point to p on the reached faces around the vertices `near`.
  SurfacePoint project(const Eigen::Vector3d& p, const std::vector<int>& near) const {
    SurfacePoint best;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (int v : near)
      for (const int* f = faces.begin(v); f != faces.end(v); ++f) {
        if (!face_reached(*f)) continue;
        const Eigen::Vector3d a = surface.V.row(surface.F(*f, 0)),
                              b = surface.V.row(surface.F(*f, 1)),
                              c = surface.V.row(surface.F(*f, 2));
        const Eigen::Vector3d w = closest_point_on_triangle(p, a, b, c);
        const Eigen::Vector3d q = w[0] * a + w[1] * b + w[2] * c;
        const double d2 = (q - p).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best.face = *f;
          best.bary = w;
          best.position = q;
        }
      }
    return best;
  }

  // W at a surface point, in the plane of its face, unit length; zero when it cancels out.
  Eigen::Vector3d direction_at(const SurfacePoint& p, const std::vector<int>& near) const {
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    if (options.interpolation == DirectionInterpolation::barycentric) {
      for (int k = 0; k < 3; ++k) w += p.bary[k] * W.row(surface.F(p.face, k)).transpose();
    } else {
      for (int v : near) {
        if (!std::isfinite(u[v])) continue;
        const double d = (surface.V.row(v).transpose() - p.position).norm();
        w += W.row(v).transpose() / (d + 1e-3 * step);
      }
    }
    const Eigen::Vector3d n = face_normal(surface, p.face);
    w -= w.dot(n) * n;
    const double len = w.norm();
    return len > 1e-6 ? Eigen::Vector3d(w / len) : Eigen::Vector3d::Zero();
  }

  Eigen::Vector3d descent_at(const SurfacePoint& p) const {
    const Eigen::Vector3d g = face_gradient(surface, u, p.face);
    const double len = g.norm();
    return len > 0 ? Eigen::Vector3d(-g / len) : Eigen::Vector3d::Zero();
  }

  SurfacePoint at_vertex(int v) const {
    SurfacePoint p;
    p.position = surface.V.row(v);
    for (const int* f = faces.begin(v); f != faces.end(v); ++f)
      if (face_reached(*f) || p.face < 0) {
        p.face = *f;
        p.bary = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k)
          if (surface.F(*f, k) == v) p.bary[k] = 1;
        if (face_reached(*f)) break;
      }
    return p;
  }

  // The lowest vertex below `lower` among those within upwind_reach of p (searched breadth-first
  // from the face's corners, so only vertices mesh-connected inside the ball count); -1 if none.
  int lower_within_reach(const SurfacePoint& p, double lower) const {
    const double reach = options.upwind_reach > 0 ? options.upwind_reach : 16 * step;
    std::vector<int> frontier;
    for (int k = 0; k < 3; ++k) frontier.push_back(surface.F(p.face, k));
    std::unordered_set<int> seen(frontier.begin(), frontier.end());
    int best = -1;
    while (!frontier.empty()) {
      std::vector<int> next;
      for (int v : frontier)
        for (const int* w = adjacency.begin(v); w != adjacency.end(v); ++w) {
          if (!seen.insert(*w).second) continue;
          if ((surface.V.row(*w).transpose() - p.position).norm() > reach) continue;
          next.push_back(*w);
          if (std::isfinite(u[*w]) && u[*w] < lower && (best < 0 || u[*w] < u[best])) best = *w;
        }
      frontier.swap(next);
    }
    return best;
  }

  Curve trace(int query) const {
    Curve curve;
    curve.kind = options.kind;
    curve.start = query;
    if (query < 0 || query >= surface.V.rows())
      throw Error("ag_paths: query vertex " + std::to_string(query) + " out of range");
    if (!std::isfinite(u[query])) return curve;
    curve.points.push_back(surface.V.row(query));
    curve.values.push_back(u[query]);
    if (is_source[query]) {
      curve.source = query;
      return curve;
    }
    SurfacePoint cur = at_vertex(query);
    if (cur.face < 0) return curve;  // a vertex on no face
    double u_cur = u[query];
    std::vector<Eigen::Vector3d>
        recent;  // positions of the last accepted steps, for stuck detection
    const int window = 32;
    auto accept = [&](const SurfacePoint& p, double value) {
      cur = p;
      u_cur = value;
      curve.points.push_back(p.position);
      curve.values.push_back(value);
    };
    for (int it = 0; it < options.max_steps; ++it) {
      const std::vector<int> near = ring(cur.face);
      // The honest end: a source within a step is the last point, at its own position and value.
      int source = -1;
      double source_d = step;
      for (int v : near)
        if (is_source[v] && u[v] < u_cur) {
          const double d = (surface.V.row(v).transpose() - cur.position).norm();
          if (d <= source_d) {
            source_d = d;
            source = v;
          }
        }
      if (source >= 0) {
        accept(at_vertex(source), u[source]);
        curve.source = source;
        return curve;
      }
      bool moved = false;
      const double lower = u_cur - 1e-12 * (1 + std::abs(u_cur));
      bool stuck = false;
      if (static_cast<int>(recent.size()) >= window) {
        // Circling or crawling: the last `window` steps went less than two steps in all.
        stuck = (cur.position - recent[recent.size() - window]).norm() < 2 * step;
      }
      const Eigen::Vector3d dirs[2] = {direction_at(cur, near), descent_at(cur)};
      for (int attempt = 0; attempt < 2 && !moved && !stuck; ++attempt) {
        if (dirs[attempt].isZero()) continue;
        for (double h = step; h >= step / 4 && !moved; h /= 2) {
          const SurfacePoint next = project(cur.position + h * dirs[attempt], near);
          if (next.face < 0) continue;
          const double value = interpolate(surface, u, next);
          if (value < lower) {
            accept(next, value);
            moved = true;
          }
        }
      }
      if (!moved) {
        // Discrete descent: hop to the lowest vertex nearby, which lowers u or proves a minimum.
        int best = -1;
        for (int v : near)
          if (std::isfinite(u[v]) && u[v] < lower && (best < 0 || u[v] < u[best])) best = v;
        if (best < 0) best = lower_within_reach(cur, lower);
        if (best < 0) return curve;  // a local minimum that is not a source: give up honestly
        accept(at_vertex(best), u[best]);
        recent.clear();
        if (is_source[best]) {
          curve.source = best;
          return curve;
        }
        continue;
      }
      recent.push_back(cur.position);
    }
    return curve;
  }
};

PathTracer::PathTracer(const Surface& surface, MapView map, const PathOptions& options) {
  const long long nv = surface.V.rows();
  if (!map.distance || !map.direction)
    throw Error("ag_paths: the map has no distance or direction array");
  if (static_cast<long long>(map.distance->size()) != nv || map.direction->rows() != nv)
    throw Error("ag_paths: the map has " + std::to_string(map.distance->size()) + " values and " +
                std::to_string(map.direction->rows()) + " directions for " + std::to_string(nv) +
                " vertices");
  auto impl = std::make_shared<Impl>(surface, map, options);
  impl->adjacency = vertex_adjacency(surface);
  impl->faces = vertex_faces(surface);
  impl->is_source.assign(nv, 0);
  if (options.sources.empty()) {
    for (long long v = 0; v < nv; ++v)
      impl->is_source[v] = (*map.distance)[v] <= options.source_tolerance;
  } else {
    for (int s : options.sources) {
      if (s < 0 || s >= nv)
        throw Error("ag_paths: source vertex " + std::to_string(s) + " out of range");
      impl->is_source[s] = 1;
    }
  }
  impl->step = options.step > 0 ? options.step : 0.5 * mean_edge_length(surface, impl->adjacency);
  if (!(impl->step > 0)) impl->step = 1;  // no edges: every trace ends at its query anyway
  impl_ = impl;
}

Curve PathTracer::trace(int query) const { return impl_->trace(query); }
double PathTracer::step() const { return impl_->step; }

std::vector<Curve> ag_paths(const Surface& surface, MapView map, const std::vector<int>& queries,
                            const PathOptions& options) {
  const PathTracer tracer(surface, map, options);
  std::vector<Curve> out;
  for (int q : queries) out.push_back(tracer.trace(q));
  return out;
}

std::vector<int> spread_query_vertices(const Surface& surface, const std::vector<double>& u,
                                       int count) {
  const int nv = static_cast<int>(surface.V.rows());
  if (static_cast<int>(u.size()) != nv)
    throw Error("spread_query_vertices: " + std::to_string(u.size()) + " values for " +
                std::to_string(nv) + " vertices");
  std::vector<int> chosen;
  if (count < 1) return chosen;
  std::vector<char> candidate(nv, 0);
  int first = -1;
  for (int v = 0; v < nv; ++v) {
    candidate[v] = std::isfinite(u[v]) && u[v] > 0;
    if (candidate[v] && (first < 0 || u[v] > u[first])) first = v;
  }
  if (first < 0) return chosen;
  const Adjacency adjacency = vertex_adjacency(surface);
  std::vector<double> distance(nv, std::numeric_limits<double>::infinity());
  const double unbounded = std::numeric_limits<double>::infinity();
  int next = first;
  while (next >= 0 && static_cast<int>(chosen.size()) < count) {
    chosen.push_back(next);
    edge_dijkstra(surface, adjacency, {next}, {}, unbounded, distance);
    // The farthest candidate from all chosen so far (another component first: it is at +inf).
    next = -1;
    for (int v = 0; v < nv; ++v)
      if (candidate[v] && distance[v] > 0 && (next < 0 || distance[v] > distance[next])) next = v;
  }
  return chosen;
}

}  // namespace agmap
