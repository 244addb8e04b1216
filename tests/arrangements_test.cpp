// Exact arrangements of trace curves (penumbra/arrangements.h), on hand-made traces whose
// implicit equations the test derives itself: rotated and translated hyperbolas (through their
// points at infinity), a rotated ellipse covered by two overlapping traces, a rotated parabola
// and lines (one vertical, one through infinity). Every curve is fully covered inside the window,
// so the faces are exactly the cells of constant sign of the curves' polynomials: labelling each
// face with the bitmask of those signs at its sample point must give, at any generic point, the
// bitmask computed directly. A misplaced arc (e.g. the wrong branch of a rotated hyperbola, the
// CGAL conic-traits defect the library avoids) changes the sign pattern of some region and fails.
#include "penumbra/arrangements.h"
#include "penumbra/traces.h"

#include "arrangements_detail.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace penumbra;
using penumbra::testing::random_points;

namespace {

using Conic = std::array<Rational, 6>;  // r, s, t, u, v, w: r x^2 + s y^2 + t xy + u x + v y + w

// Own evaluator (the library's conic_value is not used for the expected values).
Rational F(const Conic& c, const Rational& x, const Rational& y) {
  return ((c[0] * x + c[2] * y + c[3]) * x) + ((c[1] * y + c[4]) * y) + c[5];
}
double Fd(const Conic& c, double x, double y) {
  return to_double(c[0]) * x * x + to_double(c[1]) * y * y + to_double(c[2]) * x * y + to_double(c[3]) * x +
         to_double(c[4]) * y + to_double(c[5]);
}
std::array<double, 2> gradd(const Conic& c, double x, double y) {
  return {2 * to_double(c[0]) * x + to_double(c[2]) * y + to_double(c[3]),
          2 * to_double(c[1]) * y + to_double(c[2]) * x + to_double(c[4])};
}
// First-order distance estimate from (x, y) to the curve.
double dist_estimate(const Conic& c, double x, double y) {
  const auto g = gradd(c, x, y);
  return std::abs(Fd(c, x, y)) / std::max(1e-300, std::hypot(g[0], g[1]));
}

Poly_t poly(const Rational& c0, const Rational& c1 = 0, const Rational& c2 = 0) {
  Poly_t p;
  p.c = {c0, c1, c2};
  return p;
}

// An affine function a0 + ax x + ay y and products of two of them as conic coefficients.
struct Affine {
  Rational a0, ax, ay;
};
Conic product(const Affine& A, const Affine& B) {
  return {A.ax * B.ax, A.ay * B.ay, A.ax * B.ay + A.ay * B.ax, A.a0 * B.ax + A.ax * B.a0, A.a0 * B.ay + A.ay * B.a0,
          A.a0 * B.a0};
}
Conic& accumulate(Conic& acc, const Rational& k, const Conic& c) {
  for (int i = 0; i < 6; ++i) acc[i] += k * c[i];
  return acc;
}

// Integer coefficients without a common factor, first non-zero one positive.
Conic primitive(Conic c) {
  CGAL::Gmpz l = 1;
  for (const Rational& x : c)
    if (x != 0) l = l / CGAL::gcd(l, x.denominator()) * x.denominator();
  CGAL::Gmpz g = 0;
  for (Rational& x : c) {
    x *= Rational(l);
    g = CGAL::gcd(g, CGAL::abs(x.numerator()));
  }
  int sign = 0;
  for (const Rational& x : c)
    if (sign == 0 && x != 0) sign = x > 0 ? 1 : -1;
  for (Rational& x : c) x = x / Rational(g) * sign;
  return c;
}

// A curve given in local coordinates (u, v): parametrisation (U/W0, V/W0) and implicit equation;
// placed in the plane by world = M (u, v) + b with a rational M (det != 0).
struct Local_curve {
  Poly_t U, V, W;
  Conic conic;  // in (u, v)
};
struct Placement {
  Rational m00 = 1, m01 = 0, m10 = 0, m11 = 1, bx = 0, by = 0;
};
Placement rotation(const Rational& c, const Rational& s, const Rational& bx = 0, const Rational& by = 0) {
  Placement p;
  p.m00 = c;
  p.m01 = -s;
  p.m10 = s;
  p.m11 = c;
  p.bx = bx;
  p.by = by;
  return p;
}

Trace placed_trace(const Local_curve& lc, const Placement& p, const Rational& t0, const Rational& t1) {
  Trace tr;
  for (int i = 0; i < 3; ++i) {
    tr.X.c[i] = p.m00 * lc.U.c[i] + p.m01 * lc.V.c[i] + p.bx * lc.W.c[i];
    tr.Y.c[i] = p.m10 * lc.U.c[i] + p.m11 * lc.V.c[i] + p.by * lc.W.c[i];
    tr.W.c[i] = lc.W.c[i];
  }
  // Implicit equation: (u, v) = M^-1 ((x, y) - b), substituted into the local conic.
  const Rational det = p.m00 * p.m11 - p.m01 * p.m10;
  const Rational i00 = p.m11 / det, i01 = -p.m01 / det, i10 = -p.m10 / det, i11 = p.m00 / det;
  const Affine u{-(i00 * p.bx + i01 * p.by), i00, i01}, v{-(i10 * p.bx + i11 * p.by), i10, i11};
  const Affine one{Rational(1), Rational(0), Rational(0)};
  Conic c{};
  for (auto& x : c) x = 0;
  accumulate(c, lc.conic[0], product(u, u));
  accumulate(c, lc.conic[1], product(v, v));
  accumulate(c, lc.conic[2], product(u, v));
  accumulate(c, lc.conic[3], product(u, one));
  accumulate(c, lc.conic[4], product(v, one));
  accumulate(c, lc.conic[5], product(one, one));
  tr.conic = primitive(c);
  tr.linear = tr.conic[0] == 0 && tr.conic[1] == 0 && tr.conic[2] == 0;
  tr.t0 = t0;
  tr.t1 = t1;
  tr.family = {};
  return tr;
}

// (t, k / t): u v = k.
Local_curve hyperbola(const Rational& k) { return {poly(0, 0, 1), poly(k), poly(0, 1), {0, 0, 1, 0, 0, -k}}; }
// (a (1 - t^2), 2 b t) / (1 + t^2) (mirror = -1: u negated): u^2 / a^2 + v^2 / b^2 = 1.
Local_curve ellipse(const Rational& a, const Rational& b, int mirror) {
  return {poly(mirror * a, 0, -mirror * a), poly(0, 2 * b), poly(1, 0, 1),
          {1 / (a * a), 1 / (b * b), 0, 0, 0, Rational(-1)}};
}
// (t, t^2 / (2 k)): u^2 = 2 k v.
Local_curve parabola(const Rational& k) { return {poly(0, 1), poly(0, 0, 1 / (2 * k)), poly(1), {1, 0, 0, 0, -2 * k, 0}}; }
// (t, 0): v = 0.
Local_curve axis() { return {poly(0, 1), poly(0), poly(1), {0, 0, 0, 0, 1, 0}}; }

// A trace given directly (lines through infinity or the like).
Trace direct_trace(const Poly_t& X, const Poly_t& Y, const Poly_t& W, const Conic& c, const Rational& t0, const Rational& t1) {
  Trace tr;
  tr.X = X;
  tr.Y = Y;
  tr.W = W;
  tr.conic = primitive(c);
  tr.linear = tr.conic[0] == 0 && tr.conic[1] == 0 && tr.conic[2] == 0;
  tr.t0 = t0;
  tr.t1 = t1;
  return tr;
}

std::string conic_str(const Conic& c) {
  std::ostringstream os;
  for (int i = 0; i < 6; ++i) os << (i ? ", " : "(") << c[i];
  os << ")";
  return os.str();
}

// The conic vanishes at many rational points of the parametrisation (a wrong hand derivation of
// any curve below fails here, before it could mislead the arrangement checks).
void expect_on_curve(const Trace& tr, const std::string& what) {
  int n = 0;
  for (int k = -40; k <= 40; ++k) {
    const Rational t = tr.t0 + (tr.t1 - tr.t0) * Rational(k + 40, 80) + Rational(1, 977);
    const Rational w = tr.W(t);
    if (w == 0) continue;
    ++n;
    ASSERT_EQ(F(tr.conic, tr.X(t) / w, tr.Y(t) / w), 0) << what << " " << conic_str(tr.conic) << " at t = " << t;
  }
  ASSERT_GT(n, 70) << what;
}

const Window window3{Rational(-3), Rational(-3), Rational(3), Rational(3)};

// The test scene. Each entry: a trace and the index of its curve (overlapping traces share one).
struct Curve_set {
  std::vector<Trace> traces;
  std::vector<Conic> curves;  // distinct curves, each fully covered inside the window
};

// Rotated hyperbola of the task: rotation by (3/5, 4/5) of (t, 1/t).
Trace rotated_hyperbola() { return placed_trace(hyperbola(1), rotation(Rational(3, 5), Rational(4, 5)), -5, 5); }

Curve_set scene() {
  Curve_set s;
  // Coverage inside [-3, 3]^2 (argued per curve; |world| > 3 sqrt 2 > 4.25 means outside):
  // rotated hyperbola u v = 1: |t| > 5 gives |y| = |4t + 3/t| / 5 > 3.8.
  s.traces.push_back(rotated_hyperbola());
  // Ellipse, semi-axes 2 and 1, rotated by (12/13, 5/13), centred at (1/2, -1/3): inside the
  // window; t in [-2, 2] covers the angles |theta| <= 126.9 degrees, its mirror image the rest.
  const Placement pe = rotation(Rational(12, 13), Rational(5, 13), Rational(1, 2), Rational(-1, 3));
  s.traces.push_back(placed_trace(ellipse(2, 1, 1), pe, -2, 2));
  s.traces.push_back(placed_trace(ellipse(2, 1, -1), pe, -2, 2));
  // Parabola u^2 = 2 v rotated by (4/5, -3/5), vertex (1/4, -1): |t| > 5 gives |local| >= 12.5.
  s.traces.push_back(placed_trace(parabola(1), rotation(Rational(4, 5), Rational(-3, 5), Rational(1, 4), -1), -5, 5));
  // Translated hyperbola (x - 1/2)(y + 1/3) = 2 through infinity at t = 0: |t| > 6 gives |x| > 5.5.
  s.traces.push_back(placed_trace(hyperbola(2), rotation(1, 0, Rational(1, 2), Rational(-1, 3)), -6, 6));
  // Rotated hyperbola u v = -1/2, rotation (5/13, 12/13), shifted by (-1/5, 1/7): |t| > 7 gives
  // |local| > 7.
  s.traces.push_back(placed_trace(hyperbola(Rational(-1, 2)), rotation(Rational(5, 13), Rational(12, 13), Rational(-1, 5), Rational(1, 7)), -7, 7));
  // Lines: 3x - 8y + 4 = 0 from (-4, -1) to (4, 2).
  s.traces.push_back(direct_trace(poly(-4, 8), poly(-1, 3), poly(1), {0, 0, 0, 3, -8, 4}, 0, 1));
  // 3x - 10y - 17 = 0 through infinity at t = 1/2; t outside [-20, 20] maps near (4, -1/2).
  s.traces.push_back(direct_trace(poly(1, 8), poly(2, -1), poly(-1, 2), {0, 0, 0, 3, -10, -17}, -20, 20));
  // The vertical line x = 1/3.
  s.traces.push_back(direct_trace(poly(Rational(1, 3)), poly(0, 1), poly(1), {0, 0, 0, 3, 0, -1}, -4, 4));
  // A line through the rotated axis: the u axis rotated by (8/17, 15/17) shifted by (0, 1/2).
  s.traces.push_back(placed_trace(axis(), rotation(Rational(8, 17), Rational(15, 17), 0, Rational(1, 2)), -5, 5));
  for (const Trace& tr : s.traces)
    if (std::find(s.curves.begin(), s.curves.end(), tr.conic) == s.curves.end()) s.curves.push_back(tr.conic);
  return s;
}

int mask(const std::vector<Conic>& curves, const Rational& x, const Rational& y) {
  int m = 0;
  for (std::size_t i = 0; i < curves.size(); ++i)
    if (F(curves[i], x, y) > 0) m |= 1 << i;
  return m;
}
bool on_some_curve(const std::vector<Conic>& curves, const Rational& x, const Rational& y) {
  for (const Conic& c : curves)
    if (F(c, x, y) == 0) return true;
  return false;
}


// labels_at against the direct bitmask at n random generic points: the number of disagreements
// (the first few reported when `report`), and the labels seen.
int count_wrong_labels(const Plane_arrangement& arr, const std::vector<Conic>& curves, int n, std::mt19937& rng,
                       const std::string& what, bool report, std::set<int>* seen = nullptr) {
  std::vector<std::pair<Rational, Rational>> pts;
  for (const auto& p : random_points(arr.window(), n, rng))
    if (!on_some_curve(curves, p.first, p.second)) pts.push_back(p);
  const std::vector<int> got = arr.labels_at(pts);
  int wrong = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int want = mask(curves, pts[i].first, pts[i].second);
    if (seen) seen->insert(want);
    if (got[i] != want && ++wrong <= 5 && report)
      ADD_FAILURE() << what << ": label at (" << to_double(pts[i].first) << ", " << to_double(pts[i].second)
                    << ") is " << got[i] << ", the signs give " << want;
  }
  EXPECT_GT(pts.size(), static_cast<std::size_t>(n) * 9 / 10) << what;
  return wrong;
}
std::set<int> expect_labels_agree(const Plane_arrangement& arr, const std::vector<Conic>& curves, int n,
                                  std::mt19937& rng, const std::string& what) {
  std::set<int> seen;
  const int wrong = count_wrong_labels(arr, curves, n, rng, what, true, &seen);
  EXPECT_EQ(wrong, 0) << what << ": " << wrong << " of about " << n << " points have a wrong label";
  return seen;
}

double shoelace(const Ring_2& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto& p = r[i];
    const auto& q = r[(i + 1) % r.size()];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a / 2;
}

double window_area(const Window& w) { return to_double((w.x1 - w.x0) * (w.y1 - w.y0)); }

// faces(tol): the rings tile the window (outer counter-clockwise, holes clockwise).
void expect_faces_tile(const Plane_arrangement& arr, double tol, const std::string& what) {
  const auto faces = arr.faces(tol);
  ASSERT_FALSE(faces.empty()) << what;
  double total = 0;
  for (const auto& [label, rings] : faces) {
    EXPECT_GE(label, 0) << what;
    ASSERT_FALSE(rings.empty()) << what;
    for (std::size_t i = 0; i < rings.size(); ++i) {
      const double a = shoelace(rings[i]);
      if (i == 0) EXPECT_GT(a, 0) << what << ": outer ring not counter-clockwise";
      else EXPECT_LT(a, 0) << what << ": hole not clockwise";
      total += a;
    }
  }
  const double W = window_area(arr.window());
  EXPECT_NEAR(total, W, 1e-6 * W) << what << ": the faces' areas do not add up to the window's";
}

Rational parse(const std::string& s) { return parse_rational(s); }
Rational eval_poly(const std::vector<std::string>& p, const Rational& x) {
  Rational v = 0;
  for (std::size_t i = p.size(); i-- > 0;) v = v * x + parse(p[i]);
  return v;
}
double eval_poly_d(const std::vector<std::string>& p, double x, double& scale) {
  double v = 0;
  scale = 0;
  for (std::size_t i = p.size(); i-- > 0;) {
    const double c = to_double(parse(p[i]));
    v = v * x + c;
    scale = scale * std::abs(x) + std::abs(c);
  }
  return v;
}

void expect_exact_coordinate(const Exact_coordinate& e, double polyline_value, const std::string& what) {
  EXPECT_NEAR(e.approx, polyline_value, 1e-9) << what;
  ASSERT_GE(e.polynomial.size(), 2u) << what;
  const Rational lo = parse(e.lo), hi = parse(e.hi);
  EXPECT_LE(lo, hi) << what;
  EXPECT_LE(to_double(lo), e.approx + 1e-12 * (1 + std::abs(e.approx))) << what;
  EXPECT_GE(to_double(hi), e.approx - 1e-12 * (1 + std::abs(e.approx))) << what;
  double scale = 0;
  const double v = eval_poly_d(e.polynomial, e.approx, scale);
  EXPECT_LE(std::abs(v), 1e-9 * scale) << what << ": approx is not a root of the polynomial";
  // The isolating interval holds a root: exactly a root when it is a point, else a sign change
  // (or an even-multiplicity root, then the value is small at both ends).
  if (lo == hi) EXPECT_EQ(eval_poly(e.polynomial, lo), 0) << what;
  else {
    const Rational a = eval_poly(e.polynomial, lo), b = eval_poly(e.polynomial, hi);
    EXPECT_TRUE(a * b <= 0) << what << ": no sign change of the polynomial on [" << e.lo << ", " << e.hi << "]";
  }
}

bool polyline_inside(const Polyline_2& pl, const Window& w) {
  for (const auto& p : pl)
    if (p[0] < to_double(w.x0) - 1e-9 || p[0] > to_double(w.x1) + 1e-9 || p[1] < to_double(w.y0) - 1e-9 ||
        p[1] > to_double(w.y1) + 1e-9)
      return false;
  return true;
}

// edges(tol): polylines on their curves, exact ends matching them, inside the window.
void expect_edges_good(const Plane_arrangement& arr, double tol, const std::string& what, bool check_window) {
  const Window& w = arr.window();
  const double size = std::max(to_double(w.x1 - w.x0), to_double(w.y1 - w.y0));
  const auto& curves = arr.curves();
  for (const Boundary_edge& e : arr.edges(tol)) {
    ASSERT_GE(e.curve, 0) << what;
    ASSERT_LT(e.curve, static_cast<int>(curves.size())) << what;
    const Curve_info& ci = curves[e.curve];
    EXPECT_FALSE(ci.window_side) << what;
    ASSERT_GE(e.polyline.size(), 2u) << what;
    for (const auto& p : e.polyline) {
      EXPECT_LT(dist_estimate(ci.conic, p[0], p[1]), 1e-9 * size) << what << ": polyline vertex (" << p[0] << ", " << p[1] << ") off its curve " << conic_str(ci.conic);
      if (check_window) {
        EXPECT_TRUE(p[0] >= to_double(w.x0) - 1e-9 && p[0] <= to_double(w.x1) + 1e-9 && p[1] >= to_double(w.y0) - 1e-9 &&
                    p[1] <= to_double(w.y1) + 1e-9)
            << what << ": polyline vertex (" << p[0] << ", " << p[1] << ") outside the window";
      }
    }
    for (std::size_t i = 0; i + 1 < e.polyline.size(); ++i) {
      const double mx = 0.5 * (e.polyline[i][0] + e.polyline[i + 1][0]), my = 0.5 * (e.polyline[i][1] + e.polyline[i + 1][1]);
      EXPECT_LE(dist_estimate(ci.conic, mx, my), tol) << what << ": polyline segment midpoint (" << mx << ", " << my << ") farther than tol from its curve";
    }
    expect_exact_coordinate(e.source[0], e.polyline.front()[0], what + " source x");
    expect_exact_coordinate(e.source[1], e.polyline.front()[1], what + " source y");
    expect_exact_coordinate(e.target[0], e.polyline.back()[0], what + " target x");
    expect_exact_coordinate(e.target[1], e.polyline.back()[1], what + " target y");
    EXPECT_LE(e.source[0].approx, e.target[0].approx) << what << ": source is not the left end";
  }
}

// The labels left and right of each edge equal the bitmask just beside its middle.
void expect_edge_sides(const Plane_arrangement& arr, const std::vector<Conic>& curves, const std::string& what) {
  int checked = 0, wrong = 0;
  for (const Boundary_edge& e : arr.edges(1e-4)) {
    const auto& pl = e.polyline;
    if (e.label_left == -1 && e.label_right == -1) continue;  // outside the window (see ArcLeavingTheWindow...)
    const std::size_t k = (pl.size() - 1) / 2;
    const double dx = pl[k + 1][0] - pl[k][0], dy = pl[k + 1][1] - pl[k][1], len = std::hypot(dx, dy);
    if (len < 1e-6) continue;
    double mx = 0.5 * (pl[k][0] + pl[k + 1][0]), my = 0.5 * (pl[k][1] + pl[k + 1][1]);
    // Onto the curve (Newton steps along the gradient), then just beside it.
    const Conic& c = arr.curves()[e.curve].conic;
    for (int it = 0; it < 4; ++it) {
      const auto g = gradd(c, mx, my);
      const double f = Fd(c, mx, my), g2 = g[0] * g[0] + g[1] * g[1];
      if (g2 == 0) break;
      mx -= f * g[0] / g2;
      my -= f * g[1] / g2;
    }
    const double d = std::min(1e-7, len * 1e-3);
    const Rational lx(mx - d * dy / len), ly(my + d * dx / len), rx(mx + d * dy / len), ry(my - d * dx / len);
    if (on_some_curve(curves, lx, ly) || on_some_curve(curves, rx, ry)) continue;
    ++checked;
    const int l = mask(curves, lx, ly), r = mask(curves, rx, ry);
    if ((l != e.label_left || r != e.label_right) && ++wrong <= 5)
      ADD_FAILURE() << what << ": edge of curve " << e.curve << " " << conic_str(c) << " from (" << pl.front()[0] << ", "
                    << pl.front()[1] << ") to (" << pl.back()[0] << ", " << pl.back()[1] << ") near (" << mx << ", " << my << ") has labels " << e.label_left << " / "
                    << e.label_right << ", the signs beside it give " << l << " / " << r;
  }
  EXPECT_EQ(wrong, 0) << what;
  EXPECT_GT(checked, 0) << what;
}

}  // namespace

TEST(ArrangementCurves, HandDerivedEquationsVanishOnTheParametrisations) {
  // The task's rotated hyperbola: X = (3 t^2 - 4) / 5, Y = (4 t^2 + 3) / 5, W = t, on
  // -12 x^2 + 12 y^2 - 7 xy - 25 = 0 (by hand: u = (3x + 4y) / 5, v = (-4x + 3y) / 5, u v = 1).
  const Trace h = rotated_hyperbola();
  EXPECT_EQ(h.X.c[0], Rational(-4, 5));
  EXPECT_EQ(h.X.c[2], Rational(3, 5));
  EXPECT_EQ(h.Y.c[0], Rational(3, 5));
  EXPECT_EQ(h.Y.c[2], Rational(4, 5));
  EXPECT_EQ(h.W.c[1], Rational(1));
  const Conic by_hand = primitive({-12, 12, -7, 0, 0, -25});
  EXPECT_EQ(h.conic, by_hand) << conic_str(h.conic);
  // The ellipse by hand: (12x + 5y)^2 / 4 + (-5x + 12y)^2 = 169 before the translation.
  const Trace e = placed_trace(ellipse(2, 1, 1), rotation(Rational(12, 13), Rational(5, 13)), -2, 2);
  EXPECT_EQ(e.conic, primitive({Rational(144, 4) + 25, Rational(25, 4) + 144, Rational(120, 4) - 120, 0, 0, -169}));
  const Curve_set s = scene();
  for (std::size_t i = 0; i < s.traces.size(); ++i) expect_on_curve(s.traces[i], "trace " + std::to_string(i));
  EXPECT_EQ(s.curves.size(), s.traces.size() - 1);  // the two ellipse traces share one curve
}

TEST(Arrangements, LabelsOfFullyCoveredCurvesAreTheExactSignPatterns) {
  const Curve_set s = scene();
  Plane_arrangement arr(window3);
  arr.insert_traces(s.traces);
  // Curve bookkeeping: four window sides, then one entry per trace.
  const auto& cs = arr.curves();
  int sides = 0;
  std::set<int> traces;
  for (const Curve_info& c : cs) {
    if (c.window_side) {
      ++sides;
      continue;
    }
    ASSERT_GE(c.trace, 0);
    ASSERT_LT(c.trace, static_cast<int>(s.traces.size()));
    EXPECT_EQ(c.conic, s.traces[c.trace].conic);
    EXPECT_EQ(c.linear, s.traces[c.trace].linear);
    traces.insert(c.trace);
  }
  EXPECT_EQ(sides, 4);
  EXPECT_EQ(traces.size(), s.traces.size());
  arr.label_faces([&](const Rational& x, const Rational& y) { return mask(s.curves, x, y); });
  const Arrangement_stats st = arr.stats();
  std::cout << "[ arrangement ] " << st.vertices << " vertices, " << st.edges << " edges, " << st.faces << " faces, "
            << st.curves << " pieces\n";
  std::mt19937 rng(7);
  const std::set<int> seen = expect_labels_agree(arr, s.curves, 2000, rng, "all curves");
  EXPECT_GT(seen.size(), 20u);  // many sign cells actually sampled
  // Points exactly on a curve (rational trace points inside the window) are on an edge or a
  // vertex; points outside the window are outside.
  std::vector<std::pair<Rational, Rational>> on, out;
  for (const Trace& tr : s.traces)
    for (int k = 1; k < 40; ++k) {
      const auto p = trace_point(tr, tr.t0 + (tr.t1 - tr.t0) * Rational(k, 40) + Rational(1, 101));
      if (!p) continue;
      if (window3.x0 < p->first && p->first < window3.x1 && window3.y0 < p->second && p->second < window3.y1)
        on.push_back(*p);
    }
  out = {{Rational(-4), Rational(0)}, {Rational(0), Rational(7, 2)}, {Rational(10), Rational(-10)}};
  ASSERT_GT(on.size(), 50u);
  for (int l : arr.labels_at(on)) EXPECT_EQ(l, -2);
  for (int l : arr.labels_at(out)) EXPECT_EQ(l, -1);
  expect_edge_sides(arr, s.curves, "all curves");
}

TEST(Arrangements, TheLabelCheckDetectsAMissingBranch) {
  // Negative control: the rotated hyperbola with only its branch t > 0 inserted (as a wrong
  // arrangement would have it) must give wrong labels near the missing branch.
  Curve_set s = scene();
  s.traces[0] = placed_trace(hyperbola(1), rotation(Rational(3, 5), Rational(4, 5)), Rational(1, 100), 5);
  Plane_arrangement arr(window3);
  arr.insert_traces(s.traces);
  arr.label_faces([&](const Rational& x, const Rational& y) { return mask(s.curves, x, y); });
  std::mt19937 rng(7);
  EXPECT_GT(count_wrong_labels(arr, s.curves, 2000, rng, "missing branch", false), 20);
}

TEST(Arrangements, InsertEdgesOfCarriesTheKeptBoundaries) {
  const Curve_set s = scene();
  const auto label = [&](const Rational& x, const Rational& y) { return mask(s.curves, x, y); };
  Plane_arrangement arr(window3);
  arr.insert_traces(s.traces);
  arr.label_faces(label);
  arr.remove_unlabelled_edges();
  Plane_arrangement map(window3);
  map.insert_edges_of(arr);
  map.label_faces(label);
  EXPECT_EQ(map.remove_unlabelled_edges(), 0u);
  // The same boundary: edges may be joined where a vertex of degree 2 no longer separates
  // different curve data, so compare the total length rather than the edge count.
  EXPECT_LE(map.edges(1e-3).size(), arr.edges(1e-3).size());
  const auto length = [](const std::vector<Boundary_edge>& es) {
    double l = 0;
    for (const Boundary_edge& e : es)
      for (std::size_t k = 0; k + 1 < e.polyline.size(); ++k)
        l += std::hypot(e.polyline[k + 1][0] - e.polyline[k][0], e.polyline[k + 1][1] - e.polyline[k][1]);
    return l;
  };
  EXPECT_NEAR(length(map.edges(1e-6)), length(arr.edges(1e-6)), 1e-4);
  EXPECT_EQ(map.faces(1e-3).size(), arr.faces(1e-3).size());
  std::mt19937 rng(13);
  expect_labels_agree(map, s.curves, 1000, rng, "insert_edges_of");
  expect_edge_sides(map, s.curves, "insert_edges_of");
  // The copied curves keep their equations.
  for (const Boundary_edge& e : map.edges(1e-3))
    EXPECT_TRUE(std::find(s.curves.begin(), s.curves.end(), map.curves()[e.curve].conic) != s.curves.end());
}

TEST(Arrangements, EveryEdgeOfCrossingFullyCoveredCurvesSeparatesLabels) {
  const Curve_set s = scene();
  Plane_arrangement arr(window3);
  arr.insert_traces(s.traces);
  arr.label_faces([&](const Rational& x, const Rational& y) { return mask(s.curves, x, y); });
  const auto before = arr.edges(1e-3);
  // Edges inside the window separate different labels; edges outside it (both sides -1) are
  // the only ones the removal may take (they should not exist at all: ArcLeavingTheWindow...).
  std::size_t outside = 0;
  for (const Boundary_edge& e : before) {
    if (e.label_left == -1 && e.label_right == -1) {
      ++outside;
      // Only the stubs left beyond a window side (the outward rounding of an irrational
      // crossing) are unlabelled: every point is outside or within 1e-9 of the window's edge.
      for (const auto& q : e.polyline) {
        const double x = q[0], y = q[1];
        const bool in = x > -3 && x < 3 && y > -3 && y < 3;
        const double d = std::min({std::abs(x + 3), std::abs(x - 3), std::abs(y + 3), std::abs(y - 3)});
        EXPECT_TRUE(!in || d < 1e-9) << "an edge inside the window has no label, near (" << x << ", " << y << ")";
      }
      continue;
    }
    EXPECT_GE(e.label_left, 0);
    EXPECT_GE(e.label_right, 0);
    EXPECT_NE(e.label_left, e.label_right) << "edge near (" << e.polyline.front()[0] << ", " << e.polyline.front()[1]
                                           << ") separates two equal labels";
  }
  const std::size_t n_inside = before.size() - outside;
  const std::size_t n_faces = arr.faces(1e-3).size();
  const std::size_t removed = arr.remove_unlabelled_edges();
  EXPECT_EQ(removed, outside) << "fully covered curves: every edge inside the window separates different signs";
  const auto after = arr.edges(1e-3);
  EXPECT_EQ(after.size(), n_inside);
  for (const Boundary_edge& e : after) {
    EXPECT_TRUE(polyline_inside(e.polyline, window3));
    EXPECT_TRUE(e.label_left >= 0 && e.label_right >= 0 && e.label_left != e.label_right);
  }
  std::mt19937 rng(11);
  expect_labels_agree(arr, s.curves, 1000, rng, "after remove_unlabelled_edges");

  // An extra trace duplicating a part of the rotated hyperbola (an overlap) changes nothing.
  Curve_set s2 = s;
  s2.traces.push_back(placed_trace(hyperbola(1), rotation(Rational(3, 5), Rational(4, 5)), Rational(1, 3), 2));
  s2.traces.push_back(placed_trace(ellipse(2, 1, 1), rotation(Rational(12, 13), Rational(5, 13), Rational(1, 2), Rational(-1, 3)), Rational(-1, 2), Rational(1, 2)));
  Plane_arrangement arr2(window3);
  arr2.insert_traces(s2.traces);
  arr2.label_faces([&](const Rational& x, const Rational& y) { return mask(s.curves, x, y); });
  EXPECT_EQ(arr2.faces(1e-3).size(), n_faces);
  arr2.remove_unlabelled_edges();
  // The overlapping traces' end points may split edges (degree-2 vertices): compare the total
  // length of the kept curves instead of the number of edges.
  const auto length = [](const std::vector<Boundary_edge>& es) {
    double l = 0;
    for (const Boundary_edge& e : es)
      for (std::size_t i = 0; i + 1 < e.polyline.size(); ++i)
        l += std::hypot(e.polyline[i + 1][0] - e.polyline[i][0], e.polyline[i + 1][1] - e.polyline[i][1]);
    return l;
  };
  EXPECT_GE(arr2.edges(1e-3).size(), n_inside);
  EXPECT_NEAR(length(arr2.edges(1e-6)), length(arr.edges(1e-6)), 1e-6);
  for (const Boundary_edge& e : arr2.edges(1e-3)) EXPECT_NE(e.label_left, e.label_right);
  expect_edge_sides(arr2, s.curves, "with overlapping traces");
  expect_labels_agree(arr2, s.curves, 1000, rng, "with overlapping traces");
}

TEST(Arrangements, DanglingPieceIsRemovedByAConstantLabel) {
  // Only t in [1/2, 2] of the rotated hyperbola: a piece with both ends inside the window.
  Trace tr = placed_trace(hyperbola(1), rotation(Rational(3, 5), Rational(4, 5)), Rational(1, 2), 2);
  for (const Rational& t : {tr.t0, tr.t1}) {
    const auto p = trace_point(tr, t);
    ASSERT_TRUE(window3.x0 < p->first && p->first < window3.x1 && window3.y0 < p->second && p->second < window3.y1);
  }
  for (int variant = 0; variant < 2; ++variant) {
    Plane_arrangement arr(window3);
    arr.insert_traces({tr});
    EXPECT_GT(arr.edges(1e-3).size(), 0u);
    if (variant == 0) arr.label_faces([](const Rational&, const Rational&) { return 0; });
    else arr.label_faces([&](const Rational& x, const Rational& y) { return F(tr.conic, x, y) > 0 ? 1 : 0; });
    const std::size_t n = arr.edges(1e-3).size();
    EXPECT_EQ(arr.remove_unlabelled_edges(), n);
    EXPECT_TRUE(arr.edges(1e-3).empty());
    const auto faces = arr.faces(1e-3);
    ASSERT_EQ(faces.size(), 1u);
    ASSERT_EQ(faces[0].second.size(), 1u);
    const Ring_2& ring = faces[0].second[0];
    EXPECT_NEAR(shoelace(ring), 36.0, 1e-9);
    for (const auto& p : ring)
      EXPECT_TRUE(std::abs(std::abs(p[0]) - 3) < 1e-12 || std::abs(std::abs(p[1]) - 3) < 1e-12)
          << "ring vertex (" << p[0] << ", " << p[1] << ") not on the window's boundary";
    const std::vector<int> l = arr.labels_at({{Rational(0), Rational(0)}, {Rational(1), Rational(1, 3)}});
    EXPECT_EQ(l[0], l[1]);
  }
}

TEST(Arrangements, FacesTileTheWindowWithOrientedRings) {
  const Curve_set s = scene();
  for (double tol : {1e-2, 1e-4}) {
    Plane_arrangement arr(window3);
    arr.insert_traces(s.traces);
    arr.label_faces([&](const Rational& x, const Rational& y) { return mask(s.curves, x, y); });
    expect_faces_tile(arr, tol, "all curves, tol " + std::to_string(tol));
  }
  // The ellipse alone: the window face has the ellipse as a hole. Areas: ellipse pi a b = 2 pi.
  Plane_arrangement arr(window3);
  arr.insert_traces({s.traces[1], s.traces[2]});
  const Conic ec = s.traces[1].conic;
  arr.label_faces([&](const Rational& x, const Rational& y) { return F(ec, x, y) > 0 ? 1 : 0; });
  const double tol = 1e-5;
  expect_faces_tile(arr, tol, "ellipse");
  const auto faces = arr.faces(tol);
  ASSERT_EQ(faces.size(), 2u);
  double inside = 0, outside = 0;
  int holes = 0;
  for (const auto& [label, rings] : faces) {
    double a = 0;
    for (const Ring_2& r : rings) a += shoelace(r);
    holes += static_cast<int>(rings.size()) - 1;
    (label == 0 ? inside : outside) += a;  // the conic is negative inside (x^2 coefficient > 0)
  }
  EXPECT_EQ(holes, 1);
  const double pi = std::acos(-1.0);
  // Polylines within tol of the curve: the area error is at most about tol times the perimeter.
  EXPECT_NEAR(inside, 2 * pi, 20 * tol);
  EXPECT_NEAR(outside, 36 - 2 * pi, 20 * tol);
}

TEST(Arrangements, EdgePolylinesFollowTheirExactCurves) {
  const Curve_set s = scene();
  for (double tol : {1e-2, 1e-5}) {
    Plane_arrangement arr(window3);
    arr.insert_traces(s.traces);
    expect_edges_good(arr, tol, "before labelling, tol " + std::to_string(tol), false);
    arr.label_faces([&](const Rational& x, const Rational& y) { return mask(s.curves, x, y); });
    arr.remove_unlabelled_edges();
    expect_edges_good(arr, tol, "after removal, tol " + std::to_string(tol), true);
  }
}

TEST(Arrangements, ArcLeavingTheWindowIsClippedToIt) {
  // t in [1/10, 4]: P(1/10) = (-7.94, 2.5...) and P(4) = (2.2, 3.35) are outside the window and
  // the arc crosses the window sides at irrational parameters.
  const Trace tr = placed_trace(hyperbola(1), rotation(Rational(3, 5), Rational(4, 5)), Rational(1, 10), 4);
  for (const Rational& t : {tr.t0, tr.t1}) {
    const auto p = trace_point(tr, t);
    ASSERT_FALSE(window3.contains(p->first, p->second));
  }
  Plane_arrangement arr(window3);
  arr.insert_traces({tr});
  const auto edges = arr.edges(1e-4);
  ASSERT_FALSE(edges.empty());
  for (const Boundary_edge& e : edges)
    EXPECT_TRUE(polyline_inside(e.polyline, window3))
        << "insert_traces left an edge outside the window, from (" << e.polyline.front()[0] << ", "
        << e.polyline.front()[1] << ") to (" << e.polyline.back()[0] << ", " << e.polyline.back()[1] << ")";
  // The in-window part separates two faces labelled by the curve's sign: after the removal the
  // kept edges are exactly inside the window and the labels are the signs.
  // Only the branch u > 0 of u v = 1 (u = (3x + 4y) / 5, v = (-4x + 3y) / 5) is in the
  // arrangement; the region beyond it is u > 0 and u v > 1.
  const auto beyond = [](const Rational& x, const Rational& y) {
    const Rational u = (3 * x + 4 * y) / 5, v = (-4 * x + 3 * y) / 5;
    return u > 0 && u * v > 1 ? 1 : 0;
  };
  arr.label_faces(beyond);
  arr.remove_unlabelled_edges();
  const auto kept = arr.edges(1e-4);
  ASSERT_FALSE(kept.empty());
  for (const Boundary_edge& e : kept) EXPECT_TRUE(polyline_inside(e.polyline, window3)) << "a kept edge outside the window";
  std::mt19937 rng(3);
  int wrong = 0, n = 0;
  std::vector<std::pair<Rational, Rational>> pts;
  for (const auto& p : random_points(window3, 500, rng))
    if (F(tr.conic, p.first, p.second) != 0) pts.push_back(p);
  const std::vector<int> got = arr.labels_at(pts);
  for (std::size_t i = 0; i < pts.size(); ++i, ++n)
    if (got[i] != beyond(pts[i].first, pts[i].second)) ++wrong;
  EXPECT_EQ(wrong, 0) << wrong << " of " << n << " labels wrong";
  EXPECT_EQ(arr.faces(1e-4).size(), 2u);
  expect_faces_tile(arr, 1e-4, "clipped arc");
}

TEST(Arrangements, StatsAndEdgesCountOnlyWhatIsInsideTheWindow) {
  // arrangements.h: the map holds "the x-monotone pieces, inside the window, of traces";
  // stats().faces counts "faces inside the window". Checked on the full test scene after
  // insertion (what shadows.cpp reports as the arrangements' complexity) and after labelling.
  const Curve_set s = scene();
  Plane_arrangement arr(window3);
  arr.insert_traces(s.traces);
  arr.label_faces([&](const Rational& x, const Rational& y) { return mask(s.curves, x, y); });
  EXPECT_EQ(arr.stats().faces, arr.faces(1e-3).size()) << "stats().faces counts faces outside the window";
  std::size_t outside = 0;
  for (const Boundary_edge& e : arr.edges(1e-3))
    if (!polyline_inside(e.polyline, window3)) ++outside;
  EXPECT_EQ(outside, 0u) << "insert_traces left " << outside << " of " << arr.edges(1e-3).size()
                         << " edges outside the window (stubs beyond the window sides, removed only by "
                            "remove_unlabelled_edges; they inflate stats() and edges() before the filter)";
}

TEST(Arrangements, TwentyRotatedHyperbolas) {
  // u v = k_i rotated by Pythagorean angles and shifted by |b| <= 1: t in [-8, 8] covers the
  // window part (|t| > 8 gives |u| > 8, |world| > 7).
  const int triples[20][3] = {{3, 4, 5},    {5, 12, 13},  {8, 15, 17},  {7, 24, 25},  {20, 21, 29},
                              {12, 35, 37}, {9, 40, 41},  {28, 45, 53}, {11, 60, 61}, {33, 56, 65},
                              {16, 63, 65}, {48, 55, 73}, {13, 84, 85}, {36, 77, 85}, {39, 80, 89},
                              {65, 72, 97}, {4, 3, 5},    {12, 5, 13},  {15, 8, 17},  {24, 7, 25}};
  std::vector<Trace> traces;
  std::vector<Conic> curves;
  for (int i = 0; i < 20; ++i) {
    const Rational c(triples[i][0], triples[i][2]), sn(i % 2 ? -triples[i][1] : triples[i][1], triples[i][2]);
    const Rational k = Rational(1 + i % 4, 2) * (i % 3 == 0 ? -1 : 1);
    const Rational bx(((i * 7) % 11) - 5, 7), by(((i * 5) % 9) - 4, 6);
    traces.push_back(placed_trace(hyperbola(k), rotation(c, sn, bx, by), -8, 8));
    ASSERT_TRUE(std::find(curves.begin(), curves.end(), traces.back().conic) == curves.end());
    curves.push_back(traces.back().conic);
    expect_on_curve(traces.back(), "hyperbola " + std::to_string(i));
  }
  const auto t0 = std::chrono::steady_clock::now();
  Plane_arrangement arr(window3);
  arr.insert_traces(traces);
  const auto t1 = std::chrono::steady_clock::now();
  arr.label_faces([&](const Rational& x, const Rational& y) { return mask(curves, x, y); });
  const auto t2 = std::chrono::steady_clock::now();
  const Arrangement_stats st = arr.stats();
  std::cout << "[ timing ] 20 rotated hyperbolas: insert " << std::chrono::duration<double>(t1 - t0).count()
            << " s, label " << std::chrono::duration<double>(t2 - t1).count() << " s; " << st.vertices
            << " vertices, " << st.edges << " edges, " << st.faces << " faces\n";
  std::mt19937 rng(5);
  expect_labels_agree(arr, curves, 1000, rng, "20 hyperbolas");
  std::size_t outside = 0;
  for (const Boundary_edge& e : arr.edges(1e300)) {
    if (e.label_left == -1 && e.label_right == -1) ++outside;
    else EXPECT_NE(e.label_left, e.label_right);
  }
  EXPECT_EQ(arr.remove_unlabelled_edges(), outside);
  expect_faces_tile(arr, 1e-3, "20 hyperbolas");
  expect_edge_sides(arr, curves, "20 hyperbolas");
}

TEST(Arrangements, KeptCurveCrossedByRemovedCurvesIsOneEdge) {
  // The rotated hyperbola's two branches are crossed by three lines; labelling by the sign of
  // the hyperbola alone removes the lines, and each branch's in-window part becomes one edge
  // again (the crossing vertices of degree 2 are merged away).
  Curve_set s = scene();
  const Conic hyper = s.curves[0];
  Plane_arrangement arr(window3);
  arr.insert_traces(s.traces);
  arr.label_faces([&](const Rational& x, const Rational& y) { return F(hyper, x, y) > 0 ? 1 : 0; });
  arr.remove_unlabelled_edges();
  const auto kept = arr.edges(1e-3);
  std::size_t on_hyperbola = 0;
  for (const Boundary_edge& e : kept) {
    EXPECT_EQ(arr.curves()[e.curve].conic, hyper) << "only the hyperbola separates the labels";
    ++on_hyperbola;
  }
  // Each branch's part in the window is one arc, cut only at its vertical tangent (x-monotone
  // edges): at most 2 edges per branch, against 10 or more before the merge (3 lines, the
  // ellipse, the parabola and the other hyperbolas cross it).
  EXPECT_GE(on_hyperbola, 2u);
  EXPECT_LE(on_hyperbola, 4u) << "crossings with the removed curves should have been merged away";
  std::mt19937 rng(5);
  for (const auto& p : random_points(window3, 500, rng)) {
    if (F(hyper, p.first, p.second) == 0) continue;
    EXPECT_EQ(arr.labels_at({p})[0], F(hyper, p.first, p.second) > 0 ? 1 : 0);
  }
}

// label_faces finds each face's sample point among the edges a Box_index reports (the edges whose
// boxes meet the vertical test segment), tried in edge order: on random arrangements of lines and
// conics, the sample points (and so the labels) must be exactly those of the search over every
// edge, and each must lie in its own face.
TEST(Arrangements, SampleSearchWithTheIndexEqualsTheSearchOverEveryEdge) {
  std::size_t faces = 0;
  for (int trial = 0; trial < 12; ++trial) {
    std::mt19937 rng(1000 + trial);
    const auto coord = [&]() { return Rational(static_cast<int>(rng() % 57) - 28, 7); };  // [-4, 4]
    std::vector<Trace> traces;
    const int lines = 4 + trial * 3;
    for (int i = 0; i < lines; ++i) {
      const Rational ax = coord(), ay = coord(), bx = coord(), by = coord();
      if (ax == bx && ay == by) continue;
      traces.push_back(direct_trace(poly(ax, bx - ax), poly(ay, by - ay), poly(1),
                                    {0, 0, 0, by - ay, ax - bx, (bx - ax) * ay - (by - ay) * ax}, 0, 1));
    }
    for (int i = 0; i < 2 + trial / 2; ++i) {
      const Rational c(3, 5), sn(i % 2 ? 4 : -4, 5);
      traces.push_back(placed_trace(ellipse(Rational(1 + i % 3, 2), Rational(1, 2 + i % 2), 1), rotation(c, sn, coord() / 2, coord() / 2), -3, 3));
      traces.push_back(placed_trace(hyperbola(Rational(i % 2 ? 1 : -1, 2 + i)), rotation(sn, c, coord() / 2, coord() / 2), -8, 8));
    }
    std::vector<std::pair<Rational, Rational>> with_index, with_all;
    std::vector<Plane_arrangement> arrs;
    for (int mode = 0; mode < 2; ++mode) {
      arrs.emplace_back(window3);
      Plane_arrangement& arr = arrs.back();
      arr.insert_traces(traces);
      detail::Arrangement_test_access::set_all_pairs_sample_search(arr, mode == 1);
      auto& points = mode == 0 ? with_index : with_all;
      arr.label_faces([&](const Rational& x, const Rational& y) {
        points.emplace_back(x, y);
        return static_cast<int>(points.size()) - 1;  // each face its own label
      });
    }
    ASSERT_EQ(with_index.size(), with_all.size()) << "trial " << trial;
    EXPECT_TRUE(with_index == with_all) << "trial " << trial << ": the sample points differ";
    // Each face's point lies in that face: its label is the point's rank.
    const std::vector<int> got = arrs[0].labels_at(with_all);
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], static_cast<int>(i)) << "trial " << trial << ", face " << i;
    faces += got.size();
  }
  EXPECT_GT(faces, 500u);
}

// Coincident segments of one line given in opposite directions (a degenerate scene's candidate
// curve and an eee trace that is a line, say: docs/design/degenerate-scenes.md 1.6) overlap:
// one edge per stretch, no zero-area face between two copies. Derived by hand: the pieces
// [-2, 1] (rightwards) and [-1, 2] (leftwards) of y = 0 and the vertical x = 0 cut the window
// [-3, 3]^2 into the vertices -2, -1, 0, 1, 2 on y = 0 and (0, +-3): edges [-2,-1], [-1,0], [0,1],
// [1,2] and two halves of x = 0, so 6 edges; faces: the window split in two by x = 0 (the
// horizontal pieces dangle), 2 faces.
TEST(Arrangements, OppositeCoincidentSegmentsOverlap) {
  const Conic line{0, 0, 0, 0, 1, 0};  // y = 0
  const Trace right = direct_trace(poly(0, 1), poly(0), poly(1), line, Rational(-2), Rational(1));
  const Trace left = direct_trace(poly(0, -1), poly(0), poly(1), line, Rational(-2), Rational(1));  // x = -t: [-1, 2]
  const Trace vertical = direct_trace(poly(0), poly(0, 1), poly(1), Conic{0, 0, 0, 1, 0, 0}, Rational(-5), Rational(5));
  Plane_arrangement arr(window3);
  arr.insert_traces({right, left, vertical});
  EXPECT_EQ(arr.edge_count(), 6u);
  arr.label_faces([](const Rational& x, const Rational&) { return x > 0 ? 1 : 0; });
  EXPECT_EQ(arr.faces(1e-3).size(), 2u);
  EXPECT_EQ(arr.remove_unlabelled_edges(), 4u) << "the four horizontal edges have equal labels on both sides";
  EXPECT_EQ(arr.edge_count(), 1u) << "the two halves of x = 0 merge";
}
