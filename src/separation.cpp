#include "penumbra/separation.h"

#include "penumbra/error.h"

#include <CGAL/Polytope_distance_d.h>
#include <CGAL/Polytope_distance_d_traits_3.h>

#include <vector>

namespace penumbra {

namespace {

// Exact range of n.x + 0 over the vertices.
void dot_range(const Polytope& P, const Vector_3& n, Rational& lo, Rational& hi) {
  bool first = true;
  for (const Point_3& p : P.vertices) {
    Rational d = n.x() * p.x() + n.y() * p.y() + n.z() * p.z();
    if (first) { lo = hi = d; first = false; continue; }
    if (d < lo) lo = d;
    if (d > hi) hi = d;
  }
}

// Plane n.x = c with A on the negative side, if the axis n separates strictly.
bool try_axis(const Polytope& a, const Polytope& b, const Vector_3& n, Separation& out) {
  if (n == CGAL::NULL_VECTOR) return false;
  Rational alo, ahi, blo, bhi;
  dot_range(a, n, alo, ahi);
  dot_range(b, n, blo, bhi);
  if (ahi < blo) {
    out.disjoint = true;
    out.plane = Plane_3(n.x(), n.y(), n.z(), -(ahi + blo) / 2);
    return true;
  }
  if (bhi < alo) {
    out.disjoint = true;
    out.plane = Plane_3(-n.x(), -n.y(), -n.z(), (bhi + alo) / 2);
    return true;
  }
  return false;
}

Vector_3 centroid(const Polytope& P) {
  Rational x = 0, y = 0, z = 0;
  for (const Point_3& p : P.vertices) { x += p.x(); y += p.y(); z += p.z(); }
  const Rational n = static_cast<int>(P.vertices.size());
  return Vector_3(x / n, y / n, z / n);
}

}  // namespace

Separation separate(const Polytope& a, const Polytope& b) {
  Separation out;
  // 1. Bounding boxes (doubles are outward-rounded, so a strict gap is a certificate; the
  //    plane itself is computed exactly).
  for (int i = 0; i < 3; ++i) {
    if (a.box_hi[i] < b.box_lo[i] || b.box_hi[i] < a.box_lo[i]) {
      Vector_3 n(i == 0 ? 1 : 0, i == 1 ? 1 : 0, i == 2 ? 1 : 0);
      if (try_axis(a, b, n, out)) return out;
    }
  }
  // 2. The axis through the centroids separates most pairs of round objects.
  if (try_axis(a, b, centroid(b) - centroid(a), out)) return out;
  // 3. Exact distance of the hulls.
  using Traits = CGAL::Polytope_distance_d_traits_3<Kernel, Rational, Rational>;
  CGAL::Polytope_distance_d<Traits> pd(a.vertices.begin(), a.vertices.end(), b.vertices.begin(),
                                       b.vertices.end());
  if (pd.squared_distance_numerator() == 0) {
    out.disjoint = false;
    return out;
  }
  auto hp = pd.realizing_point_p_coordinates_begin();
  auto hq = pd.realizing_point_q_coordinates_begin();
  Rational p[4], q[4];
  for (int i = 0; i < 4; ++i) { p[i] = *hp++; q[i] = *hq++; }
  const Point_3 pa(p[0] / p[3], p[1] / p[3], p[2] / p[3]);
  const Point_3 qb(q[0] / q[3], q[1] / q[3], q[2] / q[3]);
  if (try_axis(a, b, qb - pa, out)) return out;
  throw Error(Error_kind::internal, "separate: the closest-point axis of disjoint hulls does not separate them");
}

namespace {

// max over the vertices of n.x.
Rational max_dot(const Polytope& P, const Vector_3& n) {
  Rational lo, hi;
  dot_range(P, n, lo, hi);
  return hi;
}

// The plane n.x = max_A n.x (= min_B n.x when n supports D = A - B at 0): A <= 0 <= B.
Weak_separation touching_plane(const Polytope& a, const Vector_3& n) {
  Weak_separation w;
  w.kind = Contact_kind::touching;
  w.plane = Plane_3(n.x(), n.y(), n.z(), -max_dot(a, n));
  return w;
}

}  // namespace

Weak_separation weak_separate(const Polytope& a, const Polytope& b) {
  Weak_separation w;
  const Separation s = separate(a, b);
  if (s.disjoint) {
    w.kind = Contact_kind::disjoint;
    w.plane = s.plane;
    return w;
  }
  // 0 is in D = A - B (they meet); is it on D's (relative) boundary?
  std::vector<Point_3> diff;
  diff.reserve(a.vertices.size() * b.vertices.size());
  for (const Point_3& p : a.vertices)
    for (const Point_3& q : b.vertices) diff.push_back(CGAL::ORIGIN + (p - q));
  const Polytope D = make_polytope(diff);  // at least two-dimensional: each object is
  const Point_3 zero = CGAL::ORIGIN;
  if (D.flat) {
    // Two coplanar polygons: D lies in their direction plane (through 0). 0 is inside D's
    // polygon unless it lies on a side (outward in-plane normal m = (v1 - v0) x N, N the
    // normal the cycle of face 0 turns around).
    const Face& f = D.faces[0];
    if (!f.plane.has_on(zero))
      throw Error(Error_kind::internal, "weak_separate: the objects meet but 0 is off the plane of A - B");
    const Vector_3 N = f.plane.orthogonal_vector();
    const std::size_t m = f.vertices.size();
    for (std::size_t i = 0; i < m; ++i) {
      const Point_3& v0 = D.vertices[f.vertices[i]];
      const Point_3& v1 = D.vertices[f.vertices[(i + 1) % m]];
      const Vector_3 out = CGAL::cross_product(v1 - v0, N);
      const Rational at_zero = -(out * (v0 - CGAL::ORIGIN));  // out . (0 - v0)
      if (at_zero > 0) throw Error(Error_kind::internal, "weak_separate: the objects meet but 0 is outside A - B");
      if (at_zero == 0) return touching_plane(a, out);
    }
    return w;  // overlapping
  }
  for (const Face& f : D.faces) {
    const Rational at_zero = f.plane.d();  // the plane's value at 0; D is on its negative side
    if (at_zero > 0) throw Error(Error_kind::internal, "weak_separate: the objects meet but 0 is outside A - B");
    if (at_zero == 0) return touching_plane(a, f.plane.orthogonal_vector());
  }
  return w;  // overlapping
}

}  // namespace penumbra
