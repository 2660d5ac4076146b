// Point clouds from PLY files (ASCII or binary, with or without normals), read and written with
// CGAL's Point_set_3 so that every property of the input comes back out, plus `ag_distance`.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "agmap/mesh/surface.h"

namespace agmap {

struct PointCloud {
  RowMatrixX3d P;  // #P x 3 positions
  RowMatrixX3d N;  // #P x 3 unit normals as stored; empty when the file has none
};

struct PlyDocument;  // the Point_set_3 with all of the file's properties, opaque

struct PlyAsset {
  std::string path;
  PointCloud cloud;
  bool binary = false;  // the input's encoding, kept for the output
  // A PLY mesh's face element: the polygons as read (vertex ids), written back by write_ply, and
  // the same as triangles (fans), #T x 3. Both empty for a cloud (no face element, or 0 faces).
  // Other face properties (colours...) are not kept.
  std::vector<std::vector<int>> faces;
  RowMatrixX3i triangles;
  std::shared_ptr<const PlyDocument> document;
};

// Throws agmap::Error("<file>: <problem>") on unreadable or malformed files, no points,
// non-finite coordinates, or a face of fewer than 3 vertices or with a vertex id out of range.
PlyAsset load_ply(const std::string& path);

// The input's points and properties plus float properties named after each entry of `values`
// (e.g. "ag_distance", one value per point; non-finite values written as NaN), and the input's
// faces when it had any (as `property list uchar int vertex_indices`). Atomic: a
// temporary file, then a rename; nothing is left at `path` on failure.
struct PlyProperty {
  std::string name;
  std::vector<double> values;
};
void write_ply(const PlyAsset& asset, const std::vector<PlyProperty>& properties,
               const std::string& path);

}  // namespace agmap
