// skeleton_classical.cpp -- the node count of the classical visibility skeleton: face nodes FvE, FEE, FF
// per face plane (the VV, VEE, EEEE counts come from the topological skeleton).
//
// What is counted (docs/skeleton.md, "The classical skeleton"), for every face plane f of an
// object A (a flat polygon's two faces count once):
//   FvE  through a vertex w of f and the point x where an edge of another object B crosses the
//        plane, tangent to B at x, the segment spanning w, x and the chord of f free;
//   FEE  through the crossing points of edges of two other objects B, C, meeting f, tangent to
//        both, free;
//   FF   the line common to f and a face plane of an object after A, meeting both faces, free.
// Non-generic candidates (a vertex in a plane, a line through a vertex of the face only, a
// tangency test with a zero sign) are counted apart (`degenerate`).
//
// Exact: every count is decided by exact signs: interval arithmetic first (interval_filter.h),
// GMP rationals when an interval comparison is uncertain. Culling never changes a count; it only
// skips candidates whose outcome is known to be "no, and not degenerate":
//   - an object whose bounding sphere lies certainly on one side of a face plane (interval test)
//     has all its vertices on that side, so none of its edges crosses the plane and none of its
//     faces straddles it (FF);
//   - FEE pairs: in the face plane (seen through the projection dropping one coordinate, an
//     affine bijection, so lines and polygons keep their incidences) a line through a crossing
//     point x meets the face polygon exactly when its direction, modulo pi, lies in the angle
//     under which x sees the polygon. These angles are computed in doubles with a proven error
//     bound (coordinates below the scene's bound M; an angle is trusted only when its error bound
//     is tiny, else the whole circle is taken) and padded by it; a pair whose padded angles do not
//     overlap (a static BVH of the arcs, box_index.h) certainly misses the polygon, which the
//     original test would have rejected with no count. Every pair that remains is decided by the
//     exact-filtered tests as before.
// The crossing points are computed in intervals; their exact rational coordinates only when an
// exact fallback needs them.
#include "skeleton_builder.h"

#include "box_index.h"
#include "parallel.h"
#include "phase_timer.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace penumbra::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The sides of every vertex of every object relative to one face plane (+1, -1, 0), and per
// object +1 / -1 when all its vertices are strictly on that side, 0 otherwise.
struct Plane_sides {
  std::vector<signed char> object;
  std::vector<std::vector<signed char>> vertex;
};

// An edge of another object crossing a face plane strictly; its crossing point in intervals, and
// exactly once asked for.
struct Crossing {
  int object, edge;
  const std::pair<V3<Rational>, Rational>* plane;  // the face plane crossed
  V3<Interval> ix;
  bool known = false;
  V3<Rational> x;
};

// The face-node counts of the faces of a scene, for one thread.
class Face_counter {
 public:
  Face_counter(const Scene& scene, const std::vector<Object_geometry>& g, const std::vector<Sphere>& spheres, double bound)
      : scene_(scene), g_(g), spheres_(spheres), b_(scene, g, spheres), bound_(bound) {}

  Plane_sides sides(int A, int f) const;
  // FvE and FEE with face f of A.
  void fve_fee(int A, int f, const Plane_sides& side, Classical_counts& cnt);
  // FF with f and the faces of the objects after A.
  void ff(int A, int f, const Plane_sides& side, const std::vector<std::vector<Plane_sides>>& all, Classical_counts& cnt) const;

 private:
  const Scene& scene_;
  const std::vector<Object_geometry>& g_;
  const std::vector<Sphere>& spheres_;
  const Builder b_;  // free_span, vertices by number type
  const double bound_;  // every coordinate of the scene is at most this in absolute value

  const V3<Rational>& exact(Crossing& c) const;
  std::vector<Crossing> crossings(int A, int f, const Plane_sides& side, Classical_counts& cnt) const;

  template <class NT>
  bool face_chord(int A, int f, const V3<NT>& p, const V3<NT>& d, NT& lo, NT& hi) const;
  template <class NT>
  bool vertex_chord(int A, int f, int i, const V3<NT>& d, NT& lo, NT& hi) const;
  template <class NT>
  bool segment_free(const V3<NT>& a, const V3<NT>& b, int o1, int o2) const;
  template <class NT>
  int fve_status(int A, int f, int i, int B, int e, const V3<NT>& x) const;
  template <class NT>
  int fee_status(int A, int f, int B, int e1, const V3<NT>& x1, int C, int e2, const V3<NT>& x2) const;
  template <class NT>
  int ff_status(int A, int f, int B, int f2) const;

  static int straddles(const std::vector<int>& vertices, const std::vector<signed char>& side);
  // The FEE candidate pairs (i < j, crossings of different objects) that may meet the face.
  std::vector<std::pair<int, int>> fee_pairs(int A, int f, const std::vector<Crossing>& xs) const;
};

Plane_sides Face_counter::sides(int A, int f) const {
  const auto& [n, c] = g_[A].halfspaces[f];
  const int k = static_cast<int>(g_.size());
  Plane_sides out;
  out.object.assign(k, 0);
  out.vertex.resize(k);
  CGAL::Protect_FPU_rounding<true> guard;
  const V3<Interval> in = to_iv(n);
  const Interval ic = to_interval(c);
  const Interval nn = dot(in, in);
  for (int B = 0; B < k; ++B) {
    const std::size_t nv = g_[B].vertices.size();
    // Every vertex lies within sqrt(r2) of every point of the interval centre, so when the
    // centre's value h satisfies h^2 > r2 |n|^2 (and h has one sign) all vertices share it.
    const Interval h = dot(spheres_[B].c, in) + ic;
    const bool away = (h.inf() > 0 || h.sup() < 0) && (h * h).inf() > (spheres_[B].r2 * nn).sup();
    if (away) {
      const signed char s = h.inf() > 0 ? 1 : -1;
      out.object[B] = s;
      out.vertex[B].assign(nv, s);
      continue;
    }
    out.vertex[B].resize(nv);
    bool pos = true, neg = true;
    for (std::size_t v = 0; v < nv; ++v) {
      int sgn = 2;
      const Interval hv = dot(g_[B].ivertices[v], in) + ic;
      if (hv.inf() > 0) sgn = 1;
      else if (hv.sup() < 0) sgn = -1;
      if (sgn == 2) sgn = detail::sgn(dot(g_[B].vertices[v], n) + c);  // (GMP: no rounding mode)
      out.vertex[B][v] = static_cast<signed char>(sgn);
      pos = pos && sgn > 0;
      neg = neg && sgn < 0;
    }
    out.object[B] = pos ? 1 : neg ? -1 : 0;
  }
  return out;
}

const V3<Rational>& Face_counter::exact(Crossing& c) const {
  if (!c.known) {
    const auto& [n, c0] = *c.plane;
    const auto& [a, u] = g_[c.object].edges[c.edge];
    const Rational t = -(dot(a, n) + c0) / dot(u, n);
    c.x = add(a, scale(u, t));
    c.known = true;
  }
  return c.x;
}

std::vector<Crossing> Face_counter::crossings(int A, int f, const Plane_sides& side, Classical_counts& cnt) const {
  const auto& [in, ic] = g_[A].ihalfspaces[f];
  std::vector<Crossing> cross;
  for (int B = 0; B < static_cast<int>(g_.size()); ++B) {
    if (B == A || side.object[B] != 0) continue;
    const Polytope& PB = scene_.objects[B].shape;
    const std::vector<signed char>& sv = side.vertex[B];
    for (int e = 0; e < static_cast<int>(PB.edges.size()); ++e) {
      const int s0 = sv[PB.edges[e].v0], s1 = sv[PB.edges[e].v1];
      if (s0 == 0 || s1 == 0) {
        if (s0 != s1) ++cnt.degenerate;  // a vertex in another object's face plane
        continue;
      }
      if (s0 == s1) continue;
      Crossing x{B, e, &g_[A].halfspaces[f], {}, false, {}};
      bool ok = false;
      {
        CGAL::Protect_FPU_rounding<true> guard;
        const auto& [ia, iu] = g_[B].iedges[e];
        const Interval den = dot(iu, in);
        if (den.inf() > 0 || den.sup() < 0) {
          const Interval t = -(dot(ia, in) + ic) / den;
          x.ix = add(ia, scale(iu, t));
          ok = true;
        }
      }
      if (!ok) x.ix = to_iv(exact(x));
      cross.push_back(std::move(x));
    }
  }
  return cross;
}

template <class NT>
bool Face_counter::face_chord(int A, int f, const V3<NT>& p, const V3<NT>& d, NT& lo, NT& hi) const {
  const Face& face = scene_.objects[A].shape.faces[f];
  const V3<NT>& n = Data<NT>::normal(g_[A], f);
  const std::size_t m = face.vertices.size();
  // Inside the polygon: for each side (a, b) (counter-clockwise around n), (n x (b - a)).(x - a) >= 0.
  lo = NT(0);
  hi = NT(0);
  bool has_lo = false, has_hi = false;
  for (std::size_t i = 0; i < m; ++i) {
    const V3<NT>& a = b_.vert<NT>(A, face.vertices[i]);
    const V3<NT>& b = b_.vert<NT>(A, face.vertices[(i + 1) % m]);
    const V3<NT> w = detail::cross(n, sub(b, a));  // inward normal of the side in the plane
    const NT f0 = dot(w, sub(p, a)), f1 = dot(w, d);
    const int s1 = sgn(f1);
    if (s1 == 0) {
      if (sgn(f0) < 0) return false;
      continue;
    }
    const NT t = -f0 / f1;
    if (s1 > 0) {
      if (!has_lo || t > lo) lo = t;
      has_lo = true;
    } else {
      if (!has_hi || t < hi) hi = t;
      has_hi = true;
    }
  }
  return has_lo && has_hi && !(hi < lo);
}

// face_chord for the line through the face's i-th vertex w with direction d: the two sides at w
// have f0 = 0 exactly (w is one of their ends), so their parameter is the exact 0 rather than an
// interval quotient around it. The same numbers as face_chord(w, d) in exact arithmetic.
template <class NT>
bool Face_counter::vertex_chord(int A, int f, int i, const V3<NT>& d, NT& lo, NT& hi) const {
  const Face& face = scene_.objects[A].shape.faces[f];
  const V3<NT>& n = Data<NT>::normal(g_[A], f);
  const std::size_t m = face.vertices.size();
  const V3<NT>& p = b_.vert<NT>(A, face.vertices[i]);
  const std::size_t prev = (i + m - 1) % m;
  lo = NT(0);
  hi = NT(0);
  bool has_lo = false, has_hi = false;
  for (std::size_t j = 0; j < m; ++j) {
    const V3<NT>& a = b_.vert<NT>(A, face.vertices[j]);
    const V3<NT>& b = b_.vert<NT>(A, face.vertices[(j + 1) % m]);
    const V3<NT> w = detail::cross(n, sub(b, a));
    const NT f1 = dot(w, d);
    const int s1 = sgn(f1);
    const bool at_w = j == prev || j == static_cast<std::size_t>(i);
    if (s1 == 0) {
      if (!at_w && sgn(dot(w, sub(p, a))) < 0) return false;
      continue;
    }
    const NT t = at_w ? NT(0) : NT(-dot(w, sub(p, a)) / f1);
    if (s1 > 0) {
      if (!has_lo || t > lo) lo = t;
      has_lo = true;
    } else {
      if (!has_hi || t < hi) hi = t;
      has_hi = true;
    }
  }
  return has_lo && has_hi && !(hi < lo);
}

// Whether the closed segment [a, b] meets no object other than o1 and o2 (Builder::free_span on
// its extreme contacts).
template <class NT>
bool Face_counter::segment_free(const V3<NT>& a, const V3<NT>& b, int o1, int o2) const {
  const std::vector<char> near = b_.spheres_meeting_segment_maybe(a, b);
  for (int o = 0; o < static_cast<int>(g_.size()); ++o) {
    if (o == o1 || o == o2 || !near[o]) continue;
    if (segment_meets(g_, o, a, b)) return false;
  }
  return true;
}

// FvE candidate through the face's i-th vertex and x on edge e of B: 0 no, 1 a node, 2 degenerate.
template <class NT>
int Face_counter::fve_status(int A, int f, int i, int B, int e, const V3<NT>& x) const {
  const V3<NT>& pw = b_.vert<NT>(A, scene_.objects[A].shape.faces[f].vertices[i]);
  const V3<NT> d = sub(x, pw);
  const int tb = edge_tangency(scene_, g_, B, e, d);
  if (tb > 0) return 0;
  if (tb == 0) return 2;
  // The contacts w (parameter 0), x (1) and the chord [lo, hi] of the face (lo <= 0 <= hi: it
  // contains w); the segment spans them.
  NT lo, hi;
  bool before = false, beyond = false;
  if (vertex_chord(A, f, i, d, lo, hi)) {
    before = lo < NT(0);
    beyond = hi > NT(1);
  }
  return segment_free(before ? add(pw, scale(d, lo)) : pw, beyond ? add(pw, scale(d, hi)) : x, A, B) ? 1 : 0;
}

template <class NT>
int Face_counter::fee_status(int A, int f, int B, int e1, const V3<NT>& x1, int C, int e2, const V3<NT>& x2) const {
  const V3<NT> d = sub(x2, x1);
  NT lo, hi;
  if (!face_chord(A, f, x1, d, lo, hi)) return 0;
  if (!(lo < hi)) return 2;  // through a vertex of the face
  const int t1 = edge_tangency(scene_, g_, B, e1, d);
  const int t2 = edge_tangency(scene_, g_, C, e2, d);
  if (t1 > 0 || t2 > 0) return 0;
  if (t1 == 0 || t2 == 0) return 2;
  std::vector<Contact_point<NT>> cs{{B, false, e1, x1}, {C, false, e2, x2}, {A, false, -1, add(x1, scale(d, lo))},
                                    {A, false, -1, add(x1, scale(d, hi))}};
  return b_.free_span(cs, d) ? 1 : 0;
}

// FF candidate of face f of A and face f2 of B (both straddle the other's plane): 1 a node, 0 not.
template <class NT>
int Face_counter::ff_status(int A, int f, int B, int f2) const {
  const auto& [n, c] = Data<NT>::halfspaces(g_[A])[f];
  const auto& [n2, c2] = Data<NT>::halfspaces(g_[B])[f2];
  // The common line: direction n1 x n2 through a point of both planes.
  const V3<NT> d = cross(n, n2);
  const NT det = dot(d, d);
  if (sgn(det) == 0) return 0;
  // Point: solve n.x = -c, n2.x = -c2, d.x = 0.
  const V3<NT> pnt = scale(add(scale(cross(n2, d), -c), scale(cross(d, n), -c2)), NT(1) / det);
  NT lo1, hi1, lo2, hi2;
  if (!face_chord(A, f, pnt, d, lo1, hi1) || !face_chord(B, f2, pnt, d, lo2, hi2)) return 0;
  std::vector<Contact_point<NT>> cs{{A, false, -1, add(pnt, scale(d, lo1))},
                                    {A, false, -1, add(pnt, scale(d, hi1))},
                                    {B, false, -1, add(pnt, scale(d, lo2))},
                                    {B, false, -1, add(pnt, scale(d, hi2))}};
  return b_.free_span(cs, d) ? 1 : 0;
}

int Face_counter::straddles(const std::vector<int>& vertices, const std::vector<signed char>& side) {
  bool pos = false, neg = false, zero = false;
  for (int v : vertices) {
    pos = pos || side[v] > 0;
    neg = neg || side[v] < 0;
    zero = zero || side[v] == 0;
  }
  if (pos && neg) return 1;
  return zero && (pos || neg) ? 2 : 0;
}

std::vector<std::pair<int, int>> Face_counter::fee_pairs(int A, int f, const std::vector<Crossing>& xs) const {
  std::vector<std::pair<int, int>> out;
  const int nc = static_cast<int>(xs.size());
  if (nc < 2) return out;
  // The plane's coordinates: drop the axis of the largest normal component (the exact normal is
  // not zero there, so the projection is a bijection of the plane onto the other two axes).
  const V3<Interval>& in = g_[A].inormals[f];
  int ax = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(in[i].inf() + in[i].sup()) > std::abs(in[ax].inf() + in[ax].sup())) ax = i;
  const int u = (ax + 1) % 3, v = (ax + 2) % 3;
  if (!(in[ax].inf() > 0 || in[ax].sup() < 0)) {  // (cannot happen for a non-zero normal)
    for (int i = 0; i < nc; ++i)
      for (int j = i + 1; j < nc; ++j)
        if (xs[i].object != xs[j].object) out.push_back({i, j});
    return out;
  }
  const Face& face = scene_.objects[A].shape.faces[f];
  std::vector<std::array<double, 2>> poly;
  for (int w : face.vertices) poly.push_back({to_double(g_[A].vertices[w][u]), to_double(g_[A].vertices[w][v])});
  // Error bounds. A face vertex's double differs from the exact coordinate by at most
  // 2^-53 M; a crossing point's midpoint from its exact coordinate by at most its interval's
  // half width (plus 2^-53 M for the midpoint's rounding); the difference r = vertex - point
  // adds one rounding (2^-52 M, |r| <= 2M). So each computed coordinate of r is within
  // E = hw + 2^-50 M of the exact one, and |r - r_exact| <= sqrt(2) E. When q = 2 E / |r| <=
  // 1e-6, the angle of r is within asin(sqrt(2) E / (|r| - sqrt(2) E)) <= 2 q of the exact angle
  // (plus atan2's own error, far below 1e-13); the arc is padded by the largest such bound plus
  // 1e-12. Otherwise (a point very close to a vertex, or a wide interval) the whole circle.
  const double M = bound_;
  std::vector<Box2> boxes;
  std::vector<int> owner;
  std::vector<Box2> query(nc);
  const Box2 all{-10, 10, 0, 0};
  for (int i = 0; i < nc; ++i) {
    const V3<Interval>& ix = xs[i].ix;
    const double hw = std::max(ix[u].sup() - ix[u].inf(), ix[v].sup() - ix[v].inf()) / 2;
    const double xu = (ix[u].inf() + ix[u].sup()) / 2, xv = (ix[v].inf() + ix[v].sup()) / 2;
    const double E = hw + std::ldexp(M, -50);
    bool full = !(std::isfinite(xu) && std::isfinite(xv) && std::isfinite(hw));
    std::vector<double> ang;
    double pad = 1e-12;
    for (const auto& p : poly) {
      if (full) break;
      const double ru = p[0] - xu, rv = p[1] - xv;
      const double len = std::hypot(ru, rv);
      const double q = 2 * E / len;
      if (!(q <= 1e-6)) {
        full = true;
        break;
      }
      pad = std::max(pad, 2 * q + 1e-12);
      ang.push_back(std::atan2(rv, ru));
    }
    double a0 = 0, width = 0;
    if (!full) {
      std::sort(ang.begin(), ang.end());
      // The smallest arc holding every angle: the complement of the largest gap.
      double gap = ang.front() + 2 * kPi - ang.back();
      a0 = ang.front();
      for (std::size_t t = 0; t + 1 < ang.size(); ++t)
        if (ang[t + 1] - ang[t] > gap) {
          gap = ang[t + 1] - ang[t];
          a0 = ang[t + 1];
        }
      width = 2 * kPi - gap;
      if (!(width + 2 * pad < kPi - 1e-9)) full = true;
    }
    if (full) {
      boxes.push_back(all);
      owner.push_back(i);
      query[i] = all;
      continue;
    }
    // Directions modulo pi: the arc [a, a + width] with a in [0, pi), and its copies shifted by
    // -pi and +pi, so that two arcs meet on the circle exactly when the query meets a copy.
    double a = a0 - std::floor(a0 / kPi) * kPi;
    if (a >= kPi) a -= kPi;
    if (a < 0) a = 0;
    const double lo = a - pad, hi = a + width + pad;
    for (int m = -1; m <= 1; ++m) {
      boxes.push_back({lo + m * kPi, hi + m * kPi, 0, 0});
      owner.push_back(i);
    }
    query[i] = {lo, hi, 0, 0};
  }
  const Box_index index(boxes);
  std::vector<int> seen(nc, -1);
  for (int i = 0; i < nc; ++i) {
    index.for_each_meeting(query[i], [&](std::size_t id) {
      const int j = owner[id];
      if (j > i && seen[j] != i && xs[j].object != xs[i].object) {
        seen[j] = i;
        out.push_back({i, j});
      }
      return true;
    });
  }
  // A fixed order (the index reports in an order of its own; the counts do not depend on it).
  std::sort(out.begin(), out.end());
  return out;
}

void Face_counter::fve_fee(int A, int f, const Plane_sides& side, Classical_counts& cnt) {
  std::vector<Crossing> xs = crossings(A, f, side, cnt);
  const Face& face = scene_.objects[A].shape.faces[f];
  const int m = static_cast<int>(face.vertices.size());
  // FvE: through a vertex of the face and a crossing point.
  for (int i = 0; i < m; ++i)
    for (Crossing& x : xs) {
      const int st = interval_then_exact([&](auto nt) {
        using NT = decltype(nt);
        if constexpr (std::is_same<NT, Interval>::value) return fve_status<NT>(A, f, i, x.object, x.edge, x.ix);
        else return fve_status<NT>(A, f, i, x.object, x.edge, exact(x));
      });
      if (st == 1) ++cnt.fve;
      if (st == 2) ++cnt.degenerate;
    }
  // FEE: through two crossing points of edges of two other objects, meeting the face.
  const V3<Interval>& in_face = g_[A].inormals[f];
  for (const auto& [i, j] : fee_pairs(A, f, xs)) {
    Crossing& x1 = xs[i];
    Crossing& x2 = xs[j];
    // The line must meet the face polygon: quick interval test of the polygon's vertices
    // against the line (in the plane); then the filtered exact test.
    {
      bool pos = false, neg = false, unsure = false;
      CGAL::Protect_FPU_rounding<true> guard;
      const V3<Interval>& ip = x1.ix;
      const V3<Interval> w = detail::cross(in_face, sub(x2.ix, x1.ix));
      for (int v : face.vertices) {
        const Interval h = dot(w, sub(g_[A].ivertices[v], ip));
        if (h.inf() > 0) pos = true;
        else if (h.sup() < 0) neg = true;
        else unsure = true;
      }
      if (!unsure && !(pos && neg)) continue;  // the polygon lies strictly on one side
    }
    const int st = interval_then_exact([&](auto nt) {
      using NT = decltype(nt);
      if constexpr (std::is_same<NT, Interval>::value)
        return fee_status<NT>(A, f, x1.object, x1.edge, x1.ix, x2.object, x2.edge, x2.ix);
      else
        return fee_status<NT>(A, f, x1.object, x1.edge, exact(x1), x2.object, x2.edge, exact(x2));
    });
    if (st == 1) ++cnt.fee;
    if (st == 2) ++cnt.degenerate;
  }
}

void Face_counter::ff(int A, int f, const Plane_sides& side, const std::vector<std::vector<Plane_sides>>& all,
                      Classical_counts& cnt) const {
  const Face& face = scene_.objects[A].shape.faces[f];
  // FF: with a face of an object after A whose plane crosses this face and vice versa.
  for (int B = A + 1; B < static_cast<int>(g_.size()); ++B) {
    // All of B strictly on one side of the plane: none of its faces straddles it.
    if (side.object[B] != 0) continue;
    const Polytope& PB = scene_.objects[B].shape;
    for (int f2 = 0; f2 < (PB.flat ? 1 : static_cast<int>(PB.faces.size())); ++f2) {
      // Each face's vertices must lie strictly on both sides of the other's plane (a vertex on
      // it is non-generic).
      const int s1 = straddles(PB.faces[f2].vertices, side.vertex[B]);
      if (s1 != 1) {
        if (s1 == 2) ++cnt.degenerate;
        continue;
      }
      const int s2 = straddles(face.vertices, all[B][f2].vertex[A]);
      if (s2 != 1) {
        if (s2 == 2) ++cnt.degenerate;
        continue;
      }
      if (interval_then_exact([&](auto nt) { return ff_status<decltype(nt)>(A, f, B, f2); }) == 1) ++cnt.ff;
    }
  }
}

}  // namespace

Classical_counts classical_counts(const Scene& scene, const std::vector<Object_geometry>& geo,
                                  const std::vector<Sphere>& spheres, const Skeleton& sk, int nthreads,
                                  std::vector<std::pair<std::string, double>>* phases) {
  Phase_timer timer;
  Classical_counts cnt;
  cnt.computed = true;
  const Skeleton_stats st = sk.stats();
  cnt.vv = sk.vv_lines;
  cnt.vee = st.vee;
  cnt.eeee = st.eeee;
  const int k = static_cast<int>(scene.objects.size());
  nthreads = std::max(1, nthreads);
  // The scene's coordinate bound (for the error bounds of the angle cull).
  double bound = 1;
  for (const auto& o : scene.objects)
    for (int i = 0; i < 3; ++i) bound = std::max({bound, std::abs(o.shape.box_lo[i]), std::abs(o.shape.box_hi[i])});
  bound *= 1 + 1e-9;
  std::vector<std::unique_ptr<Face_counter>> counters;
  for (int t = 0; t < nthreads; ++t) counters.emplace_back(new Face_counter(scene, geo, spheres, bound));
  std::vector<std::vector<Plane_sides>> sides(k);
  std::vector<std::pair<int, int>> faces;
  for (int A = 0; A < k; ++A) {
    sides[A].resize(scene.objects[A].shape.faces.size());
    // A flat polygon's two faces share one plane: one of them stands for both.
    const int nf = scene.objects[A].shape.flat ? 1 : static_cast<int>(scene.objects[A].shape.faces.size());
    for (int f = 0; f < nf; ++f) faces.push_back({A, f});
  }
  parallel_for_workers(nthreads, faces.size(), [&](int t, std::size_t i) {
    sides[faces[i].first][faces[i].second] = counters[t]->sides(faces[i].first, faces[i].second);
  });
  timer.lap("sides");
  std::vector<Classical_counts> part(nthreads);
  parallel_for_workers(nthreads, faces.size(), [&](int t, std::size_t i) {
    counters[t]->fve_fee(faces[i].first, faces[i].second, sides[faces[i].first][faces[i].second], part[t]);
  });
  timer.lap("fve+fee");
  parallel_for_workers(nthreads, faces.size(), [&](int t, std::size_t i) {
    counters[t]->ff(faces[i].first, faces[i].second, sides[faces[i].first][faces[i].second], sides, part[t]);
  });
  timer.lap("ff");
  for (const auto& p : part) {
    cnt.fve += p.fve;
    cnt.fee += p.fee;
    cnt.ff += p.ff;
    cnt.degenerate += p.degenerate;
  }
  if (phases) *phases = timer.take();
  return cnt;
}

}  // namespace penumbra::detail
