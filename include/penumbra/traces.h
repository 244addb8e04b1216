// penumbra/traces.h -- the traces on the receiving plane of the arcs used by step 2 (docs/method.md 6).
//
// Concept: a Trace is the image on the plane z = 0 of a one-parameter family of lines of the
// skeleton, P(t) = (X(t) / W(t), Y(t) / W(t)) for t in a rational interval [t0, t1], where X, Y, W
// are polynomials of degree at most 2 in t with rational coefficients. Every P(t) lies on the
// supporting curve r x^2 + s y^2 + t xy + u x + v y + w = 0 (`conic`, rational coefficients,
// r = s = t = 0 for a line). An ev arc (vertex v, edge e0 -> e1) gives a line: the trace of the
// line through v and e0 + tau (e1 - e0), linear in tau. An eee arc gives one conic per piece (one
// triple of edges of its chains): t is the parameter on the piece's first edge.
//
// Invariants: t0 < t1; X, Y, W have no common root (a common factor is divided out, so a
// degenerate eee section that is a line becomes `linear`); `conic` is primitive (integer
// coefficients with no common factor, first non-zero one positive) and vanishes on every P(t).
//
// Exact: all coefficients are rationals computed from the scene's coordinates. The parameter
// interval is the arc's exact extent rounded outward to rationals (eeee node parameters lie in
// Q(sqrt d)): a trace covers its arc's trace and may overhang it at such ends by a stub of
// parameter length at most 1e-9 (|t| + 1) (short rationals keep the arithmetic cheap). The
// arrangements label their faces exactly, so a stub, which has the same label on both sides,
// never shows in a result. Arcs of one family (the same vertex and edge, or the same
// three edges) that meet are merged into one trace.
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/scene.h"
#include "penumbra/skeleton.h"
#include "penumbra/window.h"

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace penumbra {

// c[0] + c[1] t + c[2] t^2
struct Poly_t {
  std::array<Rational, 3> c{{Rational(0), Rational(0), Rational(0)}};
  Rational operator()(const Rational& t) const { return c[0] + t * (c[1] + t * c[2]); }
  int degree() const { return c[2] != 0 ? 2 : c[1] != 0 ? 1 : c[0] != 0 ? 0 : -1; }
};

enum class Trace_arrangement { a, b };

struct Trace {
  Trace_arrangement arrangement = Trace_arrangement::a;
  int light_rank = -1;            // the light's rank: its position in Scene::light_indices()
  std::vector<int> arcs;          // the skeleton arcs (indices) this trace covers
  std::vector<Feature> family;    // {vertex, edge} or the three edges, parametrised by family[1] / family[0]
  bool linear = false;
  std::array<Rational, 6> conic;  // r, s, t, u, v, w
  Poly_t X, Y, W;                 // P(t) = (X / W, Y / W)
  Rational t0, t1;                // the parameter interval, t0 < t1
  // Germ type of the arc (1, 2 or 3) read from the plane towards the light.
  int type = 0;
  // Side mark (the paper's shading): +1 when the light is locally more visible on the side where
  // the conic polynomial is positive, -1 where it is negative, 0 not determined (set by
  // compute_shadows from the exact local view at the trace of one of the arcs' sample lines;
  // undetermined when something blocks that ray before its contacts).
  int lit_side = 0;
  // A candidate curve of a degenerate configuration (Skeleton::candidates), not an arc's trace.
  bool candidate = false;
};

// Whether p may vanish somewhere in [ta, tb] (ta < tb): false only when it certainly has no root
// there (exact signs at the ends and at the vertex; true for the zero polynomial).
bool may_have_root_in(const Poly_t& p, const Rational& ta, const Rational& tb);

// The point P(t), or nothing when W(t) = 0 (the line of parameter t is parallel to the plane).
std::optional<std::pair<Rational, Rational>> trace_point(const Trace& tr, const Rational& t);

// Value of the supporting curve's polynomial at (x, y) (zero exactly on the curve).
Rational conic_value(const std::array<Rational, 6>& c, const Rational& x, const Rational& y);

// The traces of the arcs that can bound the shadows of the light of rank `light_rank` (a position
// in Scene::light_indices(), or -1 for every light), for arrangement (a) and (b), merged by family.
// Selection (a superset of docs/method.md section 5's rule; the labelling removes what is not a
// boundary): an arc is read in the orientation leaving the plane, and in the other one too when
// its family contains a line parallel to the plane (its trace passes through infinity and the
// orientation flips there); by relevance_of (skeleton.h): type 1 with the light last goes to (a)
// of that light, type 2 with the light last to (b); type 3 goes to (a) of every light that a half-line past the farthest contact
// may reach (the ray past the three occluders can end on different objects along one arc: only
// lights proved out of reach, by an interval Fourier-Motzkin test against their bounding boxes,
// are left out); an arc whose germ is degenerate goes everywhere. Throws Error (not
// supported, error.h) naming the family when it is degenerate in a way the traces cannot
// represent (which general position excludes).
//
// Degenerate scenes: the skeleton's candidate curves (Skeleton::candidates) become linear traces
// (X, Y linear in s, W = 1; `arcs` empty, `type` 0) in (a) and (b) of each of their lights, after
// the arcs' traces; an unbounded candidate is cut to a range of s covering `window` (when null,
// a box 1000 times the scene's size). Families whose lines all meet on the plane (a point trace)
// and zero-length extents give no trace.
std::vector<Trace> traces_on_plane(const Scene& scene, const Skeleton& skeleton, int light_rank = -1,
                                   const Window* window = nullptr);

// Leaves out the parts of traces that certainly cannot be on a boundary of their arrangement,
// read from a few points of each light (its extreme vertices in the directions of the axes and
// of the diagonals, (+-1, +-1, +-1)) taken as point
// lights, whose hard shadows on the plane are exact convex regions (polygons, or unbounded cone
// sections for occluders reaching above the point):
//   (a) an umbra boundary lies in the closure of the umbra, so where the trace sees such a point
//       past every occluder (outside all of its shadow polygons) it is dropped;
//   (b) a penumbra/full-light boundary lies in the closure of the fully lit region, so where the
//       trace is strictly inside one of the shadow polygons it is dropped.
// Exact: a part is dropped only on a proof in interval arithmetic over a parameter interval (a
// box of its points against the polygons' sides); parameter intervals are halved down to 1/64 of
// the trace's, at rational points. What is kept is a superset of the boundary, as the labelling
// needs. A trace may become several traces with the same curve, or none.
std::vector<Trace> trim_by_light_vertices(const Scene& scene, const std::vector<Trace>& traces);

// Rational bounds lo <= a + b sqrt(d) <= hi with hi - lo <= 2^-60 (1 + |a| + |b| sqrt(d)).
std::pair<Rational, Rational> enclose(const Quadratic_number& q);

}  // namespace penumbra
