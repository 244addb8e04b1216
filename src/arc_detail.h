// arc_detail.h (private) -- what the two halves of the arc traits share: a point's
// representation (Point_rep) and the signs of polynomials on a support. src/arc_traits.cpp holds
// the supports and the points (exact coordinates, comparisons); src/arc_curves.cpp the x-monotone
// curves and the traits' predicates on them (y at x, order near a point, intersections, merging).
#pragma once

#include "arc_traits.h"

#include <optional>
#include <vector>

namespace penumbra::arc {

struct Point_rep {
  int kind = 0;  // 0: rational; 1: x rational, y = a (a root of F(x, .)); 2: P(a) on support s
  Rational x, y;
  bool has_xr = false, has_yr = false;  // kind 2: x (y) known rational
  Alg a;
  Support_ptr s;
  IV ix, iy, it;
  int prec = 0;
  std::optional<Alg> xa, ya;
  std::vector<Support_ptr> on;  // other supports the point is known to lie on (by construction)
};

inline int sgn(const Rational& r) { return CGAL::sign(r); }

// G(X, Y, W) homogenised of degree 2 (W^2 G(X / W, Y / W)) on the support's integer polynomials:
// its sign at tau is the sign of G at P(tau).
Poly1 homogenised(const Support& s, const Conic& G);

}  // namespace penumbra::arc
