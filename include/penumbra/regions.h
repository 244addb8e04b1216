// penumbra/regions.h -- regions of the plane, as exact polygon sets.
//
// Concept: a region is a CGAL::Polygon_set_2 over the exact rational kernel, clipped to a
// rectangular window of the plane (plane coordinates). This file holds the second, independent
// path to the penumbra/full-light boundary (docs/method.md section 2): for one light, the region that
// is not fully lit is the union over the other objects of the convex regions from which each
// hides part of the light. Its boundary, inside the window, is the penumbra/full-light boundary.
// Exact: the convex pieces are intersections of rational half-planes, the union is CGAL's exact
// Boolean set operation.
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/view.h"
#include "penumbra/window.h"

#include <CGAL/Polygon_set_2.h>

namespace penumbra {

using Region_set = CGAL::Polygon_set_2<Kernel>;


// The part of the window from which light `light` (a position in classifier.lights()) is not
// fully visible: the union of the not-fully-lit regions of every other object. Closed: its
// boundary points are exactly on the penumbra/full-light boundary (or on the window's edge).
// The convex polygon (counter-clockwise, possibly empty) of the points of the window that satisfy
// every half-plane a x + b y + c <= 0. Exact.
std::vector<Kernel::Point_2> clip_to_half_planes(const Window& window,
                                                const std::vector<View_classifier::Half_plane_2>& half_planes);

Region_set not_fully_lit(const View_classifier& classifier, int light, const Window& window);

}  // namespace penumbra
