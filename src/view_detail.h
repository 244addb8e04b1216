// view_detail.h (private) -- what the two halves of the exact classifier share: convex polygons
// of the projection plane generic in the number type (P2, hull, overlap, clip, covered), the
// classifier's state (View_classifier::Impl: per light and occluder the separating plane and the
// not-fully-lit region), the region test of a point and the central projection of an object.
// src/view.cpp builds the classifier and classifies points; src/light_view.cpp computes what of a
// light is seen from a point (light_view, visible_pieces, local_visibility).
#pragma once

#include "penumbra/view.h"

#include <CGAL/FPU.h>

#include <algorithm>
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
  std::vector<P2<NT>> out;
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
  std::vector<std::vector<P2<NT>>> pieces{P}, next;
  for (const auto& Q : Qs) {
    next.clear();
    for (const auto& A : pieces) {
      std::vector<P2<NT>> rest = A;
      for (auto [i, j] : sides(Q)) {
        std::vector<P2<NT>> outside = clip(rest, Q[i], Q[j], -1);
        if (dim(outside) >= dP) next.push_back(std::move(outside));
        rest = clip(rest, Q[i], Q[j], +1);
        if (dim(rest) < dP) break;
      }
    }
    pieces.swap(next);
    if (pieces.empty()) return true;
  }
  return false;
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
