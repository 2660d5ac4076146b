// bench: the accuracy and speed tables of tools/bench/README.md. Four subcommands:
//   accuracy  the paper's Section 6.1 on N random points (Figs. 7-8, Table 1): l1 on the plane and
//             the bent cylinder over a sigma sweep, TI against TS; Delaunay vs skinny invariance
//   meshes    the euclidean map on every mesh of ../shared/data against exact polyhedral geodesics
//             (CGAL), with CGAL's heat method beside it
//   timing    vertices, neighbours, h, gamma, preprocessing and solve time (medians), peak memory
//             and the ratio of the solve to a plain Dijkstra over the same edges, on the shared
//             meshes and generated meshes of 10K to 1M vertices
//   speeds    the curvature preprocessing per vertex and the f1 / f2 solves against euclidean
//   refinement the observed order of convergence on refined icospheres and random planes
// Every table is markdown on stdout. Timings are medians of --repeat runs in this process.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include "agmap/error.h"
#include "agmap/extract/surface_query.h"
#include "agmap/geometry/curvature.h"
#include "agmap/geometry/reference_geodesic.h"
#include "agmap/geometry/sampled_surfaces.h"
#include "agmap/io/asset.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/shapes.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "agmap/speed/curvature_speed.h"
#include "curvature.h"
#include "median.h"
#include "segment_update_scan.h"

using namespace agmap;

namespace {

constexpr double kPi = 3.14159265358979323846;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using bench::median;

// Mean and max of |u - exact| / exact over vertices where both are finite and exact > 0 (the
// paper's mean relative error, MRE); count says how many vertices entered.
struct RelativeError {
  double mean = 0, max = 0;
  long count = 0;
  long unreached = 0;  // exact finite but u infinite: a solver failure, reported not hidden
};

RelativeError relative_error(const std::vector<double>& u, const std::vector<double>& exact) {
  RelativeError e;
  double sum = 0;
  for (size_t i = 0; i < u.size(); ++i) {
    if (!std::isfinite(exact[i]) || !(exact[i] > 0)) continue;
    if (!std::isfinite(u[i])) {
      ++e.unreached;
      continue;
    }
    const double r = std::abs(u[i] - exact[i]) / exact[i];
    sum += r;
    e.max = std::max(e.max, r);
    ++e.count;
  }
  e.mean = e.count ? sum / e.count : std::numeric_limits<double>::quiet_NaN();
  return e;
}

// The vertex nearest a point, for sources placed by position.
int nearest_vertex(const Surface& s, const Eigen::RowVector3d& p) {
  int best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (int v = 0; v < s.V.rows(); ++v) {
    const double d = (s.V.row(v) - p).squaredNorm();
    if (d < bd) bd = d, best = v;
  }
  return best;
}

// The first vertex some face references (welded meshes may keep unreferenced ones).
int first_referenced_vertex(const Surface& s) {
  int best = std::numeric_limits<int>::max();
  for (int f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) best = std::min(best, s.F(f, c));
  return best;
}

// ---- memory: VmRSS / VmHWM of this process ---------------------------------------------------

long status_kib(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(in, line))
    if (line.compare(0, key.size(), key) == 0) return std::stol(line.substr(key.size()));
  return -1;
}

// Resets VmHWM to the current RSS (Linux >= 4.0), after giving freed heap back to the system, so
// the next peak measures only what comes after. Returns false where the kernel refuses.
bool reset_peak() {
  malloc_trim(0);
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

// ---- the Dijkstra baseline -------------------------------------------------------------------

struct EdgeGraph {
  Adjacency adjacency;
  std::vector<double> length;  // parallel to adjacency.neighbors
};

EdgeGraph edge_graph(const Surface& s) {
  EdgeGraph g;
  g.adjacency = vertex_adjacency(s);
  g.length.resize(g.adjacency.neighbors.size());
  for (int v = 0; v < s.V.rows(); ++v)
    for (int k = g.adjacency.offsets[v]; k < g.adjacency.offsets[v + 1]; ++k)
      g.length[k] = (s.V.row(v) - s.V.row(g.adjacency.neighbors[k])).norm();
  return g;
}

// Plain Dijkstra over mesh edges with a binary heap and lazy deletion: the cheapest possible
// "geodesic" on the same vertices, the yardstick for the solver's cost.
std::vector<double> dijkstra(const EdgeGraph& g, const std::vector<int>& sources) {
  const int n = static_cast<int>(g.adjacency.offsets.size()) - 1;
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (int s : sources) d[s] = 0, heap.emplace(0.0, s);
  while (!heap.empty()) {
    auto [dv, v] = heap.top();
    heap.pop();
    if (dv > d[v]) continue;
    for (int k = g.adjacency.offsets[v]; k < g.adjacency.offsets[v + 1]; ++k) {
      const int w = g.adjacency.neighbors[k];
      const double dw = dv + g.length[k];
      if (dw < d[w]) d[w] = dw, heap.emplace(dw, w);
    }
  }
  return d;
}

// ---- accuracy: Section 6.1 ----------------------------------------------------------------------

struct AccuracyArgs {
  int points = 22000;
  std::vector<double> sigmas = {1, 2, 3, 4, 5, 6, 8};
  unsigned long seed = 1;
};

// TI's front chords for every table (the top-level --chord-clearance and --chord-spacings).
FrontChordOptions g_chords;

SolverOptions ti_options(double sigma) {
  SolverOptions o;
  o.kind = SolverKind::ti;
  o.neighbourhood.sigma = sigma;
  o.detail.chords = g_chords;
  return o;
}

SolverOptions ts_options() {
  SolverOptions o;
  o.kind = SolverKind::ts;
  return o;
}

struct Run {
  AGMap map;
  double seconds = 0;  // construction and solve, wall clock
};

Run run_solver(const Surface& s, const SpeedField& f, int source, const SolverOptions& o) {
  const auto t0 = Clock::now();
  Run r;
  r.map = ag_map(s, f, {source}, o);
  r.seconds = seconds_since(t0);
  return r;
}

void accuracy(const AccuracyArgs& a) {
  SquareSampleOptions so;
  so.count = a.points;
  so.seed = a.seed;
  const RowMatrixX2d points = sample_unit_square(so);
  const Surface plane = delaunay_plane(points);
  const SkinnyResult skinny = skinny_retriangulation(plane);
  const BentCylinder cyl = bent_cylinder(plane);
  const int source = nearest_vertex(plane, Eigen::RowVector3d(0.5, 0.5, 0));
  const int cyl_source = cyl.of_plane[source];

  // Exact l1 maps: |dx| + |dy| on the plane; |dz| + R * (angle difference) on the cylinder, the
  // (axis, circumference) frame of l1_speed(axis z).
  std::vector<double> exact_plane(plane.V.rows()), exact_cyl(cyl.surface.V.rows());
  for (int v = 0; v < plane.V.rows(); ++v)
    exact_plane[v] =
        std::abs(plane.V(v, 0) - plane.V(source, 0)) + std::abs(plane.V(v, 1) - plane.V(source, 1));
  for (int v = 0; v < cyl.surface.V.rows(); ++v) {
    const Eigen::RowVector3d p = cyl.surface.V.row(v), q = cyl.surface.V.row(cyl_source);
    double dtheta = std::abs(std::atan2(p.y(), p.x()) - std::atan2(q.y(), q.x()));
    dtheta = std::min(dtheta, 2 * kPi - dtheta);
    exact_cyl[v] = std::abs(p.z() - q.z()) + cyl.radius * dtheta;
  }
  const SpeedField plane_speed = l1_speed(plane, 0);
  const SpeedField skinny_speed = l1_speed(skinny.surface, 0);
  const SpeedField cyl_speed = l1_speed(cyl.surface, 2);

  std::printf(
      "## Accuracy: l1 on %d random points (seed %lu), source vertex %d near (0.5, 0.5)\n\n",
      a.points, a.seed, source);
  std::printf(
      "Plane: %ld vertices, %ld triangles; cylinder: %ld vertices (seam stitched), radius "
      "1/(2 pi). Skinny: %d of the Delaunay edges flipped.\n\n",
      static_cast<long>(plane.V.rows()), static_cast<long>(plane.F.rows()),
      static_cast<long>(cyl.surface.V.rows()), skinny.flips);

  const Run ts_plane = run_solver(plane, plane_speed, source, ts_options());
  const Run ts_cyl = run_solver(cyl.surface, cyl_speed, cyl_source, ts_options());
  const RelativeError ts_pe = relative_error(ts_plane.map.distance, exact_plane);
  const RelativeError ts_ce = relative_error(ts_cyl.map.distance, exact_cyl);

  // The euclidean map on the plane is the cone |x - x_s|, which no triangulation represents
  // exactly, so it shows triangulation dependence that the piecewise-linear l1 map hides.
  std::vector<double> exact_euclid(plane.V.rows());
  for (int v = 0; v < plane.V.rows(); ++v)
    exact_euclid[v] = (plane.V.row(v) - plane.V.row(source)).norm();
  const SpeedField plane_euclid = euclidean_speed(plane);
  const SpeedField skinny_euclid = euclidean_speed(skinny.surface);
  const RelativeError ts_ee = relative_error(
      run_solver(plane, plane_euclid, source, ts_options()).map.distance, exact_euclid);

  std::printf(
      "### Sigma sweep (Fig. 7c, 7e): mean relative error (MRE); TS does not depend on sigma\n\n");
  std::printf(
      "| solver | sigma | mean neighbours | h_max | l1 plane MRE | l1 plane max | l1 cylinder MRE "
      "| euclidean plane MRE | unreached | l1 plane s | l1 cylinder s |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::printf("| TS | - | %.1f | - | %.4f%% | %.2f%% | %.3f%% | %.4f%% | %ld | %.3f | %.3f |\n",
              ts_plane.map.stats.mean_neighbours, 100 * ts_pe.mean, 100 * ts_pe.max,
              100 * ts_ce.mean, 100 * ts_ee.mean,
              ts_pe.unreached + ts_ce.unreached + ts_ee.unreached, ts_plane.seconds,
              ts_cyl.seconds);
  for (double sigma : a.sigmas) {
    const Run tp = run_solver(plane, plane_speed, source, ti_options(sigma));
    const Run tc = run_solver(cyl.surface, cyl_speed, cyl_source, ti_options(sigma));
    const Run te = run_solver(plane, plane_euclid, source, ti_options(sigma));
    const RelativeError pe = relative_error(tp.map.distance, exact_plane);
    const RelativeError ce = relative_error(tc.map.distance, exact_cyl);
    const RelativeError ee = relative_error(te.map.distance, exact_euclid);
    std::printf(
        "| TI | %.1f | %.1f | %.4f | %.4f%% | %.2f%% | %.3f%% | %.4f%% | %ld | %.3f | %.3f |\n",
        sigma, tp.map.stats.mean_neighbours, tp.map.stats.h_max, 100 * pe.mean, 100 * pe.max,
        100 * ce.mean, 100 * ee.mean, pe.unreached + ce.unreached + ee.unreached, tp.seconds,
        tc.seconds);
    std::fflush(stdout);
  }
  std::printf(
      "\nunreached: vertices the exact map reaches but the solver left at +inf, summed over the "
      "three maps of the row (should be 0; MRE is over the reached ones).\n\n");

  std::printf(
      "### Table 1 analogue: seconds (construction + solve, one run), l1, TI at sigma = 4\n\n");
  const Run ti_plane4 = run_solver(plane, plane_speed, source, ti_options(4));
  const Run ti_cyl4 = run_solver(cyl.surface, cyl_speed, cyl_source, ti_options(4));
  std::printf("| model | TS s | TI s | TI / TS |\n|---|---:|---:|---:|\n");
  std::printf("| plane | %.3f | %.3f | %.2f |\n", ts_plane.seconds, ti_plane4.seconds,
              ti_plane4.seconds / ts_plane.seconds);
  std::printf("| cylinder | %.3f | %.3f | %.2f |\n\n", ts_cyl.seconds, ti_cyl4.seconds,
              ti_cyl4.seconds / ts_cyl.seconds);

  // Invariance: the same points, two triangulations. The change is measured relative to the
  // exact value so that both solvers are judged on one scale.
  std::printf("### Triangulation invariance: Delaunay vs skinny on the same points (plane)\n\n");
  std::printf("Change: |u_Delaunay - u_skinny| / exact per vertex.\n\n");
  std::printf(
      "| metric | solver | MRE Delaunay | MRE skinny | mean change | max change "
      "|\n|---|---|---:|---:|---:|---:|\n");
  for (int metric = 0; metric < 2; ++metric) {
    const SpeedField& fd = metric == 0 ? plane_speed : plane_euclid;
    const SpeedField& fs = metric == 0 ? skinny_speed : skinny_euclid;
    const std::vector<double>& exact = metric == 0 ? exact_plane : exact_euclid;
    for (int k = 0; k < 2; ++k) {
      const SolverOptions o = k == 0 ? ti_options(4) : ts_options();
      const Run d = run_solver(plane, fd, source, o);
      const Run s = run_solver(skinny.surface, fs, source, o);
      double sum = 0, mx = 0;
      long n = 0;
      for (size_t v = 0; v < exact.size(); ++v) {
        if (!(exact[v] > 0)) continue;
        const double c = std::abs(d.map.distance[v] - s.map.distance[v]) / exact[v];
        if (!std::isfinite(c)) continue;
        sum += c, mx = std::max(mx, c), ++n;
      }
      std::printf("| %s | %s | %.4f%% | %.4f%% | %.4f%% | %.2f%% |\n",
                  metric == 0 ? "l1" : "euclidean", k == 0 ? "TI (sigma 4)" : "TS",
                  100 * relative_error(d.map.distance, exact).mean,
                  100 * relative_error(s.map.distance, exact).mean, 100 * sum / n, 100 * mx);
    }
  }
  std::printf("\n");
}

// ---- meshes: euclidean vs exact and heat ------------------------------------------------------

// The shared assets the tables cover, relative to the data folder.
const std::vector<std::string> kSharedAssets = {"meshes/spot/spot.obj",
                                                "meshes/fandisk.obj",
                                                "meshes/stanford-bunny.obj",
                                                "meshes/woody.obj",
                                                "gltf/Duck/glTF-Binary/Duck.glb",
                                                "gltf/Fox/glTF-Binary/Fox.glb",
                                                "gltf/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf",
                                                "gltf/Box/glTF-Binary/Box.glb"};

struct NamedSurface {
  std::string name;
  Surface surface;
};

// Every mesh of every shared asset that loads; a failure is printed, not fatal.
std::vector<NamedSurface> shared_surfaces(const std::string& data, int max_vertices) {
  std::vector<NamedSurface> out;
  for (const std::string& rel : kSharedAssets) {
    try {
      const Asset asset = load_asset(data + "/" + rel);
      for (const MeshSurface& m : asset.meshes) {
        if (m.surface.F.rows() == 0 || m.surface.V.rows() > max_vertices) continue;
        const std::string name = rel.substr(rel.find_last_of('/') + 1) +
                                 (asset.meshes.size() > 1 ? "#" + std::to_string(m.mesh) : "");
        out.push_back({name, m.surface});
      }
    } catch (const std::exception& e) {
      std::printf("(skipped %s: %s)\n\n", rel.c_str(), e.what());
    }
  }
  return out;
}

struct MeshesArgs {
  int max_vertices = 100000;
  SolverOptions ti = ti_options(4);
  std::string projection = "arc";
  std::string dump_dir;  // per-vertex CSV (x, y, z, exact, ti, ts, heat) per mesh, for plots
};

void meshes(const std::string& data, const MeshesArgs& args) {
  const int max_vertices = args.max_vertices;
  std::printf(
      "## Euclidean map vs exact polyhedral geodesics (CGAL Surface_mesh_shortest_path)\n\n");
  std::printf("TI: sigma %g, n_i %d, %s h, %s projection, ", args.ti.neighbourhood.sigma,
              args.ti.neighbourhood.target_count,
              args.ti.neighbourhood.per_vertex ? "per-vertex" : "global", args.projection.c_str());
  if (args.ti.detail.short_segments)
    std::printf(
        "rows cut where the normal turns %.0f degrees (floor %.1f spacings) and at the boundary, "
        "eq. (5) on "
        "segments of row neighbours up to %.1f spacings.\n\n",
        args.ti.neighbourhood.max_normal_angle * 180 / kPi, args.ti.neighbourhood.min_sigma,
        args.ti.detail.max_segment_spacings);
  else
    std::printf("plain eq. (4) rows, every AF segment.\n\n");
  std::printf(
      "Source: the first referenced vertex. MRE over the vertices the exact distance reaches.\n\n");
  const std::vector<NamedSurface> list = shared_surfaces(data, max_vertices);
  std::printf(
      "| mesh | vertices | TI MRE | TI max | TS MRE | heat (iDT) MRE | heat max | TI s | TS s | "
      "heat s | exact s |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const NamedSurface& m : list) {
    try {
      const int source = first_referenced_vertex(m.surface);
      auto t0 = Clock::now();
      const std::vector<double> exact = exact_geodesic_distance(m.surface, {source});
      const double t_exact = seconds_since(t0);
      t0 = Clock::now();
      const std::vector<double> heat = heat_method_distance(m.surface, {source});
      const double t_heat = seconds_since(t0);
      const SpeedField speed = euclidean_speed(m.surface);
      const Run ti = run_solver(m.surface, speed, source, args.ti);
      const Run ts = run_solver(m.surface, speed, source, ts_options());
      const RelativeError ti_e = relative_error(ti.map.distance, exact);
      const RelativeError ts_e = relative_error(ts.map.distance, exact);
      const RelativeError heat_e = relative_error(heat, exact);
      if (!args.dump_dir.empty()) {
        std::ofstream csv(args.dump_dir + "/" + m.name + ".csv");
        csv << "x,y,z,exact,ti,ts,heat\n";
        csv.precision(9);
        for (int v = 0; v < m.surface.V.rows(); ++v)
          csv << m.surface.V(v, 0) << ',' << m.surface.V(v, 1) << ',' << m.surface.V(v, 2) << ','
              << exact[v] << ',' << ti.map.distance[v] << ',' << ts.map.distance[v] << ','
              << heat[v] << '\n';
        std::ofstream obj(args.dump_dir + "/" + m.name + ".obj");  // the welded mesh the rows index
        obj.precision(9);
        for (int v = 0; v < m.surface.V.rows(); ++v)
          obj << "v " << m.surface.V(v, 0) << ' ' << m.surface.V(v, 1) << ' ' << m.surface.V(v, 2)
              << '\n';
        for (int f = 0; f < m.surface.F.rows(); ++f)
          obj << "f " << m.surface.F(f, 0) + 1 << ' ' << m.surface.F(f, 1) + 1 << ' '
              << m.surface.F(f, 2) + 1 << '\n';
      }
      std::printf(
          "| %s | %ld | %.3f%% | %.1f%% | %.3f%% | %.3f%% | %.1f%% | %.3f | %.3f | %.3f | %.2f |\n",
          m.name.c_str(), static_cast<long>(m.surface.V.rows()), 100 * ti_e.mean, 100 * ti_e.max,
          100 * ts_e.mean, 100 * heat_e.mean, 100 * heat_e.max, ti.seconds, ts.seconds, t_heat,
          t_exact);
      if (ti_e.unreached || ts_e.unreached)
        std::printf("| (%s: TI left %ld, TS %ld reachable vertices unreached) |||||||||||\n",
                    m.name.c_str(), ti_e.unreached, ts_e.unreached);
    } catch (const std::exception& e) {
      std::printf("| %s | %ld | failed: %s |||||||||\n", m.name.c_str(),
                  static_cast<long>(m.surface.V.rows()), e.what());
    }
    std::fflush(stdout);
  }
  std::printf("\n");
}

// ---- refinement: observed order of convergence -----------------------------------------------

struct RefinementRow {
  std::string name;
  long vertices = 0;
  double h = 0;
  double ti = 0, ts = 0;          // MRE
  double ti_abs = 0, ts_abs = 0;  // mean |u - exact| / mean exact
};

// mean |u - exact| over mean exact, over the vertices both reach: unlike the MRE it is not
// dominated by the first rings round a point source, whose relative error does not fall with h.
double normalised_abs_error(const std::vector<double>& u, const std::vector<double>& exact) {
  double num = 0, den = 0;
  for (size_t i = 0; i < u.size(); ++i)
    if (std::isfinite(u[i]) && std::isfinite(exact[i]))
      num += std::abs(u[i] - exact[i]), den += exact[i];
  return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

void fill_errors(RefinementRow& r, const std::vector<double>& ti, const std::vector<double>& ts,
                 const std::vector<double>& exact) {
  r.ti = relative_error(ti, exact).mean;
  r.ts = relative_error(ts, exact).mean;
  r.ti_abs = normalised_abs_error(ti, exact);
  r.ts_abs = normalised_abs_error(ts, exact);
}

// order_k = log(e_{k-1} / e_k) / log(h_{k-1} / h_k): the observed order between two levels.
void print_refinement(const std::string& title, const std::vector<RefinementRow>& rows) {
  std::printf("### %s\n\n", title.c_str());
  std::printf(
      "| mesh | V | mean edge | TI MRE | order | TS MRE | order | TI abs | order | TS abs | order "
      "|\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (size_t k = 0; k < rows.size(); ++k) {
    const RefinementRow& r = rows[k];
    auto order = [&](double RefinementRow::*e) {
      if (k == 0) return std::string("-");
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.2f",
                    std::log(rows[k - 1].*e / r.*e) / std::log(rows[k - 1].h / r.h));
      return std::string(buf);
    };
    std::printf("| %s | %ld | %.4g | %.4f%% | %s | %.4f%% | %s | %.4f%% | %s | %.4f%% | %s |\n",
                r.name.c_str(), r.vertices, r.h, 100 * r.ti, order(&RefinementRow::ti).c_str(),
                100 * r.ts, order(&RefinementRow::ts).c_str(), 100 * r.ti_abs,
                order(&RefinementRow::ti_abs).c_str(), 100 * r.ts_abs,
                order(&RefinementRow::ts_abs).c_str());
    std::fflush(stdout);
  }
  std::printf("\n");
}

void refinement(int max_level, int max_points) {
  std::printf("## Refinement: observed order of convergence (TI at default settings, TS)\n\n");
  std::printf(
      "order = log(e_coarse / e_fine) / log(h_coarse / h_fine), h the mean edge length (extract/"
      "surface_query.h); MRE the mean "
      "relative error, abs = mean |u - exact| / mean exact.\n\n");
  {
    std::vector<RefinementRow> rows;
    for (int level = 2; level <= max_level; ++level) {
      const Surface s = icosphere(level);
      std::vector<double> exact(s.V.rows());
      for (int v = 0; v < s.V.rows(); ++v)
        exact[v] = std::acos(std::clamp(s.V.row(v).dot(s.V.row(0)), -1.0, 1.0));
      const SpeedField f = euclidean_speed(s);
      RefinementRow r{"icosphere " + std::to_string(level), long(s.V.rows()),
                      mean_edge_length(s, vertex_adjacency(s))};
      fill_errors(r, run_solver(s, f, 0, ti_options(4)).map.distance,
                  run_solver(s, f, 0, ts_options()).map.distance, exact);
      rows.push_back(r);
    }
    print_refinement("Euclidean on the unit icosphere against great circles (source vertex 0)",
                     rows);
  }
  for (int metric = 0; metric < 2; ++metric) {
    std::vector<RefinementRow> rows;
    for (int n = 1375; n <= max_points; n *= 4) {
      SquareSampleOptions so;
      so.count = n;
      so.seed = 1;
      const Surface plane = delaunay_plane(sample_unit_square(so));
      const int source = nearest_vertex(plane, Eigen::RowVector3d(0.5, 0.5, 0));
      std::vector<double> exact(plane.V.rows());
      for (int v = 0; v < plane.V.rows(); ++v) {
        const double dx = plane.V(v, 0) - plane.V(source, 0),
                     dy = plane.V(v, 1) - plane.V(source, 1);
        exact[v] = metric == 0 ? std::abs(dx) + std::abs(dy) : std::sqrt(dx * dx + dy * dy);
      }
      const SpeedField f = metric == 0 ? l1_speed(plane, 0) : euclidean_speed(plane);
      RefinementRow r{"random plane " + std::to_string(n), long(plane.V.rows()),
                      mean_edge_length(plane, vertex_adjacency(plane))};
      fill_errors(r, run_solver(plane, f, source, ti_options(4)).map.distance,
                  run_solver(plane, f, source, ts_options()).map.distance, exact);
      rows.push_back(r);
    }
    print_refinement(metric == 0 ? "l1 on random planes (Delaunay), source near (0.5, 0.5)"
                                 : "Euclidean on random planes (Delaunay), source near (0.5, 0.5)",
                     rows);
  }
}

// ---- timing -----------------------------------------------------------------------------------

struct TimingArgs {
  int repeat = 5;
  int max_vertices = 200000;
  int min_vertices = 0;   // skip smaller meshes (to run only the big rows)
  bool global_h = false;  // also a row with the paper's single global h for each mesh
};

void timing_row(const std::string& name, const Surface& s, const TimingArgs& a, bool per_vertex) {
  const int source = first_referenced_vertex(s);
  const SpeedField speed = euclidean_speed(s);
  SolverOptions o = ti_options(4);
  o.neighbourhood.per_vertex = per_vertex;
  // Big meshes get fewer repetitions: a 1M-vertex row must finish in minutes on 2 cores.
  const int reps = s.V.rows() > 300000 ? std::min(a.repeat, 2) : a.repeat;

  const bool reset = reset_peak();
  const long rss0 = status_kib("VmRSS");
  std::vector<double> pre, solve, dij;
  AGMap map;
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    AGMapSolver solver(s, speed, o);
    pre.push_back(seconds_since(t0));
    t0 = Clock::now();
    map = solver.solve({source});
    solve.push_back(seconds_since(t0));
  }
  const long hwm = status_kib("VmHWM");
  const EdgeGraph g = edge_graph(s);
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    const std::vector<double> d = dijkstra(g, {source});
    dij.push_back(seconds_since(t0));
    if (!std::isfinite(d[source])) throw Error("bench: Dijkstra lost its source");
  }
  const double n = static_cast<double>(s.V.rows());
  const double peak_bytes = 1024.0 * static_cast<double>(hwm - rss0);
  std::printf(
      "| %s%s | %ld | %.1f | %d | %.4g / %.4g | %.3g | %.3f | %.3f | %.3f | %.1f | %.4f | %.1f | "
      "%.0f%s |\n",
      name.c_str(), per_vertex ? "" : " (global h)", static_cast<long>(s.V.rows()),
      map.stats.mean_neighbours, map.stats.max_neighbours, map.stats.h_min, map.stats.h_max,
      map.stats.gamma, median(pre), median(solve), 1e9 * median(solve) / (n * std::log2(n)),
      map.stats.mean_near_front, median(dij), median(solve) / median(dij), peak_bytes / n,
      reset ? "" : "*");
  std::fflush(stdout);
}

void timing(const std::string& data, const TimingArgs& a) {
  std::printf(
      "## Timing: euclidean TI (sigma 4, n_i 64, per-vertex h_i), single source, medians of %d "
      "runs\n\n",
      a.repeat);
  std::printf(
      "pre: neighbourhoods and set-up (AGMapSolver construction); solve: AGMapSolver::solve; "
      "ns/(V log2 V): solve time normalised by M log M; NF: mean near-front evaluations per "
      "vertex; Dijkstra: a binary-heap Dijkstra over the same mesh's edges in the same run; "
      "bytes/vertex: peak RSS growth (VmHWM after the runs minus VmRSS before) per vertex.\n\n");
  std::printf(
      "| mesh | V | mean nbrs | max nbrs | h_min / h_max | gamma | pre s | solve s | ns/(V log2 V) "
      "| NF | Dijkstra s | solve/Dijkstra | bytes/vertex |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<NamedSurface> list = shared_surfaces(data, a.max_vertices);
  {
    SquareSampleOptions so;
    so.count = 22000;
    list.push_back({"random plane 22K", delaunay_plane(sample_unit_square(so))});
  }
  // Generated: grids and icospheres from about 10K to 1M vertices.
  const std::vector<std::pair<std::string, std::function<Surface()>>> generated = {
      {"grid 100x100", [] { return grid_plane(100, 100); }},
      {"icosphere 5", [] { return icosphere(5); }},
      {"grid 200x200", [] { return grid_plane(200, 200); }},
      {"icosphere 6", [] { return icosphere(6); }},
      {"grid 316x316", [] { return grid_plane(316, 316); }},
      {"icosphere 7", [] { return icosphere(7); }},
      {"grid 707x707", [] { return grid_plane(707, 707); }},
      {"icosphere 8", [] { return icosphere(8); }},
      {"grid 1000x1000", [] { return grid_plane(1000, 1000); }}};
  for (const auto& [name, make] : generated) {
    Surface s = make();
    if (s.V.rows() <= a.max_vertices) list.push_back({name, std::move(s)});
  }
  for (const NamedSurface& m : list) {
    if (m.surface.V.rows() < a.min_vertices) continue;
    try {
      timing_row(m.name, m.surface, a, true);
      if (a.global_h) timing_row(m.name, m.surface, a, false);
    } catch (const std::exception& e) {
      std::printf("| %s | %ld | failed: %s |||||||||||\n", m.name.c_str(),
                  static_cast<long>(m.surface.V.rows()), e.what());
    }
  }
  std::printf("\n(* VmHWM could not be reset: the peak is of the whole run so far.)\n\n");
}

// ---- speeds -----------------------------------------------------------------------------------

// Issue 4's row: what the curvature preprocessing costs beside the solve, and what the
// anisotropic speeds cost against the euclidean one on the same mesh, medians of `repeat` runs.
void speeds(const std::string& data, int max_vertices, int repeat) {
  std::printf(
      "## Curvature speeds: preprocessing and solve, TI sigma 4, default gamma 4, medians of %d "
      "runs\n\n",
      repeat);
  std::printf(
      "curv: CGAL jet fitting of N and C over the geodesic neighbourhoods (incl. those "
      "neighbourhoods); "
      "f1, f2: TI solve with the curvature and curvature-variation speeds (AGMapSolver "
      "construction "
      "and solve); share: curv / (curv + f1).\n\n");
  std::printf(
      "| mesh | V | curv s | curv us/vertex | euclidean s | f1 s | f1 / euclidean | f2 s | f2 / "
      "euclidean | share |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const NamedSurface& m : shared_surfaces(data, max_vertices)) {
    try {
      const int source = first_referenced_vertex(m.surface);
      std::vector<double> tc, te, t1, t2;
      for (int r = 0; r < repeat; ++r) {
        auto t0 = Clock::now();
        const Curvature curv = curvature(m.surface);
        tc.push_back(seconds_since(t0));
        const SpeedField fe = euclidean_speed(m.surface);
        const SpeedField f1 = curvature_speed(m.surface, curv);
        const SpeedField f2 = curvature_variation_speed(m.surface, curv);
        for (auto [field, times] :
             {std::pair{&fe, &te}, std::pair{&f1, &t1}, std::pair{&f2, &t2}}) {
          t0 = Clock::now();
          const AGMap map = ag_map(m.surface, *field, {source}, ti_options(4));
          times->push_back(seconds_since(t0));
        }
      }
      const double n = static_cast<double>(m.surface.V.rows());
      std::printf("| %s | %ld | %.3f | %.1f | %.3f | %.3f | %.1f | %.3f | %.1f | %.0f%% |\n",
                  m.name.c_str(), static_cast<long>(n), median(tc), 1e6 * median(tc) / n,
                  median(te), median(t1), median(t1) / median(te), median(t2),
                  median(t2) / median(te), 100 * median(tc) / (median(tc) + median(t1)));
    } catch (const std::exception& e) {
      std::printf("| %s | %ld | failed: %s ||||||||\n", m.name.c_str(),
                  static_cast<long>(m.surface.V.rows()), e.what());
    }
    std::fflush(stdout);
  }
  std::printf("\n");
}

}  // namespace

namespace agmap {
void point_normal_timing(const std::string& data, int repeat);  // normals.cpp
void pipeline_tables(const std::string& data, const std::vector<std::string>& tables, int repeat,
                     int max_vertices, int largest, bool f1_solve,
                     const std::vector<std::string>& metrics, const std::string& mesh_dir,
                     bool print_repeats);  // prep.cpp
}  // namespace agmap

int main(int argc, char** argv) {
  CLI::App app{"agmap bench: accuracy and timing tables for tools/bench/README.md"};
  app.require_subcommand(1);
  // Default: CMake's AGMAP_SHARED_DIR (../shared beside the repository unless configured).
  std::string data = AGMAP_DEFAULT_DATA;
  app.add_option("--data", data, "the shared data folder")->check(CLI::ExistingDirectory);
  app.add_option("--chord-clearance", g_chords.clearance,
                 "TI's front chords: empty-ball radius over half the chord (0: none)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--chord-spacings", g_chords.max_spacings,
                 "TI's front chords: longest, in sample spacings (0: any)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--chord-normal-angle", g_chords.max_normal_angle,
                 "TI's front chords: most normal turn, radians (0: any)");

  AccuracyArgs acc;
  CLI::App* acc_cmd =
      app.add_subcommand("accuracy", "Section 6.1: l1 plane and cylinder, sigma sweep, invariance");
  acc_cmd->add_option("--points", acc.points, "random points in the unit square")
      ->check(CLI::Range(100, 5000000));
  acc_cmd->add_option("--sigma", acc.sigmas, "sigma values of the sweep (eq. 4)");
  acc_cmd->add_option("--seed", acc.seed, "point-set seed");

  MeshesArgs mesh_args;
  bool mesh_global_h = false;
  CLI::App* mesh_cmd =
      app.add_subcommand("meshes", "euclidean TI/TS vs exact geodesics and the heat method");
  mesh_cmd->add_option("--max-vertices", mesh_args.max_vertices, "skip larger meshes");
  mesh_cmd->add_option("--sigma", mesh_args.ti.neighbourhood.sigma, "TI's sigma (eq. 4)");
  mesh_cmd->add_option("--neighbors", mesh_args.ti.neighbourhood.target_count, "TI's n_i (eq. 4)");
  mesh_cmd->add_option("--projection", mesh_args.projection, "TI's tangent projection")
      ->check(CLI::IsMember({"arc", "chord", "orthogonal"}));
  mesh_cmd->add_flag("--global-h", mesh_global_h, "TI with the paper's single global h");
  double mesh_angle_deg = -1;
  mesh_cmd->add_option("--max-normal-angle", mesh_angle_deg,
                       "TI rows stop where the normal turns this many degrees");
  mesh_cmd->add_option("--min-sigma", mesh_args.ti.neighbourhood.min_sigma,
                       "floor of a cut row, in spacings");
  mesh_cmd->add_option(
      "--max-segment-spacings", mesh_args.ti.detail.max_segment_spacings,
      "eq. (5) only on AF segments up to this many spacings (0: row membership only)");
  mesh_cmd->add_flag("!--no-coarse-pairs", mesh_args.ti.detail.coarse_pairs,
                     "TI without the rows' coarse pairs in regions and candidate sets (ti.cpp)");
  bool mesh_plain_rows = false;
  mesh_cmd->add_flag("--plain-rows", mesh_plain_rows,
                     "TI with eq. (4) balls and every AF segment (no curvature cut, boundary "
                     "visibility or short segments)");
  mesh_cmd
      ->add_option("--dump", mesh_args.dump_dir,
                   "write per-vertex CSVs (x,y,z,exact,ti,ts,heat) here")
      ->check(CLI::ExistingDirectory);

  int refine_level = 6, refine_points = 88000;
  CLI::App* ref_cmd =
      app.add_subcommand("refinement", "observed order of convergence under refinement");
  ref_cmd->add_option("--max-level", refine_level, "finest icosphere level")
      ->check(CLI::Range(3, 8));
  ref_cmd->add_option("--max-points", refine_points, "most random plane points (1375 x 4^k)");

  TimingArgs tim;
  CLI::App* tim_cmd = app.add_subcommand("timing", "preprocessing, solve, Dijkstra ratio, memory");
  tim_cmd->add_option("--repeat", tim.repeat, "runs per mesh; the median is reported")
      ->check(CLI::Range(1, 100));
  tim_cmd->add_option("--max-vertices", tim.max_vertices,
                      "skip larger meshes (the 1M rows are slow)");
  tim_cmd->add_option("--min-vertices", tim.min_vertices, "skip smaller meshes");
  tim_cmd->add_flag("--global-h", tim.global_h, "also time the paper's single global h");

  int speeds_max = 100000, speeds_repeat = 3;
  CLI::App* speeds_cmd =
      app.add_subcommand("speeds", "curvature preprocessing and f1/f2 solves against euclidean");
  speeds_cmd->add_option("--max-vertices", speeds_max, "skip larger meshes");
  speeds_cmd->add_option("--repeat", speeds_repeat, "runs per mesh; the median is reported")
      ->check(CLI::Range(1, 100));

  int normals_repeat = 3;
  CLI::App* normals_cmd =
      app.add_subcommand("normals", "point-cloud normal estimation: sequential vs TBB (bunny)");
  normals_cmd->add_option("--repeat", normals_repeat, "runs; the median is reported")
      ->check(CLI::Range(1, 100));

  bench::CurvatureBenchArgs curv_args;
  std::string curv_solver = "ti";
  CLI::App* curv_cmd = app.add_subcommand(
      "curvature",
      "f1 / f2 maps against euclidean: minima, contour pieces, near front, solve time");
  curv_cmd
      ->add_option("--extra", curv_args.extra,
                   "a folder of more .obj meshes (e.g. common-3d-test-models)")
      ->check(CLI::ExistingDirectory);
  curv_cmd->add_option("--only", curv_args.only, "meshes whose name contains one of these");
  curv_cmd->add_option("--metric", curv_args.metrics, "f1 and / or f2")
      ->check(CLI::IsMember({"f1", "f2"}));
  curv_cmd
      ->add_option("--repeat", curv_args.repeat,
                   "runs per map; medians (wall) and least and median (CPU) are reported")
      ->check(CLI::Range(1, 100));
  curv_cmd->add_option("--max-vertices", curv_args.max_vertices, "skip larger meshes");
  curv_cmd->add_flag("!--no-generated", curv_args.generated, "leave out the generated meshes");
  curv_cmd->add_flag("--heat", curv_args.heat, "whole in-process bake against CGAL's heat method");
  curv_cmd->add_option("--anisotropy", curv_args.anisotropy, "the speed's gamma (default 4)");
  curv_cmd->add_option("--B", curv_args.B, "dimensionless B instead of --anisotropy");
  curv_cmd->add_option("--label", curv_args.label, "a name for this variant in the title");
  curv_cmd->add_option("--solver", curv_solver, "ti or ts")->check(CLI::IsMember({"ti", "ts"}));
  curv_cmd->add_option("--sigma", curv_args.solver.neighbourhood.sigma, "sigma of eq. (4)");
  double nf_normal_deg = -1;
  curv_cmd->add_option("--near-front-normal-angle", nf_normal_deg,
                       "TI near front: most normal turn from x*, degrees (0: any)");
  curv_cmd->add_option("--gamma-override", curv_args.solver.detail.gamma_override,
                       "the solver's gamma instead of the speed's (experiments)");
  curv_cmd->add_flag("--path-quadrature", curv_args.solver.path_quadrature,
                     "eq. (5) with the path's mean of 1/f, not the speed at x alone (the paper's)");
  curv_cmd->add_flag("!--no-upwind-node", curv_args.solver.detail.upwind_node,
                     "eq. (5) with 1/f at x alone, not the upwind charge along x's row (march.h)");
  curv_cmd->add_flag("!--no-upwind-hops", curv_args.solver.detail.upwind_hops,
                     "the upwind charge from x's row alone, not hops along the path (march.h)");
  curv_cmd->add_flag("!--no-transport-directions", curv_args.solver.detail.transport_directions,
                     "the upwind charge's node speeds toward the direction projected to each "
                     "node's plane, not turned with the normal (march.h)");
  curv_cmd->add_flag("!--no-skip-folded", curv_args.solver.detail.skip_folded_segments,
                     "eq. (5) also on segments beyond a fold of x's tangent plane (march.h)");
  curv_cmd->add_flag("!--no-candidate-walk-angle",
                     curv_args.solver.detail.candidate_updates_in_walk,
                     "new candidates beyond the region updated whatever their normal (ti.cpp)");
  curv_cmd->add_flag("!--no-skip-repeated-charges", curv_args.solver.detail.skip_repeated_charges,
                     "price every upwind charge, also a repeat of one already made (march.h)");
  curv_cmd->add_option("--charge-samples", curv_args.solver.detail.charge_samples,
                       "price the upwind charge at this many points of each segment too, and "
                       "keep the least (0: at eq. (5)'s front point alone; march.h)");
  curv_cmd->add_option("--max-unpriced", curv_args.solver.detail.max_unpriced_edges,
                       "an upwind charge whose hops stall with more than this many edges of the "
                       "path left cannot lower u (0: off; march.h)");
  // The table times the serial march, so that its CPU ratios are the algorithm's cost and compare
  // across sessions (the parallel updates' spinning worker adds a quarter to a half).
  curv_args.solver.detail.parallel_updates = false;
  curv_cmd->add_flag("--parallel-updates", curv_args.solver.detail.parallel_updates,
                     "the region's eq. (5) updates on every thread, as bakes do (ti.cpp)");
  curv_cmd->add_flag("!--no-serial-after-stall", curv_args.solver.detail.serial_after_stall,
                     "with --parallel-updates: keep them parallel after a join waited on a worker");
  curv_cmd->add_flag("!--no-coarse-pairs", curv_args.solver.detail.coarse_pairs,
                     "TI without the rows' coarse pairs in regions and candidate sets (ti.cpp)");
  curv_cmd->add_flag("!--no-ball-walk", curv_args.solver.detail.ball_walk,
                     "the near front's walk over whole rows, not from a grid of its ball (ti.cpp)");
  bool curv_scan = false;
  curv_cmd->add_flag(
      "--scan-minimiser", curv_scan,
      "eq. (5) by the previous scan + golden-section minimiser (segment_update_scan.h)");
  std::string curv_near_front = "global";
  curv_cmd->add_option("--near-front", curv_near_front, "TI near-front bound: local or global")
      ->check(CLI::IsMember({"local", "global"}));
  bool curv_reference = false;
  curv_cmd->add_flag("--near-front-reference", curv_reference,
                     "only the smooth-step plane: local and global near fronts against a 4x finer "
                     "grid (README: Local near front)");
  bool curv_refined = false;
  std::vector<double> curv_radii = {4, 3, 2};
  int curv_splits = 1;
  curv_cmd->add_flag("--refined-reference", curv_refined,
                     "only the near-front radius against a finer solve of the same speed (the "
                     "meshes split 1-to-4, the speed carried; README: Measurements behind code "
                     "choices)");
  curv_cmd->add_option("--radii", curv_radii,
                       "with --refined-reference: near-front radii in row reaches (>= gamma: the "
                       "default)");
  curv_cmd->add_option("--splits", curv_splits, "with --refined-reference: 1-to-4 splits")
      ->check(CLI::Range(1, 3));
  bool curv_noise = false;
  double curv_noise_curvature = 3e-10, curv_noise_positions = 0;
  int curv_noise_seeds = 5;
  curv_cmd->add_flag("--noise-floor", curv_noise,
                     "only the maps against themselves after a rounding-level change of the input "
                     "(README: Measurements behind code choices)");
  curv_cmd->add_option("--perturb-curvature", curv_noise_curvature,
                       "with --noise-floor: curvature entries moved by this times the largest |k| "
                       "(0: unmoved)");
  curv_cmd->add_option("--perturb-positions", curv_noise_positions,
                       "with --noise-floor: positions moved by this times the bounding-box "
                       "diagonal (the curvature refitted)");
  curv_cmd->add_option("--seeds", curv_noise_seeds, "with --noise-floor: perturbed runs per map")
      ->check(CLI::Range(1, 100));
  curv_cmd->add_flag("--compare-global", curv_args.compare_global,
                     "also solve with --near-front global: MRE, NF, time and minima against it");
  curv_cmd->add_flag("!--grouped", curv_args.interleave,
                     "all repeats of one map before the next's (default: interleaved repeats)");
  curv_cmd->add_flag("--print-repeats", curv_args.print_repeats,
                     "print every run's construction and march seconds, wall and CPU");
  curv_cmd->add_flag("!--jet-frames", curv_args.vertex_frames,
                     "the curvature speeds in the jet fit's frames, not the vertex normals'");

  std::vector<std::string> pipeline_sections = {"startup", "curvature", "scale"};
  int pipeline_repeat = 3, pipeline_max = 200000, pipeline_largest = 1000000;
  bool pipeline_no_f1 = false, pipeline_print_repeats = false;
  std::string pipeline_mesh_dir;
  std::vector<std::string> pipeline_metrics = {"euclidean", "curvature"};
  CLI::App* pipeline_cmd = app.add_subcommand(
      "pipeline", "start-up, curvature stage vs solve, 100K-1M whole-process bakes (prep.cpp)");
  pipeline_cmd->add_option("--tables", pipeline_sections, "which tables")
      ->check(CLI::IsMember({"startup", "curvature", "scale", "clouds"}));
  pipeline_cmd->add_option("--repeat", pipeline_repeat, "runs per row; the median is reported")
      ->check(CLI::Range(1, 100));
  pipeline_cmd->add_option("--max-vertices", pipeline_max, "curvature table: skip larger meshes");
  pipeline_cmd->add_option("--largest", pipeline_largest,
                           "scale table: 1000000 adds the 1M rows, less leaves them out");
  pipeline_cmd->add_flag("--no-f1-solve", pipeline_no_f1,
                         "curvature table: skip the (slow) f1 solves");
  pipeline_cmd
      ->add_option("--metrics", pipeline_metrics, "scale and clouds tables: the bakes' metrics")
      ->check(CLI::IsMember({"euclidean", "curvature"}));
  pipeline_cmd->add_option(
      "--mesh-dir", pipeline_mesh_dir,
      "scale and clouds tables: keep the generated sphere meshes here and reuse them "
      "(default: a temporary folder, removed)");
  pipeline_cmd->add_flag("--print-repeats", pipeline_print_repeats,
                         "scale table: print every bake's wall, cpu, peak and load to stderr");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*normals_cmd) agmap::point_normal_timing(data, normals_repeat);
    if (*pipeline_cmd)
      agmap::pipeline_tables(data, pipeline_sections, pipeline_repeat, pipeline_max,
                             pipeline_largest, !pipeline_no_f1, pipeline_metrics, pipeline_mesh_dir,
                             pipeline_print_repeats);
    if (*acc_cmd) accuracy(acc);
    if (*mesh_cmd) {
      mesh_args.ti.neighbourhood.per_vertex = !mesh_global_h;
      mesh_args.ti.detail.chords = g_chords;
      if (mesh_angle_deg >= 0)
        mesh_args.ti.neighbourhood.max_normal_angle = mesh_angle_deg * kPi / 180;
      if (mesh_plain_rows) {
        mesh_args.ti.neighbourhood.max_normal_angle = 0;
        mesh_args.ti.neighbourhood.boundary_visibility = false;
        mesh_args.ti.detail.short_segments = false;
      }
      mesh_args.ti.detail.projection = mesh_args.projection == "arc" ? TangentProjection::arc_length
                                       : mesh_args.projection == "chord"
                                           ? TangentProjection::chord_length
                                           : TangentProjection::orthogonal;
      meshes(data, mesh_args);
    }
    if (*ref_cmd) refinement(refine_level, refine_points);
    if (*tim_cmd) timing(data, tim);
    if (*speeds_cmd) speeds(data, speeds_max, speeds_repeat);
    if (*curv_cmd) {
      curv_args.data = data;
      curv_args.solver.kind = curv_solver == "ts" ? SolverKind::ts : SolverKind::ti;
      curv_args.solver.detail.chords = g_chords;
      if (curv_scan) curv_args.solver.detail.minimiser = bench::scan_minimiser;
      if (nf_normal_deg >= 0)
        curv_args.solver.detail.near_front_normal_angle = nf_normal_deg * kPi / 180;
      curv_args.solver.near_front =
          curv_near_front == "local" ? NearFront::local : NearFront::global;
      if (curv_reference)
        bench::near_front_reference(60, 4);
      else if (curv_noise)
        bench::noise_floor(curv_args, curv_noise_curvature, curv_noise_positions, curv_noise_seeds);
      else if (curv_refined)
        bench::refined_reference(curv_args, curv_radii, curv_splits);
      else
        bench::curvature_bench(curv_args);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
