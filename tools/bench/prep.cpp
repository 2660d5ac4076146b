// bench pipeline: what surrounds the solve (issue 14). Four tables, each with its baseline
// measured in the same run:
//   startup    the agmap binary's start-up (--version) and a texture-free bake against exec of
//              /bin/true, through fork/exec as a build step runs it
//   curvature  the curvature stage (jet fitting and its rows) against the solves on the same mesh
//   scale      whole-process euclidean and f1 bakes of random sphere meshes of 100K and 1M points
//              (the binary, as a user runs it): seconds per stage, peak RSS, bytes per vertex
//   clouds     the 100K sphere baked as a point cloud against the same mesh: peak bytes per point
// Timings are medians of --repeat runs; ratios are to a row of the same run.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "agmap/error.h"
#include "agmap/geometry/curvature.h"
#include "agmap/geometry/reference_geodesic.h"
#include "agmap/io/asset.h"
#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/normals.h"
#include "agmap/mesh/shapes.h"
#include "agmap/solver/ag_map.h"
#include "agmap/speed/basic.h"
#include "agmap/speed/curvature_speed.h"
#include "median.h"

extern char** environ;

namespace agmap {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using bench::median;

// ---- child processes --------------------------------------------------------------------------

struct ChildRun {
  double seconds = 0;
  double cpu_seconds = 0;  // the child's user + system seconds (time(1)'s %U + %S)
  long peak_kib = 0;       // the child's ru_maxrss
  int status = -1;
};

// Runs argv (stdout and stderr to /dev/null unless `log` is given), waits, and returns the wall
// time and the child's peak resident set.
// The peak comes from /usr/bin/time's %M, not from this process's wait4: a child spawned from
// here starts with this process's memory map, and Linux folds its high-water mark into the
// child's ru_maxrss at exec (the bench holds a generated 1M mesh: every later child "peaked" at
// 784 MB). time(1) is small, so its children's peaks are their own.
ChildRun run_child(const std::vector<std::string>& command, const std::string& log = "/dev/null") {
  const std::string peak_file =
      (fs::temp_directory_path() / ("agmap-bench-peak-" + std::to_string(::getpid()))).string();
  std::vector<std::string> args = {"/usr/bin/time", "-f", "%M %U %S", "-o", peak_file};
  args.insert(args.end(), command.begin(), command.end());
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ChildRun r;
  const auto t0 = Clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0)
    throw Error("bench: cannot run " + args[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  r.seconds = since(t0);
  std::ifstream peak(peak_file);
  std::string line, last;
  while (std::getline(peak, line))
    if (!line.empty()) last = line;  // "Command exited with non-zero status" may come first
  std::istringstream fields(last);
  long peak_kib = -1;
  double user = 0, system = 0;
  r.peak_kib = fields >> peak_kib ? peak_kib : -1;
  if (fields >> user >> system) r.cpu_seconds = user + system;
  fs::remove(peak_file);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  posix_spawn_file_actions_destroy(&actions);
  return r;
}

// The agmap binary beside this bench binary (both are built into the build folder's root).
std::string agmap_beside() {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const fs::path p = self.parent_path() / "agmap";
  if (!fs::exists(p))
    throw Error("bench: no agmap binary beside " + self.string() + " (build the agmap target)");
  return p.string();
}

// ---- generated meshes ---------------------------------------------------------------------------

// n uniformly random points on the unit sphere (normalised normal deviates, seed fixed),
// triangulated as their convex hull (CGAL): Delaunay-like triangles of random sizes, vertices in
// the hull's order, which keeps no spatial order: what a scan or a point cloud gives.
Surface random_sphere(int n, unsigned seed = 1) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<K::Point_3> pts;
  pts.reserve(n);
  while (static_cast<int>(pts.size()) < n) {
    const double x = g(rng), y = g(rng), z = g(rng), r = std::sqrt(x * x + y * y + z * z);
    if (r > 1e-9) pts.emplace_back(x / r, y / r, z / r);
  }
  Mesh mesh;
  CGAL::convex_hull_3(pts.begin(), pts.end(), mesh);
  Surface s;
  s.V.resize(static_cast<Eigen::Index>(mesh.number_of_vertices()), 3);
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    s.V.row(static_cast<int>(v)) << p.x(), p.y(), p.z();
  }
  s.F.resize(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  int f = 0;
  for (auto face : mesh.faces()) {
    int k = 0;
    for (auto v : vertices_around_face(mesh.halfedge(face), mesh))
      s.F(f, k++) = static_cast<int>(v);
    ++f;
  }
  return s;
}

void write_obj(const Surface& s, const std::string& path) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) throw Error(path + ": cannot write");
  for (Eigen::Index v = 0; v < s.V.rows(); ++v)
    std::fprintf(out, "v %.17g %.17g %.17g\n", s.V(v, 0), s.V(v, 1), s.V(v, 2));
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    std::fprintf(out, "f %d %d %d\n", s.F(f, 0) + 1, s.F(f, 1) + 1, s.F(f, 2) + 1);
  std::fclose(out);
}

// ---- startup -----------------------------------------------------------------------------------

void startup_table(const std::string& data, int repeat) {
  const std::string agmap = agmap_beside();
  const std::string fandisk = data + "/meshes/fandisk.obj";
  const fs::path dir =
      fs::temp_directory_path() / ("agmap-bench-startup-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const int quick = std::max(20, 4 * repeat);
  std::vector<double> t_true, t_version, t_bake, t_heat;
  for (int r = 0; r < quick; ++r) {
    t_true.push_back(run_child({"/bin/true"}).seconds);
    t_version.push_back(run_child({agmap, "--version"}).seconds);
  }
  for (int r = 0; r < repeat; ++r) {
    const ChildRun b = run_child({agmap, "bake", fandisk, "-o", (dir / "f.glb").string(),
                                  "--metric", "euclidean", "--source-vertex", "0", "--quiet"});
    if (b.status != 0) throw Error("bench: the fandisk bake failed");
    t_bake.push_back(b.seconds);
  }
  const Surface s = load_asset(fandisk).meshes.at(0).surface;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    heat_method_distance(s, {0});
    t_heat.push_back(since(t0));
  }
  fs::remove_all(dir);
  std::printf(
      "## Start-up: the agmap binary through fork/exec, medians (%d runs of the first two, %d of "
      "the rest)\n\n",
      quick, repeat);
  std::printf("| what | median s | / exec of /bin/true |\n|---|---:|---:|\n");
  const double base = median(t_true);
  std::printf("| exec of /bin/true (baseline) | %.4f | 1.0 |\n", base);
  std::printf("| `agmap --version` | %.4f | %.1f |\n", median(t_version), median(t_version) / base);
  std::printf("| `agmap bake fandisk.obj --metric euclidean` (whole process) | %.3f | %.0f |\n",
              median(t_bake), median(t_bake) / base);
  std::printf(
      "| heat-idt on fandisk (CGAL, in this process: no load, no write) | %.3f | %.0f |\n\n",
      median(t_heat), median(t_heat) / base);
  std::fflush(stdout);
}

// ---- curvature ---------------------------------------------------------------------------------

struct NamedMesh {
  std::string name;
  Surface surface;
};

// The rows curvature()'s one-shot form gathers for itself (curvature.cpp): the fit's 36 nearest.
Neighbourhoods own_rows(const Surface& s, const Adjacency& adj) {
  return geodesic_neighbourhoods(s, adj, fit_neighbourhood_options());
}

// The TI solver's rows as a bake gathers them (vertex normals; pipeline/part.cpp), with the fit's
// rows read off the same searches into `fit` when it is given.
Neighbourhoods solver_rows(const Surface& s, const Adjacency& adj, const RowMatrixX3d& normals,
                           Neighbourhoods* fit) {
  NeighbourhoodOptions o;
  o.keep_distance = false;
  if (!fit) return geodesic_neighbourhoods(s, adj, o, &normals);
  return geodesic_neighbourhoods(s, adj, o, &normals, fit_neighbourhood_options(), *fit);
}

void curvature_table(const std::string& data, int repeat, int max_vertices, bool f1_solve) {
  std::vector<NamedMesh> meshes;
  for (const char* rel :
       {"meshes/fandisk.obj", "meshes/spot/spot.obj", "meshes/stanford-bunny.obj"}) {
    const Asset a = load_asset(data + "/" + rel);
    const std::string name = fs::path(rel).stem().string();
    meshes.push_back({name, a.meshes.at(0).surface});
  }
  meshes.push_back({"torus 400x100", torus(400, 100)});
  meshes.push_back({"random sphere 100K", random_sphere(100000)});
  std::printf("## Curvature stage against the solve, medians of %d runs (solves: one run)\n\n",
              repeat);
  std::printf(
      "own rows: the fit's 36-nearest rows gathered alone (curvature()'s one-shot form); solver "
      "rows: the TI solver's rows alone; shared: the solver's rows with the fit's read off the "
      "same searches, as a bake gathers them; fit: jet fitting over the fit's rows; stage: "
      "(shared - solver rows) + fit, what the bake pays for curvature besides the solver's own "
      "rows; 1 thread: the fit on one thread; speed: curvature_speed (f1) from the tensors; "
      "euclidean solve, f1 solve: AGMapSolver construction (its rows included) + solve from "
      "vertex 0, gamma 4; share: stage / f1 solve (target <= 0.25).\n\n");
  std::printf(
      "| mesh | V | own rows s | solver rows s | shared s | fit s | stage s | 1 thread s | speed s "
      "| euclidean solve s | f1 solve s | share |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const NamedMesh& m : meshes) {
    if (m.surface.V.rows() > max_vertices) continue;
    const Surface& s = m.surface;
    const RowMatrixX3d normals = vertex_normals(s);
    std::vector<double> t_own, t_solver, t_shared, t_fit, t_one, t_speed;
    Curvature curv;
    for (int r = 0; r < repeat; ++r) {
      const Adjacency adj = vertex_adjacency(s);
      auto t0 = Clock::now();
      own_rows(s, adj);
      t_own.push_back(since(t0));
      t0 = Clock::now();
      solver_rows(s, adj, normals, nullptr);
      t_solver.push_back(since(t0));
      Neighbourhoods fit;
      t0 = Clock::now();
      solver_rows(s, adj, normals, &fit);
      t_shared.push_back(since(t0));
      t0 = Clock::now();
      curv = curvature(s, adj, fit);
      t_fit.push_back(since(t0));
      t0 = Clock::now();
      curvature_speed(s, curv);
      t_speed.push_back(since(t0));
    }
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      const Adjacency adj = vertex_adjacency(s);
      const Neighbourhoods rows = own_rows(s, adj);
      const auto t0 = Clock::now();
      curvature(s, adj, rows);
      t_one.push_back(since(t0));
    }
    auto t0 = Clock::now();
    ag_map(s, euclidean_speed(s), {0});
    const double t_euc = since(t0);
    double t_f1 = NAN;
    if (f1_solve) {
      const SpeedField f1 = curvature_speed(s, curv);
      t0 = Clock::now();
      ag_map(s, f1, {0});
      t_f1 = since(t0);
    }
    const double stage = std::max(0.0, median(t_shared) - median(t_solver)) + median(t_fit);
    std::printf(
        "| %s | %ld | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f |\n",
        m.name.c_str(), static_cast<long>(s.V.rows()), median(t_own), median(t_solver),
        median(t_shared), median(t_fit), stage, median(t_one), median(t_speed), t_euc, t_f1,
        stage / t_f1);
    std::fflush(stdout);
  }
  std::printf("\n");
}

// ---- scale -------------------------------------------------------------------------------------

// One bake of the scale table: wall time from fork/exec to exit, the child's CPU seconds (user +
// system, its threads included: time(1)'s %U + %S), peak RSS and the report's stage seconds.
struct BakeRun {
  double wall = 0, cpu = 0;
  long peak_kib = 0;
  nlohmann::json seconds;
};

BakeRun bake_once(const std::string& agmap, const std::string& input, const fs::path& dir,
                  const std::string& metric, bool as_points = false) {
  const std::string report = (dir / "report.json").string();
  std::vector<std::string> args = {agmap,
                                   "bake",
                                   input,
                                   "-o",
                                   (dir / "out.glb").string(),
                                   "--metric",
                                   metric,
                                   "--source-vertex",
                                   "0",
                                   "--report",
                                   report,
                                   "--quiet"};
  if (as_points) args.push_back("--as-points");
  const ChildRun c = run_child(args, (dir / "stderr.txt").string());
  if (c.status != 0)
    throw Error("bench: the " + metric + " bake of " + input + " failed (see " +
                (dir / "stderr.txt").string() + ")");
  std::ifstream in(report);
  return {c.seconds, c.cpu_seconds, c.peak_kib, nlohmann::json::parse(in)["seconds"]};
}

// The medians of one row's runs. The stage seconds are the run with the median wall time, so they
// add up to it.
struct BakeRow {
  double wall = 0, cpu = 0;
  long peak_kib = 0;
  nlohmann::json seconds;
};

BakeRow median_row(const std::vector<BakeRun>& runs) {
  std::vector<double> wall, cpu;
  std::vector<long> peak;
  for (const BakeRun& r : runs) {
    wall.push_back(r.wall);
    cpu.push_back(r.cpu);
    peak.push_back(r.peak_kib);
  }
  std::vector<size_t> order(runs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return wall[a] < wall[b]; });
  std::sort(peak.begin(), peak.end());
  return {median(wall), median(cpu), peak[peak.size() / 2], runs[order[runs.size() / 2]].seconds};
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one.empty() ? "?" : one;
}

// A scratch folder for one table's bakes (removed by the table).
fs::path scratch_dir(const std::string& table) {
  const fs::path dir =
      fs::temp_directory_path() / ("agmap-bench-" + table + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// The random sphere mesh of n vertices in mesh_dir (in dir when mesh_dir is empty), written on
// first use and reused after.
std::string sphere_input(const fs::path& dir, const std::string& mesh_dir, int n) {
  const fs::path meshes = mesh_dir.empty() ? dir : fs::path(mesh_dir);
  fs::create_directories(meshes);
  const std::string input = (meshes / ("sphere-" + std::to_string(n) + ".obj")).string();
  if (!fs::exists(input)) write_obj(random_sphere(n), input);
  return input;
}

// The repeats are interleaved (every metric and size once per repeat), so a change of load falls
// on the 100K and the 1M rows alike and their ratio stays comparable.
void scale_table(int repeat, int largest, const std::vector<std::string>& metrics,
                 const std::string& mesh_dir, bool print_repeats) {
  const std::string agmap = agmap_beside();
  const fs::path dir = scratch_dir("scale");
  std::vector<int> sizes = {100000};
  if (largest >= 1000000) sizes.push_back(1000000);
  std::vector<std::string> inputs;
  for (int n : sizes) inputs.push_back(sphere_input(dir, mesh_dir, n));
  const std::string load_before = load_average();
  // runs[metric][size]
  std::vector<std::vector<std::vector<BakeRun>>> runs(
      metrics.size(), std::vector<std::vector<BakeRun>>(sizes.size()));
  for (int r = 0; r < repeat; ++r)
    for (size_t m = 0; m < metrics.size(); ++m)
      for (size_t k = 0; k < sizes.size(); ++k) {
        runs[m][k].push_back(bake_once(agmap, inputs[k], dir, metrics[m]));
        if (print_repeats)
          std::fprintf(stderr, "repeat %d %s %d: wall %.2f s cpu %.2f s peak %.0f MB load %s\n",
                       r + 1, metrics[m].c_str(), sizes[k], runs[m][k].back().wall,
                       runs[m][k].back().cpu, runs[m][k].back().peak_kib / 1024.0,
                       load_average().c_str());
      }
  std::printf(
      "## Scale: whole-process bakes of random sphere meshes (the binary, one source), medians of "
      "%d interleaved runs, load average %s before, %s after\n\n",
      repeat, load_before.c_str(), load_average().c_str());
  std::printf(
      "wall: fork/exec to exit; cpu: the process's user + system seconds (all threads); load, "
      "preprocess (neighbourhoods and set-up), speed (curvature and f1), solve, write: the "
      "report's "
      "seconds of the median run; peak: the process's maximum RSS; bytes/vertex: peak / V; ratio "
      "and cpu ratio: wall and cpu / the 100K row of the same metric in the same run.\n\n");
  std::printf(
      "| mesh | metric | V | wall s | cpu s | load | preprocess | speed | solve | write | peak MB "
      "| "
      "bytes/vertex | ratio | cpu ratio |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (size_t m = 0; m < metrics.size(); ++m) {
    const BakeRow base = median_row(runs[m][0]);
    for (size_t k = 0; k < sizes.size(); ++k) {
      const BakeRow row = median_row(runs[m][k]);
      auto sec = [&](const char* key) {
        return row.seconds.contains(key) ? row.seconds[key].get<double>() : 0.0;
      };
      const int n = sizes[k];
      std::printf(
          "| random sphere %dK | %s | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.0f | "
          "%.0f | %.1f | %.1f |\n",
          n / 1000, metrics[m].c_str(), n, row.wall, row.cpu, sec("load"), sec("preprocess"),
          sec("speed"), sec("solve"), sec("write"), row.peak_kib / 1024.0,
          1024.0 * row.peak_kib / n, row.wall / base.wall, row.cpu / base.cpu);
    }
  }
  std::printf("\n");
  std::fflush(stdout);
  fs::remove_all(dir);
}

// ---- clouds ------------------------------------------------------------------------------------

// The 100K random sphere's vertices baked as a point cloud (--as-points: Euclidean rows, estimated
// and oriented normals), against the same mesh's bake in the same run: peak memory per point and
// the cloud's stages. Repeats interleaved, as the scale table's.
void clouds_table(int repeat, const std::vector<std::string>& metrics,
                  const std::string& mesh_dir) {
  const std::string agmap = agmap_beside();
  const fs::path dir = scratch_dir("clouds");
  const int n = 100000;
  const std::string input = sphere_input(dir, mesh_dir, n);
  const std::string load_before = load_average();
  // runs[metric][0]: the mesh, [1]: the cloud
  std::vector<std::vector<std::vector<BakeRun>>> runs(metrics.size(),
                                                      std::vector<std::vector<BakeRun>>(2));
  for (int r = 0; r < repeat; ++r)
    for (size_t m = 0; m < metrics.size(); ++m)
      for (int points = 0; points < 2; ++points)
        runs[m][points].push_back(bake_once(agmap, input, dir, metrics[m], points == 1));
  std::printf(
      "## Point clouds: the 100K random sphere baked as points (--as-points) and as a mesh, "
      "medians of %d interleaved runs, load average %s before, %s after\n\n",
      repeat, load_before.c_str(), load_average().c_str());
  std::printf(
      "peak: the process's maximum RSS; bytes/point: peak / points; / mesh: against the mesh "
      "bake's peak; neighbourhoods, normals, speed, solve: the report's seconds of the median "
      "run (a mesh's rows are in preprocess).\n\n");
  std::printf(
      "| input | metric | wall s | cpu s | neighbourhoods | normals | speed | solve | peak MB | "
      "bytes/point | / mesh |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (size_t m = 0; m < metrics.size(); ++m) {
    const BakeRow mesh = median_row(runs[m][0]);
    for (int points = 0; points < 2; ++points) {
      const BakeRow row = median_row(runs[m][points]);
      auto sec = [&](const char* key) {
        return row.seconds.contains(key) ? row.seconds[key].get<double>() : 0.0;
      };
      std::printf(
          "| random sphere 100K %s | %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.0f | "
          "%.0f | %.2f |\n",
          points ? "as points" : "mesh", metrics[m].c_str(), row.wall, row.cpu,
          sec(points ? "neighbourhoods" : "preprocess"), sec("normals"), sec("speed"), sec("solve"),
          row.peak_kib / 1024.0, 1024.0 * row.peak_kib / n,
          double(row.peak_kib) / double(mesh.peak_kib));
    }
  }
  std::printf("\n");
  std::fflush(stdout);
  fs::remove_all(dir);
}

}  // namespace

void pipeline_tables(const std::string& data, const std::vector<std::string>& tables, int repeat,
                     int max_vertices, int largest, bool f1_solve,
                     const std::vector<std::string>& metrics, const std::string& mesh_dir,
                     bool print_repeats) {
  for (const std::string& t : tables) {
    if (t == "startup") startup_table(data, repeat);
    if (t == "curvature") curvature_table(data, repeat, max_vertices, f1_solve);
    if (t == "scale") scale_table(repeat, largest, metrics, mesh_dir, print_repeats);
    if (t == "clouds") clouds_table(repeat, metrics, mesh_dir);
  }
}

}  // namespace agmap
