// The x-monotone curves of the arc traits (arc_traits.h) and the traits' predicates on them:
// construction, the point at a rational x, y at x, the order of two curves near a common point,
// intersections, merging. Supports and points are src/arc_traits.cpp; what both share,
// arc_detail.h.
#include "arc_traits.h"

#include "arc_detail.h"

#include "penumbra/error.h"
#include "penumbra/traces.h"

#include <CGAL/Polynomial.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace penumbra::arc {

namespace {

// The linear forms dF/dx = 2 r x + t y + u and dF/dy = t x + 2 s y + v as conic coefficients.
Conic d_dx(const Conic& F) { return {Rational(0), Rational(0), Rational(0), 2 * F[0], F[2], F[3]}; }
Conic d_dy(const Conic& F) { return {Rational(0), Rational(0), Rational(0), F[2], 2 * F[1], F[4]}; }
// Product of two linear forms (entries 3, 4, 5).
Conic product(const Conic& a, const Conic& b) {
  return {a[3] * b[3], a[4] * b[4], a[3] * b[4] + a[4] * b[3], a[3] * b[5] + a[5] * b[3], a[4] * b[5] + a[5] * b[4], a[5] * b[5]};
}
Conic minus(const Conic& a, const Conic& b) {
  Conic r;
  for (int i = 0; i < 6; ++i) r[i] = a[i] - b[i];
  return r;
}

int degree_of(const std::array<Rational, 3>& p) { return p[2] != 0 ? 2 : p[1] != 0 ? 1 : p[0] != 0 ? 0 : -1; }

}  // namespace

// ------------------------------------------------------------------------------------- curves

X_monotone_curve_2::X_monotone_curve_2(const Support_ptr& s, const Point_2& a, const Point_2& b, int branch)
    : s_(s), branch_(branch) {
  const int c = compare_xy(a, b);
  if (c == 0) throw Error(Error_kind::internal, "arc traits: a curve of length zero");
  left_ = c < 0 ? a : b;
  right_ = c < 0 ? b : a;
  vertical_ = s->linear && s->F[4] == 0;
  const auto l = left_.box(), r = right_.box();
  bbox_ = {IV(std::min(l[0].inf(), r[0].inf())), IV(std::max(l[0].sup(), r[0].sup())), IV(std::min(l[1].inf(), r[1].inf())),
           IV(std::max(l[1].sup(), r[1].sup()))};
  for (const auto& h : s->horizontal_tangents) {
    if (h[0].sup() < bbox_[0].inf() || h[0].inf() > bbox_[1].sup()) continue;
    bbox_[2] = IV(std::min(bbox_[2].inf(), h[1].inf()));
    bbox_[3] = IV(std::max(bbox_[3].sup(), h[1].sup()));
  }
}

Point_2 X_monotone_curve_2::point_at_x(const Rational& x) const {
  const Conic& F = s_->F;
  if (vertical_) throw Error(Error_kind::internal, "arc traits: point_at_x on a vertical curve");
  if (F[1] == 0) return Point_2(x, -(F[0] * x * x + F[3] * x + F[5]) / (F[2] * x + F[4]));
  const auto p = Point_2::on_branch(s_, x, branch_);
  if (!p) throw Error(Error_kind::internal, "arc traits: no point of the curve at this x");
  return *p;
}

namespace {

// F(q) = 0 is known without computation when q was built on an equal support.
int sign_of_support_at(const Point_2& q, const Support& s) {
  const Point_rep& r = q.rep();
  if (r.kind != 0 && r.s && same_support(*r.s, s)) return 0;
  for (const Support_ptr& o : r.on)
    if (same_support(*o, s)) return 0;
  return q.sign_at(s.F);
}

// The sign of (y of q) - (the curve's y at q's x), q strictly inside the curve's x-range.
int compare_y_inside(const Point_2& q, const X_monotone_curve_2& cv) {
  const Support& S = *cv.support();
  const int f = sign_of_support_at(q, S);
  if (S.F[1] == 0) return f * cv.branch();
  const int m = q.sign_at(d_dy(S.F));
  const int ss = sgn(S.F[1]);
  if (m != cv.branch()) return m == 0 ? -cv.branch() * ss : m * ss;
  return cv.branch() * f;
}

// The real common points of two different supports (all of them, unsorted).
std::vector<Point_2> support_intersections(const Support_ptr& a, const Support_ptr& b) {
  std::vector<Point_2> out;
  if (a->linear && b->linear) {
    const Conic &f = a->F, &g = b->F;
    const Rational det = f[3] * g[4] - g[3] * f[4];
    if (det == 0) return out;
    out.emplace_back((-f[5] * g[4] + g[5] * f[4]) / det, (-f[3] * g[5] + g[3] * f[5]) / det);
    return out;
  }
  // Parametrise a line if there is one (degree 2), else one of the conics (degree 4), chosen
  // independently of the argument order, so that a point found twice is P(tau) of one support
  // both times (equal points are then recognised by their parameters).
  const bool use_b = b->linear != a->linear ? b->linear : b->serial < a->serial;
  const Support_ptr& P = use_b ? b : a;
  const Support& O = use_b ? *a : *b;
  const Poly1 g = homogenised(*P, O.F);
  if (CGAL::is_zero(g)) {
    std::ostringstream os;
    os << "arc traits: one support contains the other:";
    for (const Rational& c : a->F) os << " " << c;
    os << " /";
    for (const Rational& c : b->F) os << " " << c;
    throw Error(Error_kind::internal, os.str());
  }
  for (const auto& [tau, m] : real_roots(g)) {
    (void)m;
    if (kernel().sign_at_1_object()(P->Wz, tau) == CGAL::ZERO) continue;  // at infinity
    out.push_back(Point_2::at_parameter(P, tau));
    out.back().mark_on(use_b ? a : b);
  }
  // P(infinity) is not any P(t): a finite point of the support when deg W is the top degree.
  const int dp = std::max({degree_of(P->X), degree_of(P->Y), degree_of(P->W)});
  if (dp >= 1 && degree_of(P->W) == dp) {
    const Rational x = P->X[dp] / P->W[dp], y = P->Y[dp] / P->W[dp];
    if (conic_value(O.F, x, y) == 0) out.emplace_back(x, y);
  }
  return out;
}

// Whether q, a point of cv's support, lies on cv; an equal end point replaces q.
bool on_curve(const X_monotone_curve_2& cv, Point_2& q) {
  if (cv.is_vertical()) {
    const int a = compare_y(q, cv.left()), b = compare_y(q, cv.right());
    if (a < 0 || b > 0) return false;
    if (a == 0) q = cv.left();
    else if (b == 0) q = cv.right();
    return true;
  }
  const int l = compare_x(q, cv.left());
  if (l < 0) return false;
  if (l == 0) {
    if (compare_y(q, cv.left()) != 0) return false;
    q = cv.left();
    return true;
  }
  const int r = compare_x(q, cv.right());
  if (r > 0) return false;
  if (r == 0) {
    if (compare_y(q, cv.right()) != 0) return false;
    q = cv.right();
    return true;
  }
  const Support& S = *cv.support();
  if (S.F[1] == 0) return true;
  return q.sign_at(d_dy(S.F)) == cv.branch();
}

bool boxes_overlap(const X_monotone_curve_2& a, const X_monotone_curve_2& b) {
  const auto &p = a.bbox(), &q = b.bbox();
  return !(p[1].sup() < q[0].inf() || q[1].sup() < p[0].inf() || p[3].sup() < q[2].inf() || q[3].sup() < p[2].inf());
}

// Whether two pieces of one support (same normalised equation Fn) lie on the same branch. The
// branch is the sign of dF/dy for the support's own F, and F = k Fn with k = F[first non-zero]:
// two supports of one curve can have opposite signs (a segment's equation depends on the order
// of the two points it was built from), so the branches are compared relative to Fn. Without
// this, two overlapping segments of one line built in opposite directions were taken for two
// branches of a conic: two edges around a zero-area face instead of an overlap.
bool same_branch(const X_monotone_curve_2& a, const X_monotone_curve_2& b) {
  if (a.support() == b.support()) return a.branch() == b.branch();
  const auto lead = [](const Support& s) {
    for (int i = 0; i < 6; ++i)
      if (s.F[i] != 0) return sgn(s.F[i]);
    return 1;
  };
  return a.branch() * lead(*a.support()) == b.branch() * lead(*b.support());
}

// Whether the curve rises from p (a vertical tangency point at one of its ends): its branch
// lies above the tangent point's midline.
bool rises(const X_monotone_curve_2& cv) { return cv.branch() * sgn(cv.support()->F[1]) > 0; }

// Order just right (dir = +1) or left (dir = -1) of p, from a sample at a rational x between p
// and the nearest of the curves' ends and of the supports' other common points on that side.
int compare_by_sample(const X_monotone_curve_2& a, const X_monotone_curve_2& b, const Point_2& p, int dir) {
  Point_2 bound = dir > 0 ? (compare_x(a.right(), b.right()) <= 0 ? a.right() : b.right())
                          : (compare_x(a.left(), b.left()) >= 0 ? a.left() : b.left());
  for (const Point_2& q : support_intersections(a.support(), b.support())) {
    const int s = compare_x(q, p);
    if (s == dir && compare_x(q, bound) == -dir) bound = q;
  }
  const Rational x = dir > 0 ? rational_between_x(p, bound) : rational_between_x(bound, p);
  return compare_y_inside(a.point_at_x(x), b);
}

int compare_near(const X_monotone_curve_2& a, const X_monotone_curve_2& b, const Point_2& p, int dir) {
  if (a.is_vertical() && b.is_vertical()) return 0;
  if (a.is_vertical()) return dir;
  if (b.is_vertical()) return -dir;
  if (same_support(*a.support(), *b.support())) {
    if (same_branch(a, b)) return 0;
    return rises(a) ? 1 : -1;  // the two branches of one conic: the upper one is above
  }
  const Conic &fa = a.support()->F, &fb = b.support()->F;
  const Conic ya = d_dy(fa), yb = d_dy(fb);
  const int sa = p.sign_at(ya), sb = p.sign_at(yb);
  if (sa != 0 && sb != 0) {
    // slope_a - slope_b = (dF_b/dx dF_a/dy - dF_a/dx dF_b/dy) / (dF_a/dy dF_b/dy)
    const int g = p.sign_at(minus(product(d_dx(fb), ya), product(d_dx(fa), yb)));
    if (g != 0) return dir * g * sa * sb;
  } else if (sa == 0 && sb != 0) {
    return rises(a) ? 1 : -1;
  } else if (sb == 0 && sa != 0) {
    return rises(b) ? -1 : 1;
  }
  return compare_by_sample(a, b, p, dir);
}

}  // namespace

int compare_y_at_x(const Point_2& q, const X_monotone_curve_2& cv) {
  if (cv.is_vertical()) {
    if (compare_y(q, cv.left()) < 0) return -1;
    if (compare_y(q, cv.right()) > 0) return 1;
    return 0;
  }
  if (compare_x(q, cv.left()) == 0) return compare_y(q, cv.left());
  if (compare_x(q, cv.right()) == 0) return compare_y(q, cv.right());
  return compare_y_inside(q, cv);
}

int compare_y_at_x_right(const X_monotone_curve_2& a, const X_monotone_curve_2& b, const Point_2& p) {
  return compare_near(a, b, p, 1);
}
int compare_y_at_x_left(const X_monotone_curve_2& a, const X_monotone_curve_2& b, const Point_2& p) {
  return compare_near(a, b, p, -1);
}

void intersect(const X_monotone_curve_2& a, const X_monotone_curve_2& b, std::vector<Point_2>& points,
               std::optional<X_monotone_curve_2>& overlap) {
  points.clear();
  overlap.reset();
  if (!boxes_overlap(a, b)) return;
  if (same_support(*a.support(), *b.support())) {
    if (a.is_vertical() || same_branch(a, b)) {
      const Point_2& lo = compare_xy(a.left(), b.left()) >= 0 ? a.left() : b.left();
      const Point_2& hi = compare_xy(a.right(), b.right()) <= 0 ? a.right() : b.right();
      const int c = compare_xy(lo, hi);
      if (c < 0) overlap = X_monotone_curve_2(a.support(), lo, hi, a.branch());
      else if (c == 0) points.push_back(lo);
      return;
    }
    // Two branches of one conic meet only at vertical tangency points, which are end points.
    for (const Point_2& p : {a.left(), a.right()})
      for (const Point_2& q : {b.left(), b.right()})
        if (compare_xy(p, q) == 0) points.push_back(p);
    std::sort(points.begin(), points.end(), [](const Point_2& p, const Point_2& q) { return compare_xy(p, q) < 0; });
    return;
  }
  for (Point_2 q : support_intersections(a.support(), b.support())) {
    if (!on_curve(a, q) || !on_curve(b, q)) continue;
    points.push_back(q);
  }
  std::sort(points.begin(), points.end(), [](const Point_2& p, const Point_2& q) { return compare_xy(p, q) < 0; });
  points.erase(std::unique(points.begin(), points.end(), [](const Point_2& p, const Point_2& q) { return compare_xy(p, q) == 0; }),
               points.end());
}

bool are_mergeable(const X_monotone_curve_2& a, const X_monotone_curve_2& b) {
  if (!same_support(*a.support(), *b.support()) || !same_branch(a, b)) return false;
  return a.right().same_object(b.left()) || b.right().same_object(a.left()) || compare_xy(a.right(), b.left()) == 0 ||
         compare_xy(b.right(), a.left()) == 0;
}

bool equal_curves(const X_monotone_curve_2& a, const X_monotone_curve_2& b) {
  return same_support(*a.support(), *b.support()) && same_branch(a, b) && compare_xy(a.left(), b.left()) == 0 &&
         compare_xy(a.right(), b.right()) == 0;
}

}  // namespace penumbra::arc
