// penumbra/regions.h -- regions of the plane, as exact polygon sets.
//
// Concept: a region is a CGAL::Polygon_set_2 over the exact rational kernel, clipped to a
// rectangular window of the plane (plane coordinates). This file holds the second, independent
// path to the penumbra/full-light boundary (method.md section 2): for one light, the region that
// is not fully lit is the union over the other objects of the convex regions from which each
// hides part of the light. Its boundary, inside the window, is the penumbra/full-light boundary.
// Exact: the convex pieces are intersections of rational half-planes, the union is CGAL's exact
// Boolean set operation.
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/view.h"

#include <CGAL/Polygon_set_2.h>

namespace penumbra {

using Region_set = CGAL::Polygon_set_2<Kernel>;

struct Window {
  Rational x0, y0, x1, y1;  // x0 < x1, y0 < y1
};

// The part of the window from which light `light` (a position in classifier.lights()) is not
// fully visible: the union of the not-fully-lit regions of every other object. Closed: its
// boundary points are exactly on the penumbra/full-light boundary (or on the window's edge).
Region_set not_fully_lit(const View_classifier& classifier, int light, const Window& window);

}  // namespace penumbra
