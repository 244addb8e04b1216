// penumbra/separation.h -- exact separation of two convex objects.
//
// Concept: two compact convex sets are disjoint iff a plane strictly separates them. For a
// pair of disjoint objects we compute one such plane exactly (rational coefficients); for a
// pair that intersects or touches we say so, exactly.
// Two convex objects (solids or flat convex polygons) *touch* when they meet but their
// relative interiors are disjoint; then a plane separates them weakly (each lies in one
// closed side) and properly (not both inside it), and they share only boundary points: a
// face, an edge, a vertex or a part of one (Rockafellar, Convex Analysis, Thm 11.3). Scenes
// may contain touching objects, never overlapping ones (docs/scene-format.md).
// Use in the classifier: if the projections of A and B from a point q overlap, q lies strictly on
// one side of any strictly separating plane, and the object on q's side is the one in front;
// from a point q on a weakly separating plane the projections meet at most in boundary points.
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/polytope.h"

namespace penumbra {

struct Separation {
  bool disjoint = false;
  // When disjoint: A lies strictly on the negative side, B strictly on the positive side.
  Plane_3 plane;
};

// Exact. Cheap certificates first (bounding boxes, the axis through the vertex centroids),
// then the exact distance of the two hulls (CGAL::Polytope_distance_d with rationals).
Separation separate(const Polytope& a, const Polytope& b);

enum class Contact_kind {
  disjoint,     // a plane separates strictly
  touching,     // they meet, relative interiors disjoint: a plane separates weakly and properly
  overlapping,  // relative interiors meet (an X of two polygons, a polygon piercing a box ...)
};

struct Weak_separation {
  Contact_kind kind = Contact_kind::overlapping;
  // disjoint: as Separation::plane (A strictly negative, B strictly positive); touching: A in
  // the closed negative side, B in the closed positive side, A and B not both in the plane.
  Plane_3 plane;
};

// Exact. `separate` first; when it fails, the Minkowski difference D = conv{a - b} (exact
// hull of |A| |B| points) decides: 0 on the (relative) boundary of D means touching, and a
// facet of D through 0 gives the plane; 0 in the (relative) interior means overlapping.
Weak_separation weak_separate(const Polytope& a, const Polytope& b);
}  // namespace penumbra
