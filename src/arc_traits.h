// arc_traits.h -- CGAL arrangement traits for the curves of the plane arrangements: x-monotone
// pieces of lines and conics that carry a proper rational parametrisation of degree <= 2.
//
// Concept (CGAL's ArrangementTraits_2, bounded curves, with left and merge): a Support is a line
// or an irreducible conic F(x, y) = r x^2 + s y^2 + t xy + u x + v y + w = 0 with rational
// coefficients, together with a proper parametrisation P(t) = (X(t) / W(t), Y(t) / W(t)),
// X, Y, W of degree <= 2 with rational coefficients (a trace's, traces.h, or a + t (b - a) for a
// segment). An x-monotone curve is the part of one support between two points, with no vertical
// tangent and no point at infinity inside, and its branch: for a conic with s != 0, the sign of
// dF/dy = 2 s y + t x + v inside it (+1: the root (-B + sqrt D) / 2s of F at each x, -1: the
// other); for s = 0, the sign of B = t x + v (F has one root y per x); for a line, sign(v)
// (0 for a vertical segment).
//
// Points have exact coordinates of three kinds: both rational; x rational and y algebraic (the
// root of F(x, .) on a branch); or P(tau) for an algebraic parameter tau of a support (an
// intersection or a vertical tangency point). Every predicate reduces to the sign of a
// polynomial of degree <= 2 in (x, y) at a point, which is the sign of a univariate polynomial
// at tau (or at y): decided in interval arithmetic when the interval excludes 0, else exactly by
// CGAL's univariate algebraic kernel (gcd and root isolation). Comparisons of two algebraic
// coordinates without a rational one fall back to their minimal polynomials (a resultant).
// Exact throughout: doubles appear only in intervals (outward rounded) that filter.
//
// Why not CGAL's traits: Arr_conic_traits_2 of CGAL 5.5.1 builds wrong data for rotated
// hyperbolic arcs; Arr_algebraic_segment_traits_2 is exact but analyses every curve's topology
// (2.6 ms per conic at vertical tangents). Here the parametrisation makes both unnecessary.
// Not thread-safe: points cache refinements (like CGAL's algebraic numbers); use one
// arrangement and its curves per thread.
#pragma once

#include "penumbra/kernel.h"

#include <CGAL/Algebraic_kernel_d_1.h>
#include <CGAL/Arr_tags.h>
#include <CGAL/Gmpz.h>
#include <CGAL/Interval_nt.h>
#include <boost/variant.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace penumbra::arc {

using Z = CGAL::Gmpz;
using AK = CGAL::Algebraic_kernel_d_1<Z>;
using Alg = AK::Algebraic_real_1;
using Poly1 = AK::Polynomial_1;
using IV = CGAL::Interval_nt<false>;
using Conic = std::array<Rational, 6>;  // r, s, t, u, v, w

const AK& kernel();

// Integer polynomial proportional (by a positive factor) to c[0] + c[1] u + ...; zero if all are.
Poly1 integer_poly(const Rational* c, std::size_t n);
// Real roots with multiplicities, ascending (none for a constant or zero polynomial).
std::vector<std::pair<Alg, int>> real_roots(const Poly1& p);
// Doubles lo < hi a few ulps apart inside a's isolating interval with a sign change of a's
// polynomial between them (exact signs): an isolating interval of a. False when not found.
bool double_bracket(const Alg& a, double& lo, double& hi);

struct Support {
  std::uint64_t serial = 0;  // creation order in its thread (a deterministic tie-break)
  Conic F;            // as given
  Conic Fn;           // F divided by its first non-zero coefficient (equal supports <=> equal Fn)
  bool linear = false;
  std::array<Rational, 3> X, Y, W;  // c0 + c1 t + c2 t^2
  Poly1 Xz, Yz, Wz;                 // the same polynomials times one positive integer
  std::array<IV, 3> Xi, Yi, Wi;
  // Interval enclosures of the points where the support has a horizontal tangent (for boxes).
  std::vector<std::array<IV, 2>> horizontal_tangents;
};
using Support_ptr = std::shared_ptr<const Support>;

// A support from a trace's data (conic coefficients and parametrisation).
Support_ptr make_support(const Conic& F, const std::array<Rational, 3>& X, const std::array<Rational, 3>& Y,
                         const std::array<Rational, 3>& W);
// The line through two distinct rational points, parametrised a + t (b - a).
Support_ptr make_segment_support(const Rational& ax, const Rational& ay, const Rational& bx, const Rational& by);

struct Point_rep;

class Point_2 {
 public:
  Point_2();  // the origin (CGAL needs default-constructible points)
  Point_2(const Rational& x, const Rational& y);
  // The point of rational x on `branch` of the conic support s (s != 0 in F); null if none.
  static std::optional<Point_2> on_branch(const Support_ptr& s, const Rational& x, int branch);
  // The point P(tau) of support s (W(tau) != 0).
  static Point_2 at_parameter(const Support_ptr& s, const Alg& tau);

  bool same_object(const Point_2& o) const { return rep_ == o.rep_; }
  // Records that the point lies on support s (known by construction: an intersection point).
  void mark_on(const Support_ptr& s) const;
  bool is_rational() const;
  const Rational& rational_x() const;  // only when x_is_rational()
  const Rational& rational_y() const;  // only when is_rational()
  bool x_is_rational() const;
  // Exact coordinates (algebraic numbers, computed on first use).
  const Alg& x() const;
  const Alg& y() const;
  // Enclosures, refined to width <= 2^-prec relative to the parameter (at least).
  std::array<IV, 2> box() const;
  bool refine() const;  // false when the box cannot get tighter (rational, or at double precision)
  std::array<double, 2> approx() const;  // within 2^-50 relative of the exact point
  // Sign of G(x, y) at the point, exactly.
  int sign_at(const Conic& G) const;

  const Point_rep& rep() const { return *rep_; }

 private:
  // A point of kind 1 or 2 (Point_rep), with its coordinates known to be rational if given.
  static Point_2 algebraic(int kind, const Alg& a, const Support_ptr& s, const std::optional<Rational>& x,
                           const std::optional<Rational>& y);
  std::shared_ptr<Point_rep> rep_;
};

int compare_x(const Point_2& p, const Point_2& q);
int compare_y(const Point_2& p, const Point_2& q);
int compare_xy(const Point_2& p, const Point_2& q);
// A short rational strictly between the x of p and the x of q (p.x < q.x).
Rational rational_between_x(const Point_2& p, const Point_2& q);

class X_monotone_curve_2 {
 public:
  X_monotone_curve_2() = default;
  // The piece of s between a and b (any order), on `branch` (see above).
  X_monotone_curve_2(const Support_ptr& s, const Point_2& a, const Point_2& b, int branch);

  const Support_ptr& support() const { return s_; }
  const Point_2& left() const { return left_; }
  const Point_2& right() const { return right_; }
  bool is_vertical() const { return vertical_; }
  int branch() const { return branch_; }
  const std::array<IV, 4>& bbox() const { return bbox_; }  // xmin, xmax, ymin, ymax
  // The point of the curve at rational x (inside its closed x-range; not vertical).
  Point_2 point_at_x(const Rational& x) const;

 private:
  Support_ptr s_;
  Point_2 left_, right_;
  bool vertical_ = false;
  int branch_ = 0;
  std::array<IV, 4> bbox_;
};

bool same_support(const Support& a, const Support& b);
// Sign of the y of q minus the curve's y at q's x (q in the curve's closed x-range).
int compare_y_at_x(const Point_2& q, const X_monotone_curve_2& cv);
// Order of the curves just right (left) of their common point p.
int compare_y_at_x_right(const X_monotone_curve_2& a, const X_monotone_curve_2& b, const Point_2& p);
int compare_y_at_x_left(const X_monotone_curve_2& a, const X_monotone_curve_2& b, const Point_2& p);
// Common points (xy-sorted) or the overlap of a and b.
void intersect(const X_monotone_curve_2& a, const X_monotone_curve_2& b, std::vector<Point_2>& points,
               std::optional<X_monotone_curve_2>& overlap);
bool are_mergeable(const X_monotone_curve_2& a, const X_monotone_curve_2& b);
bool equal_curves(const X_monotone_curve_2& a, const X_monotone_curve_2& b);

inline CGAL::Comparison_result cr(int s) { return s < 0 ? CGAL::SMALLER : s > 0 ? CGAL::LARGER : CGAL::EQUAL; }

class Arc_traits_2 {
 public:
  using Point_2 = arc::Point_2;
  using X_monotone_curve_2 = arc::X_monotone_curve_2;
  using Curve_2 = arc::X_monotone_curve_2;
  using Multiplicity = unsigned int;
  using Has_left_category = CGAL::Tag_true;
  using Has_merge_category = CGAL::Tag_true;
  using Has_do_intersect_category = CGAL::Tag_false;
  using Left_side_category = CGAL::Arr_oblivious_side_tag;
  using Bottom_side_category = CGAL::Arr_oblivious_side_tag;
  using Top_side_category = CGAL::Arr_oblivious_side_tag;
  using Right_side_category = CGAL::Arr_oblivious_side_tag;

  struct Compare_x_2 {
    CGAL::Comparison_result operator()(const Point_2& p, const Point_2& q) const { return cr(compare_x(p, q)); }
  };
  Compare_x_2 compare_x_2_object() const { return {}; }
  struct Compare_xy_2 {
    CGAL::Comparison_result operator()(const Point_2& p, const Point_2& q) const { return cr(compare_xy(p, q)); }
  };
  Compare_xy_2 compare_xy_2_object() const { return {}; }
  struct Construct_min_vertex_2 {
    const Point_2& operator()(const X_monotone_curve_2& c) const { return c.left(); }
  };
  Construct_min_vertex_2 construct_min_vertex_2_object() const { return {}; }
  struct Construct_max_vertex_2 {
    const Point_2& operator()(const X_monotone_curve_2& c) const { return c.right(); }
  };
  Construct_max_vertex_2 construct_max_vertex_2_object() const { return {}; }
  struct Is_vertical_2 {
    bool operator()(const X_monotone_curve_2& c) const { return c.is_vertical(); }
  };
  Is_vertical_2 is_vertical_2_object() const { return {}; }
  struct Compare_y_at_x_2 {
    CGAL::Comparison_result operator()(const Point_2& p, const X_monotone_curve_2& c) const {
      return cr(compare_y_at_x(p, c));
    }
  };
  Compare_y_at_x_2 compare_y_at_x_2_object() const { return {}; }
  struct Compare_y_at_x_right_2 {
    CGAL::Comparison_result operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b, const Point_2& p) const {
      return cr(compare_y_at_x_right(a, b, p));
    }
  };
  Compare_y_at_x_right_2 compare_y_at_x_right_2_object() const { return {}; }
  struct Compare_y_at_x_left_2 {
    CGAL::Comparison_result operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b, const Point_2& p) const {
      return cr(compare_y_at_x_left(a, b, p));
    }
  };
  Compare_y_at_x_left_2 compare_y_at_x_left_2_object() const { return {}; }
  struct Equal_2 {
    bool operator()(const Point_2& p, const Point_2& q) const { return compare_xy(p, q) == 0; }
    bool operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b) const { return equal_curves(a, b); }
  };
  Equal_2 equal_2_object() const { return {}; }
  struct Make_x_monotone_2 {
    template <class OutputIterator>
    OutputIterator operator()(const Curve_2& c, OutputIterator oi) const {
      *oi++ = boost::variant<Point_2, X_monotone_curve_2>(c);
      return oi;
    }
  };
  Make_x_monotone_2 make_x_monotone_2_object() const { return {}; }
  struct Split_2 {
    void operator()(const X_monotone_curve_2& c, const Point_2& p, X_monotone_curve_2& c1, X_monotone_curve_2& c2) const {
      c1 = X_monotone_curve_2(c.support(), c.left(), p, c.branch());
      c2 = X_monotone_curve_2(c.support(), p, c.right(), c.branch());
    }
  };
  Split_2 split_2_object() const { return {}; }
  struct Intersect_2 {
    template <class OutputIterator>
    OutputIterator operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b, OutputIterator oi) const {
      using Result = boost::variant<std::pair<Point_2, Multiplicity>, X_monotone_curve_2>;
      std::vector<Point_2> pts;
      std::optional<X_monotone_curve_2> ov;
      intersect(a, b, pts, ov);
      if (ov) *oi++ = Result(*ov);
      else
        for (const Point_2& p : pts) *oi++ = Result(std::make_pair(p, Multiplicity(0)));
      return oi;
    }
  };
  Intersect_2 intersect_2_object() const { return {}; }
  struct Are_mergeable_2 {
    bool operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b) const { return are_mergeable(a, b); }
  };
  Are_mergeable_2 are_mergeable_2_object() const { return {}; }
  struct Merge_2 {
    void operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b, X_monotone_curve_2& c) const {
      const bool ab = a.right().same_object(b.left()) || compare_xy(a.right(), b.left()) == 0;
      c = ab ? X_monotone_curve_2(a.support(), a.left(), b.right(), a.branch())
             : X_monotone_curve_2(a.support(), b.left(), a.right(), a.branch());
    }
  };
  Merge_2 merge_2_object() const { return {}; }
  struct Compare_endpoints_xy_2 {
    CGAL::Comparison_result operator()(const X_monotone_curve_2&) const { return CGAL::SMALLER; }
  };
  Compare_endpoints_xy_2 compare_endpoints_xy_2_object() const { return {}; }
};

}  // namespace penumbra::arc
