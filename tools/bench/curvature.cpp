// bench curvature: the roughness and cost of the curvature maps (issue 14) against the euclidean
// map on the same mesh, in the same run. Roughness: spurious minima (vertices below all their mesh
// neighbours that are not sources: a true AG map has none, u falls along every optimal path) and
// the pieces of 10 evenly spaced isocontours (what `--isocontours 10` writes). Cost: the solve
// (AGMapSolver construction and solve: median wall seconds, and the least and median CPU seconds
// of repeats that interleave the euclidean and curvature maps), near-front evaluations per
// vertex, eq. (5) evaluations; and the whole in-process bake (curvature + speed + solve) against
// CGAL's heat method with intrinsic Delaunay on the same mesh.
#include "curvature.h"

#include <dirent.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "agmap/error.h"
#include "agmap/extract/isocontour.h"
#include "agmap/geometry/curvature.h"
#include "agmap/geometry/reference_geodesic.h"
#include "agmap/geometry/sampled_surfaces.h"
#include "agmap/io/asset.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/normals.h"
#include "agmap/mesh/shapes.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "agmap/speed/curvature_speed.h"
#include "median.h"
#include "refine.h"
#include "tensor_speed.h"

namespace agmap::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Named {
  std::string name;
  Surface surface;
};

// The shared meshes the issue names (the glTF ones too), then every .obj of the extra folder,
// then generated ones.
std::vector<Named> surfaces(const CurvatureBenchArgs& a) {
  std::vector<std::string> files;
  for (const char* rel :
       {"meshes/fandisk.obj", "meshes/spot/spot.obj", "meshes/stanford-bunny.obj",
        "meshes/woody.obj", "gltf/Duck/glTF-Binary/Duck.glb", "gltf/Fox/glTF-Binary/Fox.glb"})
    files.push_back(a.data + "/" + rel);
  if (!a.extra.empty()) {
    std::vector<std::string> extra;
    if (DIR* d = opendir(a.extra.c_str())) {
      while (dirent* e = readdir(d)) {
        const std::string n = e->d_name;
        if (n.size() > 4 && n.substr(n.size() - 4) == ".obj") extra.push_back(a.extra + "/" + n);
      }
      closedir(d);
    }
    std::sort(extra.begin(), extra.end());
    files.insert(files.end(), extra.begin(), extra.end());
  }
  std::vector<Named> out;
  auto wanted = [&](const std::string& name) {
    if (a.only.empty()) return true;
    for (const std::string& o : a.only)
      if (name.find(o) != std::string::npos) return true;
    return false;
  };
  for (const std::string& f : files) {
    const std::string base = f.substr(f.find_last_of('/') + 1);
    if (!wanted(base)) continue;
    try {
      const Asset asset = load_asset(f);
      // The largest mesh of the asset (the Fox and Duck have one).
      const MeshSurface* best = nullptr;
      for (const MeshSurface& m : asset.meshes)
        if (m.surface.F.rows() > 0 && (!best || m.surface.V.rows() > best->surface.V.rows()))
          best = &m;
      if (best && best->surface.V.rows() <= a.max_vertices) out.push_back({base, best->surface});
    } catch (const std::exception& e) {
      std::printf("(skipped %s: %s)\n\n", f.c_str(), e.what());
    }
  }
  if (a.generated) {
    const std::vector<std::pair<std::string, std::function<Surface()>>> gen = {
        {"torus 120x40", [] { return torus(120, 40, 1.0, 0.3); }},
        {"bumpy plane 10K", [] { return bumpy_plane(10000, 3); }},
        {"icosphere 5", [] { return icosphere(5); }}};
    for (const auto& [name, make] : gen)
      if (wanted(name)) out.push_back({name, make()});
  }
  return out;
}

// The curvature speeds' options the bench's --anisotropy and --B ask for.
CurvatureSpeedOptions speed_options(const CurvatureBenchArgs& a) {
  CurvatureSpeedOptions o;
  if (a.anisotropy > 0) o.anisotropy = a.anisotropy;
  if (a.B >= 0) o.B = a.B;
  return o;
}

int first_referenced_vertex(const Surface& s) {
  int best = std::numeric_limits<int>::max();
  for (int f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) best = std::min(best, s.F(f, c));
  return best;
}

}  // namespace

int spurious_minima(const Adjacency& adjacency, const std::vector<double>& u,
                    const std::vector<int>& sources) {
  std::vector<char> is_source(u.size(), 0);
  for (int s : sources) is_source[s] = 1;
  int count = 0;
  for (int v = 0; v < int(u.size()); ++v) {
    if (is_source[v] || !std::isfinite(u[v]) || adjacency.count(v) == 0) continue;
    bool lowest = true;
    for (const int* w = adjacency.begin(v); w != adjacency.end(v) && lowest; ++w)
      lowest = u[v] < u[*w];
    count += lowest;
  }
  return count;
}

int contour_pieces(const Surface& s, const std::vector<double>& u, int levels) {
  IsocontourOptions o;
  o.count = levels;
  return int(isocontours(s, u, o).size());
}

namespace {

// One AGMapSolver construction + solve, timed by stage. CPU seconds of the whole process
// (clock_gettime CLOCK_PROCESS_CPUTIME_ID) for both: the row gathering runs on TBB's worker
// thread too, and so may the march's updates (SolverTuning::parallel_updates). Until session 9 the
// march was timed on the solving thread's clock alone, so that a TBB worker still spinning after
// the gathering would not count; march_thread_cpu keeps that figure for --print-repeats.
struct RunTimes {
  double build_wall = 0, build_cpu = 0, march_wall = 0, march_cpu = 0;
  double march_thread_cpu = 0;  // of march_cpu, the solving thread's (CLOCK_THREAD_CPUTIME_ID)
  double march_sys = 0;         // of march_cpu, the kernel's (getrusage RUSAGE_SELF)
  long march_faults = 0;        // minor page faults of the march (fresh memory from the kernel)
  double wall() const { return build_wall + march_wall; }
  double cpu() const { return build_cpu + march_cpu; }
};

double cpu_seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct MapRun {
  AGMap map;
  std::vector<RunTimes> times;  // one per repeat, in run order
  double seconds = 0;           // median wall of AGMapSolver construction + solve
  int minima = 0, pieces = 0;
};

void run_once(const Surface& s, const SpeedField& f, int source, const SolverOptions& o,
              MapRun& r) {
  RunTimes t;
  const auto w0 = Clock::now();
  const double c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
  const AGMapSolver solver(s, f, o);
  t.build_cpu = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
  t.build_wall = seconds_since(w0);
  const auto w1 = Clock::now();
  rusage u1{}, u2{};
  getrusage(RUSAGE_SELF, &u1);
  const double c1 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID),
               d1 = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
  r.map = solver.solve({source});
  t.march_thread_cpu = cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - d1;
  t.march_cpu = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c1;
  getrusage(RUSAGE_SELF, &u2);
  t.march_sys = double(u2.ru_stime.tv_sec - u1.ru_stime.tv_sec) +
                1e-6 * double(u2.ru_stime.tv_usec - u1.ru_stime.tv_usec);
  t.march_faults = u2.ru_minflt - u1.ru_minflt;
  t.march_wall = seconds_since(w1);
  r.times.push_back(t);
}

void finish(const Surface& s, const Adjacency& adj, int source, MapRun& r) {
  std::vector<double> wall;
  for (const RunTimes& t : r.times) wall.push_back(t.wall());
  r.seconds = median(wall);
  r.minima = spurious_minima(adj, r.map.distance, {source});
  r.pieces = contour_pieces(s, r.map.distance, 10);
}

MapRun run(const Surface& s, const Adjacency& adj, const SpeedField& f, int source,
           const SolverOptions& o, int repeat) {
  MapRun r;
  for (int i = 0; i < repeat; ++i) run_once(s, f, source, o, r);
  finish(s, adj, source, r);
  return r;
}

// Over the repeats of one map: the least and the median CPU seconds of construction + solve, and
// the least of the march alone.
struct CpuSummary {
  double min = 0, median = 0, march_min = 0;
};
CpuSummary cpu_summary(const MapRun& r) {
  std::vector<double> cpu, march;
  for (const RunTimes& t : r.times) cpu.push_back(t.cpu()), march.push_back(t.march_cpu);
  return {*std::min_element(cpu.begin(), cpu.end()), median(cpu),
          *std::min_element(march.begin(), march.end())};
}

// Mean and largest |u - ref| / ref over vertices reached in both with ref > 0 (sources
// excluded), and how many vertices u has above and below ref by more than 1e-9 relative.
struct RelativeError {
  double mean = 0, max = 0;
  long higher = 0, lower = 0;
};
RelativeError relative_error(const std::vector<double>& u, const std::vector<double>& ref) {
  RelativeError r;
  long count = 0;
  for (size_t i = 0; i < u.size(); ++i)
    if (std::isfinite(ref[i]) && ref[i] > 0 && std::isfinite(u[i])) {
      const double e = std::abs(u[i] - ref[i]) / ref[i];
      r.mean += e, r.max = std::max(r.max, e), ++count;
      if (e > 1e-9) ++(u[i] > ref[i] ? r.higher : r.lower);
    }
  if (count) r.mean /= double(count);
  return r;
}

// The smooth step of tools/bench/README.md "Local near front": f = 1 for x < 0.4; for x > 0.6
// k_a = (a . g)^2 with |g| = 1, f = exp(-B k_a), B = ln 4 (gamma 4); between, |g|^2 a smoothstep.
// g points along x (turning = false) or turns with y once over the plane.
SpeedField smooth_step_speed(const Surface& s, bool turning) {
  SpeedField f = zero_tensor_speed(s, std::log(4.0));
  const int nv = int(s.V.rows());
  for (int v = 0; v < nv; ++v) {
    const double t = std::clamp((s.V(v, 0) - 0.4) / 0.2, 0.0, 1.0), w = t * t * (3 - 2 * t);
    const double angle = turning ? 2 * 3.14159265358979323846 * s.V(v, 1) : 0.0;
    const double gx = std::sqrt(w) * std::cos(angle), gy = std::sqrt(w) * std::sin(angle);
    const double a1 = gx * f.e1(v, 0) + gy * f.e1(v, 1), a2 = gx * f.e2(v, 0) + gy * f.e2(v, 1);
    f.N(v, 0) = a1 * a1, f.N(v, 1) = a1 * a2, f.N(v, 2) = a2 * a2;
  }
  f.f_min = 0.25, f.f_max = 1.0;
  return f;
}

}  // namespace

void near_front_reference(int coarse, int refine) {
  std::printf(
      "## --near-front local and global against a %dx finer grid: smooth step from isotropic to "
      "gamma 4, %d x %d grid, source at (0.25, 0.5)\n\n",
      refine, coarse + 1, coarse + 1);
  std::printf(
      "| slow direction | local MRE | global MRE | local vs global | global closer | local "
      "closer | nf gamma | NF local | NF global "
      "|\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  const int fine = coarse * refine;
  for (bool turning : {false, true}) {
    const Surface sf = grid_plane(fine, fine), s = grid_plane(coarse, coarse);
    SolverOptions global, local;
    local.near_front = NearFront::local;
    const AGMap ref =
        ag_map(sf, smooth_step_speed(sf, turning), {(fine / 2) * (fine + 1) + fine / 4}, global);
    const SpeedField f = smooth_step_speed(s, turning);
    const int source = (coarse / 2) * (coarse + 1) + coarse / 4;
    const AGMap ml = ag_map(s, f, {source}, local), mg = ag_map(s, f, {source}, global);
    double el = 0, eg = 0, d = 0;
    long count = 0, local_closer = 0, global_closer = 0;
    for (int j = 0; j <= coarse; ++j)
      for (int i = 0; i <= coarse; ++i) {
        const int v = j * (coarse + 1) + i, w = j * refine * (fine + 1) + i * refine;
        if (v == source) continue;
        const double r = ref.distance[w];
        const double a = std::abs(ml.distance[v] - r) / r, b = std::abs(mg.distance[v] - r) / r;
        el += a, eg += b, d += std::abs(ml.distance[v] - mg.distance[v]) / mg.distance[v];
        if (std::abs(ml.distance[v] - mg.distance[v]) > 1e-12 * r)
          ++(a < b ? local_closer : global_closer);
        ++count;
      }
    std::printf("| %s | %.3f%% | %.3f%% | %.4f%% | %ld | %ld | %.2f | %.0f | %.0f |\n",
                turning ? "turning with y" : "fixed (x)", 100 * el / double(count),
                100 * eg / double(count), 100 * d / double(count), global_closer, local_closer,
                ml.stats.mean_near_front_gamma, ml.stats.mean_near_front, mg.stats.mean_near_front);
    std::fflush(stdout);
  }
  std::printf("\n");
}

void refined_reference(const CurvatureBenchArgs& a, const std::vector<double>& radii, int splits) {
  std::printf(
      "## Near-front radius against a finer solve of the same speed: each mesh split 1-to-4 %d "
      "time(s) at its edge midpoints (the same piecewise-flat surface), the speed carried to the "
      "new vertices (refine.h), solved with the default radius; maps compared at the original "
      "vertices, source the first referenced vertex, serial march\n\n",
      splits);
  std::printf(
      "radius: the near front's walk in x*'s row reaches (SolverTuning::gamma_override; the "
      "default is the speed's gamma); MRE / signed / max: relative error against the reference "
      "map; vs default: MRE against the first radius's map (the default's when it is at least the "
      "speed's gamma); eu vs ref: the euclidean map against "
      "the euclidean map of the reference mesh (with the carried normals), the discretisation "
      "level; ref at radius: the reference mesh solved at this radius against the reference (the "
      "radius's effect after refinement); cpu s: construction + solve, process CPU.\n\n");
  std::printf(
      "| mesh | V | ref V | metric | radius | NF | upd M | cpu s | min | MRE | signed | max | vs "
      "default | eu vs ref | ref at radius |\n"
      "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  struct Compared {
    double mean = 0, signed_mean = 0, max = 0;
  };
  auto compare = [](const std::vector<double>& u, const std::vector<double>& ref, int n,
                    int source) {
    Compared c;
    long count = 0;
    for (int v = 0; v < n; ++v) {
      if (v == source || !(ref[size_t(v)] > 0) || !std::isfinite(ref[size_t(v)]) ||
          !std::isfinite(u[size_t(v)]))
        continue;
      const double e = (u[size_t(v)] - ref[size_t(v)]) / ref[size_t(v)];
      c.mean += std::abs(e), c.signed_mean += e, c.max = std::max(c.max, std::abs(e)), ++count;
    }
    if (count) c.mean /= double(count), c.signed_mean /= double(count);
    return c;
  };
  auto solve = [&](const Surface& s, const SpeedField& f, int source, double radius, double* cpu) {
    SolverOptions o = a.solver;
    o.detail.gamma_override = radius;
    const double c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
    AGMap m = ag_map(s, f, {source}, o);
    if (cpu) *cpu = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
    return m;
  };
  for (const Named& m : surfaces(a)) {
    try {
      const Surface& s = m.surface;
      const int n = int(s.V.rows()), source = first_referenced_vertex(s);
      const Adjacency adj = vertex_adjacency(s);
      std::vector<SplitSurface> levels;
      for (int i = 0; i < splits; ++i)
        levels.push_back(split_1_to_4(i ? levels.back().surface : s));
      const Surface& fine = levels.back().surface;
      auto carried = [&](SpeedField f) {
        for (const SplitSurface& l : levels) f = carry_speed(f, l);
        return f;
      };
      const AGMap eu = solve(s, euclidean_speed(s), source, 0, nullptr);
      const AGMap eu_ref =
          solve(fine, euclidean_speed(carried(euclidean_speed(s)).normal), source, 0, nullptr);
      const Compared eu_error = compare(eu.distance, eu_ref.distance, n, source);
      const Curvature k = curvature(s);
      for (const std::string& metric : a.metrics) {
        const CurvatureSpeedOptions copt = speed_options(a);
        const SpeedField f =
            metric == "f2" ? curvature_variation_speed(s, k, copt) : curvature_speed(s, k, copt);
        const SpeedField f_fine = carried(f);
        const AGMap ref = solve(fine, f_fine, source, 0, nullptr);
        std::vector<double> def;
        for (double radius : radii) {
          // At or above the speed's gamma: the default's own walk (and gamma-1 refinements).
          const double r = radius >= f.anisotropy() * (1 - 1e-9) ? 0.0 : radius;
          double cpu = 0;
          const AGMap c = solve(s, f, source, r, &cpu);
          if (def.empty()) def = c.distance;
          const Compared e = compare(c.distance, ref.distance, n, source);
          const Compared d = def.empty() ? Compared{} : compare(c.distance, def, n, source);
          std::string at_radius = "";
          if (r > 0) {
            const AGMap fr = solve(fine, f_fine, source, r, nullptr);
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.3f%%",
                          100 * compare(fr.distance, ref.distance, n, source).mean);
            at_radius = buf;
          }
          std::printf(
              "| %s | %d | %ld | %s | %g | %.0f | %.2f | %.2f | %d | %.3f%% | %+.3f%% | %.1f%% | "
              "%.3f%% | %.3f%% | %s |\n",
              m.name.c_str(), n, long(fine.V.rows()), metric.c_str(), r > 0 ? r : f.anisotropy(),
              c.stats.mean_near_front, 1e-6 * double(c.stats.updates), cpu,
              spurious_minima(adj, c.distance, {source}), 100 * e.mean, 100 * e.signed_mean,
              100 * e.max, 100 * d.mean, 100 * eu_error.mean, at_radius.c_str());
          std::fflush(stdout);
        }
      }
    } catch (const std::exception& e) {
      std::printf("| %s | %ld | failed: %s |\n", m.name.c_str(), long(m.surface.V.rows()),
                  e.what());
    }
  }
  std::printf("\n");
}

void noise_floor(const CurvatureBenchArgs& a, double curvature_eps, double position_eps,
                 int seeds) {
  std::printf(
      "## Noise floor: the f1 / f2 maps against themselves after a rounding-level change of the "
      "input (curvature entries moved by %g of the largest |k|, positions by %g of the "
      "bounding-box diagonal; uniform, %d seeds), TI defaults, serial march, source the first "
      "referenced vertex\n\n",
      curvature_eps, position_eps, seeds);
  std::printf(
      "min / pieces: spurious minima and isocontour pieces of the unmoved map, then their range "
      "over the seeds; MRE: mean |u' - u| / u against the unmoved map, median and largest over "
      "the seeds; max: the largest relative change of any vertex over all seeds; moved: the share "
      "of vertices that changed by more than 1e-9 relative (median over the seeds); worst: the "
      "vertex of that largest change, its value unmoved -> moved.\n\n");
  std::printf(
      "| mesh | V | metric | min | min range | pieces | pieces range | MRE median | MRE max | max "
      "| "
      "worst | moved |\n|---|---:|---|---:|---|---:|---|---:|---:|---:|---|---:|\n");
  SolverOptions o = a.solver;
  // The curvature as a bake computes it (pipeline/part.cpp): the vertex normals with the faces'
  // orientation, the fit's rows read off the solver's searches.
  auto bake_curvature = [&](const Surface& s) {
    std::vector<signed char> reversed;
    const RowMatrixX3d normals = vertex_normals(s, &reversed);
    CurvatureOptions fit_options;
    fit_options.neighbourhood = o.neighbourhood;
    const NeighbourhoodOptions row_options = solver_row_options(o);
    return fit_with_rows(s, normals, fit_options, &row_options, &reversed).curvature;
  };
  auto moved_curvature = [](Curvature k, double eps, std::mt19937_64& rng) {
    double top = 0;
    for (int v = 0; v < int(k.k_max.size()); ++v)
      top = std::max({top, std::abs(k.k_min[v]), std::abs(k.k_max[v])});
    std::uniform_real_distribution<double> r(-1, 1);
    const double step = eps * top;
    for (int v = 0; v < int(k.k_max.size()); ++v) {
      for (int c = 0; c < 3; ++c) k.N(v, c) += step * r(rng);
      for (int c = 0; c < 4; ++c) k.C(v, c) += step * r(rng);
      k.k_min[v] += step * r(rng), k.k_max[v] += step * r(rng);
    }
    return k;
  };
  for (const Named& m : surfaces(a)) {
    try {
      const Surface& s = m.surface;
      const int n = int(s.V.rows()), source = first_referenced_vertex(s);
      const Adjacency adj = vertex_adjacency(s);
      const Curvature k = bake_curvature(s);
      const double diagonal = (s.V.colwise().maxCoeff() - s.V.colwise().minCoeff()).norm();
      for (const std::string& metric : a.metrics) {
        const CurvatureSpeedOptions copt = speed_options(a);
        auto map_of = [&](const Surface& surface, const Curvature& curv) {
          const SpeedField f = metric == "f2" ? curvature_variation_speed(surface, curv, copt)
                                              : curvature_speed(surface, curv, copt);
          return ag_map(surface, f, {source}, o).distance;
        };
        const std::vector<double> base = map_of(s, k);
        const int min0 = spurious_minima(adj, base, {source});
        const int pieces0 = contour_pieces(s, base, 10);
        int min_lo = min0, min_hi = min0, pieces_lo = pieces0, pieces_hi = pieces0;
        std::vector<double> mre, moved;
        double largest = 0;
        struct Worst {
          int v = -1;
          double before = 0, after = 0;
        } worst;
        for (int seed = 1; seed <= seeds; ++seed) {
          std::mt19937_64 rng{uint64_t(seed)};
          std::vector<double> u;
          if (position_eps > 0) {
            Surface p = s;
            std::uniform_real_distribution<double> r(-1, 1);
            for (int v = 0; v < n; ++v)
              for (int c = 0; c < 3; ++c) p.V(v, c) += position_eps * diagonal * r(rng);
            const Curvature kp = bake_curvature(p);
            u = map_of(p, curvature_eps > 0 ? moved_curvature(kp, curvature_eps, rng) : kp);
          } else {
            u = map_of(s, moved_curvature(k, curvature_eps, rng));
          }
          double sum = 0;
          long count = 0, changed = 0;
          for (int v = 0; v < n; ++v) {
            if (v == source || !(base[size_t(v)] > 0) || !std::isfinite(base[size_t(v)]) ||
                !std::isfinite(u[size_t(v)]))
              continue;
            const double e = std::abs(u[size_t(v)] - base[size_t(v)]) / base[size_t(v)];
            if (e > largest) worst = {v, base[size_t(v)], u[size_t(v)]};
            sum += e, largest = std::max(largest, e), changed += e > 1e-9, ++count;
          }
          mre.push_back(count ? sum / double(count) : 0);
          moved.push_back(count ? double(changed) / double(count) : 0);
          const int mins = spurious_minima(adj, u, {source}), pieces = contour_pieces(s, u, 10);
          min_lo = std::min(min_lo, mins), min_hi = std::max(min_hi, mins);
          pieces_lo = std::min(pieces_lo, pieces), pieces_hi = std::max(pieces_hi, pieces);
        }
        std::printf(
            "| %s | %d | %s | %d | %d-%d | %d | %d-%d | %.4f%% | %.4f%% | %.2f%% | v%d %.4g -> "
            "%.4g | "
            "%.0f%% |\n",
            m.name.c_str(), n, metric.c_str(), min0, min_lo, min_hi, pieces0, pieces_lo, pieces_hi,
            100 * median(mre), 100 * *std::max_element(mre.begin(), mre.end()), 100 * largest,
            worst.v, worst.before, worst.after, 100 * median(moved));
        std::fflush(stdout);
      }
    } catch (const std::exception& e) {
      std::printf("| %s | %ld | failed: %s |\n", m.name.c_str(), long(m.surface.V.rows()),
                  e.what());
    }
  }
  std::printf("\n");
}

void curvature_bench(const CurvatureBenchArgs& a) {
  const std::vector<Named> list = surfaces(a);
  std::printf(
      "## Curvature maps against the euclidean map, TI defaults, one source (the first referenced "
      "vertex), %d runs of each map%s%s\n\n",
      a.repeat, a.interleave ? ", interleaved (each repeat runs every map once)" : "",
      a.label.empty() ? "" : (" — " + a.label).c_str());
  std::printf(
      "min: spurious minima (below all mesh neighbours, not a source); pieces: curves of 10 evenly "
      "spaced isocontours; NF: eq. (5) evaluations per reached vertex; upd: eq. (5) evaluations "
      "(millions); solve: AGMapSolver construction + solve, median wall seconds; / euclidean: the "
      "ratio of those medians; pruned: updates settled by the speed_max lower bound; cpu: CPU "
      "seconds of construction + solve, the process's (rows and updates may run on 2 threads), "
      "least and median over the repeats; cpu / eu: the ratio of the least; march / eu: the "
      "same for the solve alone (no construction).%s\n\n",
      (std::string(a.heat ? " curv: the curvature stage as a bake runs it (its rows read off the "
                            "solver's searches: "
                            "their cost beyond the solver's rows, + the jet fit), median wall; "
                            "curv cpu: the same in "
                            "process CPU, the least, against cpu s; whole: curvature "
                            "+ speed + solve; heat: CGAL heat method (iDT) on the same mesh."
                          : "") +
       (a.compare_global
            ? " nf gamma: mean near-front factor (--near-front local: the local bound); vs global: "
              "the same map with --near-front global in the same run (MRE and largest relative "
              "difference of u, vertices above / below it, its NF, this solve / its solve, its "
              "minima)."
            : ""))
          .c_str());
  std::printf(
      "| mesh | V | metric | gamma | nbrs | NF | upd M | solve s | / euclidean | min | min eu | "
      "pieces | pieces eu | pruned | cpu s | cpu med s | cpu / eu | march / eu |%s%s\n",
      a.heat ? " curv s | curv / solve | curv cpu s | curv cpu / cpu | whole s | heat s | whole / "
               "heat |"
             : "",
      a.compare_global ? " nf gamma | MRE vs global | max vs global | above / below | NF global | "
                         "/ global | min global |"
                       : "");
  std::printf(
      "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|%s%"
      "s\n",
      a.heat ? "---:|---:|---:|---:|---:|---:|---:|" : "",
      a.compare_global ? "---:|---:|---:|---:|---:|---:|---:|" : "");
  for (const Named& m : list) {
    try {
      const Surface& s = m.surface;
      const Adjacency adj = vertex_adjacency(s);
      const int source = first_referenced_vertex(s);
      // The curvature stage as a TI bake runs it (pipeline/part.cpp bake_mesh): fit_with_rows
      // reads the fit's rows off the solver's own searches, then fits. The solver's rows are
      // the solve's (its construction gathers them below), so the stage is what the shared
      // gathering costs beyond them, plus the adjacency and the fit.
      std::vector<signed char> reversed;  // as the bake, the faces' orientation with the normals
      const RowMatrixX3d normals = vertex_normals(s, &reversed);
      CurvatureOptions fit_options;
      fit_options.neighbourhood = a.solver.neighbourhood;
      const NeighbourhoodOptions row_options = solver_row_options(a.solver);
      std::vector<double> tcurv, tcurv_cpu;  // wall; process CPU (the fit runs on 2 threads)
      Curvature k;
      for (int i = 0; i < std::max(1, a.heat ? a.repeat : 1); ++i) {
        auto t0 = Clock::now();
        double c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
        geodesic_neighbourhoods(s, adj, row_options, &normals);
        const double solver_rows = seconds_since(t0),
                     solver_rows_cpu = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
        t0 = Clock::now();
        c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
        FitAndRows fit = fit_with_rows(s, normals, fit_options, &row_options, &reversed);
        tcurv.push_back(std::max(0.0, seconds_since(t0) - solver_rows));
        tcurv_cpu.push_back(
            std::max(0.0, cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0 - solver_rows_cpu));
        k = std::move(fit.curvature);
      }
      double heat_s = std::numeric_limits<double>::quiet_NaN();  // NaN: CGAL refused the mesh
      if (a.heat) {
        std::vector<double> th;
        try {
          for (int i = 0; i < a.repeat; ++i) {
            const auto t0 = Clock::now();
            const std::vector<double> h = heat_method_distance(s, {source});
            th.push_back(seconds_since(t0));
          }
          heat_s = median(th);
        } catch (const std::exception& e) {
          std::printf("(%s: no heat-method time: %s)\n", m.name.c_str(), e.what());
        }
      }
      const SpeedField fe = euclidean_speed(s);
      std::vector<SpeedField> fields;
      std::vector<double> t_speeds;
      for (const std::string& metric : a.metrics) {
        const CurvatureSpeedOptions copt = speed_options(a);
        const auto t0 = Clock::now();
        // The Surface overloads work in the vertex normals' frames; the (curvature, L) ones in
        // the jet fit's.
        const double L = length_scale(s);
        fields.push_back(a.vertex_frames ? (metric == "f2" ? curvature_variation_speed(s, k, copt)
                                                           : curvature_speed(s, k, copt))
                                         : (metric == "f2" ? curvature_variation_speed(k, L, copt)
                                                           : curvature_speed(k, L, copt)));
        t_speeds.push_back(seconds_since(t0));
      }
      // runs[0] is the euclidean map, runs[1 + j] metric j's. Interleaved (default), repeat i
      // runs every map once before repeat i + 1, so a drift of the machine (load, clock) over
      // the repeats reaches the euclidean run and the curvature runs alike.
      std::vector<MapRun> runs(1 + fields.size());
      auto field_of = [&](size_t j) -> const SpeedField& { return j ? fields[j - 1] : fe; };
      for (int i = 0; i < (a.interleave ? a.repeat : 0); ++i)
        for (size_t j = 0; j < runs.size(); ++j)
          run_once(s, field_of(j), source, a.solver, runs[j]);
      for (size_t j = 0; j < (a.interleave ? 0 : runs.size()); ++j)
        for (int i = 0; i < a.repeat; ++i) run_once(s, field_of(j), source, a.solver, runs[j]);
      for (MapRun& r : runs) finish(s, adj, source, r);
      if (a.print_repeats)
        for (size_t j = 0; j < runs.size(); ++j)
          for (size_t i = 0; i < runs[j].times.size(); ++i) {
            const RunTimes& t = runs[j].times[i];
            std::printf(
                "(%s %s repeat %zu: construction wall %.3f s cpu %.3f s, march wall %.3f s cpu "
                "%.3f s, of it the solving thread's %.3f s and system %.3f s, %ld minor faults)\n",
                m.name.c_str(), j ? a.metrics[j - 1].c_str() : "euclidean", i + 1, t.build_wall,
                t.build_cpu, t.march_wall, t.march_cpu, t.march_thread_cpu, t.march_sys,
                t.march_faults);
          }
      const MapRun& eu = runs[0];
      const CpuSummary eu_cpu = cpu_summary(eu);
      for (size_t j = 0; j < a.metrics.size(); ++j) {
        const std::string& metric = a.metrics[j];
        const SpeedField& f = fields[j];
        const double t_speed = t_speeds[j];
        const MapRun& r = runs[1 + j];
        const CpuSummary cpu = cpu_summary(r);
        std::string extra;
        char buf[128];
        if (a.heat) {
          const double whole = median(tcurv) + t_speed + r.seconds;
          const double curv_cpu = *std::min_element(tcurv_cpu.begin(), tcurv_cpu.end());
          // curv s and curv cpu s to 0.1 ms: the small meshes' stage takes 2-20 ms.
          std::snprintf(buf, sizeof buf, " %.4f | %.2f | %.4f | %.2f | %.3f | %.3f | %.2f |",
                        median(tcurv), median(tcurv) / r.seconds, curv_cpu, curv_cpu / cpu.min,
                        whole, heat_s, whole / heat_s);
          extra += buf;
        }
        if (a.compare_global) {
          SolverOptions go = a.solver;
          go.near_front = NearFront::global;
          const MapRun g = run(s, adj, f, source, go, a.repeat);
          const RelativeError e = relative_error(r.map.distance, g.map.distance);
          std::snprintf(buf, sizeof buf, " %.2f | %.4f%% | %.3f%% | %ld / %ld | %.0f | %.2f | %d |",
                        r.map.stats.mean_near_front_gamma, 100 * e.mean, 100 * e.max, e.higher,
                        e.lower, g.map.stats.mean_near_front, r.seconds / g.seconds, g.minima);
          extra += buf;
        }
        const SolveStats& st = r.map.stats;
        std::printf(
            "| %s | %ld | %s | %.3g | %.1f | %.0f | %.2f | %.3f | %.2f | %d | %d | %d | %d | "
            "%.0f%% | %.3f | %.3f | %.2f | %.2f |%s\n",
            m.name.c_str(), long(s.V.rows()), metric.c_str(), st.gamma, st.mean_neighbours,
            st.mean_near_front, 1e-6 * double(st.updates), r.seconds, r.seconds / eu.seconds,
            r.minima, eu.minima, r.pieces, eu.pieces,
            st.updates ? 100.0 * double(st.pruned_updates) / double(st.updates) : 0.0, cpu.min,
            cpu.median, cpu.min / eu_cpu.min, cpu.march_min / eu_cpu.march_min, extra.c_str());
        std::fflush(stdout);
      }
    } catch (const std::exception& e) {
      std::printf("| %s | %ld | failed: %s |\n", m.name.c_str(), long(m.surface.V.rows()),
                  e.what());
    }
  }
  std::printf("\n");
}

}  // namespace agmap::bench
