// f1 and f2 speed fields with a dimensionless, robustly bounded B (see curvature_speed.h).
#include "agmap/speed/curvature_speed.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "agmap/error.h"
#include "agmap/mesh/normals.h"

namespace agmap {
namespace {

// Nearest-rank percentile (p in (0, 100]) of `values`, which it reorders; 0 when empty.
double percentile(std::vector<double>& values, double p) {
  if (values.empty()) return 0;
  const size_t n = values.size();
  size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(n)));
  rank = std::min(std::max<size_t>(rank, 1), n) - 1;
  std::nth_element(values.begin(), values.begin() + rank, values.end());
  return values[rank];
}

Percentiles percentiles(std::vector<double> values) {
  Percentiles p;
  p.p50 = percentile(values, 50);
  p.p90 = percentile(values, 90);
  p.p95 = percentile(values, 95);
  p.p99 = percentile(values, 99);
  p.max = values.empty() ? 0 : *std::max_element(values.begin(), values.end());
  return p;
}

void check(const Surface& surface, const Curvature& k, const CurvatureSpeedOptions&) {
  const int nv = static_cast<int>(surface.V.rows());
  if (k.normal.rows() != nv)
    throw Error("curvature speed: the curvature does not belong to this surface (" +
                std::to_string(k.normal.rows()) + " rows for " + std::to_string(nv) + " vertices)");
}

// The curvature's own arrays agree in rows, and the options are sane.
void check(const Curvature& k, const CurvatureSpeedOptions& opt) {
  const int nv = static_cast<int>(k.normal.rows());
  if (k.N.rows() != nv || k.C.rows() != nv || static_cast<int>(k.degree.size()) != nv)
    throw Error("curvature speed: the curvature's arrays disagree (" +
                std::to_string(k.normal.rows()) + " normals, " + std::to_string(k.N.rows()) +
                " tensors)");
  if (opt.B && opt.anisotropy) throw Error("curvature speed: give --B or --anisotropy, not both");
  if (opt.B && !(*opt.B >= 0 && std::isfinite(*opt.B)))
    throw Error("curvature speed: --B must be a finite number >= 0, got " + std::to_string(*opt.B));
  if (opt.anisotropy && !(*opt.anisotropy >= 1 && std::isfinite(*opt.anisotropy)))
    throw Error("curvature speed: --anisotropy must be a finite number >= 1, got " +
                std::to_string(*opt.anisotropy));
  if (!(opt.default_anisotropy >= 1))
    throw Error("curvature speed: the default anisotropy must be >= 1");
  if (!(opt.percentile > 0 && opt.percentile <= 100))
    throw Error("curvature speed: the clamp percentile must be in (0, 100]");
  if (!(opt.variation_noise_floor >= 0 && std::isfinite(opt.variation_noise_floor)))
    throw Error("curvature speed: the variation noise floor must be a finite number >= 0");
}

// The shared B selection from K (the clamp: max_a of |k(a)| or |C(a,a,a)| over all vertices
// after clamping), `flattest` (m: the smallest min_a of the same) and `power`, 1 for f1 and 2
// for f2 (B_absolute has units length^power).
// B_bound >= K: the bound B is chosen for (f2's noise floor), K the one the speed reaches.
void choose_B(const CurvatureSpeedOptions& opt, double L, int power, double K, double flattest,
              double B_bound, SpeedField& field, CurvatureSpeedStats& st) {
  const double unit = std::pow(L, power);
  double B_abs = 0;
  if (opt.B) {
    st.mode = "B";
    B_abs = *opt.B * unit;
  } else {
    const double gamma = opt.anisotropy ? *opt.anisotropy : opt.default_anisotropy;
    st.mode = opt.anisotropy ? "anisotropy" : "default";
    st.requested_gamma = gamma;
    // exp(B_abs K) = gamma: the speed ratio of a flat direction to one of curvature K; it is
    // f_max / f_min when m = 0 (see the header for why not ln(gamma) / (K - m)).
    if (B_bound > 0) B_abs = std::log(gamma) / B_bound;
  }
  field.B_absolute = B_abs;
  field.f_min = std::exp(-B_abs * K);
  field.f_max = std::exp(-B_abs * flattest);
  const double gamma = field.f_max / field.f_min;
  if (!(field.f_min > 0) || !(gamma <= opt.max_anisotropy))
    throw Error("curvature speed: B = " + std::to_string(unit > 0 ? B_abs / unit : B_abs) +
                " gives an anisotropy ratio above " + std::to_string(opt.max_anisotropy) +
                "; lower --B or use --anisotropy");
  st.B_absolute = B_abs;
  st.B = unit > 0 ? B_abs / unit : 0;
  st.length_scale = L;
  st.gamma = gamma;
  st.bound = K;
  st.percentile = opt.percentile;
}

// Percentiles of |k_min|, |k_max| and |C|_max over fitted vertices, and the per-vertex |C|_max.
void distribution(const Curvature& k, CurvatureSpeedStats& st, std::vector<double>& cmax) {
  const int nv = static_cast<int>(k.degree.size());
  std::vector<double> kmin, kmax, cm;
  cmax.assign(nv, 0);
  // cubic_form_max is a search over directions, the costliest per-vertex step of this stage;
  // the vertices are independent, so it runs in parallel (the values do not depend on threads).
  tbb::parallel_for(tbb::blocked_range<int>(0, nv, 1024), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v)
      cmax[v] = cubic_form_max(k.C(v, 0), k.C(v, 1), k.C(v, 2), k.C(v, 3));
  });
  for (int v = 0; v < nv; ++v) {
    if (k.degree[v] < 1) continue;
    kmin.push_back(std::abs(k.k_min[v]));
    kmax.push_back(std::abs(k.k_max[v]));
    cm.push_back(cmax[v]);
  }
  st.k_min = percentiles(kmin);
  st.k_max = percentiles(kmax);
  st.C = percentiles(cm);
}

// The field without its frames: the tensor columns, zero. with_frames gives it the curvature's
// normals and axes, copied or (from a curvature given up by the caller) moved.
SpeedField base_field(const Curvature& k, Metric metric) {
  SpeedField field;
  field.metric = metric;
  const int nv = static_cast<int>(k.normal.rows());
  field.N.setZero(nv, 3);
  field.C.setZero(nv, 4);
  return field;
}

SpeedField with_frames(SpeedField field, const Curvature& k) {
  field.normal = k.normal;
  field.e1 = k.e1;
  field.e2 = k.e2;
  return field;
}

SpeedField with_frames(SpeedField field, Curvature&& k) {
  field.normal = std::move(k.normal);
  field.e1 = std::move(k.e1);
  field.e2 = std::move(k.e2);
  return field;
}

// f1 and f2 of the curvature's own frames (the public (curvature, L) forms), the frames not yet
// attached.
SpeedField f1_field(const Curvature& k, double L, const CurvatureSpeedOptions& options,
                    CurvatureSpeedStats* stats);
SpeedField f2_field(const Curvature& k, double L, const CurvatureSpeedOptions& options,
                    CurvatureSpeedStats* stats);

// in_vertex_frames (curvature_speed.h) in place: each vertex's tensors are read before its rows
// are written, so the result is the same as into a copy, without the copy (152 bytes per vertex
// beside the bake's own Curvature and the field being built).
void carry_into_vertex_frames(const Surface& surface, const RowMatrixX3d& vn, Curvature& k) {
  const int nv = static_cast<int>(surface.V.rows());
  if (k.normal.rows() != nv || k.N.rows() != nv || k.C.rows() != nv)
    throw Error("curvature speed: the curvature does not belong to this surface");
  if (vn.rows() != nv)
    throw Error("curvature speed: " + std::to_string(vn.rows()) + " vertex normals for " +
                std::to_string(nv) + " vertices");
  // Only vertices of a face with an area have a mesh normal (vertex_normals gives the others
  // +z): a point cloud's degenerate faces (v, v, v) keep the fit's frames.
  std::vector<char> meshed(nv, 0);
  for (int f = 0; f < surface.F.rows(); ++f) {
    const Eigen::Vector3d a = surface.V.row(surface.F(f, 0)), b = surface.V.row(surface.F(f, 1)),
                          c = surface.V.row(surface.F(f, 2));
    if ((b - a).cross(c - a).squaredNorm() > 0)
      for (int j = 0; j < 3; ++j) meshed[surface.F(f, j)] = 1;
  }
  for (int v = 0; v < nv; ++v) {
    if (!meshed[v]) continue;
    // The fit's values at v, read before v's rows are overwritten.
    const Eigen::Vector3d n = vn.row(v), n0 = k.normal.row(v), a0 = k.e1.row(v), b0 = k.e2.row(v);
    const double N0 = k.N(v, 0), N1 = k.N(v, 1), N2 = k.N(v, 2);
    const double C0 = k.C(v, 0), C1 = k.C(v, 1), C2 = k.C(v, 2), C3 = k.C(v, 3);
    Eigen::Vector3d e1 = a0 - a0.dot(n) * n;
    if (e1.norm() < 1e-6) e1 = b0 - b0.dot(n) * n;
    if (!(e1.norm() >= 1e-6)) continue;
    e1.normalize();
    const Eigen::Vector3d e2 = n.cross(e1);
    // N and C are derivatives of the height along -normal: they change sign with the normal.
    const double sign = n.dot(n0) < 0 ? -1.0 : 1.0;
    // N as the ambient form a^T T a, restricted to the new plane.
    auto kform = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
      return N0 * p.dot(a0) * q.dot(a0) + N1 * (p.dot(a0) * q.dot(b0) + p.dot(b0) * q.dot(a0)) +
             N2 * p.dot(b0) * q.dot(b0);
    };
    const double n11 = sign * kform(e1, e1), n12 = sign * kform(e1, e2), n22 = sign * kform(e2, e2);
    // C(p, p, p) for p in the new plane, read back from four directions (a cubic in (x, y) is
    // fixed by its values at (1, 0), (0, 1), (1, 1) and (1, -1)).
    auto cform = [&](const Eigen::Vector3d& p) {
      const double x = p.dot(a0), y = p.dot(b0);
      return sign * (C0 * x * x * x + 3 * C1 * x * x * y + 3 * C2 * x * y * y + C3 * y * y * y);
    };
    k.normal.row(v) = n;
    // Principal curvatures and axes in the new plane, so that N stays diagonal in (e1, e2).
    const double p = 0.5 * (n11 + n22), q = std::hypot(0.5 * (n11 - n22), n12);
    const double t = 0.5 * std::atan2(2 * n12, n11 - n22);  // the axis of p + q from e1
    const Eigen::Vector3d u_max = std::cos(t) * e1 + std::sin(t) * e2;
    const Eigen::Vector3d u_min = n.cross(u_max);  // 90 degrees on: the axis of p - q
    k.e1.row(v) = u_min;
    k.e2.row(v) = n.cross(u_min);
    k.k_min[v] = p - q;
    k.k_max[v] = p + q;
    k.N(v, 0) = p - q;
    k.N(v, 1) = 0;
    k.N(v, 2) = p + q;
    const Eigen::Vector3d f1 = k.e1.row(v), f2 = k.e2.row(v);
    const double a = cform(f1), d = cform(f2), h11 = cform(f1 + f2), h1m = cform(f1 - f2);
    k.C(v, 0) = a;
    k.C(v, 1) = (h11 - h1m - 2 * d) / 6;
    k.C(v, 2) = (h11 + h1m - 2 * a) / 6;
    k.C(v, 3) = d;
  }
}

// field_of's field (f1_field or f2_field) in the mesh's vertex frames, from a curvature the
// caller gives up: carried into those frames in place, its frames then moved into the field.
using FieldOf = SpeedField (*)(const Curvature&, double, const CurvatureSpeedOptions&,
                               CurvatureSpeedStats*);
SpeedField in_frames(FieldOf field_of, const Surface& surface, Curvature&& k,
                     const RowMatrixX3d& normals, const CurvatureSpeedOptions& options,
                     CurvatureSpeedStats* stats) {
  check(surface, k, options);
  carry_into_vertex_frames(surface, normals, k);
  SpeedField field = field_of(k, length_scale(surface), options, stats);
  return with_frames(std::move(field), std::move(k));
}

}  // namespace

double length_scale(const Surface& surface) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  bool any = false;
  for (int f = 0; f < surface.F.rows(); ++f)
    for (int j = 0; j < 3; ++j) {
      const int v = surface.F(f, j);
      if (v < 0 || v >= surface.V.rows()) throw Error("length_scale: face index out of range");
      lo = lo.cwiseMin(surface.V.row(v).transpose());
      hi = hi.cwiseMax(surface.V.row(v).transpose());
      any = true;
    }
  return any ? (hi - lo).norm() : 0.0;
}

Curvature in_vertex_frames(const Surface& surface, const Curvature& k) {
  return in_vertex_frames(surface, k, vertex_normals(surface));
}

Curvature in_vertex_frames(const Surface& surface, const Curvature& k, const RowMatrixX3d& vn) {
  Curvature out = k;
  carry_into_vertex_frames(surface, vn, out);
  return out;
}

SpeedField curvature_speed(const Surface& surface, const Curvature& k,
                           const CurvatureSpeedOptions& options, CurvatureSpeedStats* stats) {
  check(surface, k, options);
  return curvature_speed(surface, k, vertex_normals(surface), options, stats);
}

SpeedField curvature_speed(const Surface& surface, const Curvature& k, const RowMatrixX3d& normals,
                           const CurvatureSpeedOptions& options, CurvatureSpeedStats* stats) {
  check(surface, k, options);
  return in_frames(f1_field, surface, Curvature(k), normals, options, stats);
}

SpeedField curvature_speed(const Curvature& k, double L, const CurvatureSpeedOptions& options,
                           CurvatureSpeedStats* stats) {
  return with_frames(f1_field(k, L, options, stats), k);
}

SpeedField curvature_speed(const Surface& surface, Curvature&& k, const RowMatrixX3d& normals,
                           const CurvatureSpeedOptions& options, CurvatureSpeedStats* stats) {
  return in_frames(f1_field, surface, std::move(k), normals, options, stats);
}

namespace {
SpeedField f1_field(const Curvature& k, double L, const CurvatureSpeedOptions& options,
                    CurvatureSpeedStats* stats) {
  check(k, options);
  const int nv = static_cast<int>(k.normal.rows());
  CurvatureSpeedStats st;
  st.metric = Metric::curvature;
  std::vector<double> cmax;
  distribution(k, st, cmax);
  std::vector<double> norm;  // |k|_max = max_a |a^T N a| per fitted vertex
  for (int v = 0; v < nv; ++v)
    if (k.degree[v] >= 1) norm.push_back(std::max(std::abs(k.k_min[v]), std::abs(k.k_max[v])));
  const double K = percentile(norm, options.percentile);

  SpeedField field = base_field(k, Metric::curvature);
  double flattest = std::numeric_limits<double>::infinity();
  for (int v = 0; v < nv; ++v) {
    // Clamp the eigenvalues to [-K, K] in the principal frame (e1, e2): directions stay, and
    // max_a |k(a)| <= K at every vertex.
    const double lo = std::clamp(k.k_min[v], -K, K), hi = std::clamp(k.k_max[v], -K, K);
    if (lo != k.k_min[v] || hi != k.k_max[v]) ++st.clamped_vertices;
    // The tensor in (e1, e2) rotated so that k_min lies along the first axis: as Curvature gives
    // e1 = the k_min direction, N is diagonal; a non-diagonal N (N12 != 0) is kept exactly by
    // clamping its eigen-decomposition instead.
    if (k.N(v, 1) == 0) {
      field.N(v, 0) = lo;
      field.N(v, 1) = 0;
      field.N(v, 2) = hi;
    } else {
      const double p = 0.5 * (k.N(v, 0) + k.N(v, 2)), q = 0.5 * (k.N(v, 0) - k.N(v, 2));
      const double r = std::hypot(q, k.N(v, 1));
      const double l1 = std::clamp(p - r, -K, K), l2 = std::clamp(p + r, -K, K);
      // N = l1 u u^T + l2 w w^T with w the eigenvector of p + r.
      const double t = 0.5 * std::atan2(k.N(v, 1), q);  // angle of the eigenvector of p + r
      const double c = std::cos(t), s = std::sin(t);
      field.N(v, 0) = l2 * c * c + l1 * s * s;
      field.N(v, 1) = (l2 - l1) * c * s;
      field.N(v, 2) = l2 * s * s + l1 * c * c;
    }
    // min_a |k(a)|: 0 where the clamped eigenvalues differ in sign (an asymptotic direction).
    flattest = std::min(flattest, lo * hi <= 0 ? 0.0 : std::min(std::abs(lo), std::abs(hi)));
  }
  if (!std::isfinite(flattest)) flattest = 0;
  choose_B(options, L, 1, K, flattest, K, field, st);
  if (stats) *stats = st;
  return field;
}
}  // namespace

SpeedField curvature_variation_speed(const Surface& surface, const Curvature& k,
                                     const CurvatureSpeedOptions& options,
                                     CurvatureSpeedStats* stats) {
  check(surface, k, options);
  return curvature_variation_speed(surface, k, vertex_normals(surface), options, stats);
}

SpeedField curvature_variation_speed(const Surface& surface, const Curvature& k,
                                     const RowMatrixX3d& normals,
                                     const CurvatureSpeedOptions& options,
                                     CurvatureSpeedStats* stats) {
  check(surface, k, options);
  return in_frames(f2_field, surface, Curvature(k), normals, options, stats);
}

SpeedField curvature_variation_speed(const Curvature& k, double L,
                                     const CurvatureSpeedOptions& options,
                                     CurvatureSpeedStats* stats) {
  return with_frames(f2_field(k, L, options, stats), k);
}

SpeedField curvature_variation_speed(const Surface& surface, Curvature&& k,
                                     const RowMatrixX3d& normals,
                                     const CurvatureSpeedOptions& options,
                                     CurvatureSpeedStats* stats) {
  return in_frames(f2_field, surface, std::move(k), normals, options, stats);
}

namespace {
SpeedField f2_field(const Curvature& k, double L, const CurvatureSpeedOptions& options,
                    CurvatureSpeedStats* stats) {
  check(k, options);
  const int nv = static_cast<int>(k.normal.rows());
  CurvatureSpeedStats st;
  st.metric = Metric::curvature_variation;
  std::vector<double> cmax;
  distribution(k, st, cmax);
  std::vector<double> fitted;
  for (int v = 0; v < nv; ++v)
    if (k.degree[v] >= 1) fitted.push_back(cmax[v]);
  const double K = percentile(fitted, options.percentile);

  SpeedField field = base_field(k, Metric::curvature_variation);
  double clamped_max = 0;
  for (int v = 0; v < nv; ++v) {
    // Scaling keeps the directions of steepest variation; the cubic's maximum becomes K.
    const double scale = cmax[v] > K ? K / cmax[v] : 1.0;
    if (scale < 1) ++st.clamped_vertices;
    for (int j = 0; j < 4; ++j) field.C(v, j) = scale * k.C(v, j);
    clamped_max = std::max(clamped_max, scale * cmax[v]);
  }
  // A cubic form is odd, C(-a) = -C(a), so it vanishes in some direction at every vertex: m = 0.
  // The clamp bound is the largest clamped |C|, which equals K unless every vertex is below it.
  const double bound = std::min(K, clamped_max);
  std::vector<double> norm;  // |k|_max per fitted vertex, as curvature_speed's clamp
  for (int v = 0; v < nv; ++v)
    if (k.degree[v] >= 1) norm.push_back(std::max(std::abs(k.k_min[v]), std::abs(k.k_max[v])));
  const double K1 = percentile(norm, options.percentile);
  st.noise_floor = options.variation_noise_floor * K1 * K1;
  choose_B(options, L, 2, bound, 0.0, std::max(bound, st.noise_floor), field, st);
  if (stats) *stats = st;
  return field;
}
}  // namespace

}  // namespace agmap
