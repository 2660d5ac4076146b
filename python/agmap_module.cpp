// The Python module `agmap`: <agmap/agmap.h> with numpy arrays in and out. Arguments are checked
// and copied while holding the GIL; the computation runs with it released, so other Python
// threads (and several solves on one Solver) run meanwhile. agmap::Error becomes ValueError
// with the library's one-line message.
#include <agmap/agmap.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <climits>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;

namespace {

[[noreturn]] void fail(const std::string& message) { throw agmap::Error(message); }

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

py::array as_array(const py::handle& h, const char* name) {
  py::array a = py::array::ensure(h);
  if (!a) fail(std::string(name) + ": expected an array");
  return a;
}

// An n x 3 array of numbers -> Eigen (copied, as double).
Eigen::MatrixXd rows3(const py::handle& h, const char* name, const char* shape) {
  py::array a = as_array(h, name);
  if (a.ndim() != 2 || a.shape(1) != 3)
    fail(std::string(name) + ": expected a " + shape + " array, got shape " + shape_text(a));
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') fail(std::string(name) + ": expected numbers");
  auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  Eigen::MatrixXd out(d.shape(0), 3);
  for (py::ssize_t i = 0; i < d.shape(0); ++i)
    for (int k = 0; k < 3; ++k) out(i, k) = d.at(i, k);
  return out;
}

Eigen::MatrixXi faces(const py::handle& h) {
  py::array a = as_array(h, "F");
  if (a.ndim() != 2 || a.shape(1) != 3)
    fail("F: expected a #F x 3 array of vertex indices, got shape " + shape_text(a));
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    fail("F: expected integer vertex indices, got dtype " + std::string(py::str(a.dtype())));
  auto d = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
  Eigen::MatrixXi out(d.shape(0), 3);
  for (py::ssize_t i = 0; i < d.shape(0); ++i)
    for (int k = 0; k < 3; ++k) {
      const long long x = d.at(i, k);
      if (x < INT_MIN || x > INT_MAX)
        fail("F: triangle " + std::to_string(i) + " refers to vertex " + std::to_string(x));
      out(i, k) = static_cast<int>(x);
    }
  return out;
}

// An int or a sequence of ints.
std::vector<int> indices(const py::handle& h, const char* name) {
  if (py::isinstance<py::bool_>(h))
    fail(std::string(name) + ": expected vertex indices, got a bool");
  py::array a = as_array(h, name);
  const char kind = a.dtype().kind();
  if (a.size() > 0 && kind != 'i' && kind != 'u')
    fail(std::string(name) + ": expected integer vertex indices, got dtype " +
         std::string(py::str(a.dtype())));
  if (a.ndim() > 1)
    fail(std::string(name) + ": expected a list of vertex indices, got shape " + shape_text(a));
  auto d = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<int> out;
  const long long* p = d.data();
  for (py::ssize_t i = 0; i < d.size(); ++i) {
    if (p[i] < INT_MIN || p[i] > INT_MAX)
      fail(std::string(name) + ": vertex " + std::to_string(p[i]) + " is out of range");
    out.push_back(static_cast<int>(p[i]));
  }
  return out;
}

std::vector<double> values(const py::handle& h, const char* name) {
  py::array a = as_array(h, name);
  if (a.ndim() != 1)
    fail(std::string(name) + ": expected one value per vertex, got shape " + shape_text(a));
  auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  return std::vector<double>(d.data(), d.data() + d.size());
}

py::array_t<double> to_numpy(const std::vector<double>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(out.mutable_data(), v.data(), v.size() * sizeof(double));
  return out;
}

py::array_t<double> to_numpy(const Eigen::MatrixXd& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto w = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index k = 0; k < m.cols(); ++k) w(i, k) = m(i, k);
  return out;
}

agmap::DistanceOptions options(const std::string& metric, std::optional<double> B,
                               std::optional<double> anisotropy, const std::string& solver,
                               const std::string& frame_axis, double sigma, int neighbors,
                               bool global_h, bool front_chords, double weld_tolerance) {
  agmap::DistanceOptions o;
  o.metric = metric;
  o.B = B;
  o.anisotropy = anisotropy;
  o.solver = solver;
  if (frame_axis.size() != 1) fail("frame_axis: '" + frame_axis + "' is not one of x, y, z");
  o.frame_axis = frame_axis[0];
  o.sigma = sigma;
  o.neighbors = neighbors;
  o.global_h = global_h;
  o.front_chords = front_chords;
  o.weld_tolerance = weld_tolerance;
  return o;
}

// The options as keyword arguments, in one place for every function that takes them.
#define AGMAP_OPTION_ARGS                                                                         \
  py::arg("metric") = "curvature", py::arg("B") = py::none(), py::arg("anisotropy") = py::none(), \
  py::arg("solver") = "ti", py::kw_only(), py::arg("frame_axis") = "x", py::arg("sigma") = 4.0,   \
  py::arg("neighbors") = 64, py::arg("global_h") = false, py::arg("front_chords") = true,         \
  py::arg("weld_tolerance") = 1e-6
#define AGMAP_OPTION_PARAMS                                                                  \
  const std::string &metric, std::optional<double> B, std::optional<double> anisotropy,      \
      const std::string &solver, const std::string &frame_axis, double sigma, int neighbors, \
      bool global_h, bool front_chords, double weld_tolerance
#define AGMAP_OPTIONS                                                                          \
  options(metric, B, anisotropy, solver, frame_axis, sigma, neighbors, global_h, front_chords, \
          weld_tolerance)

std::vector<double> levels_of(const py::handle& h, const std::vector<double>& u) {
  if (py::isinstance<py::int_>(h) && !py::isinstance<py::bool_>(h)) {
    // A count: evenly spaced strictly inside the reached range, as --isocontours N.
    const int count = h.cast<int>();
    double lo = INFINITY, hi = -INFINITY;
    for (double x : u)
      if (std::isfinite(x) && x >= 0) lo = std::min(lo, x), hi = std::max(hi, x);
    std::vector<double> out;
    if (!(count >= 1)) fail("levels: a count must be at least 1");
    if (!(lo < hi)) fail("levels: the map has no range to place levels in");
    for (int k = 1; k <= count; ++k) out.push_back(lo + (hi - lo) * k / (count + 1));
    return out;
  }
  return values(h, "levels");
}

const char* curve_doc =
    "A curve on the surface: points (#P x 3), values (u at each point), closed, level "
    "(isocontours) and source (paths: the row reached, -1 if none).";

}  // namespace

PYBIND11_MODULE(agmap, m) {
  m.doc() =
      "Anisotropic geodesic maps on triangle meshes and point clouds (the agmap library). "
      "Maps are numpy arrays with one value per row of V (or P), -1 where no source reaches.";
  m.attr("__version__") = agmap::version();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const agmap::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<agmap::SurfaceCurve>(m, "Curve", curve_doc)
      .def_property_readonly("points",
                             [](const agmap::SurfaceCurve& p) { return to_numpy(p.points); })
      .def_property_readonly("values",
                             [](const agmap::SurfaceCurve& p) { return to_numpy(p.values); })
      .def_readonly("closed", &agmap::SurfaceCurve::closed)
      .def_readonly("level", &agmap::SurfaceCurve::level)
      .def_readonly("source", &agmap::SurfaceCurve::source)
      .def("__len__", [](const agmap::SurfaceCurve& p) { return p.points.rows(); })
      .def("__repr__", [](const agmap::SurfaceCurve& p) {
        return "<agmap.Curve of " + std::to_string(p.points.rows()) + " points" +
               (p.closed ? ", closed" : "") + ">";
      });

  m.def(
      "distance",
      [](py::object V, py::object F, py::object sources, AGMAP_OPTION_PARAMS) {
        const Eigen::MatrixXd v = rows3(V, "V", "#V x 3");
        const Eigen::MatrixXi f = faces(F);
        const std::vector<int> s = indices(sources, "sources");
        const agmap::DistanceOptions o = AGMAP_OPTIONS;
        std::vector<double> u;
        {
          py::gil_scoped_release release;
          u = agmap::distance(v, f, s, o);
        }
        return to_numpy(u);
      },
      py::arg("V"), py::arg("F"), py::arg("sources"), AGMAP_OPTION_ARGS,
      "The AG map of a triangle mesh from source vertices: V #V x 3 positions, F #F x 3 vertex "
      "indices, "
      "sources rows of V. Returns #V arrival times, -1 where unreached. The options are the `agmap "
      "bake` "
      "flags: metric (euclidean, l1, curvature, curvature-variation), B, anisotropy, solver (ti, "
      "ts), ...");

  py::class_<agmap::DistanceSolver>(
      m, "Solver",
      "A mesh's welded surface, neighbourhoods, curvature and speed, kept for many "
      "source sets.")
      .def(py::init([](py::object V, py::object F, AGMAP_OPTION_PARAMS) {
             const Eigen::MatrixXd v = rows3(V, "V", "#V x 3");
             const Eigen::MatrixXi f = faces(F);
             const agmap::DistanceOptions o = AGMAP_OPTIONS;
             py::gil_scoped_release release;
             return new agmap::DistanceSolver(v, f, o);
           }),
           py::arg("V"), py::arg("F"), AGMAP_OPTION_ARGS)
      .def(
          "solve",
          [](const agmap::DistanceSolver& self, py::object sources) {
            const std::vector<int> s = indices(sources, "sources");
            std::vector<double> u;
            {
              py::gil_scoped_release release;
              u = self.solve(s);
            }
            return to_numpy(u);
          },
          py::arg("sources"), "#V arrival times from these source rows, -1 where unreached.")
      .def(
          "solve_map",
          [](const agmap::DistanceSolver& self, py::object sources) {
            const std::vector<int> s = indices(sources, "sources");
            agmap::DistanceMap map;
            {
              py::gil_scoped_release release;
              map = self.solve_map(s);
            }
            return py::make_tuple(to_numpy(map.distance), to_numpy(map.direction));
          },
          py::arg("sources"),
          "(u, direction): the map and its #V x 3 upwind characteristic directions.")
      .def(
          "trace_path",
          [](const agmap::DistanceSolver& self, py::object u, py::object direction, int start) {
            agmap::DistanceMap map;
            map.distance = values(u, "u");
            map.direction = rows3(direction, "direction", "#V x 3");
            py::gil_scoped_release release;
            return self.trace_path(map, start);
          },
          py::arg("u"), py::arg("direction"), py::arg("start"),
          "The AG path from row `start` back to a source, along the directions of solve_map.")
      .def(
          "isocontours",
          [](const agmap::DistanceSolver& self, py::object u, py::object levels) {
            const std::vector<double> uu = values(u, "u");
            const std::vector<double> l = levels_of(levels, uu);
            py::gil_scoped_release release;
            return self.isocontours(uu, l);
          },
          py::arg("u"), py::arg("levels"),
          "Isocontours of u: levels a list, or a count spread over u's range.")
      .def_property_readonly("rows", &agmap::DistanceSolver::rows);

  m.def(
      "distance_points",
      [](py::object P, py::object sources, py::object normals, AGMAP_OPTION_PARAMS) {
        const Eigen::MatrixXd p = rows3(P, "P", "#P x 3");
        const Eigen::MatrixXd n =
            normals.is_none() ? Eigen::MatrixXd() : rows3(normals, "normals", "#P x 3");
        const std::vector<int> s = indices(sources, "sources");
        const agmap::DistanceOptions o = AGMAP_OPTIONS;
        std::vector<double> u;
        {
          py::gil_scoped_release release;
          u = agmap::distance_points(p, s, n, o);
        }
        return to_numpy(u);
      },
      py::arg("P"), py::arg("sources"), py::arg("normals") = py::none(), AGMAP_OPTION_ARGS,
      "The AG map of a point cloud (no triangles): P #P x 3, normals #P x 3 or None to estimate "
      "them. "
      "Returns #P arrival times, -1 where unreached. solver must be ti.");

  py::class_<agmap::PointDistanceSolver>(
      m, "PointSolver",
      "A point cloud's neighbourhoods, normals, curvature and speed, kept for many "
      "source sets.")
      .def(py::init([](py::object P, py::object normals, AGMAP_OPTION_PARAMS) {
             const Eigen::MatrixXd p = rows3(P, "P", "#P x 3");
             const Eigen::MatrixXd n =
                 normals.is_none() ? Eigen::MatrixXd() : rows3(normals, "normals", "#P x 3");
             const agmap::DistanceOptions o = AGMAP_OPTIONS;
             py::gil_scoped_release release;
             return new agmap::PointDistanceSolver(p, n, o);
           }),
           py::arg("P"), py::arg("normals") = py::none(), AGMAP_OPTION_ARGS)
      .def(
          "solve",
          [](const agmap::PointDistanceSolver& self, py::object sources) {
            const std::vector<int> s = indices(sources, "sources");
            std::vector<double> u;
            {
              py::gil_scoped_release release;
              u = self.solve(s);
            }
            return to_numpy(u);
          },
          py::arg("sources"))
      .def(
          "solve_map",
          [](const agmap::PointDistanceSolver& self, py::object sources) {
            const std::vector<int> s = indices(sources, "sources");
            agmap::DistanceMap map;
            {
              py::gil_scoped_release release;
              map = self.solve_map(s);
            }
            return py::make_tuple(to_numpy(map.distance), to_numpy(map.direction));
          },
          py::arg("sources"))
      .def_property_readonly(
          "normals",
          [](const agmap::PointDistanceSolver& self) { return to_numpy(self.normals()); })
      .def_property_readonly("rows", &agmap::PointDistanceSolver::rows);

  m.def(
      "isocontours",
      [](py::object V, py::object F, py::object u, py::object levels) {
        const Eigen::MatrixXd v = rows3(V, "V", "#V x 3");
        const Eigen::MatrixXi f = faces(F);
        const std::vector<double> uu = values(u, "u");
        const std::vector<double> l = levels_of(levels, uu);
        py::gil_scoped_release release;
        return agmap::isocontours(v, f, uu, l);
      },
      py::arg("V"), py::arg("F"), py::arg("u"), py::arg("levels"),
      "Isocontours of a per-vertex map u (-1: unreached): levels a list of values, or a count of "
      "levels "
      "spread evenly inside u's range. Returns a list of Curve.");

  m.def(
      "trace_path",
      [](py::object V, py::object F, py::object u, int start, py::object direction) {
        const Eigen::MatrixXd v = rows3(V, "V", "#V x 3");
        const Eigen::MatrixXi f = faces(F);
        const std::vector<double> uu = values(u, "u");
        const Eigen::MatrixXd d =
            direction.is_none() ? Eigen::MatrixXd() : rows3(direction, "direction", "#V x 3");
        py::gil_scoped_release release;
        return agmap::trace_path(v, f, uu, start, d);
      },
      py::arg("V"), py::arg("F"), py::arg("u"), py::arg("start"), py::arg("direction") = py::none(),
      "The path from row `start` down u to a source (u = 0): along `direction` "
      "(Solver.solve_map's) when "
      "given, else along the gradient of u. Returns a Curve.");
}
