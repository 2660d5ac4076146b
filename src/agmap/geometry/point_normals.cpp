// CGAL's point set processing stays in this TU: its headers are heavy. The estimation runs on TBB
// (CGAL::Parallel_tag; CMakeLists.txt defines CGAL_LINKED_WITH_TBB for this file only).
#include "agmap/geometry/point_normals.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>

#ifndef CGAL_LINKED_WITH_TBB
#error "point_normals.cpp needs CGAL_LINKED_WITH_TBB (set in CMakeLists.txt) for CGAL::Parallel_tag"
#endif

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "agmap/error.h"

namespace agmap {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Item = std::tuple<int, Point, Vector>;  // original index, position, normal
using IndexMap = CGAL::Nth_of_tuple_property_map<0, Item>;
using PointMap = CGAL::Nth_of_tuple_property_map<1, Item>;
using NormalMap = CGAL::Nth_of_tuple_property_map<2, Item>;

Vector unit(const Vector& v) {
  const double len = std::sqrt(v.squared_length());
  return len > 0 && std::isfinite(len) ? v / len : Vector(0, 0, 1);
}

}  // namespace

PointNormals point_normals(const RowMatrixX3d& points, const PointNormalOptions& options) {
  const int np = static_cast<int>(points.rows());
  if (options.neighbors < 3) throw Error("point normals: the neighbour count k must be at least 3");
  if (np < 3)
    throw Error("point normals: a cloud needs at least 3 points, got " + std::to_string(np));
  std::vector<Item> items;
  items.reserve(np);
  for (int i = 0; i < np; ++i) {
    if (!points.row(i).allFinite())
      throw Error("point normals: point " + std::to_string(i) + " is not finite");
    items.emplace_back(i, Point(points(i, 0), points(i, 1), points(i, 2)), Vector(0, 0, 0));
  }
  const unsigned k = static_cast<unsigned>(std::min(options.neighbors, np - 1));
  const auto params = CGAL::parameters::point_map(PointMap()).normal_map(NormalMap());
  // Each point's fit reads only its k nearest points and writes only its own normal, so the
  // parallel estimation gives the same normals whatever the number of threads.
  const bool jet =
      options.estimator == NormalEstimator::jet && k >= 6;  // a degree-2 jet needs 6 points
  if (options.parallel) {
    if (jet)
      CGAL::jet_estimate_normals<CGAL::Parallel_tag>(items, k, params);
    else
      CGAL::pca_estimate_normals<CGAL::Parallel_tag>(items, k, params);
  } else {
    if (jet)
      CGAL::jet_estimate_normals<CGAL::Sequential_tag>(items, k, params);
    else
      CGAL::pca_estimate_normals<CGAL::Sequential_tag>(items, k, params);
  }
  for (Item& it : items) std::get<2>(it) = unit(std::get<2>(it));

  PointNormals out;
  if (options.orient) {
    // mst_orient_normals orients what its graph connects to the seed and moves the rest to the
    // end of the range: orient that rest again, as its own part, until nothing is left or the rest
    // is too small for a k-nearest graph.
    auto first = items.begin();
    while (first != items.end()) {
      const long left = static_cast<long>(items.end() - first);
      if (left < static_cast<long>(k) + 1) {
        out.unoriented = static_cast<int>(left);
        break;
      }
      std::vector<Item> part(first, items.end());
      const auto unoriented = CGAL::mst_orient_normals(part, k, params);
      std::copy(part.begin(), part.end(), first);
      const long done = static_cast<long>(unoriented - part.begin());
      ++out.parts;
      if (done == 0) {  // nothing could be oriented (should not happen: the seed always is)
        out.unoriented = static_cast<int>(left);
        break;
      }
      first += done;
    }
  }
  out.normal.resize(np, 3);
  for (const Item& it : items) {
    const Vector& n = std::get<2>(it);
    out.normal.row(std::get<0>(it)) << n.x(), n.y(), n.z();
  }
  return out;
}

int align_curvature(Curvature& c, const RowMatrixX3d& normal) {
  const Eigen::Index nv = c.normal.rows();
  if (normal.rows() != nv)
    throw Error("align curvature: " + std::to_string(normal.rows()) + " normals for " +
                std::to_string(nv) + " vertices");
  int turned = 0;
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (c.normal.row(v).dot(normal.row(v)) >= 0) continue;
    ++turned;
    // n' = -n; k' = -k, so the new k_min is -k_max along the old e2 and e2' = n' x e2 = e1.
    c.normal.row(v) = -c.normal.row(v);
    const Eigen::RowVector3d e1 = c.e1.row(v), e2 = c.e2.row(v);
    c.e1.row(v) = e2;
    c.e2.row(v) = e1;
    const double kmin = c.k_min[v], kmax = c.k_max[v];
    c.k_min[v] = -kmax;
    c.k_max[v] = -kmin;
    const double N11 = c.N(v, 0), N12 = c.N(v, 1), N22 = c.N(v, 2);
    c.N(v, 0) = -N22;  // k'(x e1' + y e2') = -k(y e1 + x e2)
    c.N(v, 1) = -N12;
    c.N(v, 2) = -N11;
    // C'(x, y) = -C(y, x): (a, b, c, d) -> (-d, -c, -b, -a).
    const double a = c.C(v, 0), b = c.C(v, 1), cc = c.C(v, 2), d = c.C(v, 3);
    c.C(v, 0) = -d;
    c.C(v, 1) = -cc;
    c.C(v, 2) = -b;
    c.C(v, 3) = -a;
  }
  return turned;
}

}  // namespace agmap
