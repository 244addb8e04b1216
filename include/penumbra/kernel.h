// penumbra/kernel.h -- the number types and geometric kernel of the whole project.
//
// Concept: every geometric decision in penumbra is a sign of a polynomial in exact rationals.
//   Rational      GMP rational (CGAL::Gmpq): every input coordinate and every constructed
//                 rational quantity.
//   Kernel        CGAL::Simple_cartesian<Rational>: exact points, vectors, planes in 3D and 2D.
//   Interval      CGAL::Interval_nt<false>: the arithmetic filter. Its operations are only
//                 correct with the rounding mode set upwards (CGAL::Protect_FPU_rounding<true>;
//                 src/interval_filter.h does it for the library). A comparison of intervals
//                 that is not certain throws CGAL::Uncertain_conversion_exception, and the
//                 caller recomputes with Rational. Doubles never decide anything.
// Invariants: a Rational parsed from text equals the decimal or fraction written, exactly; an
// Interval from to_interval contains its rational.
// Exact: everything but to_double (drawing, filters) and the Interval enclosures.
#pragma once

#include <CGAL/Gmpq.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Simple_cartesian.h>

#include <string>
#include <vector>

namespace penumbra {

using Rational = CGAL::Gmpq;
using Kernel = CGAL::Simple_cartesian<Rational>;
using Point_3 = Kernel::Point_3;
using Vector_3 = Kernel::Vector_3;
using Plane_3 = Kernel::Plane_3;
using Point_2 = Kernel::Point_2;
using Vector_2 = Kernel::Vector_2;
using Interval = CGAL::Interval_nt<false>;

// Parses an exact rational from text: an integer ("-12"), a decimal with optional exponent
// ("0.125", "-3.5e-2", "1E3"), or a fraction of two integers ("1/3", "-4/6").
// Throws Error (bad input, error.h) with a message naming the text if it is none of these
// (including "inf", "nan", "0x1p3", empty text, or a zero denominator).
Rational parse_rational(const std::string& text);

// The integers c_i * L, L the least common multiple of the denominators of c_0 .. c_{n-1}: the
// same coefficients (of a polynomial, an equation) up to a positive factor, as integers.
std::vector<CGAL::Gmpz> scaled_to_integers(const Rational* c, std::size_t n);

// The rational with the smallest denominator (then numerator) in the closed interval [lo, hi]
// (lo <= hi): short numbers for points whose exact position only has to lie in a range.
Rational simplest_rational(const Rational& lo, const Rational& hi);

// Exact text of a rational: "n" when it is an integer, otherwise "n/d" in lowest terms.
std::string to_string(const Rational& r);

// Nearest double (for drawing and for filters only).
double to_double(const Rational& r);

// An interval containing r: [pred(d), succ(d)] with d the double r truncates to (two ulps wide);
// CGAL's enclosure beyond 1e300.
Interval to_interval(const Rational& r);

// Sign of an exact rational: -1, 0, +1.
int sign_of(const Rational& r);

}  // namespace penumbra
