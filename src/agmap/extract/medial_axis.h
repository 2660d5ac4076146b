// The geodesic medial axis of a source set (paper Section 6.3, "Offset curves and medial axes"):
// a Hamilton-Jacobi skeleton, the place where the nearest source changes abruptly. Neighbouring
// sources along the source set are not a change (every edge near a boundary has two labels on a
// fine mesh); a change is abrupt when the two sources are far apart along the set compared with
// the distance u (source_separation), or when the characteristic directions disagree
// (direction_angle).
//
// An edge whose ends jump gets one point: where the two fronts meet, extrapolating each end's u
// along its own direction W. A vertex whose direction lies within the angle of two neighbours
// whose directions jump (the TI solver blends the two fronts' directions where both arrive at
// once, as on a corner's bisector) is a point of the axis itself (direction_angle only). A
// triangle joins the points on its edges and corners: two straight, one jump edge or three
// points at its centre (a branch end or a junction). Chains shorter than prune_length between
// junctions (the tangle where three fronts meet) are contracted to one junction; a spur (a branch
// from a junction to a free end) shorter than max(prune_length, prune_radius_ratio * u at the
// junction) is removed, repeatedly; free ends are joined across gaps of up to 2.5 mean edges and
// u / 2 to the piece ahead of them; spurs are pruned again, and any remaining piece shorter than
// prune_length goes. The branches left are joined into the longest polylines (join_curves).
#pragma once
#include <vector>

#include "agmap/extract/curve.h"
#include "agmap/mesh/surface.h"

namespace agmap {

enum class MedialCriterion {
  // The characteristic directions at the two ends differ by more than min_angle_degrees (180 on
  // the mid-line of a strip, 90 on the bisector of a right-angle corner, about 0 elsewhere). The
  // default: it needs no labels to be exact, and the TI solver's labels are noisy within a few
  // samples of the source set (a vertex may take the label of a source two or three edges along),
  // which source_separation reads as jumps where u is small.
  direction_angle,
  // The sources of the two labels are more than separation_ratio * max(u_i, u_j) apart along the
  // source set (shortest path over mesh edges between source vertices; sources the set does not
  // connect are infinitely apart). On the mid-line of a strip the ratio is >= 2, on the bisector
  // of a corner it is 2, between neighbours near the set it is about 1. Exact labels only.
  source_separation,
};

struct MedialAxisOptions {
  MedialCriterion criterion = MedialCriterion::direction_angle;
  double separation_ratio = 1.5;
  double min_angle_degrees = 60;
  // Spurs and pieces shorter than this are noise. < 0: three mean edge lengths.
  double prune_length = -1;
  // Spurs shorter than this times u at their junction are noise too (0 turns it off).
  double prune_radius_ratio = 0.5;
};

// surface: #V x 3, #F x 3. u: #V distances from the source set (+inf unreached); direction: #V x 3
// unit upwind tangents; label: #V indices into `sources` (-1 unreached), as the solver returns
// them; sources: the source vertex ids the map was solved from. Returns the axis as curves of kind
// medial_axis, the branches joined into the longest polylines (through a junction, the
// straightest continuation), with interpolated u per point.
// Throws agmap::Error when the arrays do not match the surface or a label is out of range.
std::vector<Curve> medial_axis(const Surface& surface, const std::vector<double>& u,
                               const RowMatrixX3d& direction, const std::vector<int>& label,
                               const std::vector<int>& sources,
                               const MedialAxisOptions& options = {});

}  // namespace agmap
