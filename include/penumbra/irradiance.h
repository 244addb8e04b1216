// penumbra/irradiance.h -- the exact visible part of each light and its certified irradiance.
//
// Concept (docs/irradiance.md): every light is a Lambertian emitter of unit radiance (a solid
// light emits from its whole surface, so q receives from its outline as seen from q; a flat light
// emits from both sides); every other object, other lights included, is opaque. The irradiance
// at the point q of the receiving plane is E(q) = integral of cos(theta) d(omega) over the solid
// angle of the part of the light that q sees, theta the angle to the plane's normal u x v (an
// unobstructed hemisphere would give pi). E is continuous; E = 0 exactly where q is in the umbra.
//
// The visible part is exact: in the classifier's image plane (View_classifier::Image_point: the
// central projection from q onto the plane parallel to the receiving plane at canonical height 1,
// rational), proj(L) minus the union of the projections of the objects in front of L, a CGAL
// polygon set over rationals. E is Lambert's formula over its boundary in world coordinates
// (the image point (s, t) is the direction s u + t v + u x v), evaluated in double interval
// arithmetic with a certified arctangent, else in MPFI interval arithmetic on exact vertices: [lo, hi] contains the exact value and hi - lo <= 1e-9 * E (E > 0 whenever the
// visible part has area; E = 0 is returned as the exact interval [0, 0]).
//
// Thread-safety: every function here is const and keeps no shared mutable state; callers may run
// them on all cores against one View_classifier.
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/view.h"

#include <CGAL/Polygon_with_holes_2.h>

#include <vector>

namespace penumbra {

using Image_polygon = CGAL::Polygon_2<Kernel>;                // counter-clockwise outer boundaries
using Image_polygon_with_holes = CGAL::Polygon_with_holes_2<Kernel>;  // holes clockwise

// A certified enclosure lo <= E <= hi of an irradiance (lo, hi doubles rounded outwards).
struct Irradiance_interval {
  double lo = 0, hi = 0;
  double value() const { return 0.5 * (lo + hi); }
};

struct Light_irradiance {
  Label label = Label::umbra;   // the classifier's label of q for this light
  Irradiance_interval bound;    // encloses the exact E of this light
  bool mpfi_geometry = false;   // the visible part was computed in 128-bit MPFI intervals (the double
                                // intervals were too wide or uncertain)
  bool exact_geometry = false;  // the visible part was computed in rationals (the intervals failed)
  int precision = 0;            // bits of the accepted evaluation: 53 for the double-interval fast
                                // path, else the MPFI precision (0 when E = 0 exactly)
};

struct Irradiance {
  double value = 0;        // nearest-ish double to the exact total (midpoint of the enclosure)
  double error_bound = 0;  // |exact total - value| <= error_bound <= 1e-9 * value (0 when value is 0)
  Irradiance_interval bound;             // encloses the exact total
  std::vector<double> per_light;         // midpoints, in the order of Scene::light_indices()
  std::vector<Light_irradiance> lights;  // the details, same order
};

// The relative width every returned enclosure satisfies: hi - lo <= kRelativeWidth * lo.
constexpr double kIrradianceRelativeWidth = 1e-9;

// The irradiance at the plane point (x, y) from every light, and the total.
Irradiance irradiance(const View_classifier& vc, const Rational& x, const Rational& y);

// The irradiance at (x, y) from the light of rank `light_rank` (a position in Scene::light_indices()).
// The visible part is computed in double intervals first, then in 128-bit MPFI intervals, then in
// rationals, each tier used when the previous one has an uncertain sign or gives too wide an
// enclosure; `start` skips the first tiers (for tests: the same enclosure property either way).
Light_irradiance light_irradiance(const View_classifier& vc, int light_rank, const Rational& x, const Rational& y,
                                  View_classifier::Tier start = View_classifier::Tier::double_interval);

// The exact visible part of the light of rank `light_rank` from (x, y) in image coordinates: proj(L) minus the
// union of the projections of the objects in front of it, as CGAL::Polygon_set_2 over rationals
// computes it (empty when q is in the umbra or sees a flat light edge-on).
std::vector<Image_polygon_with_holes> visible_part(const View_classifier& vc, int light_rank, const Rational& x,
                                                   const Rational& y);

// Lambert's formula, certified, for polygons with holes in image coordinates of the scene's plane
// (outer boundaries counter-clockwise, holes clockwise, as Polygon_set_2 returns them): an
// enclosure of the integral of cos(theta) d(omega) over the solid angle they subtend from q, with
// hi - lo <= relative_width * lo before the final rounding to doubles (smaller widths than the
// default: high-precision reference values, for tests).
Irradiance_interval lambert(const Receiving_plane& plane, const std::vector<Image_polygon_with_holes>& polygons,
                            double relative_width = kIrradianceRelativeWidth);

// Lambert's formula, certified, for a closed polygon given by world-frame direction vectors r_i
// from q (any positive multiples of P_i - q, P_i its vertices; consecutive ones not parallel): an
// enclosure of (1/2) sum_i gamma_i (n . (r_i x r_{i+1})) / |r_i x r_{i+1}|, n = normal / |normal|,
// gamma_i the angle between r_i and r_{i+1}. A planar convex polygon on the side of `normal`
// counts positively when det(r_0, r_1, r_2) > 0 (its vertices turn clockwise as seen from q).
// Independent of the image plane: used by the tests on 3D faces.
Irradiance_interval lambert_directions(const Vector_3& normal, const std::vector<Vector_3>& directions);

// The high-precision tier keeps MPFR's caches (constants such as pi) per thread. A thread that
// computed irradiances and is about to end calls this to free its caches (otherwise they stay
// allocated until the process ends; LeakSanitizer reports them).
void release_thread_caches();

}  // namespace penumbra
