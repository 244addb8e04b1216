#include "penumbra/view.h"

#include "penumbra/separation.h"
#include "parallel.h"

#include <CGAL/FPU.h>

#include <mpfi.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace penumbra {

const char* label_name(Label l) {
  switch (l) {
    case Label::umbra: return "umbra";
    case Label::penumbra: return "penumbra";
    case Label::full: return "full";
    case Label::penumbra_full: return "penumbra/full";
  }
  return "?";
}

Label combine_labels(const std::vector<Label>& per_light) {
  bool all_umbra = true, all_fullish = true, any_boundary = false;
  for (Label l : per_light) {
    if (l != Label::umbra) all_umbra = false;
    if (l != Label::full && l != Label::penumbra_full) all_fullish = false;
    if (l == Label::penumbra_full) any_boundary = true;
  }
  if (per_light.empty()) return Label::umbra;
  if (all_umbra) return Label::umbra;
  if (all_fullish) return any_boundary ? Label::penumbra_full : Label::full;
  return Label::penumbra;
}

namespace {

using Uncertain = CGAL::Uncertain_conversion_exception;

// An MPFI interval at 128 bits with the arithmetic and the certain comparisons the geometry below
// needs: an uncertain comparison throws Uncertain, as with CGAL::Interval_nt. The middle tier of
// visible_pieces, between double intervals and rationals.
class Mp {
 public:
  static constexpr mpfr_prec_t precision = 128;
  Mp() { mpfi_init2(v_, precision); mpfi_set_si(v_, 0); }
  explicit Mp(const Rational& r) { mpfi_init2(v_, precision); mpfi_set_q(v_, r.mpq()); }
  Mp(int i) { mpfi_init2(v_, precision); mpfi_set_si(v_, i); }  // NOLINT: literals in the templates
  Mp(const Mp& o) { mpfi_init2(v_, precision); mpfi_set(v_, o.v_); }
  Mp(Mp&& o) noexcept { mpfi_init2(v_, precision); mpfi_swap(v_, o.v_); }
  Mp& operator=(const Mp& o) { mpfi_set(v_, o.v_); return *this; }
  Mp& operator=(Mp&& o) noexcept { mpfi_swap(v_, o.v_); return *this; }
  ~Mp() { mpfi_clear(v_); }
  mpfi_srcptr get() const { return v_; }
  mpfr_srcptr lo() const { return &v_->left; }
  mpfr_srcptr hi() const { return &v_->right; }

  friend Mp operator+(const Mp& a, const Mp& b) { Mp r; mpfi_add(r.v_, a.v_, b.v_); return r; }
  friend Mp operator-(const Mp& a, const Mp& b) { Mp r; mpfi_sub(r.v_, a.v_, b.v_); return r; }
  friend Mp operator*(const Mp& a, const Mp& b) { Mp r; mpfi_mul(r.v_, a.v_, b.v_); return r; }
  friend Mp operator/(const Mp& a, const Mp& b) { Mp r; mpfi_div(r.v_, a.v_, b.v_); return r; }
  friend Mp operator*(int a, const Mp& b) { Mp r; mpfi_mul_si(r.v_, b.v_, a); return r; }
  friend Mp operator-(const Mp& a) { Mp r; mpfi_neg(r.v_, a.v_); return r; }
  // Certain order, else Uncertain (NaN endpoints compare false everywhere: uncertain).
  friend bool operator<(const Mp& a, const Mp& b) {
    if (mpfr_less_p(a.hi(), b.lo())) return true;
    if (mpfr_greaterequal_p(a.lo(), b.hi())) return false;
    throw Uncertain("Mp <");
  }
  friend bool operator==(const Mp& a, const Mp& b) {
    if (mpfr_less_p(a.hi(), b.lo()) || mpfr_less_p(b.hi(), a.lo())) return false;
    if (mpfr_equal_p(a.lo(), a.hi()) && mpfr_equal_p(b.lo(), b.hi()) && mpfr_equal_p(a.lo(), b.lo())) return true;
    throw Uncertain("Mp ==");
  }
  friend int sgn(const Mp& a) {
    if (mpfr_cmp_si(a.lo(), 0) > 0 && !mpfr_nan_p(a.lo())) return 1;
    if (mpfr_cmp_si(a.hi(), 0) < 0 && !mpfr_nan_p(a.hi())) return -1;
    if (mpfr_zero_p(a.lo()) && mpfr_zero_p(a.hi())) return 0;
    throw Uncertain("Mp sign");
  }

 private:
  mpfi_t v_;
};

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

}  // namespace

struct View_classifier::Impl {
  struct Pair {
    int object = -1;
    Rational sa, sb, sc;  // separating plane restricted to z = 0: occluder side < 0, light side > 0
    Interval isa, isb, isc;
    std::vector<Half_plane> region;  // not-fully-lit region of the light by this occluder
    bool never = false;              // the region misses the plane entirely
    bool boxed = false;              // region inside [lo, hi] (doubles, outward rounded)
    double lo[2] = {0, 0}, hi[2] = {0, 0};
  };
  struct Light {
    int object = -1;
    std::vector<Pair> pairs;
  };
  std::vector<Light> lights;
  std::vector<std::vector<std::array<Interval, 3>>> ivert;  // interval copies of the vertices
  std::vector<Twins> twins;                                 // per object (see Twins)
  mutable std::atomic<std::uint64_t> fallbacks{0};          // queries rerun in rationals
  std::vector<std::vector<std::vector<int>>> neighbours;    // per object and vertex: the vertices joined by an edge
};

namespace {

using Impl = View_classifier::Impl;

// Sign of n.(w - v) for n = (e0 - v) x (e1 - v), filtered.
int plane_side(const Point_3& v, const Point_3& e0, const Point_3& e1, const Point_3& w,
               const std::array<Interval, 3>* iv, const std::array<Interval, 3>* ie0,
               const std::array<Interval, 3>* ie1, const std::array<Interval, 3>& iw) {
  try {
    CGAL::Protect_FPU_rounding<true> guard;
    const Interval ax = (*ie0)[0] - (*iv)[0], ay = (*ie0)[1] - (*iv)[1], az = (*ie0)[2] - (*iv)[2];
    const Interval bx = (*ie1)[0] - (*iv)[0], by = (*ie1)[1] - (*iv)[1], bz = (*ie1)[2] - (*iv)[2];
    const Interval cx = iw[0] - (*iv)[0], cy = iw[1] - (*iv)[1], cz = iw[2] - (*iv)[2];
    const Interval d = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    return sgn(d);
  } catch (const Uncertain&) {
    return static_cast<int>(CGAL::sign(CGAL::cross_product(e0 - v, e1 - v) * (w - v)));
  }
}

// Tries the plane through vertex v of `vobj` and edge (e0, e1) of `eobj`: if it weakly separates
// the light from the occluder, appends the half-plane of z = 0 on the occluder's closed side.
void try_plane(const Impl& impl, int light, int occ, int vobj, int vi, int eobj, int e0i, int e1i,
               const Scene& scene, std::set<std::tuple<Rational, Rational, Rational>>& out, bool& never) {
  const Polytope& V = scene.objects[vobj].shape;
  const Polytope& E = scene.objects[eobj].shape;
  const Point_3& v = V.vertices[vi];
  const Point_3& e0 = E.vertices[e0i];
  const Point_3& e1 = E.vertices[e1i];
  // (Collinear v, e0, e1 give a null normal: every side is 0 below and the plane is skipped.)
  const auto* iv = &impl.ivert[vobj][vi];
  const auto* ie0 = &impl.ivert[eobj][e0i];
  const auto* ie1 = &impl.ivert[eobj][e1i];
  // Light on one closed side, occluder on the other.
  int light_side = 0, occ_side = 0;
  // The plane's own points (v, e0, e1) are on it: no sign to compute.
  const auto on_plane = [&](int obj, int w) {
    return (obj == vobj && w == vi) || (obj == eobj && (w == e0i || w == e1i));
  };
  const auto side_of = [&](int obj, int w) {
    return on_plane(obj, w) ? 0 : plane_side(v, e0, e1, scene.objects[obj].shape.vertices[w], iv, ie0, ie1, impl.ivert[obj][w]);
  };
  // A necessary condition first, on a few vertices: the plane supports vobj at v (its neighbours
  // on one side) and eobj along the edge (the other vertices of the edge's two faces on one side).
  {
    int sv = 0, se = 0;
    const auto agree = [](int& side, int s) {
      if (s == 0) return true;
      if (side == 0) side = s;
      return s == side;
    };
    for (int w : impl.neighbours[vobj][vi])
      if (!agree(sv, side_of(vobj, w))) return;
    for (int w : {e0i, e1i})
      for (int u : impl.neighbours[eobj][w])
        if (!agree(se, side_of(eobj, u))) return;
    if (sv != 0 && se != 0 && sv == se) return;
  }
  auto scan = [&](int obj, int& side_out) -> bool {
    const Polytope& P = scene.objects[obj].shape;
    for (int w = 0; w < static_cast<int>(P.vertices.size()); ++w) {
      const int s = side_of(obj, w);
      if (s == 0) continue;
      if (side_out == 0) side_out = s;
      else if (s != side_out) return false;
    }
    return true;
  };
  if (!scan(light, light_side) || !scan(occ, occ_side)) return;
  if (light_side != 0 && occ_side != 0 && light_side == occ_side) return;
  if (light_side == 0 && occ_side == 0) return;  // impossible for solid disjoint objects
  // Orient: occluder negative.
  Vector_3 n = CGAL::cross_product(e0 - v, e1 - v);
  const int osign = occ_side != 0 ? occ_side : -light_side;
  if (osign > 0) n = -n;
  const Rational a = n.x(), b = n.y(), c = -(n.x() * v.x() + n.y() * v.y() + n.z() * v.z());
  if (a == 0 && b == 0) {
    if (c > 0) never = true;  // the plane z = 0 lies on the light's side
    return;
  }
  const Rational s = CGAL::abs(a) > CGAL::abs(b) ? CGAL::abs(a) : CGAL::abs(b);
  out.emplace(a / s, b / s, c / s);
}

Region_status region_status(const Impl::Pair& p, const Rational& x, const Rational& y, const Interval& ix,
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
P2<Interval> project(const Point_3&, const std::array<Interval, 3>& iw, const Interval& qx, const Interval& qy) {
  return {(iw[0] - qx) / iw[2], (iw[1] - qy) / iw[2]};
}

template <>
P2<Mp> project(const Point_3& w, const std::array<Interval, 3>&, const Mp& qx, const Mp& qy) {
  const Mp z(w.z());
  return {(Mp(w.x()) - qx) / z, (Mp(w.y()) - qy) / z};
}

template <>
P2<Rational> project(const Point_3& w, const std::array<Interval, 3>&, const Rational& qx, const Rational& qy) {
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
Interval sep_value(const Impl::Pair& p, const Interval& qx, const Interval& qy) {
  return p.isa * qx + p.isb * qy + p.isc;
}
template <>
Mp sep_value(const Impl::Pair& p, const Mp& qx, const Mp& qy) {
  return Mp(p.sa) * qx + Mp(p.sb) * qy + Mp(p.sc);
}
template <>
Rational sep_value(const Impl::Pair& p, const Rational& qx, const Rational& qy) {
  return p.sa * qx + p.sb * qy + p.sc;
}

template <class NT>
Label view_test(const Impl& impl, const Scene& scene, const Impl::Light& L, const std::vector<Candidate>& cands,
                const NT& qx, const NT& qy) {
  const std::vector<P2<NT>> P = projection(impl, scene, L.object, qx, qy);
  std::vector<std::vector<P2<NT>>> fronts;
  bool occluded = false, touching = false;
  for (const Candidate& c : cands) {
    const Impl::Pair& pr = L.pairs[c.pair];
    if (c.status == Region_status::boundary && sgn(sep_value(pr, qx, qy)) >= 0) continue;  // not in front
    std::vector<P2<NT>> Q = projection(impl, scene, pr.object, qx, qy);
    bool counts = c.status == Region_status::inside;
    if (!counts) {
      const Overlap ov = overlap(P, Q);
      if (ov == Overlap::none) continue;
      if (ov == Overlap::touch) {
        touching = true;
        continue;
      }
      counts = true;
    }
    occluded = true;
    if (Q.size() >= 3) fronts.push_back(std::move(Q));
  }
  if (!occluded) return touching ? Label::penumbra_full : Label::full;
  return covered(P, fronts) ? Label::umbra : Label::penumbra;
}

// The exact region (clipped to a large square) to bound it with a box when it is bounded.
void bound_region(Impl::Pair& p, const Rational& M) {
  using R2 = P2<Rational>;
  std::vector<R2> poly{{-M, -M}, {M, -M}, {M, M}, {-M, M}};
  for (const Half_plane& h : p.region) {
    // Keep a x + b y + c <= 0: clip against the line through two of its points.
    R2 a, b;
    if (h.b != 0) {
      a = {0, -h.c / h.b};
      b = {1, -(h.c + h.a) / h.b};
    } else {
      a = {-h.c / h.a, 0};
      b = {-h.c / h.a, 1};
    }
    // orient(a, b, x) has the sign of -(a x + b y + c) * (sign depending on the direction).
    const R2 probe{a.x + h.a, a.y + h.b};  // a point where a x + b y + c > 0
    const int bad_side = sgn(orient(a, b, probe));
    poly = clip(poly, a, b, -bad_side);
    if (poly.empty()) break;
  }
  if (poly.empty()) {
    p.boxed = false;  // empty inside the square: the region may lie farther away
    return;
  }
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (const R2& q : poly) {
    if (CGAL::abs(q.x) == M || CGAL::abs(q.y) == M) {
      p.boxed = false;
      return;
    }
    const auto ix = CGAL::to_interval(q.x), iy = CGAL::to_interval(q.y);
    lo[0] = std::min(lo[0], ix.first);
    hi[0] = std::max(hi[0], ix.second);
    lo[1] = std::min(lo[1], iy.first);
    hi[1] = std::max(hi[1], iy.second);
  }
  p.boxed = true;
  for (int i = 0; i < 2; ++i) {
    p.lo[i] = lo[i];
    p.hi[i] = hi[i];
  }
}

// The objects in front of L at q whose projections meet the interior of proj(L) and have area
// (the only ones that can hide area of L): `cands` are the classifier's candidates at q.
template <class NT>
std::vector<std::vector<P2<NT>>> front_projections(const Impl& impl, const Scene& scene, const Impl::Light& L,
                                                   const std::vector<Candidate>& cands, const std::vector<P2<NT>>& P,
                                                   const NT& qx, const NT& qy) {
  std::vector<std::vector<P2<NT>>> fronts;
  for (const Candidate& c : cands) {
    const Impl::Pair& pr = L.pairs[c.pair];
    // Inside the not-fully-lit region the object is in front and overlaps (view_test).
    if (c.status != Region_status::inside && sgn(sep_value(pr, qx, qy)) >= 0) continue;  // not in front
    std::vector<P2<NT>> Q = projection(impl, scene, pr.object, qx, qy);
    if (Q.size() < 3) continue;  // edge-on: hides no area
    if (c.status != Region_status::inside && overlap(P, Q) != Overlap::interior) continue;
    fronts.push_back(std::move(Q));
  }
  return fronts;
}

// P (a convex polygon with area) minus the union of the convex polygons Qs: interior-disjoint
// convex polygons with area (the pieces of P outside each Q in turn, as in `covered`).
template <class NT>
std::vector<std::vector<P2<NT>>> subtract(const std::vector<P2<NT>>& P, const std::vector<std::vector<P2<NT>>>& Qs) {
  std::vector<std::vector<P2<NT>>> pieces{P}, next;
  for (const auto& Q : Qs) {
    next.clear();
    for (const auto& A : pieces) {
      std::vector<P2<NT>> rest = A;
      for (auto [i, j] : sides(Q)) {
        std::vector<P2<NT>> outside = clip(rest, Q[i], Q[j], -1);
        if (dim(outside) == 2) next.push_back(std::move(outside));
        rest = clip(rest, Q[i], Q[j], +1);
        if (dim(rest) < 2) break;
      }
    }
    pieces.swap(next);
    if (pieces.empty()) break;
  }
  return pieces;
}

std::vector<Candidate> candidates_at(const Impl::Light& L, const Rational& x, const Rational& y) {
  const Interval ix = to_interval(x), iy = to_interval(y);
  CGAL::Protect_FPU_rounding<true> guard;
  std::vector<Candidate> cands;
  for (int i = 0; i < static_cast<int>(L.pairs.size()); ++i) {
    const Region_status s = region_status(L.pairs[i], x, y, ix, iy);
    if (s != Region_status::outside) cands.push_back({i, s});
  }
  return cands;
}

View_classifier::Image_point image_point(const P2<Rational>& p) { return {p.x, p.y}; }

// The exact end points of an MPFI interval (dyadic rationals).
std::array<Rational, 2> end_points(const Mp& v) {
  std::array<Rational, 2> out;
  mpfr_get_q(out[0].mpq(), v.lo());
  mpfr_get_q(out[1].mpq(), v.hi());
  return out;
}

std::vector<View_classifier::Image_point> image_points(const std::vector<P2<Rational>>& v) {
  std::vector<View_classifier::Image_point> out;
  out.reserve(v.size());
  for (const auto& p : v) out.push_back(image_point(p));
  return out;
}

}  // namespace

View_classifier::View_classifier(const Scene& scene) : scene_(scene), lights_(scene.light_indices()), impl_(new Impl) {
  const int k = static_cast<int>(scene.objects.size());
  impl_->ivert.resize(k);
  Rational extent = 1;
  for (int o = 0; o < k; ++o)
    for (const Point_3& p : scene.objects[o].shape.vertices) {
      impl_->ivert[o].push_back({to_interval(p.x()), to_interval(p.y()), to_interval(p.z())});
      for (int i = 0; i < 3; ++i) extent = std::max(extent, Rational(CGAL::abs(p[i])));
    }
  const Rational M = extent * Rational(1 << 20);
  impl_->neighbours.resize(k);
  for (int o = 0; o < k; ++o) {
    const Polytope& P = scene.objects[o].shape;
    impl_->neighbours[o].resize(P.vertices.size());
    for (const Edge& e : P.edges) {
      impl_->neighbours[o][e.v0].push_back(e.v1);
      impl_->neighbours[o][e.v1].push_back(e.v0);
    }
  }
  impl_->twins.resize(k);
  for (int o = 0; o < k; ++o) {
    const auto& V = scene.objects[o].shape.vertices;
    Twins& t = impl_->twins[o];
    t.twin.assign(V.size(), -1);
    t.below.assign(V.size(), 0);
    std::map<std::pair<Rational, Rational>, int> seen;
    for (int v = 0; v < static_cast<int>(V.size()); ++v) {
      const auto [it, fresh] = seen.emplace(std::make_pair(V[v].x(), V[v].z()), v);
      if (fresh) continue;
      // Two vertices of a convex object on one line parallel to y: never three.
      const int w = it->second;
      t.twin[v] = w;
      t.twin[w] = v;
      t.below[v] = V[v].y() < V[w].y();
      t.below[w] = !t.below[v];
    }
  }
  for (int l : lights_) {
    Impl::Light L;
    L.object = l;
    for (int o = 0; o < k; ++o)
      if (o != l) L.pairs.emplace_back().object = o;
    // The pairs are independent (exact rationals and intervals only): on all cores.
    detail::parallel_for(L.pairs.size(), [&](std::size_t i) {
      Impl::Pair& p = L.pairs[i];
      const int o = p.object;
      const Separation sep = separate(scene.objects[o].shape, scene.objects[l].shape);
      if (!sep.disjoint) throw std::invalid_argument("View_classifier: objects '" + scene.objects[o].name + "' and '" +
                                                     scene.objects[l].name + "' are not disjoint");
      p.sa = sep.plane.a();
      p.sb = sep.plane.b();
      p.sc = sep.plane.d();
      p.isa = to_interval(p.sa);
      p.isb = to_interval(p.sb);
      p.isc = to_interval(p.sc);
      std::set<std::tuple<Rational, Rational, Rational>> hp;
      const Polytope& LP = scene.objects[l].shape;
      const Polytope& OP = scene.objects[o].shape;
      for (int v = 0; v < static_cast<int>(LP.vertices.size()); ++v)
        for (const Edge& e : OP.edges) try_plane(*impl_, l, o, l, v, o, e.v0, e.v1, scene, hp, p.never);
      for (int v = 0; v < static_cast<int>(OP.vertices.size()); ++v)
        for (const Edge& e : LP.edges) try_plane(*impl_, l, o, o, v, l, e.v0, e.v1, scene, hp, p.never);
      if (!p.never && hp.empty())
        throw std::logic_error("View_classifier: no separating plane found for '" + scene.objects[o].name + "' and '" +
                               scene.objects[l].name + "'");
      for (const auto& [a, b, c] : hp)
        p.region.push_back({a, b, c, to_interval(a), to_interval(b), to_interval(c)});
      if (!p.never) bound_region(p, M);
    });
    impl_->lights.push_back(std::move(L));
  }
}

View_classifier::~View_classifier() = default;

std::uint64_t View_classifier::exact_fallbacks() const { return impl_->fallbacks.load(std::memory_order_relaxed); }

std::size_t View_classifier::region_half_planes() const {
  std::size_t n = 0;
  for (const auto& L : impl_->lights)
    for (const auto& p : L.pairs) n += p.region.size();
  return n;
}

Label View_classifier::classify_light(int light, const Rational& x, const Rational& y) const {
  const Impl::Light& L = impl_->lights.at(light);
  const Interval ix = to_interval(x), iy = to_interval(y);
  CGAL::Protect_FPU_rounding<true> guard;  // interval arithmetic needs rounding towards +infinity
  std::vector<Candidate> cands;
  for (int i = 0; i < static_cast<int>(L.pairs.size()); ++i) {
    const Region_status s = region_status(L.pairs[i], x, y, ix, iy);
    if (s != Region_status::outside) cands.push_back({i, s});
  }
  if (cands.empty()) return Label::full;
  try {
    return view_test<Interval>(*impl_, scene_, L, cands, ix, iy);
  } catch (const Uncertain&) {
  }
  impl_->fallbacks.fetch_add(1, std::memory_order_relaxed);
  return view_test<Rational>(*impl_, scene_, L, cands, x, y);
}

View_classifier::Local View_classifier::local_visibility(int light, const Rational& x, const Rational& y,
                                                         const Vector_3& d, const Rational& r) const {
  if (d.z() <= 0) throw std::invalid_argument("local_visibility: the direction must point away from the plane");
  const Impl::Light& L = impl_->lights.at(light);
  std::vector<P2<Rational>> P = projection(*impl_, scene_, L.object, x, y);
  const Rational cx = d.x() / d.z(), cy = d.y() / d.z();
  const P2<Rational> corner[4] = {{cx - r, cy - r}, {cx + r, cy - r}, {cx + r, cy + r}, {cx - r, cy + r}};
  for (int i = 0; i < 4 && !P.empty(); ++i) P = clip(P, corner[i], corner[(i + 1) % 4], +1);
  if (dim(P) < 2) return Local::no_light;
  P = hull(P);
  std::vector<std::vector<P2<Rational>>> fronts;
  bool occluded = false;
  // Occluders whose not-fully-lit region excludes (x, y) hide nothing of the light, so nothing of
  // this part of it either (the classifier's own filter).
  std::vector<const Impl::Pair*> near;
  {
    const Interval ix = to_interval(x), iy = to_interval(y);
    CGAL::Protect_FPU_rounding<true> guard;
    for (const Impl::Pair& pr : L.pairs)
      if (region_status(pr, x, y, ix, iy) != Region_status::outside) near.push_back(&pr);
  }
  for (const Impl::Pair* prp : near) {
    const Impl::Pair& pr = *prp;
    if (sgn(sep_value(pr, x, y)) >= 0) continue;  // not in front of the light
    std::vector<P2<Rational>> Q = projection(*impl_, scene_, pr.object, x, y);
    if (overlap(P, Q) != Overlap::interior) continue;
    occluded = true;
    if (Q.size() >= 3) fronts.push_back(std::move(Q));
  }
  if (!occluded) return Local::fully;
  return covered(P, fronts) ? Local::hidden : Local::partly;
}

View_classifier::Light_view View_classifier::light_view(int light, const Rational& x, const Rational& y) const {
  Light_view out;
  out.label = classify_light(light, x, y);
  const Impl::Light& L = impl_->lights.at(light);
  const std::vector<P2<Rational>> P = projection(*impl_, scene_, L.object, x, y);
  out.light = image_points(P);
  if (out.label == Label::full || out.label == Label::penumbra_full) return out;
  for (const auto& Q : front_projections(*impl_, scene_, L, candidates_at(L, x, y), P, x, y))
    out.fronts.push_back(image_points(Q));
  return out;
}

View_classifier::Visible_pieces View_classifier::visible_pieces(int light, const Rational& x, const Rational& y,
                                                                Tier start) const {
  Visible_pieces out;
  out.label = classify_light(light, x, y);
  if (out.label == Label::umbra) return out;
  const Impl::Light& L = impl_->lights.at(light);
  const bool partial = out.label == Label::penumbra;
  const std::vector<Candidate> cands = partial ? candidates_at(L, x, y) : std::vector<Candidate>{};
  if (start == Tier::double_interval) {
    try {
      std::vector<std::vector<P2<Interval>>> pcs;
      {
        const Interval ix = to_interval(x), iy = to_interval(y);
        CGAL::Protect_FPU_rounding<true> guard;
        std::vector<P2<Interval>> P = projection(*impl_, scene_, L.object, ix, iy);
        if (dim(P) < 2) return out;  // edge-on: no area
        if (partial)
          pcs = subtract(P, front_projections(*impl_, scene_, L, cands, P, ix, iy));
        else
          pcs.push_back(std::move(P));
      }
      for (const auto& pc : pcs) {
        auto& b = out.boxes.emplace_back();
        b.reserve(pc.size());
        for (const auto& p : pc) b.push_back({p.x, p.y});
      }
      return out;
    } catch (const Uncertain&) {
      out.boxes.clear();
    }
  }
  if (start != Tier::exact) {
    try {
      const Mp mx(x), my(y);
      std::vector<P2<Mp>> P = projection(*impl_, scene_, L.object, mx, my);
      if (dim(P) < 2) return out;
      std::vector<std::vector<P2<Mp>>> pcs;
      if (partial)
        pcs = subtract(P, front_projections(*impl_, scene_, L, cands, P, mx, my));
      else
        pcs.push_back(std::move(P));
      for (const auto& pc : pcs) {
        auto& b = out.fine_boxes.emplace_back();
        b.reserve(pc.size());
        for (const auto& p : pc) {
          const auto sx = end_points(p.x), sy = end_points(p.y);
          b.push_back({sx[0], sx[1], sy[0], sy[1]});
        }
      }
      out.fine = true;
      return out;
    } catch (const Uncertain&) {
      out.fine_boxes.clear();
    }
  }
  out.exact = true;
  std::vector<P2<Rational>> P = projection(*impl_, scene_, L.object, x, y);
  if (dim(P) < 2) return out;
  if (partial) {
    for (const auto& pc : subtract(P, front_projections(*impl_, scene_, L, cands, P, x, y)))
      out.pieces.push_back(image_points(pc));
  } else {
    out.pieces.push_back(image_points(P));
  }
  return out;
}

std::vector<View_classifier::Half_plane_2> View_classifier::not_fully_lit_region(int light, int object, bool& never) const {
  const Impl::Light& L = impl_->lights.at(light);
  for (const Impl::Pair& p : L.pairs)
    if (p.object == object) {
      never = p.never;
      std::vector<Half_plane_2> out;
      for (const Half_plane& h : p.region) out.push_back({h.a, h.b, h.c});
      return out;
    }
  throw std::invalid_argument("not_fully_lit_region: no such occluder");
}

Classification View_classifier::classify(const Rational& x, const Rational& y) const {
  Classification c;
  for (int i = 0; i < static_cast<int>(lights_.size()); ++i) c.per_light.push_back(classify_light(i, x, y));
  c.combined = combine_labels(c.per_light);
  return c;
}

Classification classify(const Scene& scene, const Rational& x, const Rational& y) {
  View_classifier vc(scene);
  return vc.classify(x, y);
}

}  // namespace penumbra
