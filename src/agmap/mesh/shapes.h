// Analytic test and benchmark surfaces with known geometry: planes, spheres, cylinders, tori.
// Each returns a welded, consistently oriented (outward normals) Surface.
#pragma once
#include "agmap/mesh/surface.h"

namespace agmap {

// [0,width] x [0,height] in z = 0, nx by ny quads split along alternating diagonals.
Surface grid_plane(int nx, int ny, double width = 1.0, double height = 1.0);
// Subdivided icosahedron projected onto the sphere of `radius` centred at the origin.
Surface icosphere(int subdivisions, double radius = 1.0);
// Latitude-longitude sphere: `rings` bands, `segments` around; poles are single vertices.
Surface uv_sphere(int rings, int segments, double radius = 1.0);
// Open cylinder around the z axis, z in [0, length], its seam welded shut.
Surface cylinder(int segments, int rows, double radius = 1.0, double length = 1.0);
// Torus around the z axis: tube radius r, centre-line radius R.
Surface torus(int major_segments, int minor_segments, double R = 1.0, double r = 0.25);
// Flat disc in z = 0 of `rim` triangles round one centre vertex (vertex 0, at the origin); rim
// vertex k + 1 at angle 2 pi k / rim. With a fine rim the centre's edges are far longer than
// the rim's spacing (a wheel hub's fan).
Surface coarse_fan(int rim, double radius = 1.0);
// Two n x n grids of [0,1]^2 in z = 0, the second shifted by 1 + gap in x, joined into one flat
// rectangle [0, 2 + gap] x [0, 1] by a strip of n - 1 quads (two long triangles each) between the
// first's right column and the second's left column: with a gap of many spacings no row of either
// grid reaches across the strip (the CesiumMilkTruck body's detail hanging on long edges).
Surface bridged_grids(int n, double gap);

}  // namespace agmap
