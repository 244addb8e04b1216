// Exact number parsing and printing.
#include "penumbra/kernel.h"
#include "test_support.h"

#include <gtest/gtest.h>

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
