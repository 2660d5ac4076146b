// The parts of a surface (the pieces no neighbourhood joins: a mesh's face-connected components,
// a cloud's neighbourhood-connected ones), the sources --source-per-part adds to those without,
// and the warning that says how much of a map is unreached instead of leaving it silent.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "agmap/mesh/neighbourhood.h"
#include "agmap/mesh/surface.h"

namespace agmap {

struct Parts {
  std::vector<int> of_vertex;  // #V part id (0..count-1, numbered by lowest vertex); -1: in no part
  int count = 0;
};

// F: #F x 3 into #V = vertex_count vertices; a vertex no face uses is in no part.
Parts mesh_parts(const RowMatrixX3i& F, int vertex_count);
// i and j are in one part when j is in i's row or i in j's.
Parts cloud_parts(const Neighbourhoods& neighbourhoods);

// --source-per-part: appends one source to `sources` for every part that holds none: the part's
// vertex nearest `point` (V: #V x 3) when given, else its lowest vertex id. Returns how many.
int add_part_sources(const Parts& parts, const RowMatrixX3d& V,
                     const std::optional<Eigen::Vector3d>& point, std::vector<int>& sources);

// How far one surface's map reaches.
struct Coverage {
  std::string label;             // "mesh 'Suzanne'", "cloud 'scene POINTS'"
  int vertices = 0;              // vertices the map is on (welded vertices, points)
  int unreached = 0;             // of those, the ones with a non-finite value
  int parts = -1;                // -1: not known (a cloud without source has no neighbourhoods)
  int parts_without_source = 0;  // parts none of whose vertices is reached
};

// distance: #V values, non-finite where unreached; parts: null when not known.
Coverage map_coverage(const std::string& label, const std::vector<double>& distance,
                      const Parts* parts);

// One line for a whole bake, empty when every vertex is reached, e.g. "7746 of 7958 vertices of
// mesh 'Suzanne' unreached: 2 of its 3 parts have no source (--source-per-part puts one on each)".
std::string unreached_warning(const std::vector<Coverage>& surfaces);

// Prints "agmap: warning: <file>: <unreached_warning>" on stderr whatever --quiet says (a partial
// map is a result the user must know of) and appends "<file>: <line>" to `warnings` (the report's
// "warnings"). Nothing when the map reaches everything.
void warn_unreached(const std::string& file, const std::vector<Coverage>& surfaces,
                    std::vector<std::string>& warnings);

}  // namespace agmap
