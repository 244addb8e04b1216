#include "penumbra/traces.h"

#include "penumbra/error.h"
#include "penumbra/germs.h"
#include "box_index.h"
#include "parallel.h"
#include "traces_detail.h"
#include "reach.h"
#include "skeleton_geometry.h"

#include <CGAL/FPU.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace penumbra {

namespace {

Poly_t constant(const Rational& a) {
  Poly_t p;
  p.c[0] = a;
  return p;
}
Poly_t linear(const Rational& a, const Rational& b) {
  Poly_t p;
  p.c[0] = a;
  p.c[1] = b;
  return p;
}
Poly_t operator-(const Poly_t& p, const Poly_t& q) {
  Poly_t r;
  for (int i = 0; i < 3; ++i) r.c[i] = p.c[i] - q.c[i];
  return r;
}
Poly_t operator*(const Rational& a, const Poly_t& p) {
  Poly_t r;
  for (int i = 0; i < 3; ++i) r.c[i] = a * p.c[i];
  return r;
}
// Product of two polynomials whose degrees add up to at most 2.
Poly_t operator*(const Poly_t& p, const Poly_t& q) {
  if (p.degree() + q.degree() > 2) throw Error(Error_kind::internal, "traces: product of degree > 2");
  Poly_t r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; i + j < 3; ++j) r.c[i + j] += p.c[i] * q.c[j];
  return r;
}

// Long division: p = q * d + rem, deg rem < deg d (d != 0).
void divide(const Poly_t& p, const Poly_t& d, Poly_t& q, Poly_t& rem) {
  q = Poly_t();
  rem = p;
  const int dd = d.degree();
  for (int k = rem.degree(); k >= dd && k >= 0; k = rem.degree()) {
    const Rational f = rem.c[k] / d.c[dd];
    q.c[k - dd] += f;
    for (int i = 0; i <= dd; ++i) rem.c[i + k - dd] -= f * d.c[i];
    rem.c[k] = 0;
  }
}

Poly_t gcd(Poly_t a, Poly_t b) {
  if (a.degree() < b.degree()) std::swap(a, b);
  while (b.degree() >= 0) {
    Poly_t q, r;
    divide(a, b, q, r);
    a = b;
    b = r;
  }
  return a;
}

using V3 = detail::V3<Rational>;
using detail::sub;
using detail::v3;
// det[a, b, P(t)] with P(t) = p0 + t d, linear in t.
Poly_t det_linear(const V3& a, const V3& b, const V3& p0, const V3& d) {
  return linear(detail::det3(a, b, p0), detail::det3(a, b, d));
}

// Makes the coefficient vector primitive with integer entries and a positive leading entry.
void make_primitive(std::array<Rational, 6>& c) {
  const std::vector<CGAL::Gmpz> n = scaled_to_integers(c.data(), c.size());
  CGAL::Gmpz g = 0;
  for (int i = 0; i < 6; ++i) g = g == 0 ? CGAL::abs(n[i]) : n[i] == 0 ? g : CGAL::gcd(g, n[i]);
  if (g == 0) return;
  int sign = 0;
  for (int i = 0; i < 6 && sign == 0; ++i) sign = CGAL::sign(n[i]);
  for (int i = 0; i < 6; ++i) c[i] = Rational(sign < 0 ? -(n[i] / g) : n[i] / g);
}

// The implicit equation of the curve t -> (X / W, Y / W) of degree 2 (r, s, t, u, v, w as in
// Trace::conic): the resultant in t of X - x W and Y - y W. With a_i = X_i - x W_i and
// b_i = Y_i - y W_i, the brackets a_i b_j - a_j b_i are linear in (x, y) and the resultant of two
// quadratics is [20]^2 - [21] [10]. False when it is identically zero or a squared line (a
// parametrization that runs twice over a line), which the caller handles as a line.
bool conic_of_parametrization(const Poly_t& X, const Poly_t& Y, const Poly_t& W, std::array<Rational, 6>& out) {
  using Lin = std::array<Rational, 3>;  // c + p x + q y
  const auto bracket = [&](int i, int j) -> Lin {
    return {X.c[i] * Y.c[j] - X.c[j] * Y.c[i], W.c[j] * Y.c[i] - W.c[i] * Y.c[j], X.c[j] * W.c[i] - X.c[i] * W.c[j]};
  };
  const auto times = [](const Lin& a, const Lin& b) -> std::array<Rational, 6> {
    return {a[1] * b[1], a[2] * b[2], a[1] * b[2] + a[2] * b[1], a[0] * b[1] + a[1] * b[0], a[0] * b[2] + a[2] * b[0], a[0] * b[0]};
  };
  const Lin b20 = bracket(2, 0), b21 = bracket(2, 1), b10 = bracket(1, 0);
  const std::array<Rational, 6> sq = times(b20, b20), pr = times(b21, b10);
  bool zero = true;
  for (int i = 0; i < 6; ++i) {
    out[i] = sq[i] - pr[i];
    zero = zero && out[i] == 0;
  }
  if (zero) return false;
  // A squared line: the symmetric matrix of the form has rank 1 (every 2 x 2 minor vanishes).
  const Rational M[3][3] = {{2 * out[0], out[2], out[3]}, {out[2], 2 * out[1], out[4]}, {out[3], out[4], 2 * out[5]}};
  bool rank1 = true;
  for (int i = 0; i < 3 && rank1; ++i)
    for (int j = i + 1; j < 3 && rank1; ++j)
      for (int k = 0; k < 3 && rank1; ++k)
        for (int l = k + 1; l < 3 && rank1; ++l) rank1 = M[i][k] * M[j][l] - M[i][l] * M[j][k] == 0;
  return !rank1;
}

std::string family_name(const Scene& scene, const std::vector<Feature>& fam) {
  std::ostringstream os;
  for (std::size_t i = 0; i < fam.size(); ++i) {
    if (i) os << ", ";
    os << scene.objects[fam[i].object].name << (fam[i].is_vertex ? " vertex " : " edge ") << fam[i].index;
  }
  return os.str();
}



}  // namespace

bool may_have_root_in(const Poly_t& p, const Rational& ta, const Rational& tb) {
  const int sa = CGAL::sign(p(ta)), sb = CGAL::sign(p(tb));
  if (sa == 0 || sb == 0 || sa != sb) return true;
  if (p.c[2] == 0) return false;
  const Rational tv = -p.c[1] / (2 * p.c[2]);
  return ta < tv && tv < tb && CGAL::sign(p(tv)) != sa;
}

std::optional<std::pair<Rational, Rational>> trace_point(const Trace& tr, const Rational& t) {
  const Rational w = tr.W(t);
  if (w == 0) return std::nullopt;
  return std::make_pair(tr.X(t) / w, tr.Y(t) / w);
}

Rational conic_value(const std::array<Rational, 6>& c, const Rational& x, const Rational& y) {
  return c[0] * x * x + c[1] * y * y + c[2] * x * y + c[3] * x + c[4] * y + c[5];
}

std::pair<Rational, Rational> enclose(const Quadratic_number& q) {
  if (q.b == 0 || q.d == 0) return {q.a, q.a};
  if (q.d < 0) throw Error(Error_kind::internal, "enclose: negative radicand");
  // sqrt(n / m) = sqrt(n m) / m; with an integer square root of n m 4^k:
  // isqrt(n m 4^k) / (m 2^k) <= sqrt(d) < (isqrt(n m 4^k) + 1) / (m 2^k). k grows until the
  // width |b| / (m 2^k) is at most 2^-60 (1 + |a| + |b| lo).
  const CGAL::Gmpz n = q.d.numerator(), m = q.d.denominator();
  const CGAL::Gmpz nm = n * m;
  for (unsigned long k = 64;; k += 64) {
    CGAL::Gmpz scaled, root;
    mpz_mul_2exp(scaled.mpz(), nm.mpz(), 2 * k);
    mpz_sqrt(root.mpz(), scaled.mpz());
    CGAL::Gmpz den;
    mpz_mul_2exp(den.mpz(), m.mpz(), k);
    const Rational lo(root, den), hi(root + 1, den);
    const Rational width = CGAL::abs(q.b) * (hi - lo);
    Rational bound = 1 + CGAL::abs(q.a) + CGAL::abs(q.b) * lo;
    CGAL::Gmpz two60;
    mpz_ui_pow_ui(two60.mpz(), 2, 60);
    if (width * Rational(two60) <= bound) {
      if (q.b > 0) return {q.a + q.b * lo, q.a + q.b * hi};
      return {q.a + q.b * hi, q.a + q.b * lo};
    }
  }
}

namespace {

// One trace-to-be of an arc: a family of lines (one eee piece, or the ev fan) and its parameter
// range, rounded outward to short rationals.
struct Trace_piece {
  std::vector<Feature> family;
  Poly_t X, Y, W;
  Rational ta, tb;
};

// Per arc: its pieces and the (arrangement, light rank) pairs it goes to.
struct Arc_traces {
  std::vector<Trace_piece> pieces;
  std::vector<std::pair<Trace_arrangement, int>> wanted;
  int type_seen = 0;
};

// One entry per (arrangement, light, family): the parameter intervals of its arcs.
struct Family_entry {
  Trace proto;
  std::vector<std::tuple<Rational, Rational, int>> ranges;  // t0 < t1, arc
};

V3 point_of(const Scene& scene, const Feature& f) { return v3(scene.objects[f.object].shape.vertices[f.index]); }
std::pair<V3, V3> edge_of(const Scene& scene, const Feature& f) {
  const Polytope& P = scene.objects[f.object].shape;
  const Edge& e = P.edges[f.index];
  const V3 e0 = v3(P.vertices[e.v0]);
  return {e0, sub(v3(P.vertices[e.v1]), e0)};
}

// The parametrised traces of the arc's families: the ev fan's line, or one conic per eee piece.
std::vector<Trace_piece> arc_pieces(const Scene& scene, const Skeleton_arc& arc) {
  std::vector<Trace_piece> pieces;
  if (arc.kind == Arc_kind::ev) {
    const V3 v = point_of(scene, arc.features[0]);
    const auto [e0, d] = edge_of(scene, arc.features[1]);
    // q(tau) = e0 + tau d; X = qz vx - vz qx, Y = qz vy - vz qy, W = qz - vz.
    const Poly_t qx = linear(e0[0], d[0]), qy = linear(e0[1], d[1]), qz = linear(e0[2], d[2]);
    const Poly_t X = v[0] * qz - v[2] * qx, Y = v[1] * qz - v[2] * qy, W = qz - constant(v[2]);
    if (arc.tau[0] == arc.tau[1]) return pieces;
    pieces.push_back({{arc.features[0], arc.features[1]}, X, Y, W, CGAL::min(arc.tau[0], arc.tau[1]),
                      CGAL::max(arc.tau[0], arc.tau[1])});
  } else {
    for (const Eee_piece& pc : arc.pieces) {
      const auto [a1, d1] = edge_of(scene, pc.edges[0]);
      const auto [a2, d2] = edge_of(scene, pc.edges[1]);
      const auto [a3, d3] = edge_of(scene, pc.edges[2]);
      // P(t) = a1 + t d1; Num = det[a3 - a2, d2, P - a2], Dn = det[d3, d2, P - a2];
      // Q = a3 - (Num / Dn) d3, homogeneously (Dn a3 - Num d3, Dn).
      const V3 p0 = sub(a1, a2);
      const Poly_t num = det_linear(sub(a3, a2), d2, p0, d1), dn = det_linear(d3, d2, p0, d1);
      const Poly_t Px = linear(a1[0], d1[0]), Py = linear(a1[1], d1[1]), Pz = linear(a1[2], d1[2]);
      const Poly_t Qx = a3[0] * dn - d3[0] * num, Qy = a3[1] * dn - d3[1] * num, Qz = a3[2] * dn - d3[2] * num;
      const Poly_t X = Qz * Px - Pz * Qx, Y = Qz * Py - Pz * Qy, W = Qz - Pz * dn;
      const auto [f0, f1] = enclose(pc.t_from);
      const auto [g0, g1] = enclose(pc.t_to);
      // Outward: the lower end rounded down, the upper end rounded up, to short rationals
      // at most 1e-9 (relative) beyond the exact ends (short rationals; the overhanging stubs
      // have the same label on both sides and leave the maps).
      const Rational lo = CGAL::min(f0, g0), hi = CGAL::max(f1, g1);
      const auto slack = [](const Rational& x) { return (CGAL::abs(x) + 1) / Rational(1000000000); };
      const Rational ta = simplest_rational(lo - slack(lo), lo), tb = simplest_rational(hi, hi + slack(hi));
      if (!(ta < tb)) continue;
      pieces.push_back({{pc.edges[0], pc.edges[1], pc.edges[2]}, X, Y, W, ta, tb});
    }
  }
  return pieces;
}

// Where the arc goes (exact, independent of the other arcs): its pieces and the arrangements of
// the lights that the relevance rule may send it to, in either orientation it can be read in.
Arc_traces analyse_arc(const Scene& scene, const Skeleton_arc& arc, const std::vector<int>& lights,
                       const std::vector<detail::Light_box>& light_box) {
  Arc_traces res;
  if (arc.germ_known) {
    // Cheap exit: neither orientation can put the arc into any arrangement.
    bool any = false;
    for (int o = 0; o < 2; ++o) {
      const int type = germ_type(arc.germ[o]);
      const Feature& last = o == 0 ? arc.sample_order.back() : arc.sample_order.front();
      any = any || relevance_of(type, scene.objects[last.object].light, true).light != Relevant_light::none;
    }
    if (!any) return res;
  }
  std::vector<Trace_piece> pieces = arc_pieces(scene, arc);
  if (pieces.empty()) return res;
  // The orientation leaving the plane is `up` on the sample's side of every line of the family
  // parallel to the plane (a root of W) and the other one beyond: both are read when the
  // family has such a line. The arc then contributes its whole trace to every arrangement
  // either orientation asks for (a superset: the labelling removes what is not a boundary).
  std::vector<int> orientations;
  bool flips = arc.up < 0;
  for (const Trace_piece& p : pieces) flips = flips || may_have_root_in(p.W, p.ta, p.tb);
  if (arc.up >= 0) orientations.push_back(arc.up);
  if (flips) {
    if (arc.up < 0) orientations = {0, 1};
    else orientations.push_back(1 - arc.up);
  }
  // (arrangement, light position) pairs.
  std::vector<std::pair<Trace_arrangement, int>> wanted;
  int type_seen = 0;
  for (int o : orientations) {
    if (!arc.germ_known) {
      // A degenerate germ cannot be read: every arrangement of every light gets the arc.
      for (int li = 0; li < static_cast<int>(lights.size()); ++li) {
        wanted.emplace_back(Trace_arrangement::a, li);
        wanted.emplace_back(Trace_arrangement::b, li);
      }
      continue;
    }
    const int type = germ_type(arc.germ[o]);
    const Feature& last = o == 0 ? arc.sample_order.back() : arc.sample_order.front();
    const bool light_last = scene.objects[last.object].light;
    const int last_light = static_cast<int>(std::find(lights.begin(), lights.end(), last.object) - lights.begin());
    // The relevance rule (relevance_of, skeleton.h), read for the whole arc: whether the ray
    // past the contacts ends on a light varies along it, so "may end on a light" stands for
    // ends_on_light, and the lights it may reach are sorted out below.
    const Arc_relevance rel = relevance_of(type, light_last, true);
    if (rel.light == Relevant_light::last_contact)
      wanted.emplace_back(rel.a ? Trace_arrangement::a : Trace_arrangement::b, last_light);
    // Type 3: the ray past the three contacts may end on any light somewhere along the arc;
    // a light is ruled out only when no half-line from the farthest contact's edge, away from
    // the nearest contact's edge, can reach its bounding box (proved in interval arithmetic).
    if (rel.light == Relevant_light::ray_end) {
      const Feature& first = o == 0 ? arc.sample_order.front() : arc.sample_order.back();
      for (int li = 0; li < static_cast<int>(lights.size()); ++li) {
        bool may = false;
        for (const Trace_piece& p : pieces) {
          if (may) break;
          const Feature* fe = nullptr;
          const Feature* ne = nullptr;
          for (const Feature& f : p.family) {
            if (f.object == last.object) fe = &f;
            if (f.object == first.object) ne = &f;
          }
          if (!fe || !ne) {
            may = true;
            break;
          }
          const auto [f0, df] = edge_of(scene, *fe);
          const auto [n0, dn] = edge_of(scene, *ne);
          may = detail::half_lines_may_reach(f0, df, n0, dn, light_box[li].lo, light_box[li].hi);
        }
        if (may) wanted.emplace_back(Trace_arrangement::a, li);
      }
    }
    if (type >= 1 && type <= 3) type_seen = type;
  }
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  res.pieces = std::move(pieces);
  res.wanted = std::move(wanted);
  res.type_seen = type_seen;
  return res;
}

// The traces of one family (exact): X, Y, W without common factor or content, the supporting
// curve, and the arcs' parameter intervals merged where they overlap.
std::vector<Trace> family_traces(const Scene& scene, Family_entry& e) {
  std::vector<Trace> out;
  Trace base = e.proto;
  // Divide out a common factor of X, Y, W.
  const Poly_t g = gcd(gcd(base.X, base.Y), base.W);
  if (g.degree() < 0)
    throw Error(Error_kind::not_supported, "traces: the family " + family_name(scene, base.family) +
                                               " has no trace (every line lies in the plane)");
  if (g.degree() > 0) {
    Poly_t q, r;
    divide(base.X, g, q, r);
    base.X = q;
    divide(base.Y, g, q, r);
    base.Y = q;
    divide(base.W, g, q, r);
    base.W = q;
  }
  {
    // X, Y, W matter only up to a common factor: make them integer polynomials without a
    // common content (a positive factor), which keeps all later arithmetic on short numbers.
    Rational all[9];
    for (int i = 0; i < 3; ++i) {
      all[i] = base.X.c[i];
      all[3 + i] = base.Y.c[i];
      all[6 + i] = base.W.c[i];
    }
    const std::vector<CGAL::Gmpz> z = scaled_to_integers(all, 9);
    CGAL::Gmpz content = 0;
    for (const CGAL::Gmpz& v : z)
      if (v != 0) content = content == 0 ? CGAL::abs(v) : CGAL::gcd(content, v);
    if (content != 0)
      for (int i = 0; i < 3; ++i) {
        base.X.c[i] = Rational(z[i] / content);
        base.Y.c[i] = Rational(z[3 + i] / content);
        base.W.c[i] = Rational(z[6 + i] / content);
      }
  }
  const int deg = std::max({base.X.degree(), base.Y.degree(), base.W.degree()});
  // A point trace (the family's lines all meet on the plane): no curve, nothing to insert.
  if (deg <= 0) return out;
  // Supporting curve.
  std::vector<std::pair<Rational, Rational>> pts;
  for (int k = 0; pts.size() < 7 && k < 40; ++k) {
    const Rational t = k % 2 ? Rational(-(k + 1) / 2) : Rational(k / 2);
    if (auto p = trace_point(base, t)) {
      if (std::find(pts.begin(), pts.end(), *p) == pts.end()) pts.push_back(*p);
    }
  }
  std::array<Rational, 6> c;
  if (deg == 2 && pts.size() >= 6 && conic_of_parametrization(base.X, base.Y, base.W, c)) {
    base.linear = false;
  } else {
    // A line: through two distinct trace points. Fewer than two among 40 parameters means a
    // constant map (a non-constant map t -> (X/W, Y/W) of degree <= 2 takes a value at most twice,
    // and W vanishes at most twice): every line of the family meets the plane in one point (a
    // family of lines through a point of the plane after a common factor, or one at infinity:
    // degenerate scenes), which bounds nothing, as the point traces above.
    if (pts.size() < 2) return out;
    const auto& [x0, y0] = pts[0];
    const auto& [x1, y1] = pts[1];
    c = {Rational(0), Rational(0), Rational(0), y1 - y0, x0 - x1, x1 * y0 - x0 * y1};
    base.linear = true;
  }
  make_primitive(c);
  base.conic = c;
  for (const auto& p : pts)
    if (conic_value(c, p.first, p.second) != 0)
      throw Error(Error_kind::not_supported,
                  "traces: the family " + family_name(scene, base.family) + " has a trace off its supporting curve");
  // Merge the overlapping parameter intervals.
  std::sort(e.ranges.begin(), e.ranges.end());
  std::size_t i = 0;
  while (i < e.ranges.size()) {
    Trace tr = base;
    tr.t0 = std::get<0>(e.ranges[i]);
    tr.t1 = std::get<1>(e.ranges[i]);
    const auto add_arc = [&](int a) {
      if (a >= 0) tr.arcs.push_back(a);  // -1: a candidate curve of a degenerate configuration
    };
    add_arc(std::get<2>(e.ranges[i]));
    std::size_t j = i + 1;
    while (j < e.ranges.size() && std::get<0>(e.ranges[j]) <= tr.t1) {
      tr.t1 = CGAL::max(tr.t1, std::get<1>(e.ranges[j]));
      add_arc(std::get<2>(e.ranges[j]));
      ++j;
    }
    // A zero-length extent traces a point: nothing to insert.
    if (tr.t0 < tr.t1) out.push_back(std::move(tr));
    i = j;
  }
  return out;
}

}  // namespace

namespace {

// The parameter range of the line point + s direction (direction != 0) covering `w` with a margin.
std::pair<Rational, Rational> range_over(const Window& w, const std::array<Rational, 2>& p, const std::array<Rational, 2>& d) {
  const Rational dd = d[0] * d[0] + d[1] * d[1];
  Rational lo, hi;
  bool first = true;
  for (const Rational& x : {w.x0, w.x1})
    for (const Rational& y : {w.y0, w.y1}) {
      const Rational s = ((x - p[0]) * d[0] + (y - p[1]) * d[1]) / dd;
      if (first || s < lo) lo = s;
      if (first || s > hi) hi = s;
      first = false;
    }
  return {lo - 1, hi + 1};
}

// A window far around the scene (1000 times its size), for unbounded candidates when the caller
// gives none.
Window far_window(const Scene& scene) {
  Rational x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool any = false;
  for (const Scene_object& o : scene.objects)
    for (const Point_3& p : o.shape.vertices) {
      if (!any) {
        x0 = x1 = p.x();
        y0 = y1 = p.y();
        any = true;
      }
      x0 = CGAL::min(x0, p.x());
      x1 = CGAL::max(x1, p.x());
      y0 = CGAL::min(y0, p.y());
      y1 = CGAL::max(y1, p.y());
    }
  const Rational size = CGAL::max(x1 - x0, y1 - y0) + 1;
  return Window{x0 - 1000 * size, y0 - 1000 * size, x1 + 1000 * size, y1 + 1000 * size};
}

}  // namespace

std::vector<Trace> traces_on_plane(const Scene& scene, const Skeleton& sk, int light_rank, const Window* window) {
  const std::vector<int> lights = scene.light_indices();
  const std::vector<detail::Light_box> light_box = detail::light_boxes(scene);
  // Per arc (independent, on all cores).
  std::vector<Arc_traces> per_arc(sk.arcs.size());
  detail::parallel_for(sk.arcs.size(),
                       [&](std::size_t ai) { per_arc[ai] = analyse_arc(scene, sk.arcs[ai], lights, light_box); });
  std::map<std::tuple<int, int, std::vector<Feature>>, Family_entry> families;
  // Into the families (arrangement, light, family), in arc order (the result does not depend on
  // the thread count).
  for (int ai = 0; ai < static_cast<int>(sk.arcs.size()); ++ai) {
    const Arc_traces& res = per_arc[ai];
    const std::vector<Trace_piece>& pieces = res.pieces;
    const int type_seen = res.type_seen;
    for (const auto& [which, li] : res.wanted) {
      if (light_rank >= 0 && li != light_rank) continue;
      for (const Trace_piece& p : pieces) {
        auto key = std::make_tuple(static_cast<int>(which), li, p.family);
        auto it = families.find(key);
        if (it == families.end()) {
          Family_entry e;
          e.proto.arrangement = which;
          e.proto.light_rank = li;
          e.proto.family = p.family;
          e.proto.X = p.X;
          e.proto.Y = p.Y;
          e.proto.W = p.W;
          e.proto.type = type_seen;
          it = families.emplace(key, std::move(e)).first;
        }
        it->second.ranges.emplace_back(p.ta, p.tb, ai);
      }
    }
  }

  // Each family's trace on its own (exact; the families are independent, so they are finished
  // on all cores, in a fixed order of the results).
  std::vector<Family_entry*> entries;
  for (auto& kv : families) entries.push_back(&kv.second);
  // The candidate curves of degenerate configurations (skeleton.h, Candidate_curve): lines
  // point + s direction, to (a) and (b) of their lights, after the arcs' traces (in the
  // skeleton's order). None in a generic scene.
  std::vector<Family_entry> candidate_entries;
  if (!sk.candidates.empty()) {
    const Window far = window ? *window : far_window(scene);
    for (const Candidate_curve& cc : sk.candidates) {
      Rational s0 = cc.s0, s1 = cc.s1;
      if (cc.unbounded) std::tie(s0, s1) = range_over(far, cc.point, cc.direction);
      for (int lo : cc.light_objects) {
        const int li = static_cast<int>(std::find(lights.begin(), lights.end(), lo) - lights.begin());
        if (li >= static_cast<int>(lights.size()) || (light_rank >= 0 && li != light_rank)) continue;
        for (Trace_arrangement which : {Trace_arrangement::a, Trace_arrangement::b}) {
          Family_entry e;
          e.proto.arrangement = which;
          e.proto.light_rank = li;
          e.proto.family = cc.features;
          e.proto.X = linear(cc.point[0], cc.direction[0]);
          e.proto.Y = linear(cc.point[1], cc.direction[1]);
          e.proto.W = constant(Rational(1));
          e.proto.type = 0;
          e.proto.candidate = true;
          e.ranges.emplace_back(s0, s1, -1);
          candidate_entries.push_back(std::move(e));
        }
      }
    }
    for (Family_entry& e : candidate_entries) entries.push_back(&e);
  }
  std::vector<std::vector<Trace>> done(entries.size());
  detail::parallel_for(entries.size(), [&](std::size_t i) { done[i] = family_traces(scene, *entries[i]); });
  std::vector<Trace> out;
  for (auto& d : done)
    for (Trace& t : d) out.push_back(std::move(t));
  return out;
}

namespace {

// ---- trimming by the light's vertices -------------------------------------------------------

// A convex polygon of the plane as half-planes a x + b y + c <= 0 (inside), in intervals, with
// its interval bounding box.
struct Interval_polygon {
  std::vector<std::array<Interval, 3>> sides;
  Interval x, y;
};

// The hard shadows of one point of the light: the shadow on the plane of every occluder seen from
// that point (the central projection of its vertices, then their hull).
struct Point_light_shadows {
  std::vector<Interval_polygon> polygons;
  bool complete = true;  // every occluder lies below the point, so `polygons` is all its shadow
  // The polygons' boxes (unbounded ones are checked at every query): a box of the plane can fail
  // to be outside only of polygons whose boxes it meets, and be inside only of polygons whose
  // boxes contain it.
  detail::Box_index boxes;
};

// The hard shadow on z = 0 of object X from the point light l (not above all of X): the plane
// points x with the segment [x, l] meeting X, i.e. the section by z = 0 of the cone from l over
// X (every point of X lies above z = 0, so the cone's points on z = 0 lie beyond X from l). The
// cone is bounded by the planes through l and X's silhouette edges seen from l; each gives a
// side. Which faces see l, and on which side of each plane X lies, are exact signs (interval
// filter, rational rerun); the sides' coefficients are interval enclosures of the exact ones,
// which is all the proofs need. When X lies below l the shadow is bounded: its box encloses the
// projections of the silhouette vertices (the hull of the projected vertices); otherwise it is
// the whole plane. Empty optional when l lies in a face plane of X (the caller gives up on l).
std::optional<Interval_polygon> shadow_region(const Polytope& X, const Point_3& l, bool below) {
  const detail::V3<Interval> il = detail::to_iv(l);
  std::vector<int> sees(X.faces.size());
  for (std::size_t f = 0; f < X.faces.size(); ++f) {
    const Plane_3& pl = X.faces[f].plane;
    const Interval v = to_interval(pl.a()) * il[0] + to_interval(pl.b()) * il[1] + to_interval(pl.c()) * il[2] + to_interval(pl.d());
    sees[f] = v.inf() > 0 ? 1 : v.sup() < 0 ? -1 : static_cast<int>(pl.oriented_side(l));
    if (sees[f] == 0) return std::nullopt;
  }
  Interval_polygon out;
  out.x = out.y = Interval::largest();
  double bx0 = HUGE_VAL, bx1 = -HUGE_VAL, by0 = HUGE_VAL, by1 = -HUGE_VAL;
  for (const Edge& e : X.edges) {
    if (sees[e.face_left] == sees[e.face_right]) continue;
    const auto& a = X.ivertices[e.v0];
    const auto& b = X.ivertices[e.v1];
    const detail::V3<Interval> n = detail::cross(detail::sub(a, il), detail::sub(b, il));
    // The side of X: a vertex of the two faces at the edge off the plane (exact on doubt).
    int side = 0;
    for (int f : {e.face_left, e.face_right})
      for (int w : X.faces[f].vertices) {
        if (side != 0 || w == e.v0 || w == e.v1) continue;
        const Interval h = detail::dot(n, detail::sub(X.ivertices[w], il));
        if (h.inf() > 0) side = 1;
        else if (h.sup() < 0) side = -1;
      }
    if (side == 0) {
      const Vector_3 en = CGAL::cross_product(X.vertices[e.v0] - l, X.vertices[e.v1] - l);
      for (const Point_3& w : X.vertices)
        if ((side = CGAL::sign(en * (w - l))) != 0) break;
      if (side == 0) return std::nullopt;
    }
    // X, and the cone, are where side n.(p - l) >= 0; on z = 0 the side (inside where
    // A x + B y + C <= 0) is -side (n_x x + n_y y - n.l).
    const Interval sg(side);
    out.sides.push_back({-sg * n[0], -sg * n[1], sg * detail::dot(n, il)});
    if (below)
      for (const auto* w : {&a, &b}) {  // l + s (w - l) on z = 0, s = l_z / (l_z - w_z)
        const Interval sc = il[2] / (il[2] - (*w)[2]);
        const Interval px = il[0] + sc * ((*w)[0] - il[0]), py = il[1] + sc * ((*w)[1] - il[1]);
        bx0 = std::min(bx0, px.inf());
        bx1 = std::max(bx1, px.sup());
        by0 = std::min(by0, py.inf());
        by1 = std::max(by1, py.sup());
      }
  }
  if (out.sides.empty()) return std::nullopt;
  if (below) {
    out.x = Interval(bx0, bx1);
    out.y = Interval(by0, by1);
  }
  return out;
}

// Certainly disjoint from the closed polygon / certainly inside its interior (false: unknown).
bool box_outside(const Interval_polygon& P, const Interval& x, const Interval& y) {
  if (x.sup() < P.x.inf() || x.inf() > P.x.sup() || y.sup() < P.y.inf() || y.inf() > P.y.sup()) return true;
  for (const auto& s : P.sides)
    if ((s[0] * x + s[1] * y + s[2]).inf() > 0) return true;
  return false;
}
bool box_inside(const Interval_polygon& P, const Interval& x, const Interval& y) {
  if (P.sides.empty()) return false;
  for (const auto& s : P.sides)
    if (!((s[0] * x + s[1] * y + s[2]).sup() < 0)) return false;
  return true;
}

}  // namespace

std::vector<Trace> detail::trim_by_light_vertices(const Scene& scene, const std::vector<Trace>& traces, bool all_pairs) {
  const std::vector<int> lights = scene.light_indices();
  // Per light: its extreme vertices in 14 directions (the axes and the diagonals) as point lights.
  std::vector<std::vector<Point_light_shadows>> shadows(lights.size());
  for (std::size_t li = 0; li < lights.size(); ++li) {
    const Polytope& L = scene.objects[lights[li]].shape;
    std::vector<int> chosen;
    std::vector<std::array<int, 3>> dirs{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int a : {-1, 1})
      for (int b : {-1, 1})
        for (int c : {-1, 1}) dirs.push_back({a, b, c});
    for (const auto& dv : dirs) {
      int best = 0;
      const auto score = [&](int i) { return dv[0] * L.vertices[i].x() + dv[1] * L.vertices[i].y() + dv[2] * L.vertices[i].z(); };
      for (int i = 1; i < static_cast<int>(L.vertices.size()); ++i)
        if (score(i) > score(best)) best = i;
      if (std::find(chosen.begin(), chosen.end(), best) == chosen.end()) chosen.push_back(best);
    }
    shadows[li].resize(chosen.size());
    detail::parallel_for(chosen.size(), [&](std::size_t c) {
      CGAL::Protect_FPU_rounding<true> guard;  // interval sides
      const Point_3& l = L.vertices[chosen[c]];
      Point_light_shadows& sh = shadows[li][c];
      for (int o = 0; o < static_cast<int>(scene.objects.size()); ++o) {
        if (o == lights[li]) continue;
        const Polytope& X = scene.objects[o].shape;
        bool below = true, above = true;
        for (const Point_3& v : X.vertices) {
          below = below && v.z() < l.z();
          above = above && v.z() > l.z();
        }
        if (above) continue;  // no segment from the plane to l meets X
        if (auto region = shadow_region(X, l, below)) sh.polygons.push_back(std::move(*region));
        else sh.complete = false;
      }
      std::vector<detail::Box2> boxes;
      for (const Interval_polygon& P : sh.polygons) boxes.push_back({P.x.inf(), P.x.sup(), P.y.inf(), P.y.sup()});
      sh.boxes = detail::Box_index(boxes);
    });
  }
  // Whether no point of the trace over [a, b] can be on a boundary of its arrangement (proved in
  // interval arithmetic; false when unsure).
  // The trace's X, Y, W in intervals (converted once per trace).
  struct Interval_trace {
    std::array<Interval, 3> X, Y, W;
  };
  // `hint` (per light point of the trace's light, -1 at first): the polygon that last decided
  // for that light point (the one that blocked it for (a), the one containing the box for (b)),
  // tried first: neighbouring boxes of a trace mostly meet the same occluder's shadow. Only the
  // order of the tests changes, not the answer (a conjunction over the polygons for (a), a
  // disjunction for (b)).
  const auto droppable = [&](const Trace& tr, const Interval_trace& it, const Rational& a, const Rational& b,
                             std::vector<int>& hint) {
    const Interval t(to_interval(a).inf(), to_interval(b).sup());
    const auto ev = [&](const std::array<Interval, 3>& p) { return p[0] + t * (p[1] + t * p[2]); };
    const Interval w = ev(it.W);
    if (w.inf() <= 0 && w.sup() >= 0) return false;
    const Interval x = ev(it.X) / w, y = ev(it.Y) / w;
    const detail::Box2 q{x.inf(), x.sup(), y.inf(), y.sup()};
    const std::vector<Point_light_shadows>& points = shadows[tr.light_rank];
    for (std::size_t c = 0; c < points.size(); ++c) {
      const Point_light_shadows& sh = points[c];
      int& h = hint[c];
      if (tr.arrangement == Trace_arrangement::a) {
        // Umbra boundary: in the closure of the umbra, where no point of the light is seen. A
        // point that sees this vertex past every occluder sees the light (the first point of
        // the light on that segment), and so does everything near it. A polygon whose box
        // misses the box (x, y) is outside it (box_outside's first test): only the others need
        // the test.
        if (!sh.complete) continue;
        bool sees = true;
        if (all_pairs) {
          for (const auto& P : sh.polygons) sees = sees && box_outside(P, x, y);
        } else {
          if (h >= 0 && !box_outside(sh.polygons[h], x, y)) continue;  // still blocked by the same polygon
          sees = sh.boxes.for_each_meeting(q, [&](std::size_t i) {
            if (box_outside(sh.polygons[i], x, y)) return true;
            h = static_cast<int>(i);
            return false;
          });
        }
        if (sees) return true;
      } else {
        // Penumbra/full-light boundary: in the closure of the fully lit region. A point strictly
        // inside an occluder's shadow from this vertex does not see the vertex, nor does
        // anything near it. box_inside proves the box inside the exact polygon, which lies in
        // the polygon's box (bounded: the hull of the projected silhouette vertices, each in the
        // box; unbounded: the box is the whole plane), so only polygons whose boxes contain the
        // box (x, y) can pass.
        if (all_pairs) {
          for (const auto& P : sh.polygons)
            if (box_inside(P, x, y)) return true;
          continue;
        }
        if (h >= 0 && box_inside(sh.polygons[h], x, y)) return true;
        if (!sh.boxes.for_each_containing(q, [&](std::size_t i) {
              if (!box_inside(sh.polygons[i], x, y)) return true;
              h = static_cast<int>(i);
              return false;
            }))
          return true;
      }
    }
    return false;
  };
  // Each trace on its own, on all cores (intervals and rationals only).
  std::vector<std::vector<std::pair<Rational, Rational>>> kept(traces.size());
  detail::parallel_for(traces.size(), [&](std::size_t i) {
    CGAL::Protect_FPU_rounding<true> guard;
    const Trace& tr = traces[i];
    // Bisection down to 1/64 of the interval: the parts proved droppable go.
    std::vector<std::pair<Rational, Rational>>& keep = kept[i];
    Interval_trace it;
    for (int k = 0; k < 3; ++k) {
      it.X[k] = to_interval(tr.X.c[k]);
      it.Y[k] = to_interval(tr.Y.c[k]);
      it.W[k] = to_interval(tr.W.c[k]);
    }
    std::vector<int> hint(shadows[tr.light_rank].size(), -1);
    std::function<void(const Rational&, const Rational&, int)> visit = [&](const Rational& a, const Rational& b, int depth) {
      if (droppable(tr, it, a, b, hint)) return;
      if (depth < 6) {
        const Rational m = (a + b) / 2;
        visit(a, m, depth + 1);
        visit(m, b, depth + 1);
        return;
      }
      if (!keep.empty() && keep.back().second == a) keep.back().second = b;
      else keep.emplace_back(a, b);
    };
    visit(tr.t0, tr.t1, 0);
  });
  std::vector<Trace> out;
  for (std::size_t i = 0; i < traces.size(); ++i)
    for (const auto& [a, b] : kept[i]) {
      Trace t = traces[i];
      t.t0 = a;
      t.t1 = b;
      out.push_back(std::move(t));
    }
  return out;
}

std::vector<Trace> trim_by_light_vertices(const Scene& scene, const std::vector<Trace>& traces) {
  return detail::trim_by_light_vertices(scene, traces, false);
}

}  // namespace penumbra
