// The supports and the points of the arc traits (arc_traits.h): the algebraic kernel, supports
// from a trace's data or a segment, points with exact coordinates of three kinds and their
// enclosures, their algebraic coordinates and comparisons. The x-monotone curves and the traits'
// predicates on them are src/arc_curves.cpp; what both share, arc_detail.h.
#include "arc_traits.h"

#include "arc_detail.h"

#include "penumbra/error.h"
#include "penumbra/traces.h"

#include <CGAL/FPU.h>
#include <CGAL/Polynomial.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace penumbra::arc {

const AK& kernel() {
  static thread_local const AK k;
  return k;
}

Poly1 integer_poly(const Rational* c, std::size_t n) {
  std::vector<Z> z = scaled_to_integers(c, n);
  while (!z.empty() && z.back() == 0) z.pop_back();
  if (z.empty()) return Poly1(0);
  return Poly1(z.begin(), z.end());
}

std::vector<std::pair<Alg, int>> real_roots(const Poly1& p) {
  std::vector<std::pair<Alg, int>> r;
  if (CGAL::degree(p) < 1) return r;
  kernel().solve_1_object()(p, std::back_inserter(r));
  return r;
}

// G(X, Y, W) homogenised of degree 2 (W^2 G(X / W, Y / W)) on the support's integer polynomials:
// its sign at tau is the sign of G at P(tau).
Poly1 homogenised(const Support& s, const Conic& G) {
  const std::vector<Z> g = scaled_to_integers(G.data(), 6);
  const Poly1 &X = s.Xz, &Y = s.Yz, &W = s.Wz;
  Poly1 r(0);
  if (g[0] != 0) r += Poly1(g[0]) * X * X;
  if (g[1] != 0) r += Poly1(g[1]) * Y * Y;
  if (g[2] != 0) r += Poly1(g[2]) * X * Y;
  if (g[3] != 0) r += Poly1(g[3]) * X * W;
  if (g[4] != 0) r += Poly1(g[4]) * Y * W;
  if (g[5] != 0) r += Poly1(g[5]) * W * W;
  return r;
}

namespace {

IV iv_of(const Rational& lo, const Rational& hi) { return IV(CGAL::to_interval(lo).first, CGAL::to_interval(hi).second); }
IV iv_of(const Rational& r) { return IV(CGAL::to_interval(r)); }

IV eval(const std::array<IV, 3>& p, const IV& t) { return p[0] + t * (p[1] + t * p[2]); }

std::array<IV, 6> conic_iv(const Conic& G) {
  std::array<IV, 6> r;
  for (int i = 0; i < 6; ++i) r[i] = iv_of(G[i]);
  return r;
}

IV conic_at(const std::array<IV, 6>& g, const IV& x, const IV& y) {
  return g[0] * x * x + g[1] * y * y + g[2] * x * y + g[3] * x + g[4] * y + g[5];
}

// Certified enclosures (doubles) of the real roots of c0 + c1 t + c2 t^2: a sign change of the
// exact value at the ends of each, the enclosures disjoint. False when not found (then the
// algebraic kernel decides).
bool quadratic_root_brackets(const Rational c[3], std::vector<IV>& out) {
  out.clear();
  const auto value = [&](const Rational& t) { return CGAL::sign(c[0] + t * (c[1] + t * c[2])); };
  if (c[2] == 0) {
    if (c[1] != 0) out.push_back(iv_of(-c[0] / c[1]));
    return true;
  }
  const Rational disc = c[1] * c[1] - 4 * c[0] * c[2];
  if (disc < 0) return true;
  if (disc == 0) {
    out.push_back(iv_of(-c[1] / (2 * c[2])));
    return true;
  }
  const double b = CGAL::to_double(c[1]), a2 = 2 * CGAL::to_double(c[2]), sd = std::sqrt(CGAL::to_double(disc));
  double r[2] = {(-b - sd) / a2, (-b + sd) / a2};
  if (r[1] < r[0]) std::swap(r[0], r[1]);
  if (!std::isfinite(r[0]) || !std::isfinite(r[1])) return false;
  for (int i = 0; i < 2; ++i) {
    bool ok = false;
    for (double step = std::max(std::abs(r[i]), 1e-300) * 1e-14; step < 1e300 && !ok; step *= 1024) {
      const double lo = r[i] - step, hi = r[i] + step;
      if (value(Rational(lo)) * value(Rational(hi)) < 0) {
        out.push_back(IV(lo, hi));
        ok = true;
      }
      if (step > std::abs(r[1] - r[0])) break;
    }
    if (!ok) return false;
  }
  if (!(out[0].sup() < out[1].inf())) return false;
  return true;
}

}  // namespace

// ----------------------------------------------------------------------------------- supports

Support_ptr make_support(const Conic& F, const std::array<Rational, 3>& X, const std::array<Rational, 3>& Y,
                         const std::array<Rational, 3>& W) {
  auto s = std::make_shared<Support>();
  static thread_local std::uint64_t serial = 0;
  s->serial = ++serial;
  s->F = F;
  int first = 0;
  while (first < 6 && F[first] == 0) ++first;
  if (first == 6) throw Error(Error_kind::internal, "arc traits: a support with a zero equation");
  for (int i = 0; i < 6; ++i) s->Fn[i] = F[i] / F[first];
  s->linear = F[0] == 0 && F[1] == 0 && F[2] == 0;
  s->X = X;
  s->Y = Y;
  s->W = W;
  Rational all[9] = {X[0], X[1], X[2], Y[0], Y[1], Y[2], W[0], W[1], W[2]};
  const std::vector<Z> z = scaled_to_integers(all, 9);  // one common positive factor
  const auto poly = [&](int o) {
    std::vector<Z> c{z[o], z[o + 1], z[o + 2]};
    while (!c.empty() && c.back() == 0) c.pop_back();
    return c.empty() ? Poly1(0) : Poly1(c.begin(), c.end());
  };
  s->Xz = poly(0);
  s->Yz = poly(3);
  s->Wz = poly(6);
  for (int i = 0; i < 3; ++i) {
    s->Xi[i] = iv_of(X[i]);
    s->Yi[i] = iv_of(Y[i]);
    s->Wi[i] = iv_of(W[i]);
  }
  if (!s->linear) {
    // Horizontal tangents: Y' W - Y W' = 0 (degree <= 2).
    const Rational h[3] = {Y[1] * W[0] - Y[0] * W[1], 2 * (Y[2] * W[0] - Y[0] * W[2]), Y[2] * W[1] - Y[1] * W[2]};
    std::vector<IV> ts;
    if (!quadratic_root_brackets(h, ts))
      for (const auto& [tau, m] : real_roots(integer_poly(h, 3))) {
        (void)m;
        const auto b = kernel().approximate_absolute_1_object()(tau, 60);
        ts.push_back(iv_of(b.first, b.second));
      }
    for (const IV& t : ts) {
      CGAL::Protect_FPU_rounding<true> guard;
      const IV w = eval(s->Wi, t);
      if (w.inf() <= 0 && w.sup() >= 0) {
        // Near a point at infinity: no finite box; the curve pieces never reach it, and a
        // tangent there cannot lie inside a bounded piece, but stay safe: unbounded.
        s->horizontal_tangents.push_back({IV(-1e300, 1e300), IV(-1e300, 1e300)});
        continue;
      }
      s->horizontal_tangents.push_back({eval(s->Xi, t) / w, eval(s->Yi, t) / w});
    }
  }
  return s;
}

Support_ptr make_segment_support(const Rational& ax, const Rational& ay, const Rational& bx, const Rational& by) {
  if (ax == bx && ay == by) throw Error(Error_kind::internal, "arc traits: a segment of length zero");
  // (by - ay) x - (bx - ax) y + (bx ay - ax by) = 0
  const Conic F{Rational(0), Rational(0), Rational(0), by - ay, ax - bx, bx * ay - ax * by};
  return make_support(F, {ax, bx - ax, Rational(0)}, {ay, by - ay, Rational(0)}, {Rational(1), Rational(0), Rational(0)});
}

bool same_support(const Support& a, const Support& b) { return &a == &b || a.Fn == b.Fn; }

// ------------------------------------------------------------------------------------- points

namespace {

void set_boxes(Point_rep& r, const Rational& lo, const Rational& hi) {
  CGAL::Protect_FPU_rounding<true> guard;
  if (r.kind == 1) {
    r.iy = iv_of(lo, hi);
    return;
  }
  r.it = iv_of(lo, hi);
  const IV w = eval(r.s->Wi, r.it);
  if (r.has_xr) r.ix = iv_of(r.x);
  else if (w.inf() > 0 || w.sup() < 0) r.ix = eval(r.s->Xi, r.it) / w;
  else r.ix = IV(-1e300, 1e300);
  if (r.has_yr) r.iy = iv_of(r.y);
  else if (w.inf() > 0 || w.sup() < 0) r.iy = eval(r.s->Yi, r.it) / w;
  else r.iy = IV(-1e300, 1e300);
}

void init_boxes(Point_rep& r) {
  if (r.kind == 0) {
    r.ix = iv_of(r.x);
    r.iy = iv_of(r.y);
    return;
  }
  if (r.kind == 1) r.ix = iv_of(r.x);
  set_boxes(r, r.a.low(), r.a.high());
}

}  // namespace

Point_2::Point_2() : Point_2(Rational(0), Rational(0)) {}

Point_2 Point_2::algebraic(int kind, const Alg& a, const Support_ptr& s, const std::optional<Rational>& x,
                           const std::optional<Rational>& y) {
  Point_2 q;
  q.rep_ = std::make_shared<Point_rep>();
  Point_rep& r = *q.rep_;
  r.kind = kind;
  r.a = a;
  r.s = s;
  if (x) {
    r.has_xr = true;
    r.x = *x;
  }
  if (y) {
    r.has_yr = true;
    r.y = *y;
  }
  init_boxes(r);
  return q;
}

Point_2::Point_2(const Rational& x, const Rational& y) : rep_(std::make_shared<Point_rep>()) {
  rep_->kind = 0;
  rep_->x = x;
  rep_->y = y;
  init_boxes(*rep_);
}

std::optional<Point_2> Point_2::on_branch(const Support_ptr& s, const Rational& x, int branch) {
  const Conic& F = s->F;
  const Rational c[3] = {F[0] * x * x + F[3] * x + F[5], F[2] * x + F[4], F[1]};
  const Poly1 p = integer_poly(c, 3);
  const auto roots = real_roots(p);
  if (roots.empty()) return std::nullopt;
  const bool upper = branch * sgn(F[1]) > 0;
  const Alg& y = roots.size() == 1 ? roots[0].first : (upper ? roots.back().first : roots.front().first);
  if (y.is_rational()) return Point_2(x, y.rational());
  return algebraic(1, y, s, x, std::nullopt);
}

Point_2 Point_2::at_parameter(const Support_ptr& s, const Alg& tau) {
  if (tau.is_rational()) {
    const Rational& t = tau.rational();
    const Rational w = s->W[0] + t * (s->W[1] + t * s->W[2]);
    if (w == 0) throw Error(Error_kind::internal, "arc traits: a point at infinity");
    return Point_2((s->X[0] + t * (s->X[1] + t * s->X[2])) / w, (s->Y[0] + t * (s->Y[1] + t * s->Y[2])) / w);
  }
  // On a vertical (horizontal) line the x (y) is rational.
  const Conic& F = s->F;
  std::optional<Rational> x, y;
  if (s->linear && F[4] == 0) x = -F[5] / F[3];
  if (s->linear && F[3] == 0) y = -F[5] / F[4];
  return algebraic(2, tau, s, x, y);
}

bool Point_2::is_rational() const { return rep_->kind == 0; }
void Point_2::mark_on(const Support_ptr& s) const { rep_->on.push_back(s); }
bool Point_2::x_is_rational() const { return rep_->kind < 2 || rep_->has_xr; }
const Rational& Point_2::rational_x() const { return rep_->x; }
const Rational& Point_2::rational_y() const { return rep_->y; }

std::array<IV, 2> Point_2::box() const { return {rep_->ix, rep_->iy}; }

// Far cheaper than refining a to 2^-56 by the kernel.
bool double_bracket(const Alg& a, double& lo, double& hi) {
  const Poly1& m = a.polynomial();
  const int d = CGAL::degree(m);
  if (d < 1) return false;
  double c[8];
  if (d > 7) return false;
  for (int i = 0; i <= d; ++i) {
    c[i] = CGAL::to_double(m[i]);
    if (!std::isfinite(c[i])) return false;
  }
  const Rational& L = a.low();
  const Rational& H = a.high();
  const CGAL::Sign s_lo = m.sign_at(L);
  if (s_lo == CGAL::ZERO) return false;
  double x0 = CGAL::to_double(L), x1 = CGAL::to_double(H);
  if (!(x0 < x1) || !std::isfinite(x0) || !std::isfinite(x1)) return false;
  const auto f = [&](double x) {
    double v = c[d];
    for (int i = d - 1; i >= 0; --i) v = v * x + c[i];
    return v;
  };
  const double sl = static_cast<int>(s_lo);
  for (int it = 0; it < 200 && x1 - x0 > 0; ++it) {
    const double xm = 0.5 * (x0 + x1);
    if (xm <= x0 || xm >= x1) break;
    (f(xm) * sl > 0 ? x0 : x1) = xm;
  }
  double step = std::max(std::abs(x0), 1e-300) * 4e-16;
  for (int k = 0; k < 4; ++k, step *= 256) {
    const double a0 = x0 - step, a1 = x1 + step;
    const Rational q0(a0), q1(a1);
    if (q0 < L || q1 > H) return false;
    if (m.sign_at(q0) == s_lo && m.sign_at(q1) == -s_lo) {
      lo = a0;
      hi = a1;
      return true;
    }
  }
  return false;
}


bool Point_2::refine() const {
  Point_rep& r = *rep_;
  if (r.kind == 0) return false;
  if (r.prec >= 112) return false;  // doubles cannot get closer
  double lo, hi;
  if (double_bracket(r.a, lo, hi)) {
    r.prec = 112;
    set_boxes(r, Rational(lo), Rational(hi));
    return true;
  }
  r.prec = r.prec == 0 ? 56 : 2 * r.prec;
  const auto b = kernel().approximate_absolute_1_object()(r.a, r.prec);
  set_boxes(r, b.first, b.second);
  return true;
}

std::array<double, 2> Point_2::approx() const {
  if (rep_->kind != 0 && rep_->prec < 56) refine();
  return {CGAL::to_double((rep_->ix.inf() + rep_->ix.sup()) / 2), CGAL::to_double((rep_->iy.inf() + rep_->iy.sup()) / 2)};
}

namespace {

// Rational enclosure of c0 + c1 t + c2 t^2 over [lo, hi] (naive interval arithmetic, exact).
std::pair<Rational, Rational> rational_range(const std::array<Rational, 3>& c, const Rational& lo, const Rational& hi) {
  const auto mul = [](const std::pair<Rational, Rational>& a, const std::pair<Rational, Rational>& b) {
    const Rational p[4] = {a.first * b.first, a.first * b.second, a.second * b.first, a.second * b.second};
    return std::make_pair(*std::min_element(p, p + 4), *std::max_element(p, p + 4));
  };
  const std::pair<Rational, Rational> t{lo, hi};
  std::pair<Rational, Rational> r{c[2], c[2]};
  r = mul(r, t);
  r = {r.first + c[1], r.second + c[1]};
  r = mul(r, t);
  return {r.first + c[0], r.second + c[0]};
}

// The root of res (a polynomial in one coordinate) that is this point's coordinate C / W at
// tau: the only root whose certified double bracket meets the point's box, or else the one
// selected by exact rational enclosures of C(tau) / W(tau) at growing precision.
Alg select_root(const Point_2& pt, const Poly1& res, const std::array<Rational, 3>& C, int coordinate) {
  const Point_rep& p = pt.rep();
  if (CGAL::is_zero(res)) throw Error(Error_kind::internal, "arc traits: a zero resultant (a point at infinity)");
  std::vector<Alg> roots;
  for (const auto& [r, m] : real_roots(res)) {
    (void)m;
    roots.push_back(r);
  }
  if (roots.size() == 1) return roots[0];
  {
    // Doubles first: certified brackets of the roots against the point's box.
    pt.refine();
    const IV b = pt.box()[coordinate];
    std::vector<std::size_t> hit;
    for (std::size_t i = 0; i < roots.size(); ++i) {
      double lo, hi;
      IV r;
      if (roots[i].is_rational()) r = iv_of(roots[i].rational());
      else if (double_bracket(roots[i], lo, hi)) r = IV(lo, hi);
      else r = iv_of(roots[i].low(), roots[i].high());
      if (!(r.sup() < b.inf() || r.inf() > b.sup())) hit.push_back(i);
    }
    if (hit.size() == 1) return roots[hit[0]];
  }
  auto approx = kernel().approximate_absolute_1_object();
  for (int prec = 64;; prec *= 2) {
    const auto t = approx(p.a, prec);
    const auto c = rational_range(C, t.first, t.second), w = rational_range(p.s->W, t.first, t.second);
    std::vector<std::size_t> hit;
    if (w.first > 0 || w.second < 0) {
      const Rational q[4] = {c.first / w.first, c.first / w.second, c.second / w.first, c.second / w.second};
      const Rational lo = *std::min_element(q, q + 4), hi = *std::max_element(q, q + 4);
      for (std::size_t i = 0; i < roots.size(); ++i) {
        const auto ab = approx(roots[i], prec);
        if (!(ab.second < lo || ab.first > hi)) hit.push_back(i);
      }
      if (hit.size() == 1) return roots[hit[0]];
    }
    if (prec > (1 << 16)) throw Error(Error_kind::internal, "arc traits: cannot identify a coordinate");
  }
}

// Res_t(m(t), q(t)) for q = a t^2 + b t + c with a, b, c in Z[x] (q of degree <= 2 in t), as a
// polynomial in x with the same roots (up to a constant factor): m is reduced modulo q to
// (U t + V) / a^(d-1) by pseudo-division, and m(r1) m(r2) over q's roots is symmetric in them:
// a^(d-1) Res = U^2 c - U V b + V^2 a; the factor a^(d-1) is divided out exactly. Far cheaper
// than the general subresultant algorithm for these small degrees.
Poly1 resultant_with_quadratic(const Poly1& m, const Poly1& a, const Poly1& b, const Poly1& c) {
  const int d = CGAL::degree(m);
  if (CGAL::is_zero(a)) {
    // q = b t + c: Res = sum_i m_i (-c)^i b^(d - i).
    Poly1 r(0), cp(1);
    std::vector<Poly1> bp(d + 1, Poly1(1));
    for (int i = 1; i <= d; ++i) bp[i] = bp[i - 1] * b;
    for (int i = 0; i <= d; ++i) {
      r += Poly1(m[i]) * cp * bp[d - i];
      cp *= -c;
    }
    return r;
  }
  if (d == 0) return Poly1(m[0]);
  // Pseudo-remainder: rem = a^(d-1) m mod q, as U t + V.
  std::vector<Poly1> rem;
  for (int i = 0; i <= d; ++i) rem.push_back(Poly1(m[i]));
  for (int top = d; top >= 2; --top) {
    const Poly1 lead = rem[top];
    for (int i = 0; i < top; ++i) rem[i] *= a;
    // subtract lead t^(top-2) (b t + c); the t^top term cancels
    rem[top - 1] -= lead * b;
    rem[top - 2] -= lead * c;
    rem.pop_back();
  }
  const Poly1 U = rem.size() > 1 ? rem[1] : Poly1(0), V = rem[0];
  Poly1 r = U * U * c - U * V * b + V * V * a;
  for (int k = 0; k < d - 1 && CGAL::degree(a) >= 1; ++k) r = CGAL::integral_division(r, a);
  return r;
}

// Coordinate `coordinate` (0: x, 1: y) of P(tau) as an algebraic number: a root of the
// resultant in t of tau's polynomial and c W(t) - C(t), a polynomial in the coordinate c.
Alg parametric_coordinate(const Point_2& p, int coordinate) {
  const Point_rep& r = p.rep();
  const Poly1& m = r.a.polynomial();
  const Poly1& W = r.s->Wz;
  const Poly1& C = coordinate == 0 ? r.s->Xz : r.s->Yz;
  // q(t) = x W(t) - C(t), coefficients in Z[x].
  const auto coeff = [&](int k) {
    const Z wk = k <= CGAL::degree(W) ? W[k] : Z(0);
    const Z ck = k <= CGAL::degree(C) ? C[k] : Z(0);
    const Z e[2] = {-ck, wk};
    return Poly1(e, e + 2);
  };
  Poly1 res = resultant_with_quadratic(m, coeff(2), coeff(1), coeff(0));
  if (CGAL::is_zero(res) && CGAL::degree(W) >= 1) {
    // tau's polynomial m shares a root with W and C (a parameter where the trace is at infinity
    // and this coordinate's numerator vanishes too: degenerate scenes). tau itself is not one:
    // the point is finite. Those roots are removed from m and the resultant taken again.
    const Poly1 g = CGAL::gcd(m, W);
    if (CGAL::degree(g) >= 1) res = resultant_with_quadratic(CGAL::integral_division(m, g), coeff(2), coeff(1), coeff(0));
  }
  return select_root(p, res, coordinate == 0 ? r.s->X : r.s->Y, coordinate);
}

}  // namespace

const Alg& Point_2::x() const {
  Point_rep& r = *rep_;
  if (!r.xa) {
    if (r.kind < 2 || r.has_xr) r.xa = Alg(r.x);
    else r.xa = parametric_coordinate(*this, 0);
  }
  return *r.xa;
}

const Alg& Point_2::y() const {
  Point_rep& r = *rep_;
  if (!r.ya) {
    if (r.kind == 0 || (r.kind == 2 && r.has_yr)) r.ya = Alg(r.y);
    else if (r.kind == 1) r.ya = r.a;
    else r.ya = parametric_coordinate(*this, 1);
  }
  return *r.ya;
}

int Point_2::sign_at(const Conic& G) const {
  Point_rep& r = *rep_;
  if (r.kind == 0) {
    {
      CGAL::Protect_FPU_rounding<true> guard;
      const IV v = conic_at(conic_iv(G), r.ix, r.iy);
      if (v.inf() > 0) return 1;
      if (v.sup() < 0) return -1;
    }
    return sgn(conic_value(G, r.x, r.y));
  }
  if (r.kind == 1) {
    const Rational& x = r.x;
    const Rational c[3] = {G[0] * x * x + G[3] * x + G[5], G[2] * x + G[4], G[1]};
    if (c[0] == 0 && c[1] == 0 && c[2] == 0) return 0;
    do {
      CGAL::Protect_FPU_rounding<true> guard;
      const IV y = r.iy;
      const IV v = iv_of(c[0]) + y * (iv_of(c[1]) + y * iv_of(c[2]));
      if (v.inf() > 0) return 1;
      if (v.sup() < 0) return -1;
    } while (refine());
    return static_cast<int>(kernel().sign_at_1_object()(integer_poly(c, 3), r.a));
  }
  const std::array<IV, 6> g = conic_iv(G);
  do {
    CGAL::Protect_FPU_rounding<true> guard;
    const IV X = eval(r.s->Xi, r.it), Y = eval(r.s->Yi, r.it), W = eval(r.s->Wi, r.it);
    const IV v = g[0] * X * X + g[1] * Y * Y + g[2] * X * Y + g[3] * X * W + g[4] * Y * W + g[5] * W * W;
    if (v.inf() > 0) return 1;
    if (v.sup() < 0) return -1;
  } while (refine());
  const Poly1 h = homogenised(*r.s, G);
  if (CGAL::is_zero(h)) return 0;
  return static_cast<int>(kernel().sign_at_1_object()(h, r.a));
}

namespace {

bool y_is_rational(const Point_rep& r) { return r.kind == 0 || (r.kind == 2 && r.has_yr); }

int compare_coordinate(const Point_2& p, const Point_2& q, int c) {
  if (p.same_object(q)) return 0;
  const Point_rep &a = p.rep(), &b = q.rep();
  const bool ra = c == 0 ? p.x_is_rational() : y_is_rational(a);
  const bool rb = c == 0 ? q.x_is_rational() : y_is_rational(b);
  if (ra && rb) return CGAL::compare(c == 0 ? a.x : a.y, c == 0 ? b.x : b.y);
  // One parametrisation, equal parameters: the same point.
  if (a.kind == 2 && b.kind == 2 && a.s == b.s && kernel().compare_1_object()(a.a, b.a) == CGAL::EQUAL) return 0;
  for (;;) {
    const IV u = p.box()[c], v = q.box()[c];
    if (u.sup() < v.inf()) return -1;
    if (u.inf() > v.sup()) return 1;
    const bool pr = p.refine(), qr = q.refine();  // both, not short-circuited
    if (!pr && !qr) break;
  }
  const Conic axis = c == 0 ? Conic{Rational(0), Rational(0), Rational(0), Rational(1), Rational(0), Rational(0)}
                            : Conic{Rational(0), Rational(0), Rational(0), Rational(0), Rational(1), Rational(0)};
  if (rb) {
    Conic g = axis;
    g[5] = -(c == 0 ? b.x : b.y);
    return p.sign_at(g);
  }
  if (ra) {
    Conic g = axis;
    g[5] = -(c == 0 ? a.x : a.y);
    return -q.sign_at(g);
  }
  return static_cast<int>(kernel().compare_1_object()(c == 0 ? p.x() : p.y(), c == 0 ? q.x() : q.y()));
}

}  // namespace

int compare_x(const Point_2& p, const Point_2& q) { return compare_coordinate(p, q, 0); }
int compare_y(const Point_2& p, const Point_2& q) { return compare_coordinate(p, q, 1); }
int compare_xy(const Point_2& p, const Point_2& q) {
  if (p.same_object(q)) return 0;
  const int c = compare_x(p, q);
  return c != 0 ? c : compare_y(p, q);
}

Rational rational_between_x(const Point_2& p, const Point_2& q) {
  if (p.x_is_rational() && q.x_is_rational()) {
    const Rational a = p.rational_x(), b = q.rational_x();
    if (!(a < b)) throw Error(Error_kind::internal, "arc traits: rational_between_x of unordered points");
    const Rational d = (b - a) / 4;
    return simplest_rational(a + d, b - d);
  }
  for (;;) {
    const IV u = p.box()[0], v = q.box()[0];
    if (u.sup() < v.inf()) {
      const Rational a(u.sup()), b(v.inf());
      const Rational d = (b - a) / 4;
      return simplest_rational(a + d, b - d);
    }
    const bool pr = p.refine(), qr = q.refine();
    if (!pr && !qr) break;
  }
  return kernel().bound_between_1_object()(p.x(), q.x());
}

}  // namespace penumbra::arc
