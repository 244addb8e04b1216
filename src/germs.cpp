// Germs of limiting bitangent (ev) and tritangent (eee) rays; see include/penumbra/germs.h and
// docs/germs.md (the derivation of the eee sign rule, F1/F2 included).
//
// Every decision below is the sign of an exact rational expression in the scene's coordinates and
// the ray's point and direction. No division is ever needed for a decision except the edge
// parameter tau of the contact point, which is itself an exact rational.
#include "penumbra/germs.h"

#include "penumbra/error.h"

#include "skeleton_geometry.h"

#include <CGAL/FPU.h>

#include <algorithm>
#include <array>
#include <sstream>
#include <stdexcept>

namespace penumbra {

const char* germ_name(Germ g) {
  switch (g) {
    case Germ::ev1: return "ev-1";
    case Germ::ev2: return "ev-2";
    case Germ::ev3: return "ev-3";
    case Germ::ev4: return "ev-4";
    case Germ::eee_V: return "eee-V";
    case Germ::eee_W: return "eee-W";
    case Germ::eee_F1: return "eee-F1";
    case Germ::eee_F2: return "eee-F2";
  }
  return "?";
}

int germ_type(Germ g) {
  switch (g) {
    case Germ::ev1: return 4;
    case Germ::ev2: return 1;
    case Germ::ev3: return 2;
    case Germ::ev4: return 2;
    case Germ::eee_V: return 1;
    case Germ::eee_W: return 3;
    case Germ::eee_F1: return 4;
    case Germ::eee_F2: return 4;
  }
  return 0;
}

namespace {

[[noreturn]] void fail(const char* fn, const std::string& what) {
  throw Precondition_error(std::string(fn) + ": " + what);
}

int sgn(const Rational& r) { return sign_of(r); }

// Signs of n.(P.vertices[i] - o) for every vertex i, filtered with the polytope's interval vertices.
struct Side_filter {
  Interval nx, ny, nz, c;
  const Vector_3& n;
  const Point_3& o;
  Side_filter(const Vector_3& n_, const Point_3& o_) : n(n_), o(o_) {
    nx = to_interval(n.x());
    ny = to_interval(n.y());
    nz = to_interval(n.z());
    const Interval ox = to_interval(o.x()), oy = to_interval(o.y()), oz = to_interval(o.z());
    CGAL::Protect_FPU_rounding<true> guard;
    c = -(nx * ox + ny * oy + nz * oz);
  }
  // The signs of every vertex of P: one interval pass under one rounding-mode switch (switching
  // per vertex cost more than the arithmetic), then exact signs where the intervals are unsure.
  std::vector<int> all(const Polytope& P) const {
    const int nv = static_cast<int>(P.vertices.size());
    std::vector<int> out(nv, 2);
    {
      CGAL::Protect_FPU_rounding<true> guard;
      for (int i = 0; i < nv; ++i) {
        const auto& w = P.ivertices[i];
        const Interval v = nx * w[0] + ny * w[1] + nz * w[2] + c;
        if (v.inf() > 0) out[i] = 1;
        else if (v.sup() < 0) out[i] = -1;
      }
    }
    for (int i = 0; i < nv; ++i)
      if (out[i] == 2) out[i] = sign_of(n * (P.vertices[i] - o));
    return out;
  }
};


Rational det3(const Vector_3& a, const Vector_3& b, const Vector_3& c) {
  return CGAL::cross_product(a, b) * c;
}

std::string describe(const Scene& scene, const Feature& f) {
  std::ostringstream s;
  s << (f.is_vertex ? "vertex " : "edge ") << f.index << " of object ";
  if (f.object >= 0 && f.object < static_cast<int>(scene.objects.size()))
    s << "'" << scene.objects[f.object].name << "'";
  else
    s << "#" << f.object;
  return s.str();
}

// Checks that `f` names an existing vertex (want_vertex) or edge of an existing object.
const Polytope& shape_of(const char* fn, const Scene& scene, const Feature& f, bool want_vertex) {
  if (f.object < 0 || f.object >= static_cast<int>(scene.objects.size()))
    fail(fn, "feature names object #" + std::to_string(f.object) + ", which does not exist");
  if (f.is_vertex != want_vertex)
    fail(fn, describe(scene, f) + " was given where " + (want_vertex ? "a vertex" : "an edge") + " is required");
  const Polytope& P = scene.objects[f.object].shape;
  const int n = static_cast<int>(want_vertex ? P.vertices.size() : P.edges.size());
  if (f.index < 0 || f.index >= n) fail(fn, describe(scene, f) + " does not exist");
  return P;
}

void check_direction(const char* fn, const Oriented_line& ray) {
  if (ray.direction == CGAL::NULL_VECTOR) fail(fn, "the ray's direction is the zero vector");
}

// Position of x along the ray, in units of |d|^2 (only compared, never used as a length).
Rational position(const Oriented_line& ray, const Point_3& x) { return (x - ray.point) * ray.direction; }

// The contact of the line with an edge that it is tangent to.
struct Edge_contact {
  Point_3 point;
  Rational t;      // position along the ray
  Vector_3 n;      // normal of the plane through the line and the edge, pointing towards the object
};

Edge_contact edge_contact(const char* fn, const Scene& scene, const Oriented_line& ray, const Feature& f) {
  const Polytope& P = shape_of(fn, scene, f, false);
  const Edge& e = P.edges[f.index];
  const Point_3& e0 = P.vertices[e.v0];
  const Point_3& e1 = P.vertices[e.v1];
  const Vector_3 u = e1 - e0;
  const Vector_3& d = ray.direction;
  const Vector_3 uxd = CGAL::cross_product(u, d);
  if (uxd == CGAL::NULL_VECTOR) fail(fn, "the line is parallel to " + describe(scene, f));
  if (det3(d, u, e0 - ray.point) != 0) fail(fn, "the line does not meet " + describe(scene, f) + " (skew lines)");
  // p + s d = e0 + tau u  =>  (p - e0) x d = tau (u x d).
  const Rational tau = (CGAL::cross_product(ray.point - e0, d) * uxd) / uxd.squared_length();
  if (tau <= 0 || tau >= 1)
    fail(fn, "the line meets the supporting line of " + describe(scene, f) +
                 " outside the edge's relative interior (edge parameter " + to_string(tau) + ")");
  Edge_contact c;
  c.point = e0 + tau * u;
  c.t = position(ray, c.point);
  // Tangency (docs/method.md section 3), strict for genericity.
  const int s1 = sgn(P.faces[e.face_left].plane.orthogonal_vector() * d);
  const int s2 = sgn(P.faces[e.face_right].plane.orthogonal_vector() * d);
  if (s1 == 0 || s2 == 0)
    fail(fn, "degenerate: the direction is parallel to a face plane at " + describe(scene, f) +
                 (P.flat ? " (the line lies in the polygon's plane)" : ""));
  if (s1 == s2) fail(fn, "the line is not tangent to object '" + scene.objects[f.object].name + "' at " +
                             describe(scene, f) + " (it crosses the interior)");
  // n: normal of the plane through the line and the edge, oriented towards the object. The object
  // lies on one closed side of that plane (it supports the object, by tangency and convexity); for
  // a flat polygon this is the side of the polygon's vertices off the edge. Any vertex strictly off
  // the plane decides the orientation; all of them are checked.
  Vector_3 n = uxd;
  int side = 0;
  const std::vector<int> vertex_sides = Side_filter(n, c.point).all(P);
  for (int i = 0; i < static_cast<int>(P.vertices.size()); ++i) {
    const int s = vertex_sides[i];
    if (s == 0) continue;
    if (side != 0 && s != side)
      fail(fn, "the plane through the line and " + describe(scene, f) + " does not support its object");
    side = s;
  }
  if (side == 0) fail(fn, "degenerate: object '" + scene.objects[f.object].name + "' lies in the plane through the line and " + describe(scene, f));
  c.n = side > 0 ? n : -n;
  return c;
}

struct Vertex_contact {
  Point_3 point;
  Rational t;
};

Vertex_contact vertex_contact(const char* fn, const Scene& scene, const Oriented_line& ray, const Feature& f) {
  const Polytope& P = shape_of(fn, scene, f, true);
  const Point_3& v = P.vertices[f.index];
  const Vector_3& d = ray.direction;
  if (CGAL::cross_product(v - ray.point, d) != CGAL::NULL_VECTOR)
    fail(fn, "the line does not pass through " + describe(scene, f));
  // Tangency: the values N_f . d over the faces at v do not all share one strict sign; none is zero.
  int pos = 0, neg = 0;
  for (const Face& face : P.faces) {
    if (std::find(face.vertices.begin(), face.vertices.end(), f.index) == face.vertices.end()) continue;
    const int s = sgn(face.plane.orthogonal_vector() * d);
    if (s == 0)
      fail(fn, "degenerate: the direction is parallel to a face plane at " + describe(scene, f) +
                   (P.flat ? " (the line lies in the polygon's plane)" : ""));
    (s > 0 ? pos : neg) += 1;
  }
  if (pos == 0 || neg == 0)
    fail(fn, "the line is not tangent to object '" + scene.objects[f.object].name + "' at " + describe(scene, f) +
                 " (it crosses the interior)");
  return {v, position(ray, v)};
}

}  // namespace

namespace {
using I3 = detail::V3<Interval>;
using detail::cross;
using detail::dot;
using detail::sub;
using detail::to_iv;
// +1 / -1 when the interval is certainly positive / negative, 0 when it may contain 0.
int certain_sign(const Interval& x) { return x.inf() > 0 ? 1 : x.sup() < 0 ? -1 : 0; }

// The side (+1 / -1) of the plane through o with normal n on which every vertex of P except
// skip0 and skip1 (which lie in it exactly) certainly is; 0 when one is uncertain, the vertices
// are on both sides, or there is none.
int strict_side(const Polytope& P, const I3& n, const I3& o, int skip0, int skip1) {
  int side = 0;
  for (int i = 0; i < static_cast<int>(P.vertices.size()); ++i) {
    if (i == skip0 || i == skip1) continue;
    const int s = certain_sign(dot(n, sub(P.ivertices[i], o)));
    if (s == 0 || (side != 0 && s != side)) return 0;
    side = s;
  }
  return side;
}

// An edge contact in interval arithmetic: position along the ray and the oriented plane normal.
struct Interval_contact {
  Interval t;
  I3 n;
};

// What edge_contact computes, in intervals. False when a sign is uncertain or a check would fail:
// the exact path then decides (and words the error). `d` and `p` enclose the ray's direction and
// point. The line is known to meet the edge's line (checked exactly by the caller).
bool interval_edge_contact(const Polytope& P, int edge, const I3& p, const I3& d, Interval_contact& out) {
  const Edge& e = P.edges[edge];
  const I3& e0 = P.ivertices[e.v0];
  const I3 u = sub(P.ivertices[e.v1], e0);
  const I3 uxd = cross(u, d);
  const Interval uu = dot(uxd, uxd);
  if (certain_sign(uu) <= 0) return false;
  const Interval tau = dot(cross(sub(p, e0), d), uxd) / uu;
  if (!(tau.inf() > 0 && tau.sup() < 1)) return false;
  const I3 c{e0[0] + tau * u[0], e0[1] + tau * u[1], e0[2] + tau * u[2]};
  out.t = dot(sub(c, p), d);
  const int s1 = certain_sign(dot(to_iv(P.faces[e.face_left].plane.orthogonal_vector()), d));
  const int s2 = certain_sign(dot(to_iv(P.faces[e.face_right].plane.orthogonal_vector()), d));
  if (s1 == 0 || s2 == 0 || s1 == s2) return false;
  // The side of the object: every vertex off the edge strictly on one side of the plane through
  // the line and the edge (the edge's own ends lie in it exactly).
  const int side = strict_side(P, uxd, c, e.v0, e.v1);
  if (side == 0) return false;
  out.n = side > 0 ? uxd : I3{-uxd[0], -uxd[1], -uxd[2]};
  return true;
}

}  // namespace

namespace {
// ev germs along the ray and against it (both from one computation of the contacts and sides).
std::array<Germ, 2> ev_germs_of(const char* fn, const Scene& scene, const Oriented_line& ray, const Feature& v, const Feature& e) {
  check_direction(fn, ray);
  const Polytope& V = shape_of(fn, scene, v, true);
  const Polytope& E = shape_of(fn, scene, e, false);
  if (v.object == e.object)
    fail(fn, describe(scene, v) + " and " + describe(scene, e) + " are on the same object (distinct objects required)");
  const Vertex_contact cv = vertex_contact(fn, scene, ray, v);
  const Edge_contact ce = edge_contact(fn, scene, ray, e);
  if (cv.t == ce.t) fail(fn, "degenerate: the two contacts coincide");

  // plane(v, e): through v and the edge's line; it contains the ray's line.
  const Edge& edge = E.edges[e.index];
  const Point_3& e0 = E.vertices[edge.v0];
  const Vector_3 m = CGAL::cross_product(E.vertices[edge.v1] - e0, cv.point - e0);
  if (m == CGAL::NULL_VECTOR) fail(fn, "degenerate: " + describe(scene, v) + " lies on the line of " + describe(scene, e));

  // Side of each object; the plane must support both, and (genericity) contain no other vertex of
  // V than v and no other vertex of E than the edge's endpoints.
  const Side_filter plane_vs(m, e0);
  auto side_of = [&](const Polytope& P, const Feature& f, const char* role, auto on_plane_ok) {
    int side = 0;
    const std::vector<int> vertex_sides = plane_vs.all(P);
    for (int i = 0; i < static_cast<int>(P.vertices.size()); ++i) {
      const int s = vertex_sides[i];
      if (s == 0) {
        if (!on_plane_ok(i))
          fail(fn, std::string("degenerate: vertex ") + std::to_string(i) + " of the " + role + " object '" +
                       scene.objects[f.object].name + "' lies in plane(v, e)");
        continue;
      }
      if (side != 0 && s != side)
        fail(fn, std::string("plane(v, e) through ") + describe(scene, v) + " and " + describe(scene, e) +
                     " does not support the " + role + " object '" + scene.objects[f.object].name +
                     "' (it has vertices on both sides)");
      side = s;
    }
    if (side == 0) fail(fn, std::string("degenerate: the ") + role + " object lies in plane(v, e)");
    return side;
  };
  const int sV = side_of(V, v, "vertex", [&](int i) { return i == v.index; });
  const int sE = side_of(E, e, "edge", [&](int i) { return i == edge.v0 || i == edge.v1; });

  const bool same_side = sV == sE;
  const auto germ = [&](bool v_in_front) {
    if (same_side) return v_in_front ? Germ::ev1 : Germ::ev2;
    return v_in_front ? Germ::ev3 : Germ::ev4;
  };
  // Against the ray, the depth order of the two contacts is reversed; nothing else changes.
  const bool v_in_front = cv.t < ce.t;
  return {germ(v_in_front), germ(!v_in_front)};
}
}  // namespace

namespace {
// Both ev germs by the interval filter; false when it cannot decide. The features were validated,
// and the line passes through the vertex and meets the edge's line (both checked exactly).
bool interval_ev_germs(const Scene& scene, const Oriented_line& ray, const Feature& v, const Feature& e, std::array<Germ, 2>& out) {
  CGAL::Protect_FPU_rounding<true> guard;
  const Polytope& V = scene.objects[v.object].shape;
  const Polytope& E = scene.objects[e.object].shape;
  const I3 p = to_iv(ray.point), d = to_iv(ray.direction);
  // Tangency at the vertex: the faces at v see d with both strict signs.
  bool pos = false, neg = false;
  for (const Face& face : V.faces) {
    if (std::find(face.vertices.begin(), face.vertices.end(), v.index) == face.vertices.end()) continue;
    const int s = certain_sign(dot(to_iv(face.plane.orthogonal_vector()), d));
    if (s == 0) return false;
    (s > 0 ? pos : neg) = true;
  }
  if (!pos || !neg) return false;
  Interval_contact ce;
  if (!interval_edge_contact(E, e.index, p, d, ce)) return false;
  const I3& pv = V.ivertices[v.index];
  const Interval tv = dot(sub(pv, p), d);
  if (!(tv.sup() < ce.t.inf() || ce.t.sup() < tv.inf())) return false;
  // plane(v, e) and the strict sides of both objects (v and the edge's ends lie in it exactly).
  const Edge& edge = E.edges[e.index];
  const I3& e0 = E.ivertices[edge.v0];
  const I3 m = cross(sub(E.ivertices[edge.v1], e0), sub(pv, e0));
  const int sV = strict_side(V, m, e0, v.index, -1);
  const int sE = strict_side(E, m, e0, edge.v0, edge.v1);
  if (sV == 0 || sE == 0) return false;
  const bool same_side = sV == sE;
  const auto germ = [&](bool v_in_front) {
    if (same_side) return v_in_front ? Germ::ev1 : Germ::ev2;
    return v_in_front ? Germ::ev3 : Germ::ev4;
  };
  const bool v_in_front = tv.sup() < ce.t.inf();
  out = {germ(v_in_front), germ(!v_in_front)};
  return true;
}

// The filtered ev germs: the exact equalities (the line passes through the vertex and meets the
// edge's line), then the interval filter, then the exact path when it is unsure.
std::array<Germ, 2> filtered_ev_germs(const char* fn, const Scene& scene, const Oriented_line& ray, const Feature& v, const Feature& e) {
  check_direction(fn, ray);
  const Polytope& V = shape_of(fn, scene, v, true);
  const Polytope& E = shape_of(fn, scene, e, false);
  std::array<Germ, 2> g;
  if (v.object != e.object) {
    const Edge& edge = E.edges[e.index];
    const Point_3& e0 = E.vertices[edge.v0];
    const bool exact_ok = CGAL::cross_product(V.vertices[v.index] - ray.point, ray.direction) == CGAL::NULL_VECTOR &&
                          det3(ray.direction, E.vertices[edge.v1] - e0, e0 - ray.point) == 0;
    if (exact_ok && interval_ev_germs(scene, ray, v, e, g)) return g;
  }
  return ev_germs_of(fn, scene, ray, v, e);
}
}  // namespace

Germ ev_germ(const Scene& scene, const Oriented_line& ray, const Feature& v, const Feature& e) {
  return filtered_ev_germs("ev_germ", scene, ray, v, e)[0];
}

std::array<Germ, 2> ev_germs(const Scene& scene, const Oriented_line& ray, const Feature& v, const Feature& e) {
  return filtered_ev_germs("ev_germs", scene, ray, v, e);
}

std::array<Germ, 2> ev_germs_exact(const Scene& scene, const Oriented_line& ray, const Feature& v, const Feature& e) {
  return ev_germs_of("ev_germs", scene, ray, v, e);
}

namespace {
// A non-zero direction and three existing edges of three distinct objects.
void check_eee_features(const char* fn, const Scene& scene, const Oriented_line& ray, const std::array<Feature, 3>& f) {
  check_direction(fn, ray);
  for (const Feature& x : f) shape_of(fn, scene, x, false);
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (f[i].object == f[j].object)
        fail(fn, describe(scene, f[i]) + " and " + describe(scene, f[j]) +
                     " are on the same object (three distinct objects required)");
}

std::array<Edge_contact, 3> eee_contacts(const char* fn, const Scene& scene, const Oriented_line& ray, const Feature& a,
                                         const Feature& b, const Feature& c) {
  check_eee_features(fn, scene, ray, {a, b, c});
  return {edge_contact(fn, scene, ray, a), edge_contact(fn, scene, ray, b), edge_contact(fn, scene, ray, c)};
}

// The germ looking along d, from the contacts (positions t along d, normals towards the objects).
Germ eee_decide(const char* fn, std::array<Edge_contact, 3> k, const Vector_3& d) {
  std::sort(k.begin(), k.end(), [](const Edge_contact& x, const Edge_contact& y) { return x.t < y.t; });
  if (k[0].t == k[1].t || k[1].t == k[2].t) fail(fn, "degenerate: two contacts coincide");
  const Vector_3 &nA = k[0].n, &nB = k[1].n, &nC = k[2].n;
  const int dAB = sgn(det3(d, nA, nB));
  const int dBC = sgn(det3(d, nB, nC));
  const int dCA = sgn(det3(d, nC, nA));
  if (dAB == 0 || dBC == 0 || dCA == 0)
    fail(fn, "degenerate: two of the planes through the line and the edges coincide (D_XY = 0)");
  // Coefficients of the linear relation alpha_A n_A + alpha_B n_B + alpha_C n_C = 0 in the plane
  // orthogonal to d: alpha_A = D_BC, alpha_B = D_CA, alpha_C = D_AB (docs/germs.md). The object
  // whose coefficient has the odd sign decides the germ.
  const int alA = dBC, alB = dCA, alC = dAB;
  if (alA == alB && alB == alC) return Germ::eee_W;
  if (alA == alB) return Germ::eee_V;   // C odd: sign D_AB = -sign D_BC = -sign D_CA
  if (alB == alC) return Germ::eee_F1;  // A odd: sign D_BC = -sign D_AB = -sign D_CA
  return Germ::eee_F2;                  // B odd: sign D_CA = -sign D_AB = -sign D_BC
}
}  // namespace

namespace {
// eee_decide in intervals: false when the depth order or a sign D_XY is uncertain.
bool interval_eee_decide(std::array<Interval_contact, 3> k, const I3& d, Germ& out) {
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (!(k[i].t.sup() < k[j].t.inf() || k[j].t.sup() < k[i].t.inf())) return false;
  std::sort(k.begin(), k.end(), [](const Interval_contact& x, const Interval_contact& y) { return x.t.sup() < y.t.inf(); });
  const int dAB = certain_sign(dot(d, cross(k[0].n, k[1].n)));
  const int dBC = certain_sign(dot(d, cross(k[1].n, k[2].n)));
  const int dCA = certain_sign(dot(d, cross(k[2].n, k[0].n)));
  if (dAB == 0 || dBC == 0 || dCA == 0) return false;
  // The same sign rule as eee_decide.
  const int alA = dBC, alB = dCA, alC = dAB;
  if (alA == alB && alB == alC) out = Germ::eee_W;
  else if (alA == alB) out = Germ::eee_V;
  else if (alB == alC) out = Germ::eee_F1;
  else out = Germ::eee_F2;
  return true;
}

// Both germs of a tritangent ray by the interval filter; false when it cannot decide. The
// features were validated and the line meets the three edge lines (both checked exactly).
bool interval_eee_germs(const Scene& scene, const Oriented_line& ray, const std::array<Feature, 3>& f, std::array<Germ, 2>& out) {
  CGAL::Protect_FPU_rounding<true> guard;
  const I3 p = to_iv(ray.point), d = to_iv(ray.direction);
  std::array<Interval_contact, 3> k;
  for (int i = 0; i < 3; ++i)
    if (!interval_edge_contact(scene.objects[f[i].object].shape, f[i].index, p, d, k[i])) return false;
  std::array<Interval_contact, 3> r = k;
  for (Interval_contact& x : r) x.t = -x.t;
  return interval_eee_decide(k, d, out[0]) && interval_eee_decide(r, {-d[0], -d[1], -d[2]}, out[1]);
}

// The germs in rationals only: along the ray, and against it when `want` has bit 2.
std::array<Germ, 2> exact_eee_germs(const char* fn, const Scene& scene, const Oriented_line& ray, const Feature& a,
                                    const Feature& b, const Feature& c, int want) {
  const std::array<Edge_contact, 3> k = eee_contacts(fn, scene, ray, a, b, c);
  std::array<Germ, 2> g{eee_decide(fn, k, ray.direction), Germ::eee_V};
  if (want & 2) {
    // Against the ray: the same contacts and normals (oriented towards their objects), positions
    // negated, direction reversed.
    std::array<Edge_contact, 3> r = k;
    for (Edge_contact& x : r) x.t = -x.t;
    g[1] = eee_decide(fn, r, -ray.direction);
  }
  return g;
}

// The filtered germs: the exact checks that the filter cannot make (valid features, a line that
// meets each edge's line: an equality), then the interval filter, then the exact path when it is
// unsure. Only the `want` orientations are computed on the fallback (1: along, 3: both).
std::array<Germ, 2> filtered_eee_germs(const char* fn, const Scene& scene, const Oriented_line& ray, const Feature& a,
                                       const Feature& b, const Feature& c, int want) {
  const std::array<Feature, 3> f = {a, b, c};
  check_eee_features(fn, scene, ray, f);
  bool meets = true;
  for (const Feature& x : f) {
    const Polytope& P = scene.objects[x.object].shape;
    const Edge& e = P.edges[x.index];
    const Vector_3 u = P.vertices[e.v1] - P.vertices[e.v0];
    meets = meets && det3(ray.direction, u, P.vertices[e.v0] - ray.point) == 0;
  }
  std::array<Germ, 2> g;
  if (meets && interval_eee_germs(scene, ray, f, g)) return g;
  return exact_eee_germs(fn, scene, ray, a, b, c, want);
}
}  // namespace

Germ eee_germ(const Scene& scene, const Oriented_line& ray, const Feature& a, const Feature& b, const Feature& c) {
  return filtered_eee_germs("eee_germ", scene, ray, a, b, c, 1)[0];
}

std::array<Germ, 2> eee_germs(const Scene& scene, const Oriented_line& ray, const Feature& a, const Feature& b, const Feature& c) {
  return filtered_eee_germs("eee_germs", scene, ray, a, b, c, 3);
}

std::array<Germ, 2> eee_germs_exact(const Scene& scene, const Oriented_line& ray, const Feature& a, const Feature& b,
                                    const Feature& c) {
  return exact_eee_germs("eee_germs", scene, ray, a, b, c, 3);
}

}  // namespace penumbra
