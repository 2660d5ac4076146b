#include "agmap/mesh/shapes.h"

#include <cmath>
#include <map>
#include <vector>

#include "agmap/error.h"

namespace agmap {
namespace {

constexpr double kPi = 3.14159265358979323846;

Surface from_vectors(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& f) {
  Surface s;
  s.V.resize(static_cast<int>(v.size()), 3);
  s.F.resize(static_cast<int>(f.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) s.V.row(i) = v[i].transpose();
  for (size_t i = 0; i < f.size(); ++i) s.F.row(i) = f[i].transpose();
  return s;
}

// Quad (a b c d counter-clockwise) as two triangles, the diagonal alternating like a chequerboard
// so that the triangulation has no preferred direction.
void quad(std::vector<Eigen::Vector3i>& f, int a, int b, int c, int d, bool flip) {
  if (flip) {
    f.emplace_back(a, b, d);
    f.emplace_back(b, c, d);
  } else {
    f.emplace_back(a, b, c);
    f.emplace_back(a, c, d);
  }
}

}  // namespace

Surface grid_plane(int nx, int ny, double width, double height) {
  if (nx < 1 || ny < 1) throw Error("grid_plane: needs at least one quad each way");
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) v.emplace_back(width * i / nx, height * j / ny, 0.0);
  auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      quad(f, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1), (i + j) % 2 == 1);
  return from_vectors(v, f);
}

Surface icosphere(int subdivisions, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> nf;
    nf.reserve(f.size() * 4);
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                c = midpoint(tri[2], tri[0]);
      nf.emplace_back(tri[0], a, c);
      nf.emplace_back(tri[1], b, a);
      nf.emplace_back(tri[2], c, b);
      nf.emplace_back(a, b, c);
    }
    f.swap(nf);
  }
  for (auto& p : v) p *= radius;
  return from_vectors(v, f);
}

Surface uv_sphere(int rings, int segments, double radius) {
  if (rings < 2 || segments < 3) throw Error("uv_sphere: needs rings >= 2 and segments >= 3");
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  v.emplace_back(0, 0, radius);  // north pole
  for (int r = 1; r < rings; ++r) {
    const double theta = kPi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * kPi * s / segments;
      v.emplace_back(radius * std::sin(theta) * std::cos(phi),
                     radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta));
    }
  }
  v.emplace_back(0, 0, -radius);  // south pole
  const int south = static_cast<int>(v.size()) - 1;
  auto id = [segments](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) f.emplace_back(0, id(1, s), id(1, s + 1));
  for (int r = 1; r < rings - 1; ++r)
    for (int s = 0; s < segments; ++s)
      quad(f, id(r, s), id(r + 1, s), id(r + 1, s + 1), id(r, s + 1), false);
  for (int s = 0; s < segments; ++s) f.emplace_back(south, id(rings - 1, s + 1), id(rings - 1, s));
  return from_vectors(v, f);
}

Surface cylinder(int segments, int rows, double radius, double length) {
  if (segments < 3 || rows < 1) throw Error("cylinder: needs segments >= 3 and rows >= 1");
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int j = 0; j <= rows; ++j)
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * kPi * s / segments;
      v.emplace_back(radius * std::cos(phi), radius * std::sin(phi), length * j / rows);
    }
  auto id = [segments](int s, int j) { return j * segments + (s % segments); };
  for (int j = 0; j < rows; ++j)
    for (int s = 0; s < segments; ++s)
      quad(f, id(s, j), id(s + 1, j), id(s + 1, j + 1), id(s, j + 1), (s + j) % 2 == 1);
  return from_vectors(v, f);
}

Surface torus(int major_segments, int minor_segments, double R, double r) {
  if (major_segments < 3 || minor_segments < 3)
    throw Error("torus: needs at least 3 segments each way");
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < major_segments; ++i) {
    const double u = 2 * kPi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double w = 2 * kPi * j / minor_segments;
      v.emplace_back((R + r * std::cos(w)) * std::cos(u), (R + r * std::cos(w)) * std::sin(u),
                     r * std::sin(w));
    }
  }
  auto id = [&](int i, int j) {
    return (i % major_segments) * minor_segments + (j % minor_segments);
  };
  for (int i = 0; i < major_segments; ++i)
    for (int j = 0; j < minor_segments; ++j)
      quad(f, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1), (i + j) % 2 == 1);
  return from_vectors(v, f);
}

Surface coarse_fan(int rim, double radius) {
  if (rim < 3) throw Error("coarse_fan: needs at least 3 rim vertices");
  Surface s;
  s.V.resize(rim + 1, 3);
  s.V.row(0) << 0, 0, 0;
  for (int k = 0; k < rim; ++k) {
    const double t = 2 * M_PI * k / rim;
    s.V.row(k + 1) << radius * std::cos(t), radius * std::sin(t), 0;
  }
  s.F.resize(rim, 3);
  for (int k = 0; k < rim; ++k) s.F.row(k) << 0, k + 1, (k + 1) % rim + 1;
  return s;
}

Surface bridged_grids(int n, double gap) {
  if (n < 2 || !(gap > 0)) throw Error("bridged_grids: needs n >= 2 and a positive gap");
  auto id = [n](int grid, int i, int j) { return grid * n * n + j * n + i; };  // i along x
  std::vector<Eigen::Vector3d> v(size_t(2 * n * n));
  for (int g = 0; g < 2; ++g)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        v[size_t(id(g, i, j))] = {g * (1 + gap) + double(i) / (n - 1), double(j) / (n - 1), 0};
  std::vector<Eigen::Vector3i> f;
  for (int g = 0; g < 2; ++g)
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i)
        quad(f, id(g, i, j), id(g, i + 1, j), id(g, i + 1, j + 1), id(g, i, j + 1), (i + j) % 2);
  for (int j = 0; j + 1 < n; ++j)
    quad(f, id(0, n - 1, j), id(1, 0, j), id(1, 0, j + 1), id(0, n - 1, j + 1), false);
  return from_vectors(v, f);
}

}  // namespace agmap
