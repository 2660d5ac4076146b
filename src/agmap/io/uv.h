// Reading a mesh's texture coordinates as the input stores them: each triangle primitive's
// triangles (strips and fans unrolled) in the input-vertex numbering, with TEXCOORD_k per corner.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "agmap/io/asset.h"

namespace agmap {

// One triangle primitive of a mesh (parallel to MeshSurface::primitives).
struct PrimitiveUV {
  int primitive = 0;           // index in the glTF mesh's primitives (0 for OBJ)
  RowMatrixX3i triangles;      // #T x 3, the primitive's own vertices (0 .. vertex_count-1), as
                               // the input lists them: TRIANGLES in order, strips with every other
                               // triangle's first two corners swapped, fans around vertex 0.
                               // OBJ: the file's `v` indices, faces in file order.
  Eigen::MatrixX2d corner_uv;  // 3*#T x 2, glTF convention (v down; OBJ's vt is flipped);
                               // empty when the set is absent
};

struct MeshUV {
  std::vector<PrimitiveUV> primitives;
  bool complete = false;  // every primitive has the set (and every OBJ face a vt)
};

// In: a loaded asset, a mesh (index into asset.meshes) and a set k (TEXCOORD_k; OBJ has only set
// 0, its vt lines); k < 0 reads triangles only. Out: per primitive, triangles and corner UVs.
// Throws agmap::Error naming the file when an accessor is broken.
MeshUV mesh_uv(const Asset& asset, int mesh, int uv_set);

// The input vertices a new per-corner UV set needs: vertex v of a primitive keeps its number for
// the first UV its corners use; each further distinct UV (bit-identical UVs are one) adds a copy,
// numbered vertex_count, vertex_count+1, ... in order of first corner. Unused vertices are kept.
struct UVCopySplit {
  std::vector<int> vertex_of_corner;  // 3*#T: the output vertex of each corner
  std::vector<int> original_vertex;   // #out: the input vertex each output vertex copies
  Eigen::MatrixX2d vertex_uv;         // #out x 2 (unused input vertices: 0, 0)
  int added = 0;                      // #out - vertex_count
};
UVCopySplit uv_copy_split(const RowMatrixX3i& triangles, const Eigen::MatrixX2d& corner_uv,
                          int vertex_count);

}  // namespace agmap
