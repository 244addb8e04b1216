// penumbra/view.h -- the exact view of the lights from a point of the receiving plane.
//
// Concept (docs/method.md section 2): from q in the plane, central projection maps every object to a
// convex polygon. An object O is in front of a light L where their projections overlap iff q lies
// on O's side of a plane strictly separating O and L. For each light L:
//   full      no object in front of L meets proj(L) (q sees all of L);
//   umbra     proj(L) is covered by the union of the projections of the objects in front of L;
//   penumbra  otherwise.
// Points exactly on the penumbra/full boundary (an object in front of L touches proj(L) without
// covering any of its area) are labelled penumbra_full. Points exactly on the umbra/penumbra
// boundary are labelled umbra (the umbra is closed); they are not singled out.
// Combined over lights: umbra iff umbra for every light, full iff full for every light,
// penumbra_full iff every light is full or penumbra_full and one is penumbra_full, else penumbra.
// Touching objects follow the blocking rule; a point of the footprint of an object resting on
// the plane is umbra for every light (docs/classifier.md), and such objects (lights too) are
// projected homogeneously (their vertices on the plane are points at infinity).
//
// Exactness: every decision is an exact sign. Each query runs first in interval arithmetic; if
// any comparison is uncertain it reruns in rationals. Precomputed per (light, occluder): the
// exact region of the plane not fully lit by the occluder (an intersection of half-planes, bounded
// by traces of separating planes through a vertex of one and an edge of the other), used to
// discard occluders that cannot matter at q and to certify those that overlap the light.
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/scene.h"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace penumbra {

enum class Label : std::uint8_t { umbra = 0, penumbra = 1, full = 2, penumbra_full = 3 };

const char* label_name(Label l);  // "umbra", "penumbra", "full", "penumbra/full"

struct Classification {
  Label combined = Label::full;
  std::vector<Label> per_light;  // in the order of Scene::light_indices()
};

Label combine_labels(const std::vector<Label>& per_light);

class View_classifier {
 public:
  // Precomputes separating planes and not-fully-lit regions. The scene must be valid
  // (validate_scene) and must outlive the classifier.
  explicit View_classifier(const Scene& scene);
  ~View_classifier();
  View_classifier(const View_classifier&) = delete;
  View_classifier& operator=(const View_classifier&) = delete;

  // Exact classification of the plane point (x, y). Thread-safe (const; no shared mutable state).
  Classification classify(const Rational& x, const Rational& y) const;
  // Only the light of rank `light_rank` (a position in Scene::light_indices()).
  Label classify_light(int light_rank, const Rational& x, const Rational& y) const;

  // The light as seen from (x, y) near one direction: the part of proj(L) inside the square of
  // half-size r around the image (d.x/d.z, d.y/d.z) of direction d (d.z > 0) in the projection
  // plane, decided exactly like classify_light: no_light (that part has no area), hidden
  // (covered by the objects in front), partly, fully (no object in front hides any of it).
  enum class Local { no_light, hidden, partly, fully };
  Local local_visibility(int light_rank, const Rational& x, const Rational& y, const Vector_3& d,
                         const Rational& r) const;

  // The closed region of the plane from which object `object` (an object index) hides part of
  // the light of rank `light_rank` (a position in lights()): the intersection of the half-planes
  // a x + b y + c <= 0 returned, or the empty set when `never` is set. Exact (docs/method.md
  // section 2); used by the classifier's filter and as the independent second path to the
  // penumbra/full-light boundary (regions.h).
  struct Half_plane_2 {
    Rational a, b, c;
  };
  std::vector<Half_plane_2> not_fully_lit_region(int light_rank, int object, bool& never) const;

  // The light as seen from q = (x, y), for the irradiance (irradiance.h, docs/irradiance.md). Image
  // coordinates (s, t) are the classifier's central projection in the canonical frame: a point P
  // maps to ((P - q).x / (P - q).z, (P - q).y / (P - q).z), its image in the plane parallel to the
  // receiving plane at canonical height 1 above q (world: the direction s u + t v + (u x v)).
  using Image_point = std::array<Rational, 2>;
  using Image_box = std::array<Interval, 2>;  // an interval enclosure of an image point
  struct Light_view {
    Label label = Label::full;  // classify_light(light_rank, x, y)
    // proj(L): the strictly convex hull of the projected vertices, counter-clockwise (the outline
    // of a solid light, the polygon of a flat one; a segment or a point when q sees it edge-on).
    // Empty when q lies in the footprint of an object resting on the plane (no light reaches q).
    std::vector<Image_point> light;
    // The projections (strictly convex, counter-clockwise, at least 3 vertices) of the objects in
    // front of L at q (q strictly on the object's side of the pair's separating plane, the
    // classifier's test) whose not-fully-lit region contains q and whose projection meets the
    // interior of proj(L): the only ones that can hide area of L. Other lights are among them.
    // The projection of an object resting on the plane is unbounded: it is given clipped to a
    // triangle containing proj(L) in its interior (the same part of proj(L)).
    std::vector<std::vector<Image_point>> fronts;
  };
  // Exact (rationals throughout). Thread-safe. light_view, visible_pieces and local_visibility
  // throw Error (not_supported) for a light resting on the plane (its image is unbounded).
  Light_view light_view(int light_rank, const Rational& x, const Rational& y) const;

  // The visible part of proj(L), proj(L) minus the union of the fronts, as interior-disjoint
  // convex polygons with area, counter-clockwise (none when label is umbra or q sees L
  // edge-on; proj(L) itself when full or penumbra_full). Computed in double interval arithmetic
  // when every sign of the subtraction is certain (`boxes`: enclosures of the exact vertices, the
  // combinatorics being exact); with `fine`, in 128-bit MPFI intervals (`fine_boxes`: each vertex
  // enclosed by [s_lo, s_hi] x [t_lo, t_hi], the exact dyadic end points); with `exact`, in
  // rationals (`pieces`). The first tier tried is given by `start` (for the irradiance's retries
  // and for tests); the first whose signs are all certain answers. Thread-safe.
  using Image_fine_box = std::array<Rational, 4>;  // s_lo, s_hi, t_lo, t_hi
  enum class Tier { double_interval, mpfi, exact };
  struct Visible_pieces {
    Label label = Label::full;
    bool fine = false;   // fine_boxes holds the answer
    bool exact = false;  // pieces holds the answer
    std::vector<std::vector<Image_box>> boxes;
    std::vector<std::vector<Image_fine_box>> fine_boxes;
    std::vector<std::vector<Image_point>> pieces;
  };
  Visible_pieces visible_pieces(int light_rank, const Rational& x, const Rational& y,
                                Tier start = Tier::double_interval) const;

  const Scene& scene() const { return scene_; }
  const std::vector<int>& lights() const { return lights_; }

  // The precomputation: half-planes of all not-fully-lit regions.
  std::size_t region_half_planes() const;
  // Queries (classify_light, and classify per light) that the interval filter could not decide
  // and that ran again in rationals, since construction: a diagnosis of slow queries (the labels
  // never depend on it). Thread-safe.
  std::uint64_t exact_fallbacks() const;

  struct Impl;

 private:
  const Scene& scene_;
  std::vector<int> lights_;
  std::unique_ptr<Impl> impl_;
};

// One-off convenience: builds a classifier and classifies one point.
Classification classify(const Scene& scene, const Rational& x, const Rational& y);

}  // namespace penumbra
