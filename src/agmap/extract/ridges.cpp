#include "agmap/extract/ridges.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "agmap/error.h"
#include "agmap/extract/surface_query.h"
#include "agmap/mesh/adjacency.h"

namespace agmap {
namespace {

constexpr double kPi = 3.14159265358979323846;

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  const size_t k = static_cast<size_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

}  // namespace

std::vector<int> FeatureSet::seeds() const {
  std::vector<int> out;
  for (const FeatureGroup& g : groups) out.push_back(g.seed);
  return out;
}

FeatureSet feature_groups(const Surface& surface, const Curvature& curvature, FeatureKind kind,
                          const FeatureOptions& options) {
  const int nv = static_cast<int>(surface.V.rows());
  if (curvature.k_min.size() != nv || curvature.k_max.size() != nv || curvature.e1.rows() != nv ||
      curvature.e2.rows() != nv || curvature.C.rows() != nv)
    throw Error("feature_groups: the curvature fields have " +
                std::to_string(curvature.k_min.size()) + " rows for " + std::to_string(nv) +
                " vertices");
  const bool ridge = kind == FeatureKind::ridge;
  // The principal curvature, its direction and its derivative along that direction (eq. 8).
  auto k = [&](int v) { return ridge ? curvature.k_max[v] : curvature.k_min[v]; };
  auto other_k = [&](int v) { return ridge ? curvature.k_min[v] : curvature.k_max[v]; };
  auto dir = [&](int v) -> Eigen::Vector3d {
    return ridge ? Eigen::Vector3d(curvature.e2.row(v)) : Eigen::Vector3d(curvature.e1.row(v));
  };
  auto dk = [&](int v) { return ridge ? curvature.C(v, 3) : curvature.C(v, 0); };
  auto mean = [&](int v) { return 0.5 * (curvature.k_min[v] + curvature.k_max[v]); };

  FeatureSet out;
  out.kind = kind;
  std::vector<double> abs_h(nv);
  for (int v = 0; v < nv; ++v) abs_h[v] = std::abs(mean(v));
  out.mean_curvature_threshold = std::max(
      options.mean_curvature_threshold, options.mean_curvature_fraction * percentile(abs_h, 0.95));
  // A ridge sample is convex-dominated with H above the threshold; a valley sample the mirror.
  auto qualifies = [&](int v) {
    const double sign = ridge ? 1.0 : -1.0;
    return sign * k(v) > std::abs(other_k(v)) && sign * mean(v) >= out.mean_curvature_threshold &&
           std::isfinite(dk(v));
  };

  const Adjacency adjacency = vertex_adjacency(surface);
  const double cos_max = std::cos(options.max_direction_angle_degrees * kPi / 180);
  std::vector<char> sample(nv, 0);
  for (int i = 0; i < nv; ++i)
    for (const int* jp = adjacency.begin(i); jp != adjacency.end(i); ++jp) {
      const int j = *jp;
      if (j < i) continue;
      const Eigen::Vector3d di = dir(i), dj = dir(j);
      const double agree = di.dot(dj);
      if (std::abs(agree) < cos_max) continue;
      const double dk_i = dk(i),
                   dk_j = agree > 0 ? dk(j) : -dk(j);  // j's derivative along di's sense
      const double s =
          di.dot(surface.V.row(j) - surface.V.row(i)) > 0 ? 1.0 : -1.0;  // i -> j runs along +di?
      // Walking i -> j along the direction: a maximum (ridge) has the derivative going + to -, a
      // minimum (valley) - to +.
      const bool crossing = ridge ? (s * dk_i > 0 && s * dk_j < 0) : (s * dk_i < 0 && s * dk_j > 0);
      if (!crossing) continue;
      const int at = std::abs(dk(i)) <= std::abs(dk(j)) ? i : j;  // the end nearer the zero
      if (qualifies(at)) sample[at] = 1;
    }
  for (int v = 0; v < nv; ++v)
    if (sample[v]) out.samples.push_back(v);

  const double separation = options.min_query_separation >= 0
                                ? options.min_query_separation
                                : 3 * mean_edge_length(surface, adjacency);
  std::vector<int> group_of(nv, -1);
  const double unbounded = std::numeric_limits<double>::infinity();
  for (int start : out.samples) {
    if (group_of[start] >= 0) continue;
    FeatureGroup g;
    std::vector<int> stack{start};
    group_of[start] = static_cast<int>(out.groups.size());
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      g.vertices.push_back(v);
      for (const int* w = adjacency.begin(v); w != adjacency.end(v); ++w)
        if (sample[*w] && group_of[*w] < 0) {
          group_of[*w] = group_of[start];
          stack.push_back(*w);
        }
    }
    if (static_cast<int>(g.vertices.size()) < options.min_group_size) {
      for (int v : g.vertices) group_of[v] = -2;  // visited, dropped
      continue;
    }
    std::sort(g.vertices.begin(), g.vertices.end());
    g.seed = g.vertices[0];
    for (int v : g.vertices)
      if (abs_h[v] > abs_h[g.seed]) g.seed = v;
    // Query vertices: the far end of the group from the seed, then the far end from that.
    auto farthest = [&](int from, double* length) {
      std::vector<double> d(nv, unbounded);
      edge_dijkstra(surface, adjacency, {from}, sample, unbounded, d);
      int best = from;
      for (int v : g.vertices)
        if (std::isfinite(d[v]) && d[v] > d[best]) best = v;
      if (length) *length = d[best];
      return std::make_pair(best, d);
    };
    double reach = 0;
    const int first = farthest(g.seed, &reach).first;
    if (first != g.seed) g.queries.push_back(first);
    const int second = farthest(first, nullptr).first;
    std::vector<double> from_seed(nv, unbounded);
    edge_dijkstra(surface, adjacency, {g.seed}, sample, unbounded, from_seed);
    if (second != first && second != g.seed && from_seed[second] >= separation)
      g.queries.push_back(second);
    out.groups.push_back(std::move(g));
  }
  out.groups.shrink_to_fit();
  return out;
}

std::vector<Curve> feature_curves(const Surface& surface, const FeatureSet& features,
                                  MapView f2_map, PathOptions path_options) {
  path_options.sources = features.seeds();
  path_options.kind = features.kind == FeatureKind::ridge ? CurveKind::ridge : CurveKind::valley;
  std::vector<Curve> out;
  if (features.groups.empty()) return out;
  const PathTracer tracer(surface, f2_map, path_options);
  for (const FeatureGroup& g : features.groups)
    for (int q : g.queries) {
      Curve c = tracer.trace(q);
      if (c.points.size() >= 2) out.push_back(std::move(c));
    }
  return out;
}

}  // namespace agmap
