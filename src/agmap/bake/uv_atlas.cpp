// Chart segmentation, LSCM flattening (CGAL) and skyline packing. The only translation unit of
// the bake stage that includes CGAL's parameterisation headers.
#include "agmap/bake/uv_atlas.h"

#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED  // LSCM's default sparse solver is Eigen's
#endif
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <queue>
#include <string>

#include "agmap/bake/uv_overlap.h"
#include "agmap/error.h"

namespace agmap {

UVSplit uv_vertex_split(const RowMatrixX3i& F, const Eigen::MatrixX2d& corner_uv) {
  if (corner_uv.rows() != 3 * F.rows())
    throw Error("uv_vertex_split: " + std::to_string(corner_uv.rows()) + " corner UVs for " +
                std::to_string(F.rows()) + " faces (need 3 per face)");
  UVSplit s;
  s.vertex_of_corner.resize(3 * static_cast<size_t>(F.rows()));
  // (vertex, u, v) -> new vertex; bit-identical UVs are one vertex.
  std::map<std::tuple<int, double, double>, int> seen;
  std::map<int, int> copies;
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int c = 3 * f + k;
      const auto key = std::make_tuple(F(f, k), corner_uv(c, 0), corner_uv(c, 1));
      auto [it, added] = seen.emplace(key, static_cast<int>(s.original_vertex.size()));
      if (added) {
        s.original_vertex.push_back(F(f, k));
        ++copies[F(f, k)];
      }
      s.vertex_of_corner[c] = it->second;
    }
  for (const auto& [v, n] : copies)
    if (n > 1) s.split_vertices.push_back(v);
  return s;
}

namespace {

using Vec2 = Eigen::Vector2d;
using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace SMP = CGAL::Surface_mesh_parameterization;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// A flattened chart: its faces and their corners' positions in surface units (y up), every
// triangle counter-clockwise.
struct FlatChart {
  std::vector<int> faces;
  std::vector<Vec2> corners;  // 3 per face, in the order of `faces`
};

struct Atlas {
  const Surface& s;
  const UVAtlasOptions& opt;
  std::vector<Eigen::Vector3d> normal;
  std::vector<double> area;
  std::vector<std::array<int, 3>>
      adjacent;                   // face across edge (k, k+1), -1: border or non-manifold
  std::vector<int> chart_id;      // per face: the chart growing or grown last
  std::vector<int> vertex_stamp;  // per vertex: last chart id that holds it
  int next_id = 0;
  double typical_edge = 1;
  std::vector<FlatChart> done;

  Atlas(const Surface& surface, const UVAtlasOptions& options) : s(surface), opt(options) {
    const int nf = static_cast<int>(s.F.rows());
    normal.resize(nf);
    area.resize(nf);
    double total = 0;
    for (int f = 0; f < nf; ++f) {
      const Eigen::Vector3d n =
          (s.V.row(s.F(f, 1)) - s.V.row(s.F(f, 0))).cross(s.V.row(s.F(f, 2)) - s.V.row(s.F(f, 0)));
      area[f] = 0.5 * n.norm();
      normal[f] = area[f] > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
      total += area[f];
    }
    typical_edge = std::sqrt(std::max(total / nf, 1e-300) * 2);
    // Edges by sorted key; two faces using it in opposite directions are neighbours.
    struct HalfEdge {
      std::uint64_t key;
      int face, k;
      bool forward;
    };
    std::vector<HalfEdge> he;
    he.reserve(3 * static_cast<size_t>(nf));
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = s.F(f, k), b = s.F(f, (k + 1) % 3);
        const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
        he.push_back({lo << 32 | hi, f, k, a < b});
      }
    std::sort(he.begin(), he.end(),
              [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
    adjacent.assign(nf, {-1, -1, -1});
    for (size_t i = 0; i < he.size();) {
      size_t j = i;
      while (j < he.size() && he[j].key == he[i].key) ++j;
      if (j - i == 2 && he[i].forward != he[i + 1].forward && he[i].face != he[i + 1].face) {
        adjacent[he[i].face][he[i].k] = he[i + 1].face;
        adjacent[he[i + 1].face][he[i + 1].k] = he[i].face;
      }
      i = j;
    }
    chart_id.assign(nf, -1);
    vertex_stamp.assign(s.V.rows(), -1);
  }

  // Adding f keeps chart c a topological disk: it joins along one edge bringing a new vertex,
  // or fills a notch along two edges. Anything else would pinch a vertex or close a hole.
  bool keeps_disk(int f, int c) const {
    int shared = 0, edge = -1;
    for (int k = 0; k < 3; ++k) {
      const int g = adjacent[f][k];
      if (g >= 0 && chart_id[g] == c) ++shared, edge = k;
    }
    if (shared == 1) return vertex_stamp[s.F(f, (edge + 2) % 3)] != c;
    return shared == 2;
  }

  // Best-first region growing over `faces` (all unassigned in this round): each chart keeps
  // its face normals within the cone of half-angle acos(cos_limit) around its area-weighted mean.
  std::vector<std::vector<int>> grow(const std::vector<int>& faces, double cos_limit) {
    const int round = next_id;
    std::vector<char> member(s.F.rows(), 0);
    for (int f : faces) member[f] = 1;
    std::vector<std::vector<int>> charts;
    for (int seed : faces) {
      if (chart_id[seed] >= round) continue;
      const int c = next_id++;
      std::vector<int> chart;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      using Item = std::pair<double, int>;
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
      auto add = [&](int f) {
        chart_id[f] = c;
        chart.push_back(f);
        for (int k = 0; k < 3; ++k) vertex_stamp[s.F(f, k)] = c;
        sum += area[f] * normal[f];
        const Eigen::Vector3d mean = sum.normalized();
        for (int k = 0; k < 3; ++k) {
          const int g = adjacent[f][k];
          if (g >= 0 && member[g] && chart_id[g] < round)
            queue.push({1.0 - normal[g].dot(mean), g});
        }
      };
      add(seed);
      while (!queue.empty()) {
        const int f = queue.top().second;
        queue.pop();
        if (chart_id[f] >= round) continue;
        if (area[f] <= 0 || normal[f].dot(sum.normalized()) < cos_limit || !keeps_disk(f, c))
          continue;
        add(f);
      }
      std::sort(chart.begin(), chart.end());
      charts.push_back(std::move(chart));
    }
    return charts;
  }

  // A triangle by itself, laid out isometrically (a zero-area one as a small right triangle).
  FlatChart single(int f) const {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    FlatChart chart{{f}, {}};
    if (area[f] > 1e-14 * typical_edge * typical_edge) {
      const Eigen::Vector3d x = (b - a).normalized(), y = normal[f].cross(x);
      chart.corners = {Vec2(0, 0), Vec2((b - a).norm(), 0), Vec2((c - a).dot(x), (c - a).dot(y))};
    } else {
      chart.corners = {Vec2(0, 0), Vec2(typical_edge, 0), Vec2(0, typical_edge)};
    }
    return chart;
  }

  // LSCM (CGAL) on one chart; nothing when it is not a disk, the solver fails, or the result
  // has a flipped triangle, overlaps itself or stretches more than allowed.
  std::optional<FlatChart> flatten(const std::vector<int>& faces) const {
    Mesh mesh;
    std::map<int, Mesh::Vertex_index> local;
    for (int f : faces)
      for (int k = 0; k < 3; ++k) {
        const int v = s.F(f, k);
        if (!local.count(v))
          local[v] = mesh.add_vertex(Kernel::Point_3(s.V(v, 0), s.V(v, 1), s.V(v, 2)));
      }
    for (int f : faces)
      if (mesh.add_face(local[s.F(f, 0)], local[s.F(f, 1)], local[s.F(f, 2)]) == Mesh::null_face())
        return {};
    std::vector<Mesh::Halfedge_index> cycles;
    CGAL::Polygon_mesh_processing::extract_boundary_cycles(mesh, std::back_inserter(cycles));
    const long euler = static_cast<long>(mesh.number_of_vertices()) -
                       static_cast<long>(mesh.number_of_edges()) +
                       static_cast<long>(mesh.number_of_faces());
    if (cycles.size() != 1 || euler != 1) return {};
    auto uvmap = mesh.add_property_map<Mesh::Vertex_index, Kernel::Point_2>("v:uv").first;
    const auto border = CGAL::Polygon_mesh_processing::longest_border(mesh).first;
    if (SMP::parameterize(mesh, SMP::LSCM_parameterizer_3<Mesh>(), border, uvmap) != SMP::OK)
      return {};

    FlatChart chart{faces, {}};
    chart.corners.reserve(3 * faces.size());
    for (int f : faces)
      for (int k = 0; k < 3; ++k) {
        const auto p = uvmap[local[s.F(f, k)]];
        chart.corners.emplace_back(p.x(), p.y());
      }
    double flat_area = 0, surface_area = 0;
    for (size_t i = 0; i < faces.size(); ++i) {
      flat_area += 0.5 * cross2(chart.corners[3 * i + 1] - chart.corners[3 * i],
                                chart.corners[3 * i + 2] - chart.corners[3 * i]);
      surface_area += area[faces[i]];
    }
    if (!(std::abs(flat_area) > 0) || !std::isfinite(flat_area)) return {};
    // LSCM's scale is arbitrary: make the chart's area its surface area (one texel density for
    // all charts); a mirrored solution is mirrored back.
    const double k = std::sqrt(surface_area / std::abs(flat_area));
    for (Vec2& p : chart.corners) p = Vec2(flat_area < 0 ? -p.x() : p.x(), p.y()) * k;
    Eigen::MatrixX2d uv(chart.corners.size(), 2);
    RowMatrixX3i F(faces.size(), 3);
    for (size_t i = 0; i < faces.size(); ++i) {
      if (cross2(chart.corners[3 * i + 1] - chart.corners[3 * i],
                 chart.corners[3 * i + 2] - chart.corners[3 * i]) <= 1e-12 * area[faces[i]])
        return {};
      F.row(i) = s.F.row(faces[i]);
    }
    for (size_t i = 0; i < chart.corners.size(); ++i)
      uv.row(i) << chart.corners[i].x(), 1.0 - chart.corners[i].y();
    if (uv_distortion(s_with(F), uv).stretch_l2 > opt.max_chart_stretch) return {};
    UVOverlapOptions overlap;
    overlap.min_area = 1e-9 * surface_area;
    overlap.max_pairs = 1;
    if (uv_overlap(uv, overlap).pair_count > 0) return {};
    return chart;
  }

  Surface s_with(const RowMatrixX3i& F) const { return Surface{s.V, F}; }

  // Breadth-first order of a chart's faces from its first, within the chart.
  std::vector<int> bfs_order(const std::vector<int>& faces) const {
    std::map<int, char> in;
    for (int f : faces) in[f] = 0;
    std::vector<int> order;
    for (int seed : faces) {
      if (in[seed]) continue;
      in[seed] = 1;
      order.push_back(seed);
      for (size_t i = order.size() - 1; i < order.size(); ++i)
        for (int k = 0; k < 3; ++k) {
          const int g = adjacent[order[i]][k];
          auto it = g >= 0 ? in.find(g) : in.end();
          if (it != in.end() && !it->second) it->second = 1, order.push_back(g);
        }
    }
    return order;
  }

  void process(const std::vector<int>& faces, double angle_degrees) {
    const double pi = 3.14159265358979323846;
    const auto charts = grow(faces, std::cos(angle_degrees * pi / 180));
    for (const auto& chart : charts) {
      if (chart.size() == 1) {
        done.push_back(single(chart[0]));
      } else if (auto flat = flatten(chart)) {
        done.push_back(std::move(*flat));
      } else if (charts.size() > 1) {
        process(chart, angle_degrees * 0.6);  // a tighter cone cuts it smaller
      } else {
        // The cone no longer cuts it: halve it along a breadth-first order.
        const std::vector<int> order = bfs_order(chart);
        const auto mid = order.begin() + static_cast<long>(order.size() / 2);
        std::vector<int> a(order.begin(), mid), b(mid, order.end());
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        process(a, angle_degrees);
        process(b, angle_degrees);
      }
    }
  }
};

// Rotates a chart to its smallest-area bounding rectangle (an edge of the convex hull lies on
// it), lying wide (width >= height), its lower-left corner at the origin. Returns (w, h).
Vec2 orient(FlatChart& chart) {
  std::vector<Vec2> p = chart.corners;
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Vec2> hull;  // Andrew's monotone chain
  for (int pass = 0; pass < 2; ++pass) {
    const size_t start = hull.size();
    for (const Vec2& q : p) {
      while (hull.size() >= start + 2 &&
             cross2(hull.back() - hull[hull.size() - 2], q - hull[hull.size() - 2]) <= 0)
        hull.pop_back();
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(p.begin(), p.end());
  }
  double best = std::numeric_limits<double>::infinity();
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
  for (size_t i = 0; i < hull.size(); ++i) {
    const Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() == 0) continue;
    const Vec2 x = e.normalized();
    Eigen::Matrix2d r;
    r << x.x(), x.y(), -x.y(), x.x();  // rotates e onto +x
    Eigen::AlignedBox2d box;
    for (const Vec2& q : hull) box.extend(r * q);
    if (box.volume() < best) best = box.volume(), R = r;
  }
  Eigen::AlignedBox2d box;
  for (const Vec2& q : chart.corners) box.extend(R * q);
  if (box.sizes().y() > box.sizes().x()) {
    Eigen::Matrix2d quarter;
    quarter << 0, -1, 1, 0;
    R = quarter * R;
  }
  box.setEmpty();
  for (Vec2& q : chart.corners) box.extend(q = R * q);
  for (Vec2& q : chart.corners) q -= box.min();
  return box.sizes();
}

// Skyline bottom-left packing of rectangles (sizes) into [0,1]^2, tallest first; each goes
// where its top is lowest (then leftmost). Fills `at` with lower-left corners; false if not all
// fit.
bool skyline_pack(const std::vector<Vec2>& sizes, std::vector<Vec2>& at) {
  struct Segment {
    double x, y, w;
  };
  std::vector<Segment> sky{{0, 0, 1}};
  std::vector<int> order(sizes.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return sizes[a].y() > sizes[b].y() ||
           (sizes[a].y() == sizes[b].y() && sizes[a].x() > sizes[b].x());
  });
  at.assign(sizes.size(), Vec2::Zero());
  const double eps = 1e-12;
  for (int r : order) {
    const double w = sizes[r].x(), h = sizes[r].y();
    double best_top = std::numeric_limits<double>::infinity(), best_x = 0, best_y = 0;
    for (size_t i = 0; i < sky.size(); ++i) {
      const double x = sky[i].x;
      if (x + w > 1 + eps) break;
      double y = 0;
      for (size_t j = i; j < sky.size() && sky[j].x < x + w - eps; ++j) y = std::max(y, sky[j].y);
      if (y + h <= 1 + eps && y + h < best_top) best_top = y + h, best_x = x, best_y = y;
    }
    if (!std::isfinite(best_top)) return false;
    at[r] = Vec2(best_x, best_y);
    std::vector<Segment> next{{best_x, best_y + h, w}};
    for (const Segment& seg : sky) {
      const double end = seg.x + seg.w;
      if (end <= best_x + eps || seg.x >= best_x + w - eps) {
        next.push_back(seg);  // beside the new rectangle
        continue;
      }
      if (seg.x < best_x) next.push_back({seg.x, seg.y, best_x - seg.x});
      if (end > best_x + w) next.push_back({best_x + w, seg.y, end - best_x - w});
    }
    std::sort(next.begin(), next.end(),
              [](const Segment& a, const Segment& b) { return a.x < b.x; });
    sky.clear();
    for (const Segment& seg : next) {
      if (seg.w <= eps) continue;
      if (!sky.empty() && sky.back().y == seg.y)
        sky.back().w += seg.w;
      else
        sky.push_back(seg);
    }
  }
  return true;
}

}  // namespace

UVAtlas uv_atlas(const Surface& surface, const UVAtlasOptions& options) {
  const int nf = static_cast<int>(surface.F.rows());
  if (nf == 0 || surface.V.rows() == 0) throw Error("uv_atlas: the surface has no faces");
  if (options.texture_size <= 0 || options.margin_texels < 0)
    throw Error("uv_atlas: texture size " + std::to_string(options.texture_size) + " / margin " +
                std::to_string(options.margin_texels) + " texels is invalid");
  Atlas atlas(surface, options);
  std::vector<int> all(nf);
  for (int f = 0; f < nf; ++f) all[f] = f;
  atlas.process(all, options.max_normal_deviation_degrees);

  std::vector<FlatChart>& charts = atlas.done;
  std::vector<Vec2> size(charts.size());
  double area = 0;
  for (size_t c = 0; c < charts.size(); ++c) {
    size[c] = orient(charts[c]);
    area += size[c].x() * size[c].y();
  }
  // The largest scale (UV per surface unit) at which the padded rectangles fit: bisection
  // between a scale that fits and the area bound 1 / sqrt(sum w h).
  const double margin = static_cast<double>(options.margin_texels) / options.texture_size;
  std::vector<Vec2> at, padded(charts.size());
  auto fits = [&](double scale) {
    for (size_t c = 0; c < charts.size(); ++c) padded[c] = size[c] * scale + Vec2(margin, margin);
    return skyline_pack(padded, at);
  };
  double hi = 1.0 / std::sqrt(area), lo = hi * 0.5;
  while (!fits(lo)) {
    lo *= 0.5;
    if (lo < hi * 1e-6)
      throw Error("uv_atlas: " + std::to_string(charts.size()) +
                  " charts do not fit the square with a margin of " +
                  std::to_string(options.margin_texels) + " texels at " +
                  std::to_string(options.texture_size) +
                  " (a larger texture size or a smaller padding makes room)");
  }
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? lo : hi) = mid;
  }
  fits(lo);

  UVAtlas out;
  out.uv_per_unit = lo;
  out.uv.resize(3 * static_cast<Eigen::Index>(nf), 2);
  out.chart_of_face.assign(nf, -1);
  out.charts.resize(charts.size());
  for (size_t c = 0; c < charts.size(); ++c) {
    // Lower-left corner in a y-up square; glTF's v runs down, so v = 1 - y.
    const Vec2 origin = at[c] + Vec2(0.5 * margin, 0.5 * margin);
    for (size_t i = 0; i < charts[c].faces.size(); ++i) {
      const int f = charts[c].faces[i];
      out.chart_of_face[f] = static_cast<int>(c);
      for (int k = 0; k < 3; ++k) {
        const Vec2 p = origin + charts[c].corners[3 * i + k] * lo;
        out.uv.row(3 * f + k) << p.x(), 1.0 - p.y();
      }
    }
    out.charts[c] = charts[c].faces;
  }
  out.split = uv_vertex_split(surface.F, out.uv);
  out.distortion = uv_distortion(surface, out.uv);
  return out;
}

}  // namespace agmap
