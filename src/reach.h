// reach.h (private) -- can a ray past an object's edge reach a light? A conservative filter shared
// by the skeleton (which families step 2 may need) and the traces (which lights a type 3 arc may
// end on).
//
// The question asked: is there a half-line {f + s (f - n) : s >= 0}, with f on one edge segment
// and n on another, that meets a light's bounding box? It is answered in interval arithmetic by
// Fourier-Motzkin elimination: "false" is a proof that no such half-line exists; "true" means
// "maybe" (the filter never changes an exact answer, it only saves work).
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/scene.h"

#include <array>
#include <vector>

namespace penumbra::detail {

using Q3 = std::array<Rational, 3>;

// An axis-aligned box, exact.
struct Box3 {
  Q3 lo, hi;
};
using Light_box = Box3;

// The bounding box of some points (at least one).
Box3 bounding_box(const std::vector<Point_3>& points);

// One box per light, in Scene::light_indices() order.
std::vector<Light_box> light_boxes(const Scene& scene);

// Whether some half-line {f + s (f - n) : s >= 0} with f in box `far` and n in box `near` meets
// box `target`. Exact (and cheap): with a = (1 + s) f and b = s n the coordinates separate, and
// what is left is a system of six linear inequalities in s >= 0. Being a relaxation of the
// segment question below (edges lie in their boxes), "false" here is "false" there.
bool boxes_may_reach(const Box3& far, const Box3& near, const Box3& target);

// The same on interval enclosures of boxes ("true" also when intervals cannot decide).
struct Interval_box {
  std::array<Interval, 3> lo, hi;
};
Interval_box to_interval_box(const Box3& b);
bool boxes_may_reach(const Interval_box& far, const Interval_box& near, const Interval_box& target);
// The exact answer of boxes_may_reach(far, near, target) when the interval computation on the
// enclosures (ifar, inear, itarget of the same boxes) is certain, the rational one otherwise.
bool boxes_reach(const Box3& far, const Box3& near, const Box3& target, const Interval_box& ifar, const Interval_box& inear,
                 const Interval_box& itarget);

// Whether some half-line from a point f of [f0, f0 + df] directed away from a point n of
// [n0, n0 + dn] may meet the box [lo, hi] (false: certainly not).
bool half_lines_may_reach(const Q3& f0, const Q3& df, const Q3& n0, const Q3& dn, const Q3& lo, const Q3& hi);
// The same on interval enclosures of the data (what the rational version calls).
using I3 = std::array<Interval, 3>;
bool half_lines_may_reach(const I3& f0, const I3& df, const I3& n0, const I3& dn, const I3& lo, const I3& hi);

}  // namespace penumbra::detail
