// penumbra/separation.h -- exact separation of two convex objects.
//
// Concept: two compact convex sets are disjoint iff a plane strictly separates them. For a
// pair of disjoint objects we compute one such plane exactly (rational coefficients); for a
// pair that intersects or touches we say so, exactly.
// Use in the classifier: if the projections of A and B from a point q overlap, q lies strictly on
// one side of any strictly separating plane, and the object on q's side is the one in front.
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

}  // namespace penumbra
