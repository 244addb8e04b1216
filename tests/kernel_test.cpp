// Exact number parsing and printing; simplest_rational against its definition.
#include "penumbra/kernel.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <random>
#include <utility>

using namespace penumbra;
using penumbra::testing::expect_error_kind;

TEST(Kernel, ParsesIntegersDecimalsFractionsExactly) {
  EXPECT_EQ(parse_rational("7"), Rational(7));
  EXPECT_EQ(parse_rational("-12"), Rational(-12));
  EXPECT_EQ(parse_rational("0.1"), Rational(1, 10));  // not the double 0.1
  EXPECT_NE(parse_rational("0.1"), Rational(0.1));
  EXPECT_EQ(parse_rational("-3.25"), Rational(-13, 4));
  EXPECT_EQ(parse_rational("1e3"), Rational(1000));
  EXPECT_EQ(parse_rational("2.5E-2"), Rational(1, 40));
  EXPECT_EQ(parse_rational(".5"), Rational(1, 2));
  EXPECT_EQ(parse_rational("1/3"), Rational(1, 3));
  EXPECT_EQ(parse_rational("-4/6"), Rational(-2, 3));
  EXPECT_EQ(parse_rational(" 5 "), Rational(5));
  EXPECT_EQ(parse_rational("123456789012345678901234567890"),
            Rational(CGAL::Gmpz("123456789012345678901234567890")));
}

TEST(Kernel, RejectsWhatIsNotAnExactNumber) {
  for (const char* bad : {"", "inf", "-inf", "nan", "NaN", "abc", "1/0", "1/", "/2", "1.2.3", "0x10", "1e", "e5", "--1",
                          "1/2/3", "1.5/2", "."}) {
    SCOPED_TRACE(std::string("'") + bad + "'");
    expect_error_kind([&] { parse_rational(bad); }, Error_kind::bad_input, "'" + std::string(bad) + "'");
  }
}

TEST(Kernel, PrintsLowestTerms) {
  EXPECT_EQ(to_string(Rational(6, 4)), "3/2");
  EXPECT_EQ(to_string(Rational(-10, 5)), "-2");
  EXPECT_EQ(to_string(Rational(0)), "0");
  EXPECT_EQ(parse_rational(to_string(Rational(-22, 7))), Rational(-22, 7));
}

TEST(Kernel, IntervalsEncloseTheRational) {
  const Rational r(1, 3);
  const Interval i = to_interval(r);
  EXPECT_LT(i.inf(), i.sup());
  EXPECT_TRUE(Rational(i.inf()) < r && r < Rational(i.sup()));
  EXPECT_EQ(sign_of(Rational(-1, 7)), -1);
  EXPECT_EQ(sign_of(Rational(0)), 0);
}

namespace {
// The definition, written apart: the continued-fraction descent on rationals (the recursive form
// simplest_rational had before it worked on integer pairs).
Rational simplest_reference(const Rational& lo, const Rational& hi) {
  if (lo <= 0 && 0 <= hi) return Rational(0);
  if (hi < 0) return -simplest_reference(-hi, -lo);
  CGAL::Gmpz fl;
  mpz_fdiv_q(fl.mpz(), lo.numerator().mpz(), lo.denominator().mpz());
  const Rational f(fl);
  if (f == lo) return f;
  if (f + 1 <= hi) return f + 1;
  return f + Rational(1) / simplest_reference(Rational(1) / (hi - f), Rational(1) / (lo - f));
}
}  // namespace

TEST(Kernel, SimplestRationalIsTheContinuedFractionDescent) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<long> num(-2000000, 2000000), den(1, 3000000), width(0, 40);
  int checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Rational lo(num(rng), den(rng)), hi;
    switch (trial % 4) {
      case 0: hi = lo; break;                                        // a point
      case 1: hi = lo + Rational(width(rng), den(rng) * 1000); break;  // narrow
      case 2: hi = lo + Rational(width(rng), 7L); break;               // wide
      default: hi = Rational(num(rng), den(rng)); break;              // anything (ordered below)
    }
    if (hi < lo) std::swap(lo, hi);
    const Rational s = simplest_rational(lo, hi), want = simplest_reference(lo, hi);
    ASSERT_EQ(s, want) << lo << " " << hi;
    ASSERT_TRUE(lo <= s && s <= hi);
    ++checked;
  }
  // Narrow intervals around irrational-looking points: long continued fractions.
  for (int n = 1; n < 200; ++n) {
    const Rational x(CGAL::Gmpz(314159265) * n + 271828, CGAL::Gmpz(100000007));
    const Rational lo = x - Rational(1, CGAL::Gmpz(1000000000) * n), hi = x + Rational(1, CGAL::Gmpz(999999937));
    ASSERT_EQ(simplest_rational(lo, hi), simplest_reference(lo, hi));
    ASSERT_EQ(simplest_rational(-hi, -lo), simplest_reference(-hi, -lo));
    ++checked;
  }
  EXPECT_EQ(checked, 20000 + 199);
}
