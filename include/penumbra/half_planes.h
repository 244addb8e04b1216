// penumbra/half_planes.h -- a window clipped by rational half-planes (exact convex polygons).
//
// Concept: the points of a Window (window.h) that satisfy every half-plane a x + b y + c <= 0
// (View_classifier::Half_plane_2, view.h) form one convex polygon, computed exactly by clipping
// the window's rectangle one half-plane at a time. Used by default_window (shadows.h: the bounded
// not-fully-lit regions) and by not_fully_lit (regions.h: the cross-check path).
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/view.h"
#include "penumbra/window.h"

#include <vector>

namespace penumbra {

// The convex polygon (counter-clockwise, possibly empty: fewer than 3 points are returned as
// none) of the points of the window that satisfy every half-plane a x + b y + c <= 0. Exact.
std::vector<Kernel::Point_2> clip_to_half_planes(const Window& window,
                                                const std::vector<View_classifier::Half_plane_2>& half_planes);

}  // namespace penumbra
