// The arrangement traits for parametrised arcs (src/arc_traits.h), on configurations that break
// careless predicates, with answers derived by hand:
//  - three ellipses of one pencil (x^2 + y^2 - 2 - k (2xy - 1) = 0) meet pairwise in the same four
//    irrational points ((+-(sqrt 3 + 1) / 2, +-(sqrt 3 - 1) / 2) and their mirror images): the
//    points computed from different pairs of curves and different parametrisations must compare
//    equal, and the arrangement must have exactly the vertices, edges and faces counted by hand;
//  - two circles tangent at (1, 0), a vertical tangency point of both, with the horizontal line
//    through it and the vertical common tangent: four curves through one point, two of them
//    tangent to every other;
// plus the sign patterns of the curves at random points (the faces' labels).
#include "arc_traits.h"
#include "penumbra/arrangements.h"
#include "penumbra/traces.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

using namespace penumbra;
using penumbra::testing::random_points;

namespace {

using Conic = std::array<Rational, 6>;

Rational F(const Conic& c, const Rational& x, const Rational& y) {
  return c[0] * x * x + c[1] * y * y + c[2] * x * y + c[3] * x + c[4] * y + c[5];
}

// The pencil member x^2 + y^2 - 2 - k (2xy - 1).
Conic pencil(const Rational& k) { return {Rational(1), Rational(1), -2 * k, Rational(0), Rational(0), k - 2}; }

// The trace of conic c parametrised from its rational point p by the slope m of the line through
// p: P(m) = p + u (1, m) with u = -L(m) / Q(m), L = dF/dx(p) + m dF/dy(p), Q = r + t m + s m^2.
Trace trace_from_point(const Conic& c, const Rational& px, const Rational& py, const Rational& m0, const Rational& m1) {
  EXPECT_EQ(F(c, px, py), 0) << "the base point is not on the conic";
  const Rational fx = 2 * c[0] * px + c[2] * py + c[3], fy = 2 * c[1] * py + c[2] * px + c[4];
  Trace tr;
  // Q(m) = c0 + c2 m + c1 m^2 (coefficients of x^2, xy, y^2), L(m) = fx + fy m.
  tr.W.c = {c[0], c[2], c[1]};
  tr.X.c = {px * c[0] - fx, px * c[2] - fy, px * c[1]};
  tr.Y.c = {py * c[0], py * c[2] - fx, py * c[1] - fy};
  // Primitive conic coefficients (what traces carry).
  const std::vector<CGAL::Gmpz> z = scaled_to_integers(c.data(), 6);
  CGAL::Gmpz g = 0;
  for (const auto& v : z) g = CGAL::gcd(g, CGAL::abs(v));
  int sign = 0;
  for (const auto& v : z)
    if (sign == 0 && v != 0) sign = v > 0 ? 1 : -1;
  for (int i = 0; i < 6; ++i) tr.conic[i] = Rational(z[i]) / Rational(g) * sign;
  tr.linear = false;
  tr.t0 = m0;
  tr.t1 = m1;
  for (int k = 0; k <= 20; ++k) {
    const Rational m = m0 + (m1 - m0) * Rational(k, 20);
    const auto p = trace_point(tr, m);
    EXPECT_TRUE(p && F(c, p->first, p->second) == 0) << "the parametrisation leaves the conic at m = " << m;
  }
  return tr;
}

Trace segment(const Rational& ax, const Rational& ay, const Rational& bx, const Rational& by) {
  Trace tr;
  tr.X.c = {ax, bx - ax, Rational(0)};
  tr.Y.c = {ay, by - ay, Rational(0)};
  tr.W.c = {Rational(1), Rational(0), Rational(0)};
  const Rational u = by - ay, v = ax - bx, w = bx * ay - ax * by;
  const Rational n = u != 0 ? u : v;
  tr.conic = {Rational(0), Rational(0), Rational(0), u / CGAL::abs(n), v / CGAL::abs(n), w / CGAL::abs(n)};
  tr.linear = true;
  tr.t0 = 0;
  tr.t1 = 1;
  return tr;
}


// The real points P(m) of trace `tr`'s parametrisation on conic c (roots of c(P(m)) = 0).
std::vector<arc::Point_2> meets(const Trace& tr, const Conic& c) {
  const arc::Support_ptr s = arc::make_support(tr.conic, tr.X.c, tr.Y.c, tr.W.c);
  // c(X, Y, W) with rational coefficients, degree 4 in m.
  std::vector<Rational> g(5, Rational(0));
  const auto mul = [](const Poly_t& a, const Poly_t& b) {
    std::vector<Rational> r(5, Rational(0));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r[i + j] += a.c[i] * b.c[j];
    return r;
  };
  const std::vector<Rational> terms[6] = {mul(tr.X, tr.X), mul(tr.Y, tr.Y), mul(tr.X, tr.Y),
                                          mul(tr.X, tr.W), mul(tr.Y, tr.W), mul(tr.W, tr.W)};
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i < 5; ++i) g[i] += c[k] * terms[k][i];
  std::vector<CGAL::Gmpz> z = scaled_to_integers(g.data(), 5);
  while (!z.empty() && z.back() == 0) z.pop_back();
  std::vector<std::pair<arc::Alg, int>> roots;
  arc::kernel().solve_1_object()(arc::Poly1(z.begin(), z.end()), std::back_inserter(roots));
  std::vector<arc::Point_2> out;
  for (const auto& [m, mult] : roots) out.push_back(arc::Point_2::at_parameter(s, m));
  std::sort(out.begin(), out.end(), [](const arc::Point_2& a, const arc::Point_2& b) { return arc::compare_xy(a, b) < 0; });
  return out;
}

const Conic c0 = pencil(0), c1 = pencil(Rational(5, 8)), c2 = pencil(Rational(-5, 16));

}  // namespace

TEST(ArcTraits, PencilBasePointsFromDifferentCurvesAreEqual) {
  // c0 through (1, 1), c1 through (3/2, 1), c2 through (3/2, -1).
  const Trace t0 = trace_from_point(c0, 1, 1, -4, 4), t1 = trace_from_point(c1, Rational(3, 2), 1, -4, 4),
              t2 = trace_from_point(c2, Rational(3, 2), -1, -4, 4);
  const std::vector<arc::Point_2> a = meets(t0, c1), b = meets(t0, c2), c = meets(t1, c2), d = meets(t2, c0);
  ASSERT_EQ(a.size(), 4u);
  for (const auto* other : {&b, &c, &d}) {
    ASSERT_EQ(other->size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(arc::compare_xy(a[i], (*other)[i]), 0) << "base point " << i;
      EXPECT_EQ(arc::compare_x(a[i], (*other)[i]), 0);
      EXPECT_EQ(arc::compare_y(a[i], (*other)[i]), 0);
      for (std::size_t j = i + 1; j < 4; ++j) EXPECT_LT(arc::compare_xy(a[i], (*other)[j]), 0);
    }
  }
  // The x-coordinates are +-(sqrt 3 +- 1) / 2 (hand-solved: x + y = +-sqrt 3, x - y = +-1):
  // the smallest is -(sqrt 3 + 1) / 2, between -1.36603 and -1.36602, and it is irrational.
  const arc::Alg& x = a[0].x();
  EXPECT_FALSE(x.is_rational());
  EXPECT_EQ(arc::kernel().compare_1_object()(x, arc::Alg(Rational(-136603, 100000))), CGAL::LARGER);
  EXPECT_EQ(arc::kernel().compare_1_object()(x, arc::Alg(Rational(-136602, 100000))), CGAL::SMALLER);
  // Every base point lies on all three conics: sign 0 of each equation, exactly.
  for (const arc::Point_2& p : c)
    for (const Conic* q : {&c0, &c1, &c2}) EXPECT_EQ(p.sign_at(*q), 0);
  // And a point near, but not on, a conic has the sign of the equation there.
  const arc::Point_2 near(Rational(1), Rational(1) + Rational(1, 1000000000));
  EXPECT_EQ(near.sign_at(c0), 1);
}

TEST(ArcTraits, ThreeEllipsesOfAPencilMeetOnlyInTheBasePoints) {
  // Each ellipse is covered by two overlapping traces, from a point p and from -p (the slopes
  // |m| <= 20 leave out a short arc near the second point on the vertical line through the base
  // point, which the other trace covers).
  std::vector<Trace> traces{trace_from_point(c0, 1, 1, -20, 20), trace_from_point(c0, -1, -1, -20, 20),
                            trace_from_point(c1, Rational(3, 2), 1, -20, 20), trace_from_point(c1, Rational(-3, 2), -1, -20, 20),
                            trace_from_point(c2, Rational(3, 2), -1, -20, 20), trace_from_point(c2, Rational(-3, 2), 1, -20, 20)};
  const Window w{Rational(-3), Rational(-3), Rational(3), Rational(3)};
  Plane_arrangement arr(w);
  arr.insert_traces(traces);
  const Arrangement_stats st = arr.stats();
  // Vertices: the 4 base points, the 4 trace ends on each ellipse (inside the other trace), the
  // 2 vertical tangency points of each ellipse (where its x-monotone pieces meet) and the
  // window's corners. Edges: 10 per ellipse, 4 window sides. Faces: 2 between the three arcs of
  // each of the 4 sectors, the middle one, and the one between the ellipses and the window.
  EXPECT_EQ(st.vertices, 4u + 12u + 6u + 4u);
  EXPECT_EQ(st.edges, 30u + 4u);
  EXPECT_EQ(st.faces, 10u);
  const auto mask = [](const Rational& x, const Rational& y) {
    return (F(c0, x, y) > 0 ? 1 : 0) | (F(c1, x, y) > 0 ? 2 : 0) | (F(c2, x, y) > 0 ? 4 : 0);
  };
  arr.label_faces(mask);
  std::mt19937 rng(3);
  std::vector<std::pair<Rational, Rational>> pts = random_points(w, 2000, rng);
  const std::vector<int> got = arr.labels_at(pts);
  int seen = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(got[i], mask(pts[i].first, pts[i].second)) << "at (" << to_double(pts[i].first) << ", " << to_double(pts[i].second) << ")";
    seen |= 1 << mask(pts[i].first, pts[i].second);
  }
  EXPECT_GE(__builtin_popcount(seen), 5);  // the sample reaches most of the 8 sign patterns' cells
}

TEST(ArcTraits, FourCurvesThroughOneTangencyPoint) {
  // Circles x^2 + y^2 = 1 and (x - 2)^2 + y^2 = 1, tangent at (1, 0), where both have a vertical
  // tangent; each is covered by two traces (the standard parametrisation and its half-turn,
  // t in [-2, 2]: ends at (-+0.6, +-0.8) and (+-0.6, +-0.8)). The segment y = 0 from (-2, 0) to
  // (4, 0) crosses both circles; the segment x = 1 from (1, -2) to (1, 2) is their common tangent.
  const Conic k1{Rational(1), Rational(1), Rational(0), Rational(0), Rational(0), Rational(-1)};
  const Conic k2{Rational(1), Rational(1), Rational(0), Rational(-4), Rational(0), Rational(3)};
  std::vector<Trace> traces{trace_from_point(k1, -1, 0, -2, 2), trace_from_point(k1, 1, 0, -2, 2),
                            trace_from_point(k2, 3, 0, -2, 2), trace_from_point(k2, 1, 0, -2, 2),
                            segment(-2, 0, 4, 0), segment(1, -2, 1, 2)};
  const Window w{Rational(-3), Rational(-3), Rational(5), Rational(3)};
  Plane_arrangement arr(w);
  arr.insert_traces(traces);
  const Arrangement_stats st = arr.stats();
  // Vertices: (1, 0), (-1, 0), (3, 0); the trace ends of the circles ((+-3/5, +-4/5) and
  // (2 +- 3/5, +-4/5): 8); the segments' ends (4); the window's corners (4). Edges: 6 per circle,
  // 4 on y = 0, 2 on x = 1, 4 window sides. Faces: the four half-disks and the rest of the window.
  EXPECT_EQ(st.vertices, 3u + 8u + 4u + 4u);
  EXPECT_EQ(st.edges, 12u + 4u + 2u + 4u);
  EXPECT_EQ(st.faces, 5u);
  const auto label = [&](const Rational& x, const Rational& y) {
    if (F(k1, x, y) < 0) return y > 0 ? 1 : 2;
    if (F(k2, x, y) < 0) return y > 0 ? 3 : 4;
    return 0;
  };
  arr.label_faces(label);
  std::mt19937 rng(11);
  std::vector<std::pair<Rational, Rational>> pts = random_points(w, 2000, rng);
  const std::vector<int> got = arr.labels_at(pts);
  for (std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_EQ(got[i], label(pts[i].first, pts[i].second)) << "at (" << to_double(pts[i].first) << ", " << to_double(pts[i].second) << ")";
  // Near the tangency point the half-disks are thin: points just right of (1, 0) between the
  // line and the circles' arcs must still be located in the right half-disk.
  const std::vector<std::pair<Rational, Rational>> near{{Rational(1001, 1000), Rational(1, 100000)},
                                                        {Rational(999, 1000), Rational(-1, 100000)}};
  const std::vector<int> n = arr.labels_at(near);
  EXPECT_EQ(n[0], 3);
  EXPECT_EQ(n[1], 2);
}

TEST(ArcTraits, OrderNextToACommonPoint) {
  using arc::Point_2;
  using arc::X_monotone_curve_2;
  const auto seg = [](const Rational& ax, const Rational& ay, const Rational& bx, const Rational& by) {
    const arc::Support_ptr s = arc::make_segment_support(ax, ay, bx, by);
    return X_monotone_curve_2(s, Point_2(ax, ay), Point_2(bx, by), CGAL::sign(s->F[4]));
  };
  // Two crossing lines at the origin: y = x is above y = -x on the right, below on the left.
  const X_monotone_curve_2 up = seg(-1, -1, 1, 1), down = seg(-1, 1, 1, -1);
  const Point_2 o(0, 0);
  EXPECT_EQ(arc::compare_y_at_x_right(up, down, o), 1);
  EXPECT_EQ(arc::compare_y_at_x_left(up, down, o), -1);
  EXPECT_EQ(arc::compare_y_at_x_right(down, up, o), -1);
  EXPECT_EQ(arc::compare_y_at_x_left(down, up, o), 1);
  // The unit circle (parametrised from (-1, 0)) and its tangent y = 1 at (0, 1): the arc is below
  // the tangent on both sides (equal slopes: decided from a sample).
  const Conic k1{Rational(1), Rational(1), Rational(0), Rational(0), Rational(0), Rational(-1)};
  const Trace tr = trace_from_point(k1, -1, 0, -2, 2);
  const arc::Support_ptr circle = arc::make_support(tr.conic, tr.X.c, tr.Y.c, tr.W.c);
  // Branches: the sign of dF/dy = 2y, +1 on the upper half, -1 on the lower one.
  const X_monotone_curve_2 cap(circle, Point_2(Rational(-3, 5), Rational(4, 5)), Point_2(Rational(3, 5), Rational(4, 5)), 1);
  const X_monotone_curve_2 tangent = seg(-1, 1, 1, 1);
  const Point_2 top(0, 1);
  EXPECT_EQ(arc::compare_y_at_x(top, cap), 0);
  EXPECT_EQ(arc::compare_y_at_x_right(cap, tangent, top), -1);
  EXPECT_EQ(arc::compare_y_at_x_left(cap, tangent, top), -1);
  EXPECT_EQ(arc::compare_y_at_x_left(tangent, cap, top), 1);
  // At the vertical tangency point (1, 0), the ends of the upper and lower quarter arcs and of
  // the segment y = 0 from the origin: to the left, upper above the segment above lower.
  const Point_2 east(1, 0);
  const X_monotone_curve_2 upper(circle, Point_2(Rational(3, 5), Rational(4, 5)), east, 1);
  const X_monotone_curve_2 lower(circle, east, Point_2(Rational(3, 5), Rational(-4, 5)), -1);
  const X_monotone_curve_2 axis = seg(0, 0, 1, 0);
  EXPECT_EQ(arc::compare_y_at_x_left(upper, lower, east), 1);
  EXPECT_EQ(arc::compare_y_at_x_left(lower, upper, east), -1);
  EXPECT_EQ(arc::compare_y_at_x_left(upper, axis, east), 1);
  EXPECT_EQ(arc::compare_y_at_x_left(lower, axis, east), -1);
  EXPECT_EQ(arc::compare_y_at_x_left(axis, lower, east), 1);
  // Points against the arcs: (0.9, 0.1) is below the upper arc (y = 0.436) and above the lower.
  const Point_2 q(Rational(9, 10), Rational(1, 10));
  EXPECT_EQ(arc::compare_y_at_x(q, upper), -1);
  EXPECT_EQ(arc::compare_y_at_x(q, lower), 1);
  // On the midline of the two branches (dF/dy = 0, here y = 0): between them.
  const Point_2 mid(Rational(9, 10), 0);
  EXPECT_EQ(arc::compare_y_at_x(mid, upper), -1);
  EXPECT_EQ(arc::compare_y_at_x(mid, lower), 1);
  // Far outside on either side.
  EXPECT_EQ(arc::compare_y_at_x(Point_2(Rational(9, 10), 2), lower), 1);
  EXPECT_EQ(arc::compare_y_at_x(Point_2(Rational(9, 10), -2), upper), -1);
  // Their intersections: the upper and lower arcs share only (1, 0); the cap and the tangent (0, 1).
  std::vector<Point_2> pts;
  std::optional<X_monotone_curve_2> overlap;
  arc::intersect(upper, lower, pts, overlap);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(arc::compare_xy(pts[0], east), 0);
  arc::intersect(cap, tangent, pts, overlap);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(arc::compare_xy(pts[0], top), 0);
  // Two pieces of the same arc overlap in their common part.
  const X_monotone_curve_2 right_cap(circle, Point_2(0, 1), Point_2(Rational(4, 5), Rational(3, 5)), 1);
  arc::intersect(cap, right_cap, pts, overlap);
  ASSERT_TRUE(overlap.has_value());
  EXPECT_EQ(arc::compare_xy(overlap->left(), top), 0);
  EXPECT_EQ(arc::compare_xy(overlap->right(), Point_2(Rational(3, 5), Rational(4, 5))), 0);
}
