// penumbra/polytope.h -- one convex object of a scene: a convex polytope or a flat convex polygon.
//
// Concept: the convex hull of a finite point set with at least three non-collinear points,
// stored exactly with its combinatorial structure.
// Invariants (established by make_polytope, all decided with exact predicates):
//   - `vertices` are the extreme points of the hull, each exactly once, in convex position;
//   - a solid polytope has faces with vertex cycles counter-clockwise seen from outside and
//     `plane` oriented so that the interior is on its negative side (outward normal
//     plane.orthogonal_vector()); coplanar hull triangles are merged into one face;
//   - a flat polygon (`flat == true`) has exactly two faces, the same vertex cycle in both
//     orientations, and its edges are the polygon's sides;
//   - every edge has two distinct vertices and the two faces it bounds (face_left sees the
//     edge as v0 -> v1 in its cycle, face_right as v1 -> v0).
#pragma once

#include "penumbra/kernel.h"

#include <array>
#include <string>
#include <vector>

namespace penumbra {

struct Face {
  std::vector<int> vertices;  // indices into Polytope::vertices, counter-clockwise from outside
  Plane_3 plane;              // outward normal = plane.orthogonal_vector()
};

struct Edge {
  int v0 = -1, v1 = -1;               // vertex indices
  int face_left = -1, face_right = -1;  // face indices (see the invariants above)
};

struct Polytope {
  std::vector<Point_3> vertices;
  std::vector<Face> faces;
  std::vector<Edge> edges;
  bool flat = false;
  // Conservative double bounding box (lo <= exact coordinate <= hi) for culling only.
  std::array<double, 3> box_lo{}, box_hi{};
  // Number of input points that were not extreme points of the hull (0 in convex position).
  int points_not_extreme = 0;
  // Interval enclosures of the vertices, for filters only.
  std::vector<std::array<Interval, 3>> ivertices;
};

// Builds the exact convex hull of `points`. Throws Error (bad input, error.h) when the points do
// not contain three non-collinear points.
Polytope make_polytope(const std::vector<Point_3>& points);

}  // namespace penumbra
