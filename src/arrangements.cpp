#include "penumbra/arrangements.h"

#include "penumbra/error.h"
#include "penumbra/traces.h"

#include "arc_traits.h"
#include "arrangements_detail.h"
#include "box_index.h"

#include <CGAL/Arr_batched_point_location.h>
#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arrangement_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace penumbra {

namespace {

using Base_traits = arc::Arc_traits_2;
using Traits = CGAL::Arr_consolidated_curve_data_traits_2<Base_traits, int>;
using Dcel = CGAL::Arr_face_extended_dcel<Traits, int>;
using Arr = CGAL::Arrangement_2<Traits, Dcel>;
using Alg = arc::Alg;
using Poly1 = arc::Poly1;
using Base_xcv = arc::X_monotone_curve_2;
using Xcv = Traits::X_monotone_curve_2;
using Point = Traits::Point_2;

static_assert(std::is_same<arc::AK::Bound, Rational>::value, "the algebraic kernel's bounds are our rationals");

const Base_traits& base_traits() {
  static const Base_traits t;
  return t;
}

Poly_t minus(const Poly_t& a, const Poly_t& b) {
  Poly_t r;
  for (int i = 0; i < 3; ++i) r.c[i] = a.c[i] - b.c[i];
  return r;
}
Poly_t scaled(const Poly_t& a, const Rational& k) {
  Poly_t r;
  for (int i = 0; i < 3; ++i) r.c[i] = a.c[i] * k;
  return r;
}

// floor(log2 |q|) within one: the bit length of q's numerator minus that of its denominator
// (q != 0), so |q| / 2^e lies in (1/2, 2).
long binary_exponent(const Rational& q) {
  return static_cast<long>(mpz_sizeinbase(mpq_numref(q.mpq()), 2)) - static_cast<long>(mpz_sizeinbase(mpq_denref(q.mpq()), 2));
}

// 2^-e for the largest binary_exponent e of the non-zero c[i] (1 when all are zero): the c[i]
// times it have their largest magnitude in (1/2, 2). Exact.
Rational normalising_factor(const Rational* c, std::size_t n) {
  bool any = false;
  long e = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (c[i] != 0) {
      const long k = binary_exponent(c[i]);
      if (!any || k > e) e = k;
      any = true;
    }
  if (!any || e == 0) return Rational(1);
  const CGAL::Gmpz p = CGAL::Gmpz(1) << static_cast<unsigned long>(e > 0 ? e : -e);
  return e > 0 ? Rational(CGAL::Gmpz(1), p) : Rational(p);
}

// The support of a conic trace, its equation and its parametrisation each scaled by a power of
// two first (exact: neither the curve, nor P(t) = (X / W, Y / W), nor a sign changes). Scene
// coordinates with many digits give traces with coefficients of thousands of bits (100-digit
// decimals: about 2,000), beyond the range of doubles; scaled, the support's interval filters,
// its points' boxes and their approximations stay finite.
arc::Support_ptr normalised_support(const Trace& tr) {
  arc::Conic F = tr.conic;
  const Rational kf = normalising_factor(F.data(), F.size());
  for (Rational& c : F) c *= kf;
  std::array<Rational, 3> X = tr.X.c, Y = tr.Y.c, W = tr.W.c;
  const Rational all[9] = {X[0], X[1], X[2], Y[0], Y[1], Y[2], W[0], W[1], W[2]};
  const Rational kp = normalising_factor(all, 9);
  for (int i = 0; i < 3; ++i) {
    X[i] *= kp;
    Y[i] *= kp;
    W[i] *= kp;
  }
  return arc::make_support(F, X, Y, W);
}

// X' W - X W' (degree <= 2 for quadratic X, W: the cubic terms cancel).
Poly_t x_derivative_numerator(const Poly_t& X, const Poly_t& W) {
  Poly_t r;
  const auto& x = X.c;
  const auto& w = W.c;
  r.c[0] = x[1] * w[0] - x[0] * w[1];
  r.c[1] = 2 * (x[2] * w[0] - x[0] * w[2]);
  r.c[2] = x[2] * w[1] - x[1] * w[2];
  return r;
}

// A rational strictly between the algebraic reals a < b, short when possible.
Rational rational_between(const Alg& a, const Alg& b) {
  auto approx_abs = arc::kernel().approximate_absolute_1_object();
  for (int prec = 8;; prec *= 2) {
    const auto ia = approx_abs(a, prec);
    const auto ib = approx_abs(b, prec);
    if (ia.second < ib.first) {
      // Short, and away from both ends: within the middle half of the gap.
      const Rational q = (ib.first - ia.second) / 4;
      return simplest_rational(ia.second + q, ib.first - q);
    }
    if (prec > 1 << 16) return arc::kernel().bound_between_1_object()(a, b);
  }
}

// A short rational beyond the algebraic real a, towards `bound` (above a when `above`), at most
// 1e-12 (relative) from a and strictly between a and bound.
Rational rational_near(const Alg& a, const Alg& bound, bool above) {
  auto approx_abs = arc::kernel().approximate_absolute_1_object();
  for (int prec = 64;; prec *= 2) {
    const auto ia = approx_abs(a, prec);
    const auto ib = approx_abs(bound, prec);
    const Rational slack = (CGAL::abs(ia.first) + 1) / (Rational(1000000) * Rational(1000000));
    if (above && ia.second < ib.first) return simplest_rational(ia.second, CGAL::min(ia.second + slack, (ia.second + ib.first) / 2));
    if (!above && ib.second < ia.first) return simplest_rational(CGAL::max(ia.first - slack, (ib.second + ia.first) / 2), ia.first);
    if (prec > 1 << 16) throw Error(Error_kind::internal, "arrangement: cannot separate two break points");
  }
}

// The value of a when it is rational, else nothing. A point built as P(tau) for an algebraic
// parameter (an intersection) has algebraic coordinates even when they are rational (a rational
// root of a quartic that was not factored), so a rational candidate is tried: the simplest
// rational q in narrower and narrower isolating intervals of a, kept when a's polynomial vanishes
// at q exactly (the interval holds no other root, so then q = a). Exact; a rational whose
// denominator has more than about 1000 bits is not recognised (nothing: taken for algebraic).
std::optional<Rational> rational_value(const Alg& a) {
  if (a.is_rational()) return a.rational();
  const Poly1& p = a.polynomial();
  auto approx_abs = arc::kernel().approximate_absolute_1_object();
  for (int prec = 32; prec <= 2048; prec *= 2) {
    const auto iv = approx_abs(a, prec);
    const Rational q = simplest_rational(iv.first, iv.second);
    Rational v(0);
    for (int i = CGAL::degree(p); i >= 0; --i) v = v * q + Rational(p[i]);
    if (v == 0) return q;
  }
  return std::nullopt;
}

// A rational r as an exact coordinate: the root of den(r) u - num(r), in [r, r].
Exact_coordinate rational_coordinate(const Rational& r) {
  Exact_coordinate e;
  const Rational c[2] = {-r, Rational(1)};
  for (const CGAL::Gmpz& z : scaled_to_integers(c, 2)) e.polynomial.push_back(to_string(Rational(z)));
  e.lo = e.hi = to_string(r);
  e.approx = CGAL::to_double(r);
  return e;
}

// A narrow isolating interval of a: a certified bracket of doubles a few ulps apart, or the
// kernel's refinement to width 2^-64 when there is none.
std::pair<Rational, Rational> isolating_interval(const Alg& a) {
  double lo, hi;
  if (arc::double_bracket(a, lo, hi) && std::isfinite(lo) && std::isfinite(hi)) return {Rational(lo), Rational(hi)};
  return arc::kernel().approximate_absolute_1_object()(a, 64);
}

Exact_coordinate exact_coordinate(const Alg& a) {
  if (a.is_rational()) return rational_coordinate(a.rational());
  Exact_coordinate e;
  const Poly1& p = a.polynomial();
  for (int i = 0; i <= CGAL::degree(p); ++i) {
    std::ostringstream os;
    os << p[i];
    e.polynomial.push_back(os.str());
  }
  const auto iv = isolating_interval(a);
  e.lo = to_string(iv.first);
  e.hi = to_string(iv.second);
  e.approx = CGAL::to_double((iv.first + iv.second) / 2);
  return e;
}

// The y of a point with x-coordinate x on the line u x + v y + w = 0 (v != 0), as an algebraic
// number directly: y = alpha x + beta is a root of p((y - beta) / alpha) for x's polynomial p,
// and the affine image of x's isolating interval isolates it (the map is a bijection of the
// roots). Exact, and cheaper than the point's own y (a resultant).
Exact_coordinate exact_y_on_line(const Alg& x, const Rational& u, const Rational& v, const Rational& w) {
  const Rational alpha = -u / v, beta = -w / v;
  if (x.is_rational() || alpha == 0) return rational_coordinate(alpha == 0 ? beta : alpha * x.rational() + beta);
  Exact_coordinate e;
  const Poly1& p = x.polynomial();
  const int d = CGAL::degree(p);
  // q(y) = sum_i p_i ((y - beta) / alpha)^i, coefficients constant term first.
  std::vector<Rational> q(d + 1, Rational(0)), power{Rational(1)};  // power = ((y - beta) / alpha)^i
  const Rational a0 = -beta / alpha, a1 = Rational(1) / alpha;    // (y - beta) / alpha = a0 + a1 y
  for (int i = 0; i <= d; ++i) {
    for (std::size_t k = 0; k < power.size(); ++k) q[k] += Rational(p[i]) * power[k];
    std::vector<Rational> next(power.size() + 1, Rational(0));
    for (std::size_t k = 0; k < power.size(); ++k) {
      next[k] += power[k] * a0;
      next[k + 1] += power[k] * a1;
    }
    power = std::move(next);
  }
  for (const CGAL::Gmpz& z : scaled_to_integers(q.data(), q.size())) e.polynomial.push_back(to_string(Rational(z)));
  const auto iv = isolating_interval(x);
  Rational lo = alpha * iv.first + beta, hi = alpha * iv.second + beta;
  if (hi < lo) std::swap(lo, hi);
  e.lo = to_string(lo);
  e.hi = to_string(hi);
  e.approx = CGAL::to_double((lo + hi) / 2);
  return e;
}

std::array<double, 2> approx(const Point& p) { return p.approx(); }

// The branch (arc_traits.h) of the support's curve at a rational point inside a piece.
int branch_at(const arc::Support& s, const Rational& x, const Rational& y) {
  const auto& F = s.F;
  if (s.linear) return CGAL::sign(F[4]);
  if (F[1] == 0) return CGAL::sign(F[2] * x + F[4]);
  return CGAL::sign(F[2] * x + 2 * F[1] * y + F[4]);
}

}  // namespace

struct Plane_arrangement::Impl {
  Window window;
  Arr arr;
  std::vector<Curve_info> curves;
  std::size_t inserted = 0;
  bool all_pairs_sample_search = false;  // tests: segment_is_free tries every edge (no index)

  explicit Impl(const Window& w) : window(w) {
    if (!(w.x0 < w.x1) || !(w.y0 < w.y1)) throw Error(Error_kind::bad_input, "arrangement: empty window");
    const std::pair<Rational, Rational> c[4] = {{w.x0, w.y0}, {w.x1, w.y0}, {w.x1, w.y1}, {w.x0, w.y1}};
    std::vector<Xcv> sides;
    for (int i = 0; i < 4; ++i) {
      Curve_info ci;
      ci.window_side = true;
      ci.linear = true;
      curves.push_back(ci);
      sides.emplace_back(rational_segment(c[i], c[(i + 1) % 4]), static_cast<int>(curves.size()) - 1);
    }
    CGAL::insert(arr, sides.begin(), sides.end());
  }

  bool is_window_edge(Arr::Halfedge_const_handle h) const {
    for (int id : h->curve().data())
      if (curves[id].window_side) return true;
    return false;
  }
  int first_curve(Arr::Halfedge_const_handle h) const {
    int best = -1;
    for (int id : h->curve().data())
      if (!curves[id].window_side && (best < 0 || id < best)) best = id;
    return best;
  }

  // The line supporting a non-window edge, or nullptr for a conic (window sides: handled by
  // their own data, the window's lines).
  const Curve_info* linear_curve(Arr::Halfedge_const_handle h) const {
    const int id = first_curve(h);
    if (id < 0) return nullptr;
    const Curve_info& c = curves[id];
    return c.linear && c.conic[4] != 0 ? &c : nullptr;
  }

  // A non-vertical line (not a window side) through the vertex, from its incident edges.
  const Curve_info* line_through(Arr::Vertex_const_handle v) const {
    auto c = v->incident_halfedges();
    const auto first = c;
    do {
      if (!c->curve().is_vertical())
        if (const Curve_info* line = linear_curve(c)) return line;
    } while (++c != first);
    return nullptr;
  }

  std::array<double, 2> approx_vertex(Arr::Vertex_const_handle v) const { return approx(v->point()); }

  bool strictly_inside(const Rational& x, const Rational& y) const {
    return window.x0 < x && x < window.x1 && window.y0 < y && y < window.y1;
  }

  void add_trace(const Trace& tr, int trace_index, std::vector<Xcv>& out) {
    auto cmp = arc::kernel().compare_1_object();
    Curve_info ci;
    ci.linear = tr.linear;
    ci.conic = tr.conic;
    ci.trace = trace_index;
    ci.lit_side = tr.lit_side;
    curves.push_back(ci);
    const int id = static_cast<int>(curves.size()) - 1;

    if (tr.linear && std::max({tr.X.degree(), tr.Y.degree(), tr.W.degree()}) <= 1) {
      add_linear_trace(tr, id, out);
      return;
    }
    const Poly_t D = x_derivative_numerator(tr.X, tr.W);
    // Breakpoints strictly inside (t0, t1): kind 1 = at infinity, 2 = vertical tangent (or fold),
    // 4 = on a line of a window side.
    std::vector<std::pair<Alg, int>> br;
    const Alg lo(tr.t0), hi(tr.t1);
    // Roots are isolated only for polynomials that may vanish in [t0, t1] (exact signs).
    const auto add_roots = [&](const Poly_t& p, int kind) {
      if (!may_have_root_in(p, tr.t0, tr.t1)) return;
      // (A constant or zero polynomial has no roots: zero means the whole trace is on that line.)
      for (const auto& [r, m] : arc::real_roots(arc::integer_poly(p.c.data(), p.c.size()))) {
        (void)m;
        if (cmp(r, lo) == CGAL::LARGER && cmp(r, hi) == CGAL::SMALLER) br.emplace_back(r, kind);
      }
    };
    add_roots(tr.W, 1);
    add_roots(D, 2);
    const Window& w = window;
    add_roots(minus(tr.X, scaled(tr.W, w.x0)), 4);
    add_roots(minus(tr.X, scaled(tr.W, w.x1)), 4);
    add_roots(minus(tr.Y, scaled(tr.W, w.y0)), 4);
    add_roots(minus(tr.Y, scaled(tr.W, w.y1)), 4);
    std::sort(br.begin(), br.end(), [&](const auto& a, const auto& b) { return cmp(a.first, b.first) == CGAL::SMALLER; });
    std::vector<std::pair<Alg, int>> nodes{{lo, 0}};
    for (const auto& b : br) {
      if (cmp(nodes.back().first, b.first) == CGAL::EQUAL) nodes.back().second |= b.second;
      else nodes.push_back(b);
    }
    nodes.emplace_back(hi, 0);

    const auto point_at = [&](const Rational& t) {
      const auto p = trace_point(tr, t);
      if (!p) throw Error(Error_kind::internal, "arrangement: trace point at infinity");
      return *p;
    };
    const arc::Support_ptr support = tr.linear ? nullptr : normalised_support(tr);

    for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
      const Rational tm = rational_between(nodes[i].first, nodes[i + 1].first);
      const auto pm = trace_point(tr, tm);
      if (!pm || !strictly_inside(pm->first, pm->second)) continue;
      // Ends: rational, rounded outward (a crossing of a window side), or critical.
      const auto& A = nodes[i];
      const auto& B = nodes[i + 1];
      if ((A.second & 1) || (B.second & 1)) throw Error(Error_kind::internal, "arrangement: a piece inside the window reaches infinity");
      if (tr.linear) {
        if ((A.second & 2) || (B.second & 2)) {
          std::ostringstream os;
          os << "trace " << trace_index << " (arc " << (tr.arcs.empty() ? -1 : tr.arcs[0])
             << ") folds back on its line: a degenerate eee section the arrangement cannot represent";
          throw Error(Error_kind::not_supported, os.str());
        }
      }
      // The end point at node k: a vertical tangency point (exact, P(tau)), or the point of a
      // rational parameter (the node's, or one just beyond a window crossing).
      const auto end_point = [&](std::size_t k, bool upper) -> Point {
        const auto& N = nodes[k];
        if ((N.second & 2) && support) return arc::Point_2::at_parameter(support, N.first);
        Rational t;
        if (N.first.is_rational()) t = N.first.rational();
        else t = upper ? rational_near(N.first, nodes[k + 1].first, true) : rational_near(N.first, nodes[k - 1].first, false);
        const auto p = point_at(t);
        return Point(p.first, p.second);
      };
      const Point pa = end_point(i, false), pb = end_point(i + 1, true);
      if (arc::compare_xy(pa, pb) == 0) continue;  // a zero-length piece
      if (tr.linear) {
        out.emplace_back(rational_segment({pa.rational_x(), point_at_rational_y(pa)}, {pb.rational_x(), point_at_rational_y(pb)}), id);
        ++inserted;
        continue;
      }
      const int branch = branch_at(*support, pm->first, pm->second);
      if (branch == 0) throw Error(Error_kind::internal, "arrangement: a vertical tangent inside an x-monotone piece");
      out.emplace_back(Base_xcv(support, pa, pb, branch), id);
      ++inserted;
    }
  }

  static Rational point_at_rational_y(const Point& p) {
    if (!p.is_rational()) throw Error(Error_kind::internal, "arrangement: an irrational end point of a segment");
    return p.rational_y();
  }

  // A trace that is a line with P(t) projective-linear in t: every break point is rational
  // (where the line of parameter t is parallel to the plane, or crosses a window side's line).
  void add_linear_trace(const Trace& tr, int id, std::vector<Xcv>& out) {
    std::vector<Rational> ts{tr.t0, tr.t1};
    const auto root = [&](const Poly_t& p) {
      if (p.c[1] != 0) {
        const Rational r = -p.c[0] / p.c[1];
        if (tr.t0 < r && r < tr.t1) ts.push_back(r);
      }
    };
    const Window& w = window;
    root(tr.W);
    root(minus(tr.X, scaled(tr.W, w.x0)));
    root(minus(tr.X, scaled(tr.W, w.x1)));
    root(minus(tr.Y, scaled(tr.W, w.y0)));
    root(minus(tr.Y, scaled(tr.W, w.y1)));
    std::sort(ts.begin(), ts.end());
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    // Consecutive kept pieces are joined into one segment (the line is the same).
    std::optional<std::pair<Rational, Rational>> start, end;
    const auto flush = [&]() {
      if (start && end && *start != *end) {
        out.emplace_back(rational_segment(*start, *end), id);
        ++inserted;
      }
      start.reset();
      end.reset();
    };
    for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
      const Rational tm = (ts[i] + ts[i + 1]) / 2;
      const auto pm = trace_point(tr, tm);
      if (!pm || !strictly_inside(pm->first, pm->second)) {
        flush();
        continue;
      }
      const auto a = trace_point(tr, ts[i]), b = trace_point(tr, ts[i + 1]);
      if (!a || !b) throw Error(Error_kind::internal, "arrangement: a piece inside the window reaches infinity");
      if (!start) start = *a;
      end = *b;
    }
    flush();
  }

  // The segment between two distinct rational points (its equation's sign, so its branch,
  // depends on their order: the traits compare branches relative to the normalised equation).
  static Base_xcv rational_segment(const std::pair<Rational, Rational>& a, const std::pair<Rational, Rational>& b) {
    const arc::Support_ptr s = arc::make_segment_support(a.first, a.second, b.first, b.second);
    return Base_xcv(s, Point(a.first, a.second), Point(b.first, b.second), CGAL::sign(s->F[4]));
  }

  // Whether the face of the window-side halfedge h (the face on its left) is inside the window,
  // exactly: from the side it lies on and its direction (CGAL orders a vertical curve bottom to
  // top). (Was the sign of a cross product in doubles, which is noise on a window edge 1e-25
  // long between two curves crossing a side at almost one point: the unbounded face was taken
  // for an inner one and label_faces crashed on it.)
  bool inner_side(Arr::Halfedge_const_handle h) const {
    const Point& s = h->source()->point();
    const bool l2r = h->direction() == CGAL::ARR_LEFT_TO_RIGHT;
    if (h->curve().is_vertical()) return (arc::compare_x(s, Point(window.x1, window.y0)) == 0) == l2r;  // right side: upwards
    return (arc::compare_y(s, Point(window.x0, window.y0)) == 0) == l2r;                                // bottom side: rightwards
  }

  // Faces inside the window: reached from the inner side of the window's sides.
  std::vector<Arr::Face_handle> inside_faces() {
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) f->set_data(-3);
    std::deque<Arr::Face_handle> queue;
    for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
      if (!is_window_edge(e)) continue;
      for (Arr::Halfedge_handle h : {Arr::Halfedge_handle(e), Arr::Halfedge_handle(e->twin())}) {
        if (inner_side(h) && h->face()->data() == -3) {
          h->face()->set_data(-4);
          queue.push_back(h->face());
        }
      }
    }
    std::vector<Arr::Face_handle> inside;
    while (!queue.empty()) {
      Arr::Face_handle f = queue.front();
      queue.pop_front();
      inside.push_back(f);
      const auto visit = [&](Arr::Ccb_halfedge_circulator c) {
        const auto first = c;
        do {
          if (!is_window_edge(c)) {
            Arr::Face_handle g = c->twin()->face();
            if (g->data() == -3) {
              g->set_data(-4);
              queue.push_back(g);
            }
          }
        } while (++c != first);
      };
      if (f->has_outer_ccb())
        for (auto o = f->outer_ccbs_begin(); o != f->outer_ccbs_end(); ++o) visit(*o);
      for (auto in = f->inner_ccbs_begin(); in != f->inner_ccbs_end(); ++in) visit(*in);
    }
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
      if (f->data() == -3) f->set_data(-1);
    return inside;
  }

  // The face containing each query point (a default handle when the point is on an edge or a
  // vertex), by one batched sweep; the results map back to the queries by exact comparison.
  std::vector<Arr::Face_const_handle> locate_faces(const std::vector<Point>& qs) const {
    using Result = CGAL::Arr_point_location_result<Arr>;
    std::vector<std::pair<Point, Result::Type>> located;
    CGAL::locate(arr, qs.begin(), qs.end(), std::back_inserter(located));
    std::vector<std::size_t> order(qs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto cmp = base_traits().compare_xy_2_object();
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cmp(qs[a], qs[b]) == CGAL::SMALLER; });
    std::sort(located.begin(), located.end(), [&](const auto& a, const auto& b) { return cmp(a.first, b.first) == CGAL::SMALLER; });
    std::vector<Arr::Face_const_handle> out(qs.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < order.size(); ++i) {
      while (k < located.size() && cmp(located[k].first, qs[order[i]]) == CGAL::SMALLER) ++k;
      if (k < located.size() && cmp(located[k].first, qs[order[i]]) == CGAL::EQUAL)
        if (const Arr::Face_const_handle* f = boost::get<Arr::Face_const_handle>(&located[k].second)) out[order[i]] = *f;
    }
    return out;
  }

  // The edges of the arrangement with their curves' boxes in a Box_index (box_index.h), for
  // segment_is_free: built by label_faces, which does not change the edges.
  struct Edge_index {
    std::vector<Arr::Halfedge_const_handle> edges;
    std::vector<detail::Box2> box_of;  // of edges[i]'s curve
    detail::Box_index boxes;
  };
  Edge_index edge_index() const {
    Edge_index ix;
    for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
      const auto& b = e->curve().bbox();
      ix.edges.push_back(e);
      ix.box_of.push_back({b[0].inf(), b[1].sup(), b[2].inf(), b[3].sup()});
    }
    ix.boxes = detail::Box_index(ix.box_of);
    return ix;
  }

  // Whether the vertical segment from `on` (a point of h's curve, excluded) up (`up`) or down to
  // s (included) meets no edge other than h. Exact; an edge that might touch it counts as a hit.
  // Only the edges whose boxes meet the segment's box can meet it: `ix` lists them, and they are
  // tried in the arrangement's edge order, as a loop over every edge would (the exact tests
  // refine the points' cached boxes, which later choices of sample points read: the same tests
  // in the same order keep every sample point, and so every output, as it was).
  bool segment_is_free(const Edge_index& ix, Arr::Halfedge_const_handle h, const Point& on, const Point& s, bool up,
                       std::vector<std::size_t>& candidates) const {
    const auto sb = s.box(), ob = on.box();
    const double x_lo = sb[0].inf(), x_hi = sb[0].sup();
    const double y_lo = std::min(sb[1].inf(), ob[1].inf()), y_hi = std::max(sb[1].sup(), ob[1].sup());
    const auto free_of = [&](std::size_t id) {
      const Arr::Halfedge_const_handle e = ix.edges[id];
      if (e == h || e->twin() == h) return true;
      const Base_xcv& c = e->curve();
      if (c.is_vertical()) return arc::compare_x(s, c.left()) != 0;
      if (arc::compare_x(s, c.left()) < 0 || arc::compare_x(s, c.right()) > 0) return true;
      const int ys = arc::compare_y_at_x(s, c);
      if (ys == 0) return false;
      const int yo = arc::compare_y_at_x(on, c);
      // Blocked iff c's y at x lies in (on, s]: s above c and on at or below c (mirrored down).
      return !(up ? (ys > 0 && yo <= 0) : (ys < 0 && yo >= 0));
    };
    const detail::Box2 q{x_lo, x_hi, y_lo, y_hi};
    candidates.clear();
    if (all_pairs_sample_search) {
      for (std::size_t id = 0; id < ix.edges.size(); ++id)  // the reference: every edge's box
        if (detail::boxes_meet(ix.box_of[id], q)) candidates.push_back(id);
    } else {
      ix.boxes.for_each_meeting(q, [&](std::size_t id) {
        candidates.push_back(id);
        return true;
      });
      std::sort(candidates.begin(), candidates.end());
    }
    for (std::size_t id : candidates)
      if (!free_of(id)) return false;
    return true;
  }

  // A rational point strictly inside the face of the non-vertical halfedge h (on its left:
  // above h when h runs left to right, below it otherwise), constructed exactly: at a rational
  // x strictly inside h's x-range, strictly between h's point there and the nearest point of any
  // other edge on that vertical line beyond it (the window's sides close the face, so there is
  // one). No edge crosses the open vertical segment between the two (an edge through it would
  // give a nearer point; no vertex lies inside h), so the point is in h's face, however thin
  // the face is. Nothing if h is vertical. Costs one exact pass over the edges.
  std::optional<std::pair<Rational, Rational>> exact_sample_point(Arr::Halfedge_const_handle h) const {
    if (h->curve().is_vertical()) return std::nullopt;
    const Point &pa = h->source()->point(), &pb = h->target()->point();
    const bool l2r = h->direction() == CGAL::ARR_LEFT_TO_RIGHT;
    const Rational xm = l2r ? arc::rational_between_x(pa, pb) : arc::rational_between_x(pb, pa);
    Point on;
    if (const Curve_info* line = linear_curve(h)) {
      const auto& c = line->conic;
      on = Point(xm, -(c[3] * xm + c[5]) / c[4]);
    } else {
      on = static_cast<const Base_xcv&>(h->curve()).point_at_x(xm);
    }
    std::optional<Point> best;  // the nearest point beyond `on` (above it when l2r)
    const auto consider = [&](const Point& p) {
      const int s = arc::compare_y(p, on);
      if (l2r ? s <= 0 : s >= 0) return;
      if (!best || (l2r ? arc::compare_y(p, *best) < 0 : arc::compare_y(p, *best) > 0)) best = p;
    };
    const Point q(xm, Rational(0));
    const auto xi = CGAL::to_interval(xm);
    for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
      if (Arr::Halfedge_const_handle(e) == h || Arr::Halfedge_const_handle(e->twin()) == h) continue;
      const Base_xcv& c = e->curve();
      const auto& b = c.bbox();
      if (b[1].sup() < xi.first || b[0].inf() > xi.second) continue;
      if (arc::compare_x(q, c.left()) < 0 || arc::compare_x(q, c.right()) > 0) continue;
      if (c.is_vertical()) {
        // Wholly above or below `on` (it cannot cross h inside h): its nearer end counts.
        consider(c.left());
        consider(c.right());
        continue;
      }
      consider(c.point_at_x(xm));
    }
    if (!best) return std::nullopt;
    const Rational y = l2r ? rational_between(on.y(), best->y()) : rational_between(best->y(), on.y());
    return std::make_pair(xm, y);
  }

  void label_faces(const std::function<int(const Rational&, const Rational&)>& label) {
    std::vector<Arr::Face_handle> inside = inside_faces();
    const Edge_index ix = edge_index();
    std::vector<std::size_t> candidates;
    // Candidate halfedges per face: those of its outer boundary, longest x-extent first.
    struct Job {
      Arr::Face_handle f;
      std::vector<Arr::Halfedge_handle> hs;
      double size = 0;
      bool done = false;
      std::pair<Rational, Rational> point;
    };
    std::vector<Job> jobs;
    std::map<Arr::Vertex_const_handle, double> vertex_x;
    const auto xapprox = [&](Arr::Vertex_const_handle v) {
      auto it = vertex_x.find(v);
      if (it == vertex_x.end()) {
        it = vertex_x.emplace(v, v->point().approx()[0]).first;
      }
      return it->second;
    };
    for (Arr::Face_handle f : inside) {
      Job j;
      j.f = f;
      // Halfedges by x-extent (from the cheap isolating intervals of the end points' x).
      double xmin = 1e300, xmax = -1e300;
      std::vector<std::pair<double, Arr::Halfedge_handle>> hs;
      auto c = *f->outer_ccbs_begin();
      const auto first = c;
      do {
        const double a = xapprox(c->source()), b = xapprox(c->target());
        xmin = std::min({xmin, a, b});
        xmax = std::max({xmax, a, b});
        if (!c->curve().is_vertical()) hs.emplace_back(-std::abs(b - a), Arr::Halfedge_handle(c));
      } while (++c != first);
      std::stable_sort(hs.begin(), hs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (std::size_t k = 0; k < hs.size() && k < 4; ++k) j.hs.push_back(hs[k].second);
      j.size = std::isfinite(xmax - xmin) ? std::max(1e-300, xmax - xmin) : 0;  // 0: exact sample only
      jobs.push_back(std::move(j));
    }
    // Each candidate (x, y) lies just above (below) a left-to-right (right-to-left) halfedge h of
    // the face, at a rational x inside h's x-range: it is in the face iff the vertical segment
    // from h's curve to it meets no other edge, which is checked exactly (edges whose boxes miss
    // the segment are skipped), so no point location is needed.
    for (Job& j : jobs) {
      for (int round = 0; round < 24 && !j.done && j.size > 0; ++round) {
        const Rational delta = Rational(j.size / 4) / Rational(CGAL::Gmpz(1) << (3 * round));
        for (Arr::Halfedge_handle h : j.hs) {
          const Point &pa = h->source()->point(), &pb = h->target()->point();
          const bool l2r = h->direction() == CGAL::ARR_LEFT_TO_RIGHT;
          const Rational xm = l2r ? arc::rational_between_x(pa, pb) : arc::rational_between_x(pb, pa);
          // The face lies above a left-to-right halfedge and below a right-to-left one.
          Rational y;
          std::optional<Point> on;
          const Curve_info* line = linear_curve(h);
          if (line) {
            const auto& c = line->conic;  // u x + v y + w = 0, v != 0 (not vertical)
            const Rational yl = -(c[3] * xm + c[5]) / c[4];
            y = l2r ? simplest_rational(yl + delta / 2, yl + delta) : simplest_rational(yl - delta, yl - delta / 2);
            on = Point(xm, yl);
          } else {
            on = static_cast<const Base_xcv&>(h->curve()).point_at_x(xm);
            Rational up, dn;
            if (on->is_rational()) up = dn = on->rational_y();
            else
              for (int prec = 16;; prec *= 2) {
                const auto b = arc::kernel().approximate_absolute_1_object()(on->y(), prec);
                dn = b.first;
                up = b.second;
                if (up - dn <= delta / 4) break;
              }
            y = l2r ? simplest_rational(up + delta / 2, up + delta) : simplest_rational(dn - delta, dn - delta / 2);
          }
          if (segment_is_free(ix, h, *on, Point(xm, y), l2r, candidates)) {
            j.done = true;
            j.point = {xm, y};
            break;
          }
        }
      }
    }
    // A face thinner than the candidates reach (a sliver between nearly touching curves):
    // the exact construction, which always succeeds.
    for (Job& j : jobs)
      for (std::size_t k = 0; k < j.hs.size() && !j.done; ++k)
        if (const auto p = exact_sample_point(j.hs[k])) {
          j.point = *p;
          j.done = true;
        }
    for (const Job& j : jobs) {
      if (!j.done) {
        const double a = j.hs.empty() ? 0.0 : xapprox(j.hs[0]->source());
        std::ostringstream os;
        os << "arrangement: no interior sample point found for a face near x = " << a
           << ": no edge of its outer boundary has a free vertical segment";
        throw Error(Error_kind::internal, os.str());
      }
    }
    for (Job& j : jobs) {
      const int l = label(j.point.first, j.point.second);
      if (l < 0) throw Error(Error_kind::internal, "arrangement: negative face label");
      j.f->set_data(l);
    }
  }

  std::size_t remove_unlabelled_edges() {
    std::vector<Arr::Halfedge_handle> dead;
    for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
      if (is_window_edge(e)) continue;
      if (e->face()->data() == e->twin()->face()->data()) dead.push_back(e);
    }
    for (Arr::Halfedge_handle h : dead) arr.remove_edge(h);
    merge_through_degree_two_vertices();
    return dead.size();
  }

  // Joins the two edges at each vertex of degree 2 left by the removal when they lie on one
  // curve (a crossing with a removed curve split them): a boundary arc becomes one edge.
  void merge_through_degree_two_vertices() {
    const Traits traits;
    auto mergeable = traits.are_mergeable_2_object();
    auto merge = traits.merge_2_object();
    std::vector<Arr::Vertex_handle> candidates;
    for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v)
      if (v->degree() == 2) candidates.push_back(v);
    for (Arr::Vertex_handle v : candidates) {
      if (v->degree() != 2) continue;
      auto c = v->incident_halfedges();
      Arr::Halfedge_handle h1 = c;
      ++c;
      Arr::Halfedge_handle h2 = c;
      if (h1 == h2 || h1->twin() == h2 || is_window_edge(h1) || is_window_edge(h2)) continue;
      if (h1->face()->data() != h2->twin()->face()->data() || h1->twin()->face()->data() != h2->face()->data()) continue;
      if (!mergeable(h1->curve(), h2->curve())) continue;
      Xcv merged;
      merge(h1->curve(), h2->curve(), merged);
      arr.merge_edge(h1, h2, merged);
    }
  }

  // Plane_arrangement::face_probes (arrangements.h). Deterministic: the edges in the
  // arrangement's order, the jitter from a running counter.
  std::vector<Face_probe> face_probes() const {
    std::vector<Face_probe> out;
    const Edge_index ix = edge_index();
    std::vector<std::size_t> candidates;
    std::vector<Point> vertical_queries;  // offset horizontally from vertical halfedges: located below
    std::size_t counter = 0;
    const auto jitter = [&](int denominator) {  // in [0, 1), a fraction of denominator 1009 * denominator
      const long j = static_cast<long>((counter * 7919) % 1009);
      return Rational(j, 1009L * denominator);
    };
    const Rational ts[3] = {Rational(1, 16), Rational(1, 2), Rational(15, 16)};
    const double fallback = CGAL::to_double(window.x1 - window.x0) * 1e-9;
    for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
      for (Arr::Halfedge_const_handle h : {Arr::Halfedge_const_handle(e), Arr::Halfedge_const_handle(e->twin())}) {
        const int label = h->face()->data();
        if (label < 0) continue;
        const Base_xcv& c = h->curve();
        const Point &L = c.left(), &R = c.right();  // bottom and top of a vertical curve
        const bool l2r = h->direction() == CGAL::ARR_LEFT_TO_RIGHT;
        const int axis = c.is_vertical() ? 1 : 0;
        const double lo = L.approx()[axis], hi = R.approx()[axis];
        const double extent = hi - lo;
        const bool usable = std::isfinite(extent) && extent > 0 && std::isfinite(lo);
        const Rational step(usable ? extent : fallback);
        for (const Rational& t : ts) {
          ++counter;
          // The coordinate along the curve (x; y on a vertical curve), strictly inside its range.
          Rational along;
          bool inside = false;
          if (usable) {
            along = Rational(lo) + step * (t + jitter(64));
            const Point q = axis == 0 ? Point(along, Rational(0)) : Point(Rational(0), along);
            inside = axis == 0 ? arc::compare_x(L, q) < 0 && arc::compare_x(q, R) < 0
                               : arc::compare_y(L, q) < 0 && arc::compare_y(q, R) < 0;
          }
          if (c.is_vertical()) {
            if (!inside || !L.x_is_rational()) continue;
            // Up (left to right) along a vertical curve, the face on the left is at smaller x.
            const Rational d = step / 1024 * (Rational(1, 2) + jitter(2));
            vertical_queries.emplace_back(l2r ? L.rational_x() - d : L.rational_x() + d, along);
            continue;
          }
          if (!inside) {
            if (t != ts[1]) continue;  // the ends: only with room; the middle always
            along = l2r ? arc::rational_between_x(h->source()->point(), h->target()->point())
                        : arc::rational_between_x(h->target()->point(), h->source()->point());
          }
          const Rational& x = along;
          Point on;
          Rational y_on_lo, y_on_hi;
          bool rational_on = false;
          if (const Curve_info* line = linear_curve(h)) {
            const auto& F = line->conic;
            y_on_lo = y_on_hi = -(F[3] * x + F[5]) / F[4];
            on = Point(x, y_on_lo);
            rational_on = true;
          } else {
            on = c.point_at_x(x);
            if (on.is_rational()) {
              y_on_lo = y_on_hi = on.rational_y();
              rational_on = true;
            }
          }
          Rational d = step / 1024 * (Rational(1, 2) + jitter(2));
          for (int round = 0; round < 6; ++round, d /= 8) {
            if (!rational_on)
              for (int prec = 16;; prec *= 2) {
                const auto b = arc::kernel().approximate_absolute_1_object()(on.y(), prec);
                y_on_lo = b.first;
                y_on_hi = b.second;
                if (y_on_hi - y_on_lo <= d / 4 || prec > 1 << 16) break;
              }
            if (!rational_on && y_on_hi - y_on_lo > d / 4) break;
            const Rational y = l2r ? y_on_hi + d : y_on_lo - d;
            if (segment_is_free(ix, h, on, Point(x, y), l2r, candidates)) {
              out.push_back({x, y, label});
              break;
            }
          }
        }
      }
    }
    if (!vertical_queries.empty()) {
      const std::vector<Arr::Face_const_handle> faces = locate_faces(vertical_queries);
      for (std::size_t i = 0; i < faces.size(); ++i)
        if (faces[i] != Arr::Face_const_handle() && faces[i]->data() >= 0) {
          const Point& q = vertical_queries[i];
          out.push_back({q.rational_x(), q.rational_y(), faces[i]->data()});
        }
    }
    return out;
  }

  // The edge e (not a window side) from its left end to its right end, with its faces' labels,
  // exact end points (when `exact`) and polyline.
  Boundary_edge boundary_edge(Arr::Halfedge_const_handle e, double tolerance, bool exact) const {
    Arr::Halfedge_const_handle h = e;
    if (h->direction() != CGAL::ARR_LEFT_TO_RIGHT) h = h->twin();
    Boundary_edge b;
    b.curve = first_curve(h);
    b.label_left = h->face()->data();
    b.label_right = h->twin()->face()->data();
    const Point& s = h->source()->point();
    const Point& t = h->target()->point();
    if (exact) {
      // y from a non-vertical line through the vertex when there is one (any incident edge's).
      const auto y_of = [&](Arr::Vertex_const_handle v) {
        if (const Curve_info* line = line_through(v))
          return exact_y_on_line(v->point().x(), line->conic[3], line->conic[4], line->conic[5]);
        return exact_coordinate(v->point().y());
      };
      b.source = {exact_coordinate(s.x()), y_of(h->source())};
      b.target = {exact_coordinate(t.x()), y_of(h->target())};
    }
    b.polyline = polyline(h, tolerance);
    return b;
  }

  // A rational point strictly inside the edge of h (not a window side), exactly. Segments lie
  // on rational lines (every linear piece is a rational_segment): a rational x strictly between
  // the ends (a rational y between them on a vertical segment) gives one. A conic piece lies on a
  // support with a proper rational parametrisation P(t) = (X / W, Y / W): for a rational x0
  // strictly inside the piece's x-range, the piece's point over x0 is P(tau) for a real root tau
  // of X - x0 W (or the one point P(infinity), when the degree drops: then another x0 is tried);
  // rationals r closer and closer to each root give rational points P(r) of the curve, and the
  // first one proved (exact comparisons) to lie strictly inside the x-range and on the piece
  // itself (compare_y_at_x = 0: on this branch over its x) is returned. P is continuous at tau, so
  // such an r exists. Nothing only if none is found within 2^-4096 of the roots (not expected).
  std::optional<std::pair<Rational, Rational>> rational_point_inside(Arr::Halfedge_const_handle h) const {
    const Base_xcv& c = h->curve();
    const Point &L = c.left(), &R = c.right();
    const int id = first_curve(h);
    if (id >= 0 && curves[id].linear) {
      const auto& F = curves[id].conic;  // u x + v y + w = 0
      if (c.is_vertical()) {
        if (F[3] == 0) return std::nullopt;
        const bool up = arc::compare_y(L, R) < 0;
        return std::make_pair(-F[5] / F[3], up ? rational_between(L.y(), R.y()) : rational_between(R.y(), L.y()));
      }
      if (F[4] == 0) return std::nullopt;
      const Rational x = arc::rational_between_x(L, R);
      return std::make_pair(x, -(F[3] * x + F[5]) / F[4]);
    }
    if (c.is_vertical() || !c.support()) return std::nullopt;
    const arc::Support& s = *c.support();
    const Rational xm = arc::rational_between_x(L, R);
    const Alg am(xm);
    const Rational xs[3] = {xm, rational_between(L.x(), am), rational_between(am, R.x())};
    auto approx_abs = arc::kernel().approximate_absolute_1_object();
    const auto at = [&](const std::array<Rational, 3>& p, const Rational& t) { return p[0] + t * (p[1] + t * p[2]); };
    for (const Rational& x0 : xs) {
      Rational p[3];
      for (int i = 0; i < 3; ++i) p[i] = s.X[i] - x0 * s.W[i];
      for (const auto& [tau, m] : arc::real_roots(arc::integer_poly(p, 3))) {
        (void)m;
        for (int prec = 16; prec <= 4096; prec *= 2) {
          const auto iv = approx_abs(tau, prec);
          const Rational r = simplest_rational(iv.first, iv.second);
          const Rational W = at(s.W, r);
          if (W == 0) continue;
          const Point q(at(s.X, r) / W, at(s.Y, r) / W);
          if (arc::compare_x(L, q) < 0 && arc::compare_x(q, R) < 0 && arc::compare_y_at_x(q, c) == 0)
            return std::make_pair(q.rational_x(), q.rational_y());
        }
      }
    }
    return std::nullopt;
  }

  // At most this many pieces in one edge's polyline: 64 + 8 sqrt(diagonal / tol), and at most
  // 8,192 (also for a tolerance that is 0, negative or NaN). An x-monotone conic piece inside the
  // window turns by at most pi and is at most about 3 diagonals long, so about
  // sqrt(2.4 diagonal / tol) chords follow it within tol: the budget binds only near vertical
  // tangents at tiny tolerances, and then the worst pieces are split first.
  std::size_t polyline_budget(double tol) const {
    const double diag = std::hypot(CGAL::to_double(window.x1 - window.x0), CGAL::to_double(window.y1 - window.y0));
    const double n = 64 + 8 * std::sqrt(diag / tol);
    return n >= 8192 || !std::isfinite(n) ? 8192 : static_cast<std::size_t>(n);
  }

  // Polyline of the edge of halfedge h, from its left (xy-smaller) end to its right end: each
  // chord is split at its middle x while the curve (in doubles, from conic_doubles) deviates from
  // it by more than tol / 2, at most 30 times, and at most polyline_budget(tol) pieces in all,
  // the worst first; a middle point that is not finite is not used. Bounded whatever the
  // tolerance or the coefficients; for drawing only.
  Polyline_2 polyline(Arr::Halfedge_const_handle h, double tol) const {
    const auto vl = h->direction() == CGAL::ARR_LEFT_TO_RIGHT ? h->source() : h->target();
    const auto vr = h->direction() == CGAL::ARR_LEFT_TO_RIGHT ? h->target() : h->source();
    const auto a = approx_vertex(vl), b = approx_vertex(vr);
    const int id = first_curve(h);
    if (id < 0 || curves[id].linear || h->curve().is_vertical()) return {a, b};
    const auto c = conic_doubles(curves[id].conic);
    const double r = c[0], s = c[1], t = c[2], u = c[3], v = c[4], w = c[5];
    // y on the branch of the arc at x: the root of s y^2 + (t x + v) y + (r x^2 + u x + w).
    int branch = 0;
    const auto y_at = [&](double x, int br) {
      const double B = t * x + v, C = r * x * x + u * x + w;
      if (s == 0) return -C / B;
      const double disc = std::max(0.0, B * B - 4 * s * C);
      return (-B + br * std::sqrt(disc)) / (2 * s);
    };
    // The branch from the arc's exact arc number: inside its x-range the conic has two real
    // points over each x (s != 0; the discriminant vanishes only at vertical tangents, which are
    // edge ends), and arc number 0 is the lower one, the root with -sign(s) sqrt(disc).
    if (s != 0) branch = h->curve().branch();
    using P = std::array<double, 2>;
    struct Piece {
      P p, q, m;
      double dev;
      int depth;
    };
    const auto piece = [&](const P& p, const P& q, int depth) {
      const double xm = 0.5 * (p[0] + q[0]);
      const P m{xm, y_at(xm, branch)};
      const double dx = q[0] - p[0], dy = q[1] - p[1], len = std::hypot(dx, dy);
      double dev = len > 0 ? std::abs(dx * (m[1] - p[1]) - dy * (m[0] - p[0])) / len : std::hypot(m[0] - p[0], m[1] - p[1]);
      if (!std::isfinite(m[0]) || !std::isfinite(m[1]) || !std::isfinite(dev)) dev = 0;  // the chord
      return Piece{p, q, m, dev, depth};
    };
    const auto splits = [&](const Piece& x) { return x.depth < 30 && !(x.dev <= tol / 2); };
    const std::size_t budget = polyline_budget(tol);
    std::vector<Piece> pieces{piece(a, b, 0)};
    for (;;) {
      std::vector<std::size_t> todo;
      for (std::size_t i = 0; i < pieces.size(); ++i)
        if (splits(pieces[i])) todo.push_back(i);
      if (todo.empty() || pieces.size() >= budget) break;
      const std::size_t room = budget - pieces.size();
      if (todo.size() > room) {
        // The worst first (ties by position: deterministic).
        std::partial_sort(todo.begin(), todo.begin() + room, todo.end(), [&](std::size_t x, std::size_t y) {
          return pieces[x].dev != pieces[y].dev ? pieces[x].dev > pieces[y].dev : x < y;
        });
        todo.resize(room);
        std::sort(todo.begin(), todo.end());
      }
      std::vector<Piece> next;
      next.reserve(pieces.size() + todo.size());
      std::size_t k = 0;
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        if (k < todo.size() && todo[k] == i) {
          ++k;
          next.push_back(piece(pieces[i].p, pieces[i].m, pieces[i].depth + 1));
          next.push_back(piece(pieces[i].m, pieces[i].q, pieces[i].depth + 1));
        } else {
          next.push_back(pieces[i]);
        }
      }
      pieces.swap(next);
    }
    Polyline_2 out{a};
    for (const Piece& x : pieces) out.push_back(x.q);
    out.back() = b;
    return out;
  }
};

std::array<double, 6> conic_doubles(const std::array<Rational, 6>& c) {
  const Rational k = normalising_factor(c.data(), c.size());
  std::array<double, 6> out;
  for (int i = 0; i < 6; ++i) out[i] = CGAL::to_double(c[i] * k);
  return out;
}

Plane_arrangement::Plane_arrangement(const Window& window) : impl_(std::make_unique<Impl>(window)) {}
Plane_arrangement::~Plane_arrangement() = default;
Plane_arrangement::Plane_arrangement(Plane_arrangement&&) noexcept = default;
Plane_arrangement& Plane_arrangement::operator=(Plane_arrangement&&) noexcept = default;

const Window& Plane_arrangement::window() const { return impl_->window; }

void Plane_arrangement::insert_traces(const std::vector<Trace>& traces) {
  std::vector<Xcv> xs;
  for (std::size_t i = 0; i < traces.size(); ++i) impl_->add_trace(traces[i], static_cast<int>(i), xs);
  CGAL::insert(impl_->arr, xs.begin(), xs.end());
}

void Plane_arrangement::insert_edges_of(const Plane_arrangement& other) {
  const int offset = static_cast<int>(impl_->curves.size());
  for (const Curve_info& c : other.impl_->curves) impl_->curves.push_back(c);
  std::vector<Xcv> xs;
  for (auto e = other.impl_->arr.edges_begin(); e != other.impl_->arr.edges_end(); ++e) {
    if (other.impl_->is_window_edge(e)) continue;
    xs.emplace_back(static_cast<const Base_xcv&>(e->curve()), offset + other.impl_->first_curve(e));
    ++impl_->inserted;
  }
  CGAL::insert(impl_->arr, xs.begin(), xs.end());
}

Arrangement_stats Plane_arrangement::stats() const {
  Arrangement_stats s;
  s.vertices = impl_->arr.number_of_vertices();
  s.edges = impl_->arr.number_of_edges();
  s.faces = 0;
  for (auto f = impl_->arr.faces_begin(); f != impl_->arr.faces_end(); ++f)
    if (!f->is_unbounded()) ++s.faces;
  s.faces = s.faces >= 1 ? s.faces : 0;
  s.curves = impl_->inserted;
  return s;
}

void Plane_arrangement::label_faces(const std::function<int(const Rational&, const Rational&)>& label) {
  impl_->label_faces(label);
}

std::size_t Plane_arrangement::remove_unlabelled_edges() { return impl_->remove_unlabelled_edges(); }

void detail::Arrangement_test_access::set_all_pairs_sample_search(Plane_arrangement& a, bool on) {
  a.impl_->all_pairs_sample_search = on;
}

std::vector<int> Plane_arrangement::labels_at(const std::vector<std::pair<Rational, Rational>>& points) const {
  std::vector<Point> qs;
  for (const auto& [x, y] : points) qs.emplace_back(x, y);
  const std::vector<Arr::Face_const_handle> faces = impl_->locate_faces(qs);
  std::vector<int> out(qs.size(), -2);
  for (std::size_t i = 0; i < qs.size(); ++i)
    if (faces[i] != Arr::Face_const_handle()) out[i] = faces[i]->data() >= 0 ? faces[i]->data() : -1;
  // A query outside the window lies in an unlabelled face: report -1.
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!impl_->window.contains(points[i].first, points[i].second)) out[i] = -1;
  return out;
}

std::vector<Plane_arrangement::Face_probe> Plane_arrangement::face_probes() const { return impl_->face_probes(); }

const std::vector<Curve_info>& Plane_arrangement::curves() const { return impl_->curves; }

std::vector<std::pair<int, Polygon_rings>> Plane_arrangement::faces(double tolerance) const {
  std::map<Arr::Halfedge_const_handle, Polyline_2> cache;  // keyed by the left-to-right halfedge
  const auto edge_polyline = [&](Arr::Halfedge_const_handle h) -> Polyline_2 {
    Arr::Halfedge_const_handle key = h->direction() == CGAL::ARR_LEFT_TO_RIGHT ? h : h->twin();
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, impl_->polyline(key, tolerance)).first;
    Polyline_2 p = it->second;
    if (key != h) std::reverse(p.begin(), p.end());
    return p;
  };
  const auto ring_of = [&](Arr::Ccb_halfedge_const_circulator c) {
    Ring_2 ring;
    const auto first = c;
    do {
      const Polyline_2 p = edge_polyline(c);
      for (std::size_t i = 0; i + 1 < p.size(); ++i) ring.push_back(p[i]);  // the end is the next edge's start
    } while (++c != first);
    return ring;
  };
  std::vector<std::pair<int, Polygon_rings>> out;
  for (auto f = impl_->arr.faces_begin(); f != impl_->arr.faces_end(); ++f) {
    if (f->data() < 0 || !f->has_outer_ccb()) continue;
    Polygon_rings rings;
    rings.push_back(ring_of(*f->outer_ccbs_begin()));
    for (auto in = f->inner_ccbs_begin(); in != f->inner_ccbs_end(); ++in) rings.push_back(ring_of(*in));
    out.emplace_back(f->data(), std::move(rings));
  }
  return out;
}

std::size_t Plane_arrangement::edge_count() const {
  std::size_t n = 0;
  for (auto e = impl_->arr.edges_begin(); e != impl_->arr.edges_end(); ++e)
    if (!impl_->is_window_edge(e)) ++n;
  return n;
}

std::vector<Plane_arrangement::Edge_box> Plane_arrangement::edge_boxes() const {
  std::vector<Edge_box> out;
  for (auto e = impl_->arr.edges_begin(); e != impl_->arr.edges_end(); ++e) {
    if (impl_->is_window_edge(e)) continue;
    const auto& b = e->curve().bbox();
    out.push_back({b[0].inf(), b[1].sup(), b[2].inf(), b[3].sup(), impl_->first_curve(e)});
  }
  return out;
}

std::vector<Boundary_edge> Plane_arrangement::edges(double tolerance, bool exact) const {
  std::vector<Boundary_edge> out;
  for (auto e = impl_->arr.edges_begin(); e != impl_->arr.edges_end(); ++e) {
    if (impl_->is_window_edge(e)) continue;
    out.push_back(impl_->boundary_edge(e, tolerance, exact));
  }
  return out;
}

Lower_dimensional_parts Plane_arrangement::lower_dimensional(const std::function<int(const Rational&, const Rational&)>& label,
                                                             const std::function<int(int, int)>& expected,
                                                             double tolerance) const {
  Lower_dimensional_parts out;
  const Arr& arr = impl_->arr;
  // Own labels of the edges (one exact rational point strictly inside each).
  std::map<Arr::Halfedge_const_handle, int> listed;  // keyed by both halfedges of a listed edge
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
    if (impl_->is_window_edge(e)) continue;
    const auto p = impl_->rational_point_inside(e);
    if (!p) {
      std::ostringstream os;
      os << "arrangement: no rational point found inside an edge near x = " << e->source()->point().approx()[0];
      throw Error(Error_kind::internal, os.str());
    }
    const int own = label(p->first, p->second);
    if (own == expected(e->face()->data(), e->twin()->face()->data())) continue;
    listed[Arr::Halfedge_const_handle(e)] = own;
    listed[Arr::Halfedge_const_handle(e->twin())] = own;
    out.edges.push_back(impl_->boundary_edge(e, tolerance, true));
    out.edge_labels.push_back(own);
  }
  // Own labels of the vertices whose incident edges the filter would all delete.
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) {
    int around = v->is_isolated() ? v->face()->data() : -1;
    std::vector<int> edge_own;
    bool deleted_only = true;
    if (!v->is_isolated()) {
      auto c = v->incident_halfedges();
      const auto first = c;
      do {
        if (impl_->is_window_edge(c) || c->face()->data() != c->twin()->face()->data() ||
            (around >= 0 && c->face()->data() != around)) {
          deleted_only = false;
          break;
        }
        around = c->face()->data();
        const auto it = listed.find(Arr::Halfedge_const_handle(c));
        if (it != listed.end()) edge_own.push_back(it->second);
      } while (++c != first);
    }
    if (!deleted_only || around < 0) continue;
    const Point& q = v->point();
    std::optional<Rational> x, y;
    if (q.is_rational()) {
      x = q.rational_x();
      y = q.rational_y();
    } else if ((x = rational_value(q.x()))) {
      y = rational_value(q.y());
    }
    if (!x || !y) {
      ++out.algebraic_vertices_skipped;
      continue;
    }
    const int own = label(*x, *y);
    if (own == around || std::find(edge_own.begin(), edge_own.end(), own) != edge_own.end()) continue;
    out.points.emplace_back(*x, *y);
    out.point_labels.push_back(own);
  }
  return out;
}

}  // namespace penumbra
