// view_detail.h (private) -- what the two halves of the exact classifier share: convex polygons
// of the projection plane generic in the number type (P2, hull, overlap, clip, covered), the
// classifier's state (View_classifier::Impl: per light and occluder the separating plane and the
// not-fully-lit region), the region test of a point and the central projection of an object.
// src/view.cpp builds the classifier and classifies points; src/light_view.cpp computes what of a
// light is seen from a point (light_view, visible_pieces, local_visibility).
#pragma once

#include "penumbra/view.h"

#include "penumbra/error.h"

#include <CGAL/FPU.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <atomic>
#include <cstdint>
#include <utility>
#include <vector>

namespace penumbra::view_detail {

using Uncertain = CGAL::Uncertain_conversion_exception;

// ---------------------------------------------------------------------------------------------
// Convex polygons in the projection plane, generic in the number type (Interval or Rational).
// With Interval, any uncertain comparison throws Uncertain; callers then redo the work exactly.

template <class NT>
struct P2 {
  NT x, y;
};

// Two vertices of one object with the same exact x and z (a line parallel to the y axis holds at
// most two vertices of a convex object): their central projections from every point of the
// plane have the same x, which interval arithmetic cannot decide, so every query would fall back
// to rationals (input on a grid has such pairs). `twin[v]` is v's partner (or -1), `below[v]`
// whether v has the smaller y; the projected y keeps the order of the vertex y (same z > 0), so
// the hull orders the two exactly without arithmetic.
struct Twins {
  std::vector<int> twin;
  std::vector<char> below;
};

template <class NT>
NT orient(const P2<NT>& a, const P2<NT>& b, const P2<NT>& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

template <class NT>
int sgn(const NT& v) {
  const CGAL::Sign s = CGAL::sign(v);  // throws for an uncertain interval
  return static_cast<int>(s);
}

template <class NT>
bool lex_less(const P2<NT>& a, const P2<NT>& b) {
  if (a.x < b.x) return true;
  if (b.x < a.x) return false;
  return a.y < b.y;
}

template <class NT>
bool same(const P2<NT>& a, const P2<NT>& b) {
  return a.x == b.x && a.y == b.y;
}

// Monotone chain over points sorted lexicographically and distinct.
template <class NT>
std::vector<P2<NT>> chain_hull(std::vector<P2<NT>> u) {
  if (u.size() <= 2) return u;
  std::vector<P2<NT>> h(2 * u.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    while (k >= 2 && sgn(orient(h[k - 2], h[k - 1], u[i])) <= 0) --k;
    h[k++] = u[i];
  }
  for (std::size_t i = u.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && sgn(orient(h[k - 2], h[k - 1], u[i])) <= 0) --k;
    h[k++] = u[i];
  }
  h.resize(k - 1);
  return h;
}

// Strictly convex hull, counter-clockwise. 1 point, 2 points (a segment) or a polygon. With
// `twins` (pts[i] is then the projection of the object's vertex i), projected twins are ordered
// exactly.
template <class NT>
std::vector<P2<NT>> hull(std::vector<P2<NT>> pts, const Twins* twins = nullptr) {
  std::vector<std::size_t> order(pts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto twin_pair = [&](std::size_t i, std::size_t j) { return twins && twins->twin[i] == static_cast<int>(j); };
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    if (twin_pair(i, j)) return twins->below[i] != 0;
    return lex_less(pts[i], pts[j]);
  });
  std::vector<P2<NT>> u;
  std::size_t last = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    if (u.empty() || twin_pair(last, i) || !same(u.back(), pts[i])) {
      u.push_back(pts[i]);
      last = i;
    }
  }
  return chain_hull(std::move(u));
}

template <class NT>
int dim(const std::vector<P2<NT>>& poly) {
  if (poly.empty()) return -1;
  if (poly.size() == 1) return 0;
  if (poly.size() == 2) return 1;
  for (std::size_t i = 2; i < poly.size(); ++i)
    if (sgn(orient(poly[0], poly[1], poly[i])) != 0) return 2;
  return 1;
}

// The directed edges whose left sides contain the set: a polygon's sides, a segment both ways.
template <class NT>
std::vector<std::pair<int, int>> sides(const std::vector<P2<NT>>& h) {
  std::vector<std::pair<int, int>> e;
  const int n = static_cast<int>(h.size());
  if (n == 2) {
    e.push_back({0, 1});
    e.push_back({1, 0});
  } else if (n >= 3) {
    for (int i = 0; i < n; ++i) e.push_back({i, (i + 1) % n});
  }
  return e;
}

enum class Overlap { none, touch, interior };

// Exact overlap class of two convex sets given by strict hulls: interior when 0 is interior to
// the Minkowski difference (for a polygon: the interiors meet), touch when they meet otherwise.
template <class NT>
Overlap overlap(const std::vector<P2<NT>>& P, const std::vector<P2<NT>>& Q) {
  bool weak = false;
  auto test = [&](const std::vector<P2<NT>>& A, const std::vector<P2<NT>>& B) -> bool {
    for (auto [i, j] : sides(A)) {
      int mx = -2;
      for (const auto& b : B) {
        mx = std::max(mx, sgn(orient(A[i], A[j], b)));
        if (mx > 0) break;
      }
      if (mx < 0) return true;  // strictly separated
      if (mx == 0) weak = true;
    }
    return false;
  };
  if (test(P, Q) || test(Q, P)) return Overlap::none;
  if (weak && P.size() == 2 && Q.size() == 2 && sgn(orient(P[0], P[1], Q[0])) == 0 &&
      sgn(orient(P[0], P[1], Q[1])) == 0) {
    // Collinear segments: compare their extents along the line.
    const NT dx = P[1].x - P[0].x, dy = P[1].y - P[0].y;
    auto t = [&](const P2<NT>& p) { return dx * (p.x - P[0].x) + dy * (p.y - P[0].y); };
    NT p0 = t(P[0]), p1 = t(P[1]), q0 = t(Q[0]), q1 = t(Q[1]);
    if (q1 < q0) std::swap(q0, q1);
    if (q1 < p0 || p1 < q0) return Overlap::none;
    if (q1 == p0 || p1 == q0) return Overlap::touch;
    return Overlap::interior;
  }
  return weak ? Overlap::touch : Overlap::interior;
}

// The walk shared by clip and clip_cone: the points of a convex ring (or a segment, a point) with
// sign s[i] >= 0, in order, and cut(i, j) between consecutive points of strictly opposite signs.
template <class Point, class Cut>
std::vector<Point> keep_nonnegative(const std::vector<Point>& poly, const std::vector<int>& s, Cut cut) {
  const std::size_t n = poly.size();
  std::vector<Point> out;
  if (n <= 1) {
    if (n == 1 && s[0] >= 0) out.push_back(poly[0]);
    return out;
  }
  if (n == 2) {
    if (s[0] >= 0) out.push_back(poly[0]);
    if (s[0] * s[1] < 0) out.push_back(cut(0, 1));
    if (s[1] >= 0) out.push_back(poly[1]);
    return out;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (s[i] >= 0) out.push_back(poly[i]);
    if (s[i] * s[j] < 0) out.push_back(cut(i, j));
  }
  return out;
}

// Part of a convex set (a polygon ring, a segment or a point) in the closed half-plane where
// side * orient(a, b, x) >= 0.
template <class NT>
std::vector<P2<NT>> clip(const std::vector<P2<NT>>& poly, const P2<NT>& a, const P2<NT>& b, int side) {
  const std::size_t n = poly.size();
  std::vector<NT> f(n);
  std::vector<int> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    f[i] = orient(a, b, poly[i]);
    s[i] = side * sgn(f[i]);
  }
  auto cut = [&](std::size_t i, std::size_t j) {
    const NT t = f[i] / (f[i] - f[j]);
    return P2<NT>{poly[i].x + t * (poly[j].x - poly[i].x), poly[i].y + t * (poly[j].y - poly[i].y)};
  };
  return keep_nonnegative(poly, s, cut);
}

// P minus the union of the convex polygons Qs, as interior-disjoint convex pieces of dimension at
// least min_dim (the pieces of P outside each Q in turn: for each side of Q, the part of the
// current piece beyond it, then the rest inside it). Exact in NT; the pieces' order is fixed.
template <class NT>
std::vector<std::vector<P2<NT>>> pieces_outside(const std::vector<P2<NT>>& P, const std::vector<std::vector<P2<NT>>>& Qs,
                                                int min_dim) {
  std::vector<std::vector<P2<NT>>> pieces{P}, next;
  for (const auto& Q : Qs) {
    next.clear();
    for (const auto& A : pieces) {
      std::vector<P2<NT>> rest = A;
      for (auto [i, j] : sides(Q)) {
        std::vector<P2<NT>> outside = clip(rest, Q[i], Q[j], -1);
        if (dim(outside) >= min_dim) next.push_back(std::move(outside));
        rest = clip(rest, Q[i], Q[j], +1);
        if (dim(rest) < min_dim) break;
      }
    }
    pieces.swap(next);
    if (pieces.empty()) break;
  }
  return pieces;
}

// Whether the convex set P is covered by the union of the convex polygons Qs (closed sets):
// P minus the union has no piece of P's own dimension.
template <class NT>
bool covered(const std::vector<P2<NT>>& P, const std::vector<std::vector<P2<NT>>>& Qs) {
  const int dP = dim(P);
  for (const auto& Q : Qs) {
    bool inside = true;
    for (auto [i, j] : sides(Q)) {
      for (const auto& p : P)
        if (sgn(orient(Q[i], Q[j], p)) < 0) { inside = false; break; }
      if (!inside) break;
    }
    if (inside) return true;
  }
  // A vertex of P strictly outside every Q has a neighbourhood in P outside the union.
  for (const auto& p : P) {
    bool outside_all = true;
    for (const auto& Q : Qs) {
      bool strictly_out = false;
      for (auto [i, j] : sides(Q))
        if (sgn(orient(Q[i], Q[j], p)) < 0) { strictly_out = true; break; }
      if (!strictly_out) { outside_all = false; break; }
    }
    if (outside_all) return false;
  }
  return pieces_outside(P, Qs, dP).empty();
}

// ---------------------------------------------------------------------------------------------

enum class Region_status { outside, inside, boundary };

struct Half_plane {  // a x + b y + c <= 0 (the occluder's closed side)
  Rational a, b, c;
  Interval ia, ib, ic;
};

}  // namespace penumbra::view_detail

namespace penumbra {

struct View_classifier::Impl {
  struct Pair {
    int object = -1;
    Rational sa, sb, sc;  // separating plane restricted to z = 0: occluder side < 0, light side > 0
    Interval isa, isb, isc;
    std::vector<view_detail::Half_plane> region;  // not-fully-lit region of the light by this occluder
    bool never = false;                           // the region misses the plane entirely
    bool boxed = false;                           // region inside [lo, hi] (doubles, outward rounded)
    double lo[2] = {0, 0}, hi[2] = {0, 0};
  };
  struct Light {
    int object = -1;
    std::vector<Pair> pairs;
  };
  std::vector<Light> lights;
  std::vector<std::vector<std::array<Interval, 3>>> ivert;  // interval copies of the vertices
  std::vector<view_detail::Twins> twins;                    // per object (see Twins)
  mutable std::atomic<std::uint64_t> fallbacks{0};          // queries rerun in rationals
  std::vector<std::vector<std::vector<int>>> neighbours;    // per object and vertex: the vertices joined by an edge
  // Objects resting on the plane (a vertex at z = 0; docs/classifier.md): per object whether it
  // rests, and the footprints O n Pi (the strictly convex hull of the vertices at z = 0,
  // counter-clockwise: 1, 2 or at least 3 points) with an outward-rounded bounding box.
  struct Footprint {
    int object = -1;
    std::vector<view_detail::P2<Rational>> ring;
    double lo[2] = {0, 0}, hi[2] = {0, 0};
  };
  std::vector<char> rests;
  std::vector<Footprint> footprints;
};

}  // namespace penumbra

namespace penumbra::view_detail {

using Impl = View_classifier::Impl;

inline Region_status region_status(const Impl::Pair& p, const Rational& x, const Rational& y, const Interval& ix,
                                   const Interval& iy) {
  if (p.never) return Region_status::outside;
  if (p.boxed && (ix.sup() < p.lo[0] || ix.inf() > p.hi[0] || iy.sup() < p.lo[1] || iy.inf() > p.hi[1]))
    return Region_status::outside;
  bool on = false;
  for (const Half_plane& h : p.region) {
    int s;
    try {
      s = sgn(h.ia * ix + h.ib * iy + h.ic);  // the caller has set rounding towards +infinity
    } catch (const Uncertain&) {
      s = sign_of(h.a * x + h.b * y + h.c);
    }
    if (s > 0) return Region_status::outside;
    if (s == 0) on = true;
  }
  return on ? Region_status::boundary : Region_status::inside;
}

struct Candidate {
  int pair;
  Region_status status;
};

template <class NT>
P2<NT> project(const Point_3& w, const std::array<Interval, 3>& iw, const NT& qx, const NT& qy);

template <>
inline P2<Interval> project(const Point_3&, const std::array<Interval, 3>& iw, const Interval& qx, const Interval& qy) {
  return {(iw[0] - qx) / iw[2], (iw[1] - qy) / iw[2]};
}

template <>
inline P2<Rational> project(const Point_3& w, const std::array<Interval, 3>&, const Rational& qx, const Rational& qy) {
  return {(w.x() - qx) / w.z(), (w.y() - qy) / w.z()};
}

template <class NT>
std::vector<P2<NT>> projection(const Impl& impl, const Scene& scene, int obj, const NT& qx, const NT& qy) {
  const Polytope& P = scene.objects[obj].shape;
  std::vector<P2<NT>> pts;
  pts.reserve(P.vertices.size());
  for (std::size_t i = 0; i < P.vertices.size(); ++i) pts.push_back(project<NT>(P.vertices[i], impl.ivert[obj][i], qx, qy));
  return hull(std::move(pts), &impl.twins[obj]);
}

// ---------------------------------------------------------------------------------------------
// Objects resting on the plane (docs/classifier.md, "Objects resting on the plane"). From q, a
// vertex w is the ray of the homogeneous point (w.x - q_x, w.y - q_y, w.z), w.z >= 0; a vertex
// on the plane (w.z = 0, w != q since q is outside every footprint) is a point at infinity of the
// projection plane. An object's image is then the cone of its homogeneous points, a pointed
// convex cone (q is not in the object), given by its extreme rays in counter-clockwise order
// (`cone_hull`, orientation det[a, b, c]: the sign of orient for points with w > 0, and its
// continuous extension to w = 0). Each query draws the images in one chart (`Frame`): the usual
// plane (x / w, y / w) unless the light itself rests on the plane, then (x / phi, y / phi) with
// a linear phi positive on the light's cone, so that the light's image is a bounded polygon.
// The other objects' cones are clipped to a triangle of the chart containing the light's image in
// its interior: a convex polygon whose overlap class with the light's image and whose part of
// it are those of the whole cone, so overlap, covered and subtract run unchanged. Objects off the
// plane in the usual chart keep today's `projection` (generic scenes take no new path).

template <class NT>
struct H3 {
  NT x, y, w;
};

template <class NT>
NT det3(const H3<NT>& a, const H3<NT>& b, const H3<NT>& c) {
  return a.x * (b.y * c.w - b.w * c.y) - a.y * (b.x * c.w - b.w * c.x) + a.w * (b.x * c.y - b.y * c.x);
}

template <class NT>
H3<NT> cross3(const H3<NT>& a, const H3<NT>& b) {
  return {a.y * b.w - a.w * b.y, a.w * b.x - a.x * b.w, a.x * b.y - a.y * b.x};
}

// Whether two non-zero points of the closed half-space w >= 0 are the same ray (cross product 0):
// false as soon as one component is certainly non-zero.
inline bool surely_nonzero(const Interval& v) { return v.inf() > 0 || v.sup() < 0; }
inline bool surely_nonzero(const Rational& v) { return !CGAL::is_zero(v); }

template <class NT>
bool parallel3(const H3<NT>& a, const H3<NT>& b) {
  const H3<NT> c = cross3(a, b);
  if (surely_nonzero(c.x) || surely_nonzero(c.y) || surely_nonzero(c.w)) return false;
  return sgn(c.x) == 0 && sgn(c.y) == 0 && sgn(c.w) == 0;  // else uncertain: throws
}

// The homogeneous point of vertex w seen from q.
template <class NT>
H3<NT> generator(const Point_3& w, const std::array<Interval, 3>& iw, const NT& qx, const NT& qy);

template <>
inline H3<Interval> generator(const Point_3& w, const std::array<Interval, 3>& iw, const Interval& qx, const Interval& qy) {
  // An exact 0 for a vertex on the plane (to_interval(0) is a tiny interval around 0), so that
  // the orientation of points at infinity is decided by the filter.
  return {iw[0] - qx, iw[1] - qy, CGAL::is_zero(w.z()) ? Interval(0) : iw[2]};
}

template <>
inline H3<Rational> generator(const Point_3& w, const std::array<Interval, 3>&, const Rational& qx, const Rational& qy) {
  return {w.x() - qx, w.y() - qy, w.z()};
}

// The extreme rays, counter-clockwise (det >= 0 for every point left of each side), of the cone of
// the points g, of which those with at_infinity[i] have w = 0 exactly (at least one). Gift
// wrapping from the most clockwise point at infinity (an extreme ray of the face w = 0 of the cone,
// hence of the cone); on a side through several points, the farthest is next (a strict hull). Two
// rays when the cone is flat (a flat object seen edge-on).
template <class NT>
std::vector<H3<NT>> cone_hull(const std::vector<H3<NT>>& g, const std::vector<char>& at_infinity) {
  const int n = static_cast<int>(g.size());
  const auto cross2 = [](const H3<NT>& a, const H3<NT>& b) { return sgn(a.x * b.y - a.y * b.x); };
  int start = -1;
  for (int i = 0; i < n; ++i)
    if (at_infinity[i] && (start < 0 || cross2(g[start], g[i]) < 0)) start = i;
  if (start < 0) throw Error(Error_kind::internal, "cone_hull: no point at infinity");
  std::vector<H3<NT>> out{g[start]};
  int cur = start;
  for (int steps = 0;; ++steps) {
    if (steps > n) throw Error(Error_kind::internal, "cone_hull: gift wrapping does not close");
    int next = -1;
    for (int j = 0; j < n; ++j) {
      if (j == cur || parallel3(g[cur], g[j])) continue;  // cur itself, or the same ray
      if (next < 0) {
        next = j;
        continue;
      }
      const int d = sgn(det3(g[cur], g[next], g[j]));
      // Right of cur -> next, or on that side beyond next.
      if (d < 0) next = j;
      else if (d == 0) {
        const H3<NT> a = cross3(g[cur], g[next]), b = cross3(g[next], g[j]);
        if (sgn(a.x * b.x + a.y * b.y + a.w * b.w) > 0) next = j;
      }
    }
    if (next < 0 || next == start || parallel3(g[next], g[start])) break;
    out.push_back(g[next]);
    cur = next;
  }
  return out;
}

// Part of a cone (extreme rays in order; two rays: a flat fan; one ray) where a x + b y + c w >= 0.
template <class NT>
std::vector<H3<NT>> clip_cone(const std::vector<H3<NT>>& poly, const NT& a, const NT& b, const NT& c) {
  const std::size_t n = poly.size();
  std::vector<NT> f(n);
  std::vector<int> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    f[i] = a * poly[i].x + b * poly[i].y + c * poly[i].w;
    s[i] = sgn(f[i]);
  }
  // The ray between rays i and j where the form vanishes (a positive combination: t in (0, 1)).
  auto cut = [&](std::size_t i, std::size_t j) {
    const NT t = f[i] / (f[i] - f[j]);
    return H3<NT>{poly[i].x + t * (poly[j].x - poly[i].x), poly[i].y + t * (poly[j].y - poly[i].y),
                  poly[i].w + t * (poly[j].w - poly[i].w)};
  };
  return keep_nonnegative(poly, s, cut);
}

// The chart of one query: a point h of the half-space w >= 0 is drawn at (X.h / Phi.h, Y.h / Phi.h)
// for three linear forms with det[X, Y, Phi] > 0 (so orient in the chart has the sign of det3 where
// Phi > 0). Standard: X = x, Y = y, Phi = w (the usual projection plane). Other objects' cones
// are clipped to the triangle {p : nu_i . p >= c_i, i = 0, 1, 2} of the chart (set by
// outer_box once needed), which contains the light's image in its interior. A triangle, not a
// box: a side cuts a cone's points at infinity at a point at infinity in the side's direction,
// which lies on every parallel side too (an exact 0 that intervals cannot decide); the other two
// sides of a triangle are never parallel to it.
constexpr int triangle_normal[3][2] = {{5, 1}, {-3, 4}, {-2, -5}};  // they sum to 0: a bounded triangle

template <class NT>
struct Frame {
  bool standard = true;
  std::array<NT, 3> X, Y, Phi;  // not standard: coefficients of x, y, w
  bool has_box = false;
  NT c[3];
};

template <class NT>
NT form(const std::array<NT, 3>& f, const H3<NT>& h) {
  return f[0] * h.x + f[1] * h.y + f[2] * h.w;
}

template <class NT>
P2<NT> in_chart(const H3<NT>& h, const Frame<NT>& f) {
  if (f.standard) return {h.x / h.w, h.y / h.w};
  const NT phi = form(f.Phi, h);
  return {form(f.X, h) / phi, form(f.Y, h) / phi};
}

// The offsets c_i of a triangle containing the box [lo0, hi0] x [lo1, hi1] with a margin of at
// least 1 (c_i = min over the corners of nu_i . corner, minus 1 + 2 max |nu_i . p|): the rounding
// of these doubles, in any mode, is far below the margin. False when not finite.
inline bool triangle_around(const double lo[2], const double hi[2], double c[3]) {
  const double ax = std::max(std::abs(lo[0]), std::abs(hi[0])), ay = std::max(std::abs(lo[1]), std::abs(hi[1]));
  for (int i = 0; i < 3; ++i) {
    const double nx = triangle_normal[i][0], ny = triangle_normal[i][1];
    const double m = std::min(nx * lo[0], nx * hi[0]) + std::min(ny * lo[1], ny * hi[1]);
    c[i] = m - (1 + 2 * (std::abs(nx) * ax + std::abs(ny) * ay));
    if (!std::isfinite(c[i])) return false;
  }
  return true;
}

// Sets f's triangle: it contains the polygon P (the light's image) in its interior. Exact numbers
// (the triangle is a fixed set, chosen from enclosures of P's coordinates).
template <class NT>
void outer_box(const std::vector<P2<NT>>& P, Frame<NT>& f);

template <>
inline void outer_box(const std::vector<P2<Interval>>& P, Frame<Interval>& f) {
  double lo[2] = {P[0].x.inf(), P[0].y.inf()}, hi[2] = {P[0].x.sup(), P[0].y.sup()};
  for (const auto& p : P) {
    lo[0] = std::min(lo[0], p.x.inf());
    hi[0] = std::max(hi[0], p.x.sup());
    lo[1] = std::min(lo[1], p.y.inf());
    hi[1] = std::max(hi[1], p.y.sup());
  }
  double c[3];
  if (!triangle_around(lo, hi, c)) throw Uncertain("outer_box: not finite");
  for (int i = 0; i < 3; ++i) f.c[i] = Interval(c[i]);
  f.has_box = true;
}

template <>
inline void outer_box(const std::vector<P2<Rational>>& P, Frame<Rational>& f) {
  Rational lo[2] = {P[0].x, P[0].y}, hi[2] = {P[0].x, P[0].y};
  for (const auto& p : P) {
    lo[0] = CGAL::min(lo[0], p.x);
    hi[0] = CGAL::max(hi[0], p.x);
    lo[1] = CGAL::min(lo[1], p.y);
    hi[1] = CGAL::max(hi[1], p.y);
  }
  // Short numbers when the coordinates fit doubles: the offsets are then doubles.
  double dlo[2], dhi[2], c[3];
  for (int i = 0; i < 2; ++i) {
    dlo[i] = CGAL::to_interval(lo[i]).first;
    dhi[i] = CGAL::to_interval(hi[i]).second;
  }
  if (std::isfinite(dlo[0]) && std::isfinite(dlo[1]) && std::isfinite(dhi[0]) && std::isfinite(dhi[1]) &&
      triangle_around(dlo, dhi, c)) {
    for (int i = 0; i < 3; ++i) f.c[i] = Rational(c[i]);
  } else {
    const Rational ax = CGAL::max(CGAL::abs(lo[0]), CGAL::abs(hi[0])), ay = CGAL::max(CGAL::abs(lo[1]), CGAL::abs(hi[1]));
    for (int i = 0; i < 3; ++i) {
      const Rational nx = triangle_normal[i][0], ny = triangle_normal[i][1];
      f.c[i] = CGAL::min(nx * lo[0], nx * hi[0]) + CGAL::min(ny * lo[1], ny * hi[1]) -
               (1 + 2 * (CGAL::abs(nx) * ax + CGAL::abs(ny) * ay));
    }
  }
  f.has_box = true;
}

// The homogeneous points of object obj seen from q; at_infinity marks those on the plane.
template <class NT>
std::vector<H3<NT>> generators(const Impl& impl, const Scene& scene, int obj, const NT& qx, const NT& qy,
                               std::vector<char>& at_infinity) {
  const Polytope& P = scene.objects[obj].shape;
  std::vector<H3<NT>> g;
  g.reserve(P.vertices.size());
  at_infinity.assign(P.vertices.size(), 0);
  for (std::size_t i = 0; i < P.vertices.size(); ++i) {
    g.push_back(generator<NT>(P.vertices[i], impl.ivert[obj][i], qx, qy));
    at_infinity[i] = CGAL::is_zero(P.vertices[i].z());
  }
  return g;
}

// The cone of object obj from q, extreme rays counter-clockwise.
template <class NT>
std::vector<H3<NT>> object_cone(const Impl& impl, const Scene& scene, int obj, const NT& qx, const NT& qy) {
  if (!impl.rests[obj]) {  // the usual projection, lifted to w = 1
    std::vector<H3<NT>> out;
    for (const P2<NT>& p : projection(impl, scene, obj, qx, qy)) out.push_back({p.x, p.y, NT(1)});
    return out;
  }
  std::vector<char> inf;
  const std::vector<H3<NT>> g = generators(impl, scene, obj, qx, qy, inf);
  return cone_hull(g, inf);
}

// The image of the light (object obj) from q, strictly convex and counter-clockwise, and the
// chart f of the query: the usual projection when the light is off the plane. For a light resting
// on the plane: Phi = n.(x, y) + m w with n.d > 0 on the light's points at infinity (from the two
// extreme ones d_a, d_b: n.d_a = n.d_b = cross(d_a, d_b) > 0) and m large enough that Phi > 0 on
// its other points too (m w >= (n.g)^2 + 1 > -n.g); X = n_perp.(x, y) = -n_y x + n_x y and Y = w
// (det[X, Y, Phi] = |n|^2 > 0), so that every point on the plane is drawn with Y = 0 exactly and
// the filter decides their (structural) collinearity.
template <class NT>
std::vector<P2<NT>> light_image(const Impl& impl, const Scene& scene, int obj, const NT& qx, const NT& qy, Frame<NT>& f) {
  if (!impl.rests[obj]) return projection(impl, scene, obj, qx, qy);
  std::vector<char> inf;
  const std::vector<H3<NT>> g = generators(impl, scene, obj, qx, qy, inf);
  int da = -1, db = -1;
  const auto cross2 = [&](int i, int j) { return sgn(g[i].x * g[j].y - g[i].y * g[j].x); };
  for (int i = 0; i < static_cast<int>(g.size()); ++i) {
    if (!inf[i]) continue;
    if (da < 0 || cross2(da, i) < 0) da = i;
    if (db < 0 || cross2(db, i) > 0) db = i;
  }
  NT nx, ny;
  if (da == db || cross2(da, db) == 0) {
    nx = g[da].x;
    ny = g[da].y;
  } else {
    nx = g[db].y - g[da].y;
    ny = g[da].x - g[db].x;
  }
  NT m(1);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (inf[i]) continue;
    const NT ng = nx * g[i].x + ny * g[i].y;
    m = m + (ng * ng + NT(1)) / g[i].w;
  }
  const NT zero(0), one(1);
  f.standard = false;
  f.X = {zero - ny, nx, zero};
  f.Y = {zero, zero, one};
  f.Phi = {nx, ny, m};
  std::vector<P2<NT>> out;
  for (const H3<NT>& h : cone_hull(g, inf)) out.push_back(in_chart(h, f));
  return out;
}

// The image of another object in the query's chart f: today's projection for an object off the
// plane in the usual chart; else its cone clipped to f's triangle (set from the light's image P
// when first needed), a strictly convex polygon (possibly empty, a segment or a point).
template <class NT>
std::vector<P2<NT>> image(const Impl& impl, const Scene& scene, int obj, const NT& qx, const NT& qy, Frame<NT>& f,
                          const std::vector<P2<NT>>& P) {
  if (f.standard && !impl.rests[obj]) return projection(impl, scene, obj, qx, qy);
  if (!f.has_box) outer_box(P, f);
  std::vector<H3<NT>> c = object_cone(impl, scene, obj, qx, qy);
  const NT one(1), zero(0);
  const std::array<NT, 3> X = f.standard ? std::array<NT, 3>{one, zero, zero} : f.X;
  const std::array<NT, 3> Y = f.standard ? std::array<NT, 3>{zero, one, zero} : f.Y;
  const std::array<NT, 3> Phi = f.standard ? std::array<NT, 3>{zero, zero, one} : f.Phi;
  // nu_i . (X, Y) >= c_i Phi.
  for (int i = 0; i < 3; ++i) {
    const NT nx(triangle_normal[i][0]), ny(triangle_normal[i][1]);
    std::array<NT, 3> F;
    for (int k = 0; k < 3; ++k) F[k] = nx * X[k] + ny * Y[k] - f.c[i] * Phi[k];
    c = clip_cone(c, F[0], F[1], F[2]);
  }
  std::vector<P2<NT>> out;
  out.reserve(c.size());
  for (const H3<NT>& h : c) out.push_back(in_chart(h, f));
  return out;
}

// Whether q lies in the footprint of an object resting on the plane (exact; closed).
inline bool in_footprint(const Impl& impl, const Rational& x, const Rational& y) {
  if (impl.footprints.empty()) return false;
  const Interval ix = to_interval(x), iy = to_interval(y);
  const P2<Rational> q{x, y};
  for (const Impl::Footprint& fp : impl.footprints) {
    if (ix.sup() < fp.lo[0] || ix.inf() > fp.hi[0] || iy.sup() < fp.lo[1] || iy.inf() > fp.hi[1]) continue;
    const auto& r = fp.ring;
    if (r.size() == 1) {
      if (same(r[0], q)) return true;
      continue;
    }
    if (r.size() == 2) {
      if (sgn(orient(r[0], r[1], q)) != 0) continue;
      const Rational dx = r[1].x - r[0].x, dy = r[1].y - r[0].y;
      const Rational t = dx * (q.x - r[0].x) + dy * (q.y - r[0].y);
      if (t >= 0 && t <= dx * dx + dy * dy) return true;
      continue;
    }
    bool inside = true;
    for (std::size_t i = 0; i < r.size() && inside; ++i)
      if (sgn(orient(r[i], r[(i + 1) % r.size()], q)) < 0) inside = false;
    if (inside) return true;
  }
  return false;
}

template <class NT>
NT sep_value(const Impl::Pair& p, const NT& qx, const NT& qy);
template <>
inline Interval sep_value(const Impl::Pair& p, const Interval& qx, const Interval& qy) {
  return p.isa * qx + p.isb * qy + p.isc;
}
template <>
inline Rational sep_value(const Impl::Pair& p, const Rational& qx, const Rational& qy) {
  return p.sa * qx + p.sb * qy + p.sc;
}

}  // namespace penumbra::view_detail
