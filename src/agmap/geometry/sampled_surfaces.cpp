// Random-point planes and cylinders for the solver validation (paper Section 6.1).
#include "agmap/geometry/sampled_surfaces.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <unordered_map>
#include <utility>

#include "agmap/error.h"

namespace agmap {
namespace {

constexpr double kPi = 3.14159265358979323846;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;

// A uniform double in [0, 1) from the top 53 bits: unlike std::uniform_real_distribution its
// output is the same on every standard library, so a seed names one point set everywhere.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Jittered stratified samples of (0, 1): one per cell of k equal cells, kept away from the cell
// ends so no two samples nearly coincide.
std::vector<double> jittered(int k, std::mt19937_64& rng) {
  std::vector<double> t(k);
  for (int i = 0; i < k; ++i) t[i] = (i + 0.5 + 0.8 * (uniform01(rng) - 0.5)) / k;
  return t;
}

double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// The smallest interior angle of triangle abc, in radians.
double min_angle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  auto angle = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
    const Eigen::Vector2d u = q - p, v = r - p;
    return std::atan2(std::abs(u.x() * v.y() - u.y() * v.x()), u.dot(v));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace

RowMatrixX2d sample_unit_square(const SquareSampleOptions& options) {
  const int k = options.per_side > 0 ? options.per_side
                                     : static_cast<int>(std::lround(std::sqrt(options.count)));
  const int interior = options.count - 4 - 4 * k;
  if (k < 1 || interior < 0)
    throw Error("sample_unit_square: " + std::to_string(options.count) +
                " points cannot hold 4 corners and " + std::to_string(k) + " samples per side");
  std::mt19937_64 rng(options.seed);
  RowMatrixX2d p(options.count, 2);
  int n = 0;
  for (int i = 0; i < interior; ++i) {
    // Rejection keeps interior points strictly inside (uniform01 can return exactly 0).
    double x, y;
    do {
      x = uniform01(rng);
      y = uniform01(rng);
    } while (x <= 0 || y <= 0);
    p.row(n++) << x, y;
  }
  for (double t : jittered(k, rng)) p.row(n++) << t, 0.0;
  for (double t : jittered(k, rng)) p.row(n++) << t, 1.0;
  std::vector<double> side = jittered(k, rng);
  side.insert(side.begin(), 0.0);
  side.push_back(1.0);
  for (double t : side) p.row(n++) << 0.0, t;
  for (double t : side) p.row(n++) << 1.0, t;
  return p;
}

Surface delaunay_plane(const RowMatrixX2d& points) {
  const int n = static_cast<int>(points.rows());
  if (n < 3) throw Error("delaunay_plane: needs at least 3 points, got " + std::to_string(n));
  std::vector<std::pair<K::Point_2, int>> input;
  input.reserve(n);
  for (int i = 0; i < n; ++i) input.emplace_back(K::Point_2(points(i, 0), points(i, 1)), i);
  Delaunay dt;
  dt.insert(input.begin(), input.end());
  if (static_cast<int>(dt.number_of_vertices()) != n)
    throw Error("delaunay_plane: " + std::to_string(n - static_cast<int>(dt.number_of_vertices())) +
                " repeated points");
  if (dt.dimension() < 2) throw Error("delaunay_plane: the points are collinear");
  Surface s;
  s.V.resize(n, 3);
  for (int i = 0; i < n; ++i) s.V.row(i) << points(i, 0), points(i, 1), 0.0;
  s.F.resize(static_cast<int>(dt.number_of_faces()), 3);
  int f = 0;
  for (auto fit = dt.finite_faces_begin(); fit != dt.finite_faces_end(); ++fit, ++f)
    s.F.row(f) << fit->vertex(0)->info(), fit->vertex(1)->info(), fit->vertex(2)->info();  // CCW
  return s;
}

Surface bumpy_plane(int count, unsigned long seed) {
  SquareSampleOptions options;
  options.count = count;
  options.seed = seed;
  Surface s = delaunay_plane(sample_unit_square(options));
  for (int v = 0; v < s.V.rows(); ++v)
    s.V(v, 2) = 0.06 * std::sin(6 * M_PI * s.V(v, 0)) * std::sin(4 * M_PI * s.V(v, 1));
  return s;
}

SkinnyResult skinny_retriangulation(const Surface& plane, const SkinnyFlipOptions& options) {
  SkinnyResult result;
  result.surface = plane;
  RowMatrixX3i& F = result.surface.F;
  const int nf = static_cast<int>(F.rows());
  auto p = [&](int v) { return Eigen::Vector2d(plane.V(v, 0), plane.V(v, 1)); };

  double mean_area = 0;
  for (int f = 0; f < nf; ++f) {
    const double a = orient(p(F(f, 0)), p(F(f, 1)), p(F(f, 2)));
    if (!(a > 0))
      throw Error("skinny_retriangulation: face " + std::to_string(f) +
                  " is not counter-clockwise in the xy plane");
    mean_area += 0.5 * a / nf;
  }
  const double min_area = options.min_area_fraction * mean_area;

  // Each undirected edge -> its (up to two) faces.
  std::unordered_map<std::uint64_t, std::pair<int, int>> faces_of;
  faces_of.reserve(3 * static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      auto [it, fresh] = faces_of.try_emplace(edge_key(F(f, c), F(f, (c + 1) % 3)), f, -1);
      if (!fresh) {
        if (it->second.second != -1)
          throw Error("skinny_retriangulation: an edge has more than two faces");
        it->second.second = f;
      }
    }
  auto replace_face = [&](int a, int b, int from, int to) {
    auto& pr = faces_of.at(edge_key(a, b));
    (pr.first == from ? pr.first : pr.second) = to;
  };
  auto runs = [&](int f, int a, int b) {  // does face f go a -> b?
    for (int c = 0; c < 3; ++c)
      if (F(f, c) == a) return F(f, (c + 1) % 3) == b;
    return false;
  };
  auto third = [&](int f, int a, int b) {
    for (int c = 0; c < 3; ++c)
      if (F(f, c) != a && F(f, c) != b) return F(f, c);
    return -1;
  };

  std::mt19937_64 rng(options.seed);
  for (int pass = 0; pass < options.passes; ++pass) {
    std::vector<std::uint64_t> edges;
    edges.reserve(faces_of.size());
    for (const auto& [key, pr] : faces_of)
      if (pr.second != -1) edges.push_back(key);
    std::sort(edges.begin(), edges.end());  // the map's order is not portable; the shuffle is
    for (size_t i = edges.size(); i > 1; --i) std::swap(edges[i - 1], edges[rng() % i]);
    for (std::uint64_t key : edges) {
      auto it = faces_of.find(key);
      if (it == faces_of.end() || it->second.second == -1) continue;
      int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      int f1 = it->second.first, f2 = it->second.second;
      if (!runs(f1, a, b)) std::swap(f1, f2);
      // f1 = (a, b, c) and f2 = (b, a, d), both CCW: every face was checked CCW above and a flip
      // keeps that, so the edge is met in opposite directions.
      if (!runs(f1, a, b) || !runs(f2, b, a)) continue;
      const int cc = third(f1, a, b);
      const int dd = third(f2, a, b);
      // New diagonal c-d: faces (c, a, d) and (d, b, c); both must stay CCW and not too thin.
      const double area1 = 0.5 * orient(p(cc), p(a), p(dd));
      const double area2 = 0.5 * orient(p(dd), p(b), p(cc));
      if (!(area1 > min_area && area2 > min_area)) continue;
      if (faces_of.count(edge_key(cc, dd))) continue;  // cannot happen when embedded; be safe
      const double before = std::min(min_angle(p(a), p(b), p(cc)), min_angle(p(b), p(a), p(dd)));
      const double after = std::min(min_angle(p(cc), p(a), p(dd)), min_angle(p(dd), p(b), p(cc)));
      if (!(after < before)) continue;
      F.row(f1) << cc, a, dd;
      F.row(f2) << dd, b, cc;
      faces_of.erase(it);
      faces_of.emplace(edge_key(cc, dd), std::make_pair(f1, f2));
      replace_face(a, dd, f2, f1);
      replace_face(b, cc, f1, f2);
      ++result.flips;
    }
  }
  return result;
}

BentCylinder bent_cylinder(const Surface& plane) {
  const int n = static_cast<int>(plane.V.rows());
  BentCylinder out;
  out.radius = 1.0 / (2 * kPi);
  out.of_plane.assign(n, -1);
  // Left-side vertices by their exact y: sample_unit_square gives the right side the same values.
  std::map<double, int> left;
  for (int v = 0; v < n; ++v)
    if (plane.V(v, 0) == 0.0) left.emplace(plane.V(v, 1), v);
  int kept = 0;
  std::vector<int> keep;
  for (int v = 0; v < n; ++v)
    if (plane.V(v, 0) != 1.0) {
      out.of_plane[v] = kept++;
      keep.push_back(v);
    }
  for (int v = 0; v < n; ++v)
    if (plane.V(v, 0) == 1.0) {
      auto it = left.find(plane.V(v, 1));
      if (it == left.end())
        throw Error("bent_cylinder: the vertex at (1, " + std::to_string(plane.V(v, 1)) +
                    ") has no twin at x = 0 to stitch to");
      out.of_plane[v] = out.of_plane[it->second];
    }
  out.surface.V.resize(kept, 3);
  for (int i = 0; i < kept; ++i) {
    const double x = plane.V(keep[i], 0), y = plane.V(keep[i], 1);
    out.surface.V.row(i) << out.radius * std::cos(2 * kPi * x), out.radius * std::sin(2 * kPi * x),
        y;
  }
  out.surface.F.resize(plane.F.rows(), 3);
  for (int f = 0; f < plane.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) out.surface.F(f, c) = out.of_plane[plane.F(f, c)];
  return out;
}

}  // namespace agmap
