// penumbra/germs.h -- the germ of a tritangent or limiting bitangent ray, and its type.
//
// Concept (docs/method.md section 5, derived): look from the ray's origin along the ray; each object
// seen tangentially projects, near the ray's direction, to a half-plane (tangent along an edge)
// or a convex wedge (through a vertex). The germ is this local picture up to homeomorphism, with
// the objects' depth order along the ray. Eight germs, four types:
//   ev  (vertex object V, edge object E, plane(v, e) supporting both):
//       ev-1 same side,     V in front -> type 4      ev-2 same side,     V behind -> type 1
//       ev-3 opposite sides, V in front -> type 2     ev-4 opposite sides, V behind -> type 2
//   eee (edges of A, B, C in depth order, A nearest; n_X the normal of the plane through the ray
//       and X's edge oriented towards X, D_XY = det[d, n_X, n_Y]):
//       eee-V  sign D_AB = -sign D_BC = -sign D_CA -> type 1 (a visible piece of C appears)
//       eee-W  sign D_AB =  sign D_BC =  sign D_CA -> type 3 (a window opens)
//       eee-F1, eee-F2 the other sign patterns     -> type 4 (a T-junction jumps)
// Exact: every germ is decided by signs of rational polynomials in the ray's rational data
// (through an interval filter with exact fallback; see ev_germs_exact and eee_germs_exact).
// Invariants / preconditions (checked, Precondition_error otherwise, error.h): the line is tangent to
// each named object at the named feature, the features are on distinct objects, and the
// configuration is generic (no sign is zero). Feature and Oriented_line: features.h.
#pragma once

#include "penumbra/error.h"
#include "penumbra/features.h"
#include "penumbra/kernel.h"
#include "penumbra/scene.h"

#include <array>
#include <string>

namespace penumbra {

enum class Germ { ev1, ev2, ev3, ev4, eee_V, eee_W, eee_F1, eee_F2 };

const char* germ_name(Germ g);  // "ev-1", ..., "eee-V", "eee-W", "eee-F1", "eee-F2"
int germ_type(Germ g);          // 1..4 as in the table above

// Germ of the limiting bitangent ray through vertex `v` (of object V) and a point of edge `e`
// (of object E), looking along `ray.direction`. The depth order is read from the positions of
// the contacts along the direction.
Germ ev_germ(const Scene& scene, const Oriented_line& ray, const Feature& v, const Feature& e);

// Germ of the tritangent ray meeting edges a, b, c (of three distinct objects), looking along
// `ray.direction`; the depth order is read from the contacts' positions along the direction.
Germ eee_germ(const Scene& scene, const Oriented_line& ray, const Feature& a, const Feature& b, const Feature& c);

// The germs looking along the ray and against it ({along, against}): the same as two calls of
// ev_germ / eee_germ with opposite directions, for the cost of one (the contacts, the planes and
// their sides do not depend on the orientation; only the depth order does).
std::array<Germ, 2> ev_germs(const Scene& scene, const Oriented_line& ray, const Feature& v, const Feature& e);
std::array<Germ, 2> eee_germs(const Scene& scene, const Oriented_line& ray, const Feature& a, const Feature& b, const Feature& c);

// All four functions above decide in interval arithmetic first (contacts, tangencies, planes,
// sides, depth order and the signs D_XY as enclosures) and recompute exactly whenever an
// enclosure contains zero; the equalities "the line passes through the vertex" and "the line
// meets the edge's line" are always checked exactly. These are the same functions without the
// filter, every sign computed in rationals: tests compare the two.
std::array<Germ, 2> ev_germs_exact(const Scene& scene, const Oriented_line& ray, const Feature& v, const Feature& e);
std::array<Germ, 2> eee_germs_exact(const Scene& scene, const Oriented_line& ray, const Feature& a, const Feature& b,
                                    const Feature& c);

}  // namespace penumbra
