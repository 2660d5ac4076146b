// Union-find over 0..n-1 with path halving; a set's root is its lowest member, so roots, and any
// numbering by them, do not depend on the order of the unions.
#pragma once
#include <algorithm>
#include <numeric>
#include <vector>

namespace agmap {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<size_t>(std::max(n, 0))) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int x) {
    while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
    return x;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[size_t(std::max(a, b))] = std::min(a, b);
  }
};

}  // namespace agmap
