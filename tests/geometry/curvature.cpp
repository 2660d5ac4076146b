#include "agmap/geometry/curvature.h"

#define TINYOBJLOADER_IMPLEMENTATION
#include <tbb/global_control.h>
#include <tiny_obj_loader.h>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "agmap/mesh/adjacency.h"
#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/shapes.h"
#include "support/paths.h"

using namespace agmap;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A grid over [-1, 1]^2 lifted to z = height(x, y); its faces are counter-clockwise seen from +z.
Surface height_field(int n, const std::function<double(double, double)>& height) {
  Surface s = grid_plane(n, n, 2.0, 2.0);
  for (int v = 0; v < s.V.rows(); ++v) {
    s.V(v, 0) -= 1.0;
    s.V(v, 1) -= 1.0;
    s.V(v, 2) = height(s.V(v, 0), s.V(v, 1));
  }
  return s;
}

int closest_vertex(const Surface& s, const Eigen::Vector3d& p) {
  int best = 0;
  for (int v = 1; v < s.V.rows(); ++v)
    if ((s.V.row(v).transpose() - p).squaredNorm() < (s.V.row(best).transpose() - p).squaredNorm())
      best = v;
  return best;
}

// Normal curvature a^T N a and C(a, a, a) for a world-space tangent direction a at vertex v.
double normal_curvature(const Curvature& k, int v, const Eigen::Vector3d& a) {
  const double x = a.dot(k.e1.row(v)), y = a.dot(k.e2.row(v));
  return k.N(v, 0) * x * x + 2 * k.N(v, 1) * x * y + k.N(v, 2) * y * y;
}
double cubic(const Curvature& k, int v, const Eigen::Vector3d& a) {
  const double x = a.dot(k.e1.row(v)), y = a.dot(k.e2.row(v));
  return k.C(v, 0) * x * x * x + 3 * k.C(v, 1) * x * x * y + 3 * k.C(v, 2) * x * y * y +
         k.C(v, 3) * y * y * y;
}

void require_finite_and_orthonormal(const Curvature& k) {
  const int nv = static_cast<int>(k.normal.rows());
  REQUIRE(k.e1.rows() == nv);
  REQUIRE(k.N.rows() == nv);
  REQUIRE(k.C.rows() == nv);
  REQUIRE(k.normal.allFinite());
  REQUIRE(k.e1.allFinite());
  REQUIRE(k.e2.allFinite());
  REQUIRE(k.k_min.allFinite());
  REQUIRE(k.k_max.allFinite());
  REQUIRE(k.N.allFinite());
  REQUIRE(k.C.allFinite());
  for (int v = 0; v < nv; ++v) {
    const Eigen::Vector3d n = k.normal.row(v), e1 = k.e1.row(v), e2 = k.e2.row(v);
    REQUIRE(n.norm() == Approx(1).margin(1e-9));
    REQUIRE(e1.norm() == Approx(1).margin(1e-9));
    REQUIRE(std::abs(n.dot(e1)) < 1e-9);
    REQUIRE((n.cross(e1) - e2).norm() < 1e-9);
    REQUIRE(k.k_min[v] <= k.k_max[v]);
  }
}

// Torus around z with centre-line radius R and tube radius r: at a point of tube angle w the
// principal curvatures (outward normal, convex positive) are cos w / (R + r cos w) around the
// z axis and 1 / r around the tube; the only non-zero entry of C is b = D_(around tube) k_min.
struct TorusTruth {
  double k_major, k_minor, b;
  Eigen::Vector3d t_major, t_minor;
};
TorusTruth torus_truth(const Eigen::Vector3d& p, double R, double r) {
  const double u = std::atan2(p.y(), p.x());
  const double rho = std::hypot(p.x(), p.y());
  const double w = std::atan2(p.z(), rho - R);
  TorusTruth t;
  t.k_major = std::cos(w) / (R + r * std::cos(w));
  t.k_minor = 1 / r;
  // d k_major / ds along the tube, s = r w (the direction of increasing w)
  t.b = -R * std::sin(w) / (r * std::pow(R + r * std::cos(w), 2));
  t.t_major = Eigen::Vector3d(-std::sin(u), std::cos(u), 0);
  t.t_minor = Eigen::Vector3d(-std::sin(w) * std::cos(u), -std::sin(w) * std::sin(u), std::cos(w));
  return t;
}

struct TorusErrors {
  double k = 0, b = 0, direction = 0;  // max errors over all vertices
};
TorusErrors torus_errors(int major, int minor, double R, double r) {
  const Surface s = torus(major, minor, R, r);
  const Curvature k = curvature(s);
  require_finite_and_orthonormal(k);
  TorusErrors e;
  for (int v = 0; v < s.V.rows(); ++v) {
    const TorusTruth t = torus_truth(s.V.row(v).transpose(), R, r);
    e.k = std::max({e.k, std::abs(k.k_min[v] - t.k_major), std::abs(k.k_max[v] - t.k_minor)});
    e.direction = std::max(e.direction, 1 - std::abs(t.t_major.dot(k.e1.row(v))));
    // C(e1, e1, e2) with e2 turned to the direction of increasing w
    const double sign = t.t_minor.dot(k.e2.row(v)) >= 0 ? 1 : -1;
    e.b = std::max(e.b, std::abs(sign * k.C(v, 1) - t.b));
  }
  return e;
}

Surface load_obj(const std::string& path) {
  tinyobj::ObjReader reader;
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  if (!reader.ParseFromFile(path, config)) FAIL("cannot read " << path << ": " << reader.Error());
  const auto& pos = reader.GetAttrib().vertices;
  Surface s;
  s.V.resize(static_cast<int>(pos.size() / 3), 3);
  for (int v = 0; v < s.V.rows(); ++v)
    for (int c = 0; c < 3; ++c) s.V(v, c) = pos[3 * v + c];
  std::vector<Eigen::Vector3i> faces;
  for (const auto& shape : reader.GetShapes())
    for (size_t i = 0; i + 2 < shape.mesh.indices.size(); i += 3)
      faces.emplace_back(shape.mesh.indices[i].vertex_index, shape.mesh.indices[i + 1].vertex_index,
                         shape.mesh.indices[i + 2].vertex_index);
  s.F.resize(static_cast<int>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) s.F.row(f) = faces[f].transpose();
  return s;
}

}  // namespace

TEST_CASE("curvature: sphere is umbilic with k = 1/R, C = 0, outward normals") {
  const double R = 2.0;
  const Surface s = icosphere(4, R);
  const Curvature k = curvature(s);
  require_finite_and_orthonormal(k);
  for (int v = 0; v < s.V.rows(); ++v) {
    const Eigen::Vector3d p = s.V.row(v);
    REQUIRE(k.degree[v] == 4);
    REQUIRE(k.k_min[v] == Approx(1 / R).margin(2e-3));
    REQUIRE(k.k_max[v] == Approx(1 / R).margin(2e-3));
    REQUIRE(k.normal.row(v).dot(p.normalized()) > 1 - 1e-5);
    REQUIRE(cubic_form_max(k.C(v, 0), k.C(v, 1), k.C(v, 2), k.C(v, 3)) < 0.02 / (R * R));
  }
}

TEST_CASE("curvature: cylinder has k = 0 along the axis and 1/R around it") {
  const double R = 0.5;
  const Surface s = cylinder(96, 60, R, 3.0);  // square-ish cells: 2 pi R / 96 ~ 3 / 60
  const Curvature k = curvature(s);
  require_finite_and_orthonormal(k);
  for (int v = 0; v < s.V.rows(); ++v) {
    const Eigen::Vector3d p = s.V.row(v);
    const Eigen::Vector3d radial = Eigen::Vector3d(p.x(), p.y(), 0).normalized();
    REQUIRE(k.normal.row(v).dot(radial) > 0.95);  // outward, boundary rows too
    if (p.z() < 0.5 || p.z() > 2.5) continue;     // the fit is one-sided near the open ends
    REQUIRE(k.k_min[v] == Approx(0).margin(2e-3));
    REQUIRE(k.k_max[v] == Approx(1 / R).margin(4e-3));
    REQUIRE(std::abs(k.e1(v, 2)) > 1 - 1e-4);  // k_min along the axis
    REQUIRE(std::abs(k.e2.row(v).dot(Eigen::Vector3d(-radial.y(), radial.x(), 0))) > 1 - 1e-4);
    REQUIRE(cubic_form_max(k.C(v, 0), k.C(v, 1), k.C(v, 2), k.C(v, 3)) < 0.05);
  }
}

TEST_CASE("curvature: saddle z = (x^2 - y^2) / 2 has k = -1 along x and +1 along y at the origin") {
  const Surface s = height_field(40, [](double x, double y) { return (x * x - y * y) / 2; });
  const Curvature k = curvature(s);
  require_finite_and_orthonormal(k);
  const int o = closest_vertex(s, Eigen::Vector3d::Zero());
  REQUIRE(k.normal(o, 2) > 1 - 1e-9);  // faces are counter-clockwise from +z
  // Convex positive for the normal: the height along +z curves up along x, so k = -1 there.
  REQUIRE(k.k_min[o] == Approx(-1).margin(1e-3));
  REQUIRE(k.k_max[o] == Approx(1).margin(1e-3));
  REQUIRE(std::abs(k.e1(o, 0)) > 1 - 1e-6);
  REQUIRE(std::abs(k.e2(o, 1)) > 1 - 1e-6);
  REQUIRE(normal_curvature(k, o, Eigen::Vector3d(1, 1, 0).normalized()) == Approx(0).margin(1e-3));
  REQUIRE(cubic_form_max(k.C(o, 0), k.C(o, 1), k.C(o, 2), k.C(o, 3)) < 1e-2);
}

TEST_CASE("curvature: torus principal curvatures, directions and derivative against closed form") {
  const double R = 1.0, r = 0.25;
  const TorusErrors e = torus_errors(192, 48, R, r);
  // k_max = 1/r = 4 and k_min in [-1.33, 0.8]; the derivative b reaches 4 on the top circle.
  CHECK(e.k < 0.03);  // measured 0.023 (0.6% of k_max)
  CHECK(e.direction < 1e-4);
  CHECK(e.b < 0.3);  // measured 0.22
  // Outer and inner equator by name: k_min = 1/(R + r) and -1/(R - r).
  const Surface s = torus(192, 48, R, r);
  const Curvature k = curvature(s);
  const int outer = closest_vertex(s, Eigen::Vector3d(R + r, 0, 0));
  const int inner = closest_vertex(s, Eigen::Vector3d(R - r, 0, 0));
  REQUIRE(k.k_min[outer] == Approx(1 / (R + r)).margin(5e-3));
  REQUIRE(k.k_min[inner] == Approx(-1 / (R - r)).margin(5e-3));
  REQUIRE(k.k_max[outer] == Approx(1 / r).margin(3e-2));
  REQUIRE(k.normal(outer, 0) > 1 - 1e-6);
  REQUIRE(k.normal(inner, 0) < -(1 - 1e-6));     // outward from the tube: towards the axis
  REQUIRE(std::abs(k.e1(outer, 1)) > 1 - 1e-6);  // around the z axis
  REQUIRE(std::abs(k.e2(outer, 2)) > 1 - 1e-6);  // around the tube
}

TEST_CASE("curvature: error falls with refinement on the torus") {
  const TorusErrors coarse = torus_errors(48, 12, 1.0, 0.25);
  const TorusErrors medium = torus_errors(96, 24, 1.0, 0.25);
  const TorusErrors fine = torus_errors(192, 48, 1.0, 0.25);
  INFO("k: " << coarse.k << " " << medium.k << " " << fine.k << "  b: " << coarse.b << " "
             << medium.b << " " << fine.b);
  REQUIRE(medium.k < 0.5 * coarse.k);
  REQUIRE(fine.k < 0.5 * medium.k);
  REQUIRE(medium.b < 0.7 * coarse.b);
  REQUIRE(fine.b < 0.7 * medium.b);
}

TEST_CASE("curvature: third-order coefficients of z = x^3/6 + x y^2/2") {
  // h_xxx = h_xyy = 1, all other third derivatives 0, curvature 0 at the origin: with the height
  // measured along -normal = -z, C(a, a, a) = -(a_x^3 + 3 a_x a_y^2).
  const Surface s =
      height_field(40, [](double x, double y) { return x * x * x / 6 + x * y * y / 2; });
  const Curvature k = curvature(s);
  require_finite_and_orthonormal(k);
  const int o = closest_vertex(s, Eigen::Vector3d::Zero());
  REQUIRE(k.degree[o] >= 3);
  REQUIRE(std::abs(k.k_min[o]) < 1e-3);
  REQUIRE(std::abs(k.k_max[o]) < 1e-3);
  for (int i = 0; i < 12; ++i) {
    const double t = kPi * i / 12;
    const Eigen::Vector3d a(std::cos(t), std::sin(t), 0);
    const double expected = -(a.x() * a.x() * a.x() + 3 * a.x() * a.y() * a.y());
    REQUIRE(cubic(k, o, a) == Approx(expected).margin(2e-3));
  }
  // Only z = x^3/6: C's a = -1 along x (|a| = 1 up to the sign of e1), nothing along y.
  const Surface s1 = height_field(40, [](double x, double) { return x * x * x / 6; });
  const Curvature k1 = curvature(s1);
  REQUIRE(cubic(k1, o, Eigen::Vector3d::UnitX()) == Approx(-1).margin(2e-3));
  REQUIRE(cubic(k1, o, Eigen::Vector3d::UnitY()) == Approx(0).margin(2e-3));
  REQUIRE(cubic_form_max(k1.C(o, 0), k1.C(o, 1), k1.C(o, 2), k1.C(o, 3)) == Approx(1).margin(2e-3));
}

TEST_CASE("curvature: cubic_form_max against the maximum over a fine sweep") {
  const double cases[][4] = {
      {1, 0, 0, 0}, {0, 1, 0, 0}, {0.3, -0.7, 0.2, 1.1}, {-2, 0.5, 0.5, -2}, {0, 0, 0, 0}};
  for (const auto& c : cases) {
    double sweep = 0;
    for (int i = 0; i < 200000; ++i) {
      const double t = kPi * i / 200000, x = std::cos(t), y = std::sin(t);
      sweep = std::max(sweep, std::abs(c[0] * x * x * x + 3 * c[1] * x * x * y +
                                       3 * c[2] * x * y * y + c[3] * y * y * y));
    }
    const double m = cubic_form_max(c[0], c[1], c[2], c[3]);
    REQUIRE(m >= sweep - 1e-12);
    REQUIRE(m == Approx(sweep).margin(1e-9));
  }
  REQUIRE(cubic_form_max(0, 1, 0, 0) == Approx(2 / std::sqrt(3.0)));  // 3 x^2 y peaks at x^2 = 2/3
}

TEST_CASE("curvature: orientation follows the faces, and is repaired when they disagree") {
  Surface s = icosphere(3);
  // Reversed faces: a closed surface is oriented by its signed volume (mesh/normals.h
  // reversed_faces), so the normals still point outwards and the curvature is +1, as the speed's
  // vertex normals do.
  Surface reversed = s;
  for (int f = 0; f < s.F.rows(); ++f) std::swap(reversed.F(f, 1), reversed.F(f, 2));
  const Curvature kr = curvature(reversed);
  for (int v = 0; v < s.V.rows(); ++v) {
    REQUIRE(kr.normal.row(v).dot(s.V.row(v)) > 0.99);
    REQUIRE(kr.k_max[v] == Approx(1).margin(2e-2));
  }
  // An open sheet keeps its faces' winding: the upper half of the sphere, wound inwards.
  Surface cap = reversed;
  int kept = 0;
  for (int f = 0; f < s.F.rows(); ++f) {
    bool upper = true;
    for (int c = 0; c < 3; ++c) upper = upper && s.V(s.F(f, c), 2) > 0.1;
    if (upper) cap.F.row(kept++) = reversed.F.row(f);
  }
  cap.F.conservativeResize(kept, 3);
  const Curvature kc = curvature(cap);
  for (int v = 0; v < s.V.rows(); ++v)
    if (kc.degree[v] >= 2 && s.V(v, 2) > 0.5) REQUIRE(kc.normal.row(v).dot(s.V.row(v)) < -0.99);
  // A quarter of the faces flipped at random: turned back to agree with the rest, so the faces
  // decide as if they had been consistent (outward).
  Surface mixed = s;
  unsigned state = 12345;
  for (int f = 0; f < s.F.rows(); ++f) {
    state = state * 1664525u + 1013904223u;
    if ((state >> 16) % 4 == 0) std::swap(mixed.F(f, 1), mixed.F(f, 2));
  }
  const Curvature km = curvature(mixed);
  require_finite_and_orthonormal(km);
  for (int v = 0; v < s.V.rows(); ++v) {
    REQUIRE(km.normal.row(v).dot(s.V.row(v)) > 0.99);
    REQUIRE(km.k_min[v] == Approx(1).margin(2e-2));
  }
}

TEST_CASE("curvature: a share of faces wound the other way gives the consistent mesh's fit") {
  // Measured before reversed_faces: with 30% of spot's faces reversed, the raw face-normal sums
  // cancelled in part and moved the reach prediction, so 155 vertices fitted other samples and
  // the f1 map moved 0.15% MRE. The turned faces' normals are the consistent ones negated
  // exactly, so now every output is bit-identical, whichever corner the reversed face starts at.
  const Surface s = load_obj(test::shared_data("meshes/spot/spot.obj"));
  const Curvature k = curvature(s);
  for (const int style : {0, 1}) {
    INFO((style ? "(c, b, a)" : "(a, c, b)"));
    Surface flipped = s;
    unsigned state = 12345;
    int count = 0;
    for (int f = 0; f < s.F.rows(); ++f) {
      state = state * 1664525u + 1013904223u;
      if ((state >> 16) % 10 < 3) {
        std::swap(flipped.F(f, style ? 0 : 1), flipped.F(f, 2));
        ++count;
      }
    }
    REQUIRE(count > s.F.rows() / 4);
    const Curvature kf = curvature(flipped);
    CHECK(kf.samples == k.samples);
    CHECK(kf.degree == k.degree);
    CHECK(kf.flipped_normals == k.flipped_normals);
    CHECK(kf.normal == k.normal);
    CHECK(kf.e1 == k.e1);
    CHECK(kf.e2 == k.e2);
    CHECK(kf.k_min == k.k_min);
    CHECK(kf.k_max == k.k_max);
    CHECK(kf.N == k.N);
    CHECK(kf.C == k.C);
  }
}

TEST_CASE("curvature: sparse and degenerate neighbourhoods lower the degree, never NaN") {
  // One triangle: a plane, its normal from the fit agreeing with the face.
  Surface tri;
  tri.V.resize(4, 3);
  tri.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 7, 7, 7;  // vertex 3 is used by no face
  tri.F.resize(1, 3);
  tri.F << 0, 1, 2;
  const Curvature kt = curvature(tri);
  require_finite_and_orthonormal(kt);
  for (int v = 0; v < 3; ++v) {
    REQUIRE(kt.degree[v] == 1);
    REQUIRE(kt.normal(v, 2) > 1 - 1e-9);
    REQUIRE(kt.k_min[v] == 0);
    REQUIRE(kt.k_max[v] == 0);
  }
  REQUIRE(kt.degree[3] == 0);
  REQUIRE(kt.normal(3, 2) == 1);
  // A 3 x 3 grid (16 vertices): enough for a degree-3 jet at most, not for degree 4 with margin.
  const Curvature kg = curvature(grid_plane(3, 3));
  require_finite_and_orthonormal(kg);
  for (int v = 0; v < 16; ++v) {
    REQUIRE(kg.degree[v] >= 1);
    REQUIRE(kg.degree[v] <= 3);
    REQUIRE(std::abs(kg.k_max[v]) < 1e-6);
    REQUIRE(kg.normal(v, 2) > 1 - 1e-9);
  }
  // A single row of collinear-ish triangles: the jets are ill-conditioned and must fall back.
  const Curvature ks = curvature(grid_plane(40, 1, 40.0, 0.01));
  require_finite_and_orthonormal(ks);
  // Boundary vertices of a curved open patch: finite, and still close to the truth at a corner.
  const Surface cap = height_field(30, [](double x, double y) { return -(x * x + y * y) / 4; });
  const Curvature kc = curvature(cap);
  require_finite_and_orthonormal(kc);
  REQUIRE(kc.k_min[0] > 0.2);  // z = -(x^2+y^2)/4 is convex for +z, curvature 1/2 at the apex
}

TEST_CASE("curvature: one thread and many give identical results") {
  const Surface s = torus(64, 24, 1.0, 0.3);
  const Curvature many = curvature(s);
  Curvature one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = curvature(s);
  }
  REQUIRE(one.normal == many.normal);
  REQUIRE(one.e1 == many.e1);
  REQUIRE(one.N == many.N);
  REQUIRE(one.C == many.C);
  REQUIRE(one.degree == many.degree);
}

TEST_CASE("curvature: the form that takes the rows over frees them and fits the same") {
  const Surface s = torus(64, 24, 1.0, 0.3);
  const Adjacency adjacency = vertex_adjacency(s);
  const CurvatureOptions options;
  Neighbourhoods rows = geodesic_neighbourhoods(s, adjacency, fit_neighbourhood_options(options));
  REQUIRE(!rows.index.empty());
  const Curvature kept = curvature(s, adjacency, rows, options);
  const Curvature taken = curvature(s, adjacency, std::move(rows), options);
  CHECK(rows.index.empty());
  CHECK(rows.offsets.empty());
  CHECK(rows.index.capacity() == 0);
  REQUIRE(taken.normal == kept.normal);
  REQUIRE(taken.e1 == kept.e1);
  REQUIRE(taken.e2 == kept.e2);
  REQUIRE(taken.k_min == kept.k_min);
  REQUIRE(taken.k_max == kept.k_max);
  REQUIRE(taken.N == kept.N);
  REQUIRE(taken.C == kept.C);
  REQUIRE(taken.degree == kept.degree);
  REQUIRE(taken.samples == kept.samples);
  REQUIRE(taken.flipped_normals == kept.flipped_normals);
}

TEST_CASE("curvature: the real meshes give finite, face-consistent fields") {
  for (const char* name : {"meshes/woody.obj", "meshes/spot/spot.obj", "meshes/fandisk.obj",
                           "meshes/stanford-bunny.obj"}) {
    INFO(name);
    const Surface s = load_obj(test::shared_data(name));
    const Curvature k = curvature(s);
    require_finite_and_orthonormal(k);
    // Agreement with the area-weighted face normal wherever that normal is meaningful.
    int agree = 0, used = 0;
    std::vector<Eigen::Vector3d> ref(s.V.rows(), Eigen::Vector3d::Zero());
    for (int f = 0; f < s.F.rows(); ++f) {
      const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
      for (int j = 0; j < 3; ++j) ref[s.F(f, j)] += (b - a).cross(c - a);
    }
    for (int v = 0; v < s.V.rows(); ++v) {
      if (ref[v].norm() == 0) continue;
      ++used;
      agree += k.normal.row(v).dot(ref[v]) > 0;
    }
    REQUIRE(used > 0);
    REQUIRE(agree >= 0.995 * used);
    if (std::string(name) == "meshes/woody.obj") {
      // Planar: every curvature vanishes, whatever the degree the outline allowed.
      REQUIRE(k.k_min.cwiseAbs().maxCoeff() < 1e-6);
      REQUIRE(k.k_max.cwiseAbs().maxCoeff() < 1e-6);
      REQUIRE(k.C.cwiseAbs().maxCoeff() < 1e-6);
    }
  }
}
