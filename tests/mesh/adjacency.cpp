#include "agmap/mesh/adjacency.h"

#include <catch2/catch.hpp>
#include <random>
#include <set>
#include <vector>

#include "agmap/mesh/shapes.h"

using namespace agmap;

namespace {
std::vector<int> row(const Adjacency& a, int v) { return {a.begin(v), a.end(v)}; }

// The rows by definition: every pair of distinct corners of a face, both ways, in a set.
Adjacency by_sets(const Surface& s) {
  std::vector<std::set<int>> rows(s.V.rows());
  for (int f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = s.F(f, c), b = s.F(f, (c + 1) % 3);
      if (a == b) continue;
      rows[a].insert(b);
      rows[b].insert(a);
    }
  Adjacency out;
  out.offsets.push_back(0);
  for (const std::set<int>& r : rows) {
    out.neighbors.insert(out.neighbors.end(), r.begin(), r.end());
    out.offsets.push_back(static_cast<int>(out.neighbors.size()));
  }
  return out;
}
}  // namespace

TEST_CASE("adjacency: a tetrahedron, a degenerate face and an unused vertex") {
  Surface s;
  s.V = RowMatrixX3d::Zero(6, 3);
  s.F.resize(6, 3);
  // A tetrahedron on 0..3 (one face listed twice, once reversed), a face (4, 4, 1) whose only
  // edge is 4-1, and vertex 5 in no face.
  s.F << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2, 2, 0, 1, 4, 4, 1;
  const Adjacency a = vertex_adjacency(s);
  REQUIRE(a.offsets.size() == 7);
  CHECK(row(a, 0) == std::vector<int>{1, 2, 3});
  CHECK(row(a, 1) == std::vector<int>{0, 2, 3, 4});
  CHECK(row(a, 2) == std::vector<int>{0, 1, 3});
  CHECK(row(a, 3) == std::vector<int>{0, 1, 2});
  CHECK(row(a, 4) == std::vector<int>{1});
  CHECK(a.count(5) == 0);
  CHECK(a.neighbors.size() == 14);
}

TEST_CASE("adjacency: rows sorted and without repeats, as the edge sets give them") {
  // A closed mesh, then the same faces shuffled, some repeated and some reversed, and a few
  // random triangles (non-manifold edges) over extra vertices.
  Surface s = icosphere(3);
  std::mt19937 rng(7);
  const int nf = static_cast<int>(s.F.rows());
  RowMatrixX3i F(nf + 400, 3);
  F.topRows(nf) = s.F;
  std::uniform_int_distribution<int> face(0, nf - 1);
  for (int i = 0; i < 300; ++i) F.row(nf + i) = s.F.row(face(rng)).reverse();
  std::uniform_int_distribution<int> vertex(0, static_cast<int>(s.V.rows()) + 9);
  for (int i = 300; i < 400; ++i) F.row(nf + i) << vertex(rng), vertex(rng), vertex(rng);
  for (int i = F.rows() - 1; i > 0; --i)
    F.row(i).swap(F.row(std::uniform_int_distribution<int>(0, i)(rng)));
  s.V.conservativeResize(s.V.rows() + 10, 3);
  s.V.bottomRows(10).setZero();
  s.F = F;
  const Adjacency a = vertex_adjacency(s), want = by_sets(s);
  CHECK(a.offsets == want.offsets);
  CHECK(a.neighbors == want.neighbors);
  CHECK(a.neighbors.capacity() == a.neighbors.size());
}
