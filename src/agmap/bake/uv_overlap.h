// Detecting overlapping UVs: triangles that share texture area, so a baked map cannot hold one
// value per surface point (mirrored or stacked charts), and the atlas must be rebuilt.
#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

namespace agmap {

struct UVOverlapOptions {
  double min_area =
      1e-12;              // in UV units (the unit square has area 1); smaller overlaps are rounding
  int max_pairs = 10000;  // pairs kept in the result; all are counted
};

struct UVOverlap {
  std::vector<std::array<int, 2>> pairs;  // triangle pairs (a < b) that overlap, at most max_pairs
  long pair_count = 0;                    // every overlapping pair
  int triangle_count = 0;                 // triangles in at least one overlapping pair
  double area = 0;                        // sum over pairs of the shared UV area
};

// In: corner_uv, 3*#T x 2 (rows 3t..3t+2 are triangle t's corners). Out: the pairs of triangles
// whose interiors share more than min_area (exact convex clipping, either orientation; triangles
// meeting along an edge or at a corner share none; degenerate triangles share none).
UVOverlap uv_overlap(const Eigen::MatrixX2d& corner_uv, const UVOverlapOptions& options = {});

}  // namespace agmap
