#include "penumbra/kernel.h"

#include "penumbra/error.h"
#include "penumbra/limits.h"

#include <cctype>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace penumbra {

namespace {
bool all_digits(const std::string& s, std::size_t b, std::size_t e) {
  if (b >= e) return false;
  for (std::size_t i = b; i < e; ++i)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
  return true;
}

[[noreturn]] void bad(const std::string& text) {
  throw Error(Error_kind::bad_input, "'" + text +
                                         "' is not an exact number (expected an integer, a decimal such as 0.25 or "
                                         "1e-3, or a fraction such as 1/3)");
}

CGAL::Gmpz parse_integer(const std::string& s, std::size_t b, std::size_t e, const std::string& text) {
  bool neg = false;
  if (b < e && (s[b] == '-' || s[b] == '+')) { neg = s[b] == '-'; ++b; }
  if (!all_digits(s, b, e)) bad(text);
  CGAL::Gmpz z(s.substr(b, e - b).c_str(), 10);
  return neg ? -z : z;
}
}  // namespace

Rational parse_rational(const std::string& text) {
  // Bounded cost: the text is at most limits::max_number_length characters and the power of ten
  // it denotes is bounded (below), so no number costs more than a few thousand digits of GMP.
  if (text.size() > limits::max_number_length)
    throw Error(Error_kind::bad_input,
                "a number of " + std::to_string(text.size()) + " characters ('" + text.substr(0, 20) +
                    "...') is longer than the limit of " + std::to_string(limits::max_number_length) + " characters");
  std::string s = text;
  // Trim spaces.
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  s = s.substr(b, e - b);
  if (s.empty()) bad(text);
  const std::size_t slash = s.find('/');
  if (slash != std::string::npos) {
    CGAL::Gmpz n = parse_integer(s, 0, slash, text);
    std::size_t db = slash + 1;
    if (db < s.size() && s[db] == '+') ++db;
    if (!all_digits(s, db, s.size())) bad(text);
    CGAL::Gmpz d(s.substr(db).c_str(), 10);
    if (d == 0) throw Error(Error_kind::bad_input, "'" + text + "' has a zero denominator");
    return Rational(n, d);
  }
  // Decimal: [sign] digits [. digits] [e|E [sign] digits]
  std::size_t i = 0;
  bool neg = false;
  if (s[i] == '-' || s[i] == '+') { neg = s[i] == '-'; ++i; }
  std::string mant;
  std::size_t int_begin = i;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) mant += s[i++];
  bool had_int = i > int_begin;
  long frac_digits = 0;
  if (i < s.size() && s[i] == '.') {
    ++i;
    std::size_t fb = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) mant += s[i++];
    frac_digits = static_cast<long>(i - fb);
    if (!had_int && frac_digits == 0) bad(text);
  } else if (!had_int) {
    bad(text);
  }
  long exp10 = 0;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    std::size_t eb = i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    if (!all_digits(s, i, s.size())) bad(text);
    while (i + 1 < s.size() && s[i] == '0') ++i;  // leading zeros of the exponent
    if (s.size() - i > 6) throw Error(Error_kind::bad_input, "'" + text + "' has an exponent too large to handle");
    exp10 = std::stol(s.substr(eb));
    i = s.size();
  }
  if (i != s.size()) bad(text);
  CGAL::Gmpz m(mant.c_str(), 10);
  if (neg) m = -m;
  long shift = exp10 - frac_digits;
  // |shift| beyond this can only give a number outside every coordinate bound (limits.h) or a
  // zero written the long way; refuse it before computing a power of ten that large.
  const long max_shift = 1000;
  if (shift > max_shift || shift < -max_shift) {
    bool zero = true;
    for (char c : mant) zero = zero && c == '0';
    if (zero) return Rational(0);
    throw Error(Error_kind::bad_input, "'" + text + "' is too large or too small in magnitude (its power of ten, " +
                                       std::to_string(shift) + ", is beyond +-" + std::to_string(max_shift) + ")");
  }
  CGAL::Gmpz p10;
  mpz_ui_pow_ui(p10.mpz(), 10, static_cast<unsigned long>(shift < 0 ? -shift : shift));
  if (shift >= 0) return Rational(m * p10);
  return Rational(m, p10);
}

namespace {
std::string mpz_text(const mpz_t z) {
  char* c = mpz_get_str(nullptr, 10, z);
  std::string out(c);
  void (*freefunc)(void*, size_t);
  mp_get_memory_functions(nullptr, nullptr, &freefunc);
  freefunc(c, out.size() + 1);
  return out;
}
}  // namespace

std::string to_string(const Rational& r) {
  const mpq_srcptr q = r.mpq();
  std::string n = mpz_text(mpq_numref(q));
  if (mpz_cmp_ui(mpq_denref(q), 1) == 0) return n;
  return n + "/" + mpz_text(mpq_denref(q));
}

double to_double(const Rational& r) { return CGAL::to_double(r); }

Interval to_interval(const Rational& r) {
  // mpq_get_d truncates towards zero, so the exact value lies within one ulp of d: the two
  // neighbours of d enclose it (much cheaper than CGAL's MPFR-based conversion).
  const double d = mpq_get_d(r.mpq());
  if (!std::isfinite(d) || std::fabs(d) > 1e300) return Interval(CGAL::to_interval(r));
  return Interval(std::nextafter(d, -HUGE_VAL), std::nextafter(d, HUGE_VAL));
}

int sign_of(const Rational& r) { return static_cast<int>(CGAL::sign(r)); }

std::vector<CGAL::Gmpz> scaled_to_integers(const Rational* c, std::size_t n) {
  CGAL::Gmpz l = 1;
  for (std::size_t i = 0; i < n; ++i)
    if (c[i] != 0) l = l / CGAL::gcd(l, c[i].denominator()) * c[i].denominator();
  std::vector<CGAL::Gmpz> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back((c[i] * Rational(l)).numerator());
  return out;
}

namespace {
// An owned mpz_t (simplest_rational's integer steps, without CGAL::Gmpz's shared handles).
struct Mpz {
  mpz_t v;
  Mpz() { mpz_init(v); }
  explicit Mpz(const CGAL::Gmpz& x) { mpz_init_set(v, x.mpz()); }
  Mpz(const Mpz& x) { mpz_init_set(v, x.v); }
  Mpz& operator=(const Mpz& x) {
    mpz_set(v, x.v);
    return *this;
  }
  ~Mpz() { mpz_clear(v); }
};
}  // namespace

Rational simplest_rational(const Rational& lo, const Rational& hi) {
  if (hi < lo) throw Error(Error_kind::internal, "simplest_rational: empty interval");
  if (lo <= 0 && 0 <= hi) return Rational(0);
  if (hi < 0) return -simplest_rational(-hi, -lo);
  // 0 < lo <= hi: continued-fraction descent, on integer pairs (no normalisation per step).
  // Level i holds lo = a / b <= hi = c / d (b, d > 0) and f = floor(a / b): the answer is f when
  // f = lo, f + 1 when f + 1 <= hi, and otherwise f + 1 / x with x the answer on
  // [1 / (hi - f), 1 / (lo - f)] = [d / (c - f d), b / (a - f b)] (both positive: f < lo <= hi < f + 1).
  // The partial quotients then give the answer as a continued fraction, already in lowest terms.
  Mpz a(lo.numerator()), b(lo.denominator()), c(hi.numerator()), d(hi.denominator());
  std::vector<Mpz> quotients;
  Mpz f, r, t;
  while (true) {
    mpz_fdiv_qr(f.v, r.v, a.v, b.v);
    if (mpz_sgn(r.v) == 0) break;  // f = lo
    mpz_add_ui(t.v, f.v, 1);
    mpz_mul(t.v, t.v, d.v);
    if (mpz_cmp(t.v, c.v) <= 0) {  // (f + 1) d <= c: f + 1 <= hi
      mpz_add_ui(f.v, f.v, 1);
      break;
    }
    quotients.push_back(f);
    // (a, b, c, d) <- (d, c - f d, b, a - f b), with a - f b = r
    mpz_mul(t.v, f.v, d.v);
    mpz_sub(t.v, c.v, t.v);  // t = c - f d
    mpz_swap(a.v, d.v);      // a = old d
    mpz_swap(c.v, b.v);      // c = old b
    mpz_swap(b.v, t.v);      // b = c - f d
    mpz_swap(d.v, r.v);      // d = a - f b
  }
  // The value f_0 + 1 / (f_1 + 1 / (... + 1 / f)): p / q from the innermost level out.
  Mpz p(f), q;
  mpz_set_ui(q.v, 1);
  for (std::size_t i = quotients.size(); i-- > 0;) {
    mpz_mul(t.v, quotients[i].v, p.v);
    mpz_add(t.v, t.v, q.v);
    mpz_swap(q.v, p.v);  // q = old p
    mpz_swap(p.v, t.v);  // p = quotient * old p + old q
  }
  return Rational(CGAL::Gmpz(p.v), CGAL::Gmpz(q.v));
}

}  // namespace penumbra
