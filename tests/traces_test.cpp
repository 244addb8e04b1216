// The traces on the receiving plane (penumbra/traces.h), checked against computations that do not
// use the library's construction: every trace point lies on the supporting conic AND on a line of
// the arc's family (exact collinearity / coplanarity with the scene's edges), the supporting conic
// is proportional to an independently expanded implicit equation (the plane of an ev family, the
// transversal quadric of an eee family restricted to z = 0), every arc the skeleton flags as
// relevant is covered by exactly one trace of its arrangement and light whose interval contains
// its exact extent and exceeds it by less than 1e-12, and `enclose` brackets numbers
// a + b sqrt(d) exactly (decided by exact sign computations, squaring with sign cases).
// (traces_on_plane may add further arcs -- a superset the labelling filters; traces.h does not
// pin that selection down, so only the flagged arcs' coverage is required here.)
#include "penumbra/generate.h"
#include "penumbra/germs.h"
#include "penumbra/io.h"
#include "penumbra/skeleton.h"
#include "penumbra/traces.h"
#include "test_support.h"
#include "traces_detail.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <unistd.h>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

using namespace penumbra;

namespace {

using V3 = std::array<Rational, 3>;

V3 v3(const Point_3& p) { return {p.x(), p.y(), p.z()}; }
V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 mul(const Rational& k, const V3& a) { return {k * a[0], k * a[1], k * a[2]}; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Rational dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Rational det(const V3& a, const V3& b, const V3& c) { return dot(a, cross(b, c)); }

// ---- exact signs of numbers a + b sqrt(d) (d >= 0), independent of `enclose` ----
int sgn(const Rational& r) { return r > 0 ? 1 : r < 0 ? -1 : 0; }
int sign_q(const Rational& a, const Rational& b, const Rational& d) {
  const int sa = sgn(a), sb = d == 0 ? 0 : sgn(b);
  if (sb == 0) return sa;
  if (sa == 0 || sa == sb) return sb;
  // Opposite signs: compare a^2 with b^2 d.
  const Rational diff = a * a - b * b * d;
  return diff > 0 ? sa : diff < 0 ? sb : 0;
}
// sign(q - r) for a rational r.
int cmp_qr(const Quadratic_number& q, const Rational& r) { return sign_q(q.a - r, q.b, q.d); }
// sign(A + B sqrt(p) + C sqrt(q)).
int sign_qq(const Rational& A, const Rational& B, const Rational& p, const Rational& C, const Rational& q) {
  const int s1 = sign_q(A, B, p);             // sign of A + B sqrt p
  const int s2 = q == 0 ? 0 : sgn(C);          // sign of C sqrt q
  if (s2 == 0) return s1;
  if (s1 == 0 || s1 == s2) return s2;
  // Opposite signs: compare (A + B sqrt p)^2 = A^2 + B^2 p + 2AB sqrt p with C^2 q.
  const int c = sign_q(A * A + B * B * p - C * C * q, 2 * A * B, p);
  return c > 0 ? s1 : c < 0 ? s2 : 0;
}
// sign(x - y) for two quadratic numbers with possibly different radicands.
int cmp_qq(const Quadratic_number& x, const Quadratic_number& y) { return sign_qq(x.a - y.a, x.b, x.d, -y.b, y.d); }

std::string str(const Quadratic_number& q) {
  std::ostringstream os;
  os << to_string(q.a) << " + " << to_string(q.b) << " sqrt(" << to_string(q.d) << ")";
  return os.str();
}

// ---- test scenes, their skeletons and traces (computed once) ----
struct Case {
  std::string name;
  Scene scene;
  Skeleton sk;
  std::vector<Trace> traces;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> all = [] {
    std::vector<Case> out;
    for (const char* f : {"two_triangles.json", "four_triangles.json", "joint_umbra.json", "triangle_light.json",
                          "light_between.json"}) {
      Case c;
      c.name = f;
      c.scene = penumbra::testing::load(f);
      out.push_back(std::move(c));
    }
    const Scene_family fams[3] = {Scene_family::cube, Scene_family::slices, Scene_family::cone};
    for (int i = 0; i < 30; ++i) {
      Generator_options o;
      o.family = fams[i % 3];
      o.k = 3 + (i / 3) % 4;       // 3..6
      o.p = 4 + (i * 7) % 5;       // 4..8
      o.seed = 100 + i;
      o.lights = i % 2 == 0 ? 1 : 2;
      Case c;
      std::ostringstream os;
      os << family_name(o.family) << " k=" << o.k << " p=" << o.p << " seed=" << o.seed << " lights=" << o.lights;
      c.name = os.str();
      c.scene = generate_scene(o);
      out.push_back(std::move(c));
    }
    // A few larger scenes: many more eee families (conic traces) and merged arcs.
    for (int i = 0; i < 6; ++i) {
      Generator_options o;
      o.family = fams[i % 3];
      o.k = 8 + 2 * (i % 3);  // 8, 10, 12
      o.p = 10 + i % 3;
      o.seed = 500 + i;
      o.lights = 1 + i % 2;
      Case c;
      std::ostringstream os;
      os << family_name(o.family) << " k=" << o.k << " p=" << o.p << " seed=" << o.seed << " lights=" << o.lights;
      c.name = os.str();
      c.scene = generate_scene(o);
      out.push_back(std::move(c));
    }
    for (Case& c : out) {
      c.sk = compute_skeleton(c.scene);
      c.traces = traces_on_plane(c.scene, c.sk);
    }
    return out;
  }();
  return all;
}

V3 vertex_of(const Scene& s, const Feature& f) { return v3(s.objects[f.object].shape.vertices[f.index]); }
// Edge line a + t d with a = v0, d = v1 - v0 (the edge's own orientation).
std::pair<V3, V3> edge_of(const Scene& s, const Feature& f) {
  const Polytope& P = s.objects[f.object].shape;
  const Edge& e = P.edges[f.index];
  const V3 a = v3(P.vertices[e.v0]);
  return {a, sub(v3(P.vertices[e.v1]), a)};
}

bool is_ev(const Trace& tr) { return tr.family.size() == 2; }

// Five rational parameters spread over [t0, t1] (both ends included) where W != 0.
std::vector<Rational> sample_params(const Trace& tr) {
  std::vector<Rational> out;
  for (int k = 0; k <= 6 && out.size() < 5; ++k) {
    const Rational t = tr.t0 + (tr.t1 - tr.t0) * Rational(k == 5 ? 1 : k == 6 ? 3 : k, k >= 5 ? 7 : 4);
    if (tr.W(t) != 0) out.push_back(t);
  }
  return out;
}

// Affine function c0 + cx x + cy y of the plane point (x, y, 0), from f evaluated at three points.
struct Affine {
  Rational c0, cx, cy;
};
template <class F>
Affine affine_on_plane(F f) {
  const Rational f0 = f(V3{Rational(0), Rational(0), Rational(0)});
  return {f0, f(V3{Rational(1), Rational(0), Rational(0)}) - f0, f(V3{Rational(0), Rational(1), Rational(0)}) - f0};
}
// r, s, t, u, v, w of the product of two affine functions.
std::array<Rational, 6> product(const Affine& A, const Affine& B) {
  return {A.cx * B.cx, A.cy * B.cy, A.cx * B.cy + A.cy * B.cx, A.c0 * B.cx + A.cx * B.c0, A.c0 * B.cy + A.cy * B.c0,
          A.c0 * B.c0};
}
bool proportional(const std::array<Rational, 6>& a, const std::array<Rational, 6>& b) {
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      if (a[i] * b[j] != a[j] * b[i]) return false;
  return true;
}
bool all_zero(const std::array<Rational, 6>& a) {
  return std::all_of(a.begin(), a.end(), [](const Rational& x) { return x == 0; });
}

std::string conic_str(const std::array<Rational, 6>& c) {
  std::ostringstream os;
  for (int i = 0; i < 6; ++i) os << (i ? ", " : "(") << to_string(c[i]);
  os << ")";
  return os.str();
}

// Degree-<=2 polynomial gcd over the rationals (Euclid), for the "no common root" invariant.
int poly_degree(const std::vector<Rational>& p) {
  for (int i = static_cast<int>(p.size()) - 1; i >= 0; --i)
    if (p[i] != 0) return i;
  return -1;
}
std::vector<Rational> poly_gcd(std::vector<Rational> a, std::vector<Rational> b) {
  if (poly_degree(a) < poly_degree(b)) std::swap(a, b);
  while (poly_degree(b) >= 0) {
    std::vector<Rational> r = a;
    const int db = poly_degree(b);
    for (int k = poly_degree(r); k >= db; k = poly_degree(r)) {
      const Rational f = r[k] / b[db];
      for (int i = 0; i <= db; ++i) r[i + k - db] -= f * b[i];
      r[k] = 0;
    }
    a = b;
    b = r;
  }
  return a;
}
std::vector<Rational> coeffs(const Poly_t& p) { return {p.c[0], p.c[1], p.c[2]}; }

// The exact extent [lo, hi] of a non-empty eee piece (lo < hi as quadratic numbers).
std::pair<Quadratic_number, Quadratic_number> piece_range(const Eee_piece& pc) {
  return cmp_qq(pc.t_from, pc.t_to) < 0 ? std::make_pair(pc.t_from, pc.t_to) : std::make_pair(pc.t_to, pc.t_from);
}

}  // namespace

TEST(Traces, ScenesHaveTraces) {
  std::size_t ev = 0, eee = 0, eee_conic = 0, total = 0;
  for (const Case& c : cases()) {
    for (const Trace& tr : c.traces) {
      ++total;
      if (is_ev(tr)) ++ev;
      else {
        ++eee;
        if (!tr.linear) ++eee_conic;
      }
    }
  }
  std::cout << "[ traces ] " << cases().size() << " scenes, " << total << " traces: " << ev << " ev, " << eee
            << " eee (" << eee_conic << " conics)\n";
  // Without enough traces of both kinds the checks below would be vacuous.
  EXPECT_GT(ev, 50u);
  EXPECT_GT(eee_conic, 10u);
}

TEST(Traces, InvariantsAndPointsOnTheSupportingCurve) {
  for (const Case& c : cases()) {
    for (std::size_t i = 0; i < c.traces.size(); ++i) {
      const Trace& tr = c.traces[i];
      const std::string what = c.name + " trace " + std::to_string(i) + " conic " + conic_str(tr.conic);
      ASSERT_TRUE(tr.t0 < tr.t1) << what;
      ASSERT_TRUE(tr.family.size() == 2 || tr.family.size() == 3) << what;
      // Primitive integer coefficients, first non-zero positive, not all zero.
      ASSERT_FALSE(all_zero(tr.conic)) << what;
      CGAL::Gmpz g = 0;
      int first = 0;
      for (const Rational& x : tr.conic) {
        ASSERT_EQ(x.denominator(), CGAL::Gmpz(1)) << what;
        if (x != 0 && first == 0) first = sgn(x);
        g = CGAL::gcd(g, CGAL::abs(x.numerator()));
      }
      EXPECT_EQ(first, 1) << what;
      EXPECT_EQ(g, CGAL::Gmpz(1)) << what;
      const bool quadratic_part = tr.conic[0] != 0 || tr.conic[1] != 0 || tr.conic[2] != 0;
      EXPECT_EQ(tr.linear, !quadratic_part) << what;
      if (is_ev(tr)) {
        EXPECT_TRUE(tr.linear) << what;
      }
      // X, Y, W have no common root; a conic trace is really of degree 2.
      const auto gg = poly_gcd(poly_gcd(coeffs(tr.X), coeffs(tr.Y)), coeffs(tr.W));
      EXPECT_EQ(poly_degree(gg), 0) << what;
      const int deg = std::max({tr.X.degree(), tr.Y.degree(), tr.W.degree()});
      EXPECT_GE(deg, 1) << what;
      if (!tr.linear) {
        EXPECT_EQ(deg, 2) << what;
      }
      const auto ts = sample_params(tr);
      EXPECT_GE(ts.size(), 4u) << what;
      for (const Rational& t : ts) {
        const auto p = trace_point(tr, t);
        ASSERT_TRUE(p.has_value()) << what;
        // trace_point is the plain quotient.
        EXPECT_EQ(p->first * tr.W(t), tr.X(t)) << what;
        EXPECT_EQ(p->second * tr.W(t), tr.Y(t)) << what;
        EXPECT_EQ(conic_value(tr.conic, p->first, p->second), 0) << what << " at t = " << t;
      }
    }
  }
}

TEST(Traces, EveryPointLiesOnALineOfTheFamily) {
  std::size_t checked_ev = 0, checked_eee = 0;
  for (const Case& c : cases()) {
    const Scene& s = c.scene;
    for (std::size_t i = 0; i < c.traces.size(); ++i) {
      const Trace& tr = c.traces[i];
      const std::string what = c.name + " trace " + std::to_string(i);
      if (tr.candidate) continue;  // parametrised along its line, not by a family (TracesDegenerate below)
      for (const Rational& t : sample_params(tr)) {
        const auto p = trace_point(tr, t);
        ASSERT_TRUE(p.has_value());
        const V3 X{p->first, p->second, Rational(0)};
        if (is_ev(tr)) {
          ASSERT_TRUE(tr.family[0].is_vertex && !tr.family[1].is_vertex) << what;
          const V3 v = vertex_of(s, tr.family[0]);
          const auto [e0, d] = edge_of(s, tr.family[1]);
          const V3 q = add(e0, mul(t, d));
          const V3 cr = cross(sub(X, v), sub(q, v));
          EXPECT_TRUE(cr[0] == 0 && cr[1] == 0 && cr[2] == 0)
              << what << ": P(" << t << ") = (" << p->first << ", " << p->second << ") is not on the line through the vertex and q(tau)";
          ++checked_ev;
        } else {
          for (const Feature& f : tr.family) ASSERT_FALSE(f.is_vertex) << what;
          const auto [a1, d1] = edge_of(s, tr.family[0]);
          const V3 pt = add(a1, mul(t, d1));
          ASSERT_FALSE(pt == X) << what;  // p has z > 0
          for (int k = 1; k < 3; ++k) {
            const auto [ak, dk] = edge_of(s, tr.family[k]);
            EXPECT_EQ(det(sub(X, pt), sub(ak, pt), dk), 0)
                << what << ": the line from p(" << t << ") to P(t) does not meet edge line " << k + 1;
          }
          ++checked_eee;
        }
      }
    }
  }
  EXPECT_GT(checked_ev, 100u);
  EXPECT_GT(checked_eee, 50u);
}

TEST(Traces, SupportingCurveIsTheIndependentImplicitEquation) {
  std::size_t ev = 0, eee = 0, eee_zero = 0, eee_linear = 0;
  for (const Case& c : cases()) {
    const Scene& s = c.scene;
    for (std::size_t i = 0; i < c.traces.size(); ++i) {
      const Trace& tr = c.traces[i];
      const std::string what = c.name + " trace " + std::to_string(i) + " conic " + conic_str(tr.conic);
      if (is_ev(tr)) {
        const V3 v = vertex_of(s, tr.family[0]);
        const auto [e0, d] = edge_of(s, tr.family[1]);
        const V3 n = cross(sub(e0, v), d);  // normal of plane(v, e)
        const std::array<Rational, 6> line{Rational(0), Rational(0), Rational(0), n[0], n[1], -dot(n, v)};
        ASSERT_FALSE(n[0] == 0 && n[1] == 0) << what << ": plane(v, e) parallel to the receiving plane";
        EXPECT_TRUE(proportional(line, tr.conic)) << what << " vs plane(v, e) trace " << conic_str(line);
        ++ev;
        continue;
      }
      const auto [a1, d1] = edge_of(s, tr.family[0]);
      const auto [a2, d2] = edge_of(s, tr.family[1]);
      const auto [a3, d3] = edge_of(s, tr.family[2]);
      // F(x) = det[d1, x-a1, a1-a2] det[a3-x, d2, d3] - det[d1, x-a1, d2] det[a3-x, a3-a2, d3].
      const Affine A = affine_on_plane([&](const V3& x) { return det(d1, sub(x, a1), sub(a1, a2)); });
      const Affine B = affine_on_plane([&](const V3& x) { return det(sub(a3, x), d2, d3); });
      const Affine C = affine_on_plane([&](const V3& x) { return det(d1, sub(x, a1), d2); });
      const Affine D = affine_on_plane([&](const V3& x) { return det(sub(a3, x), sub(a3, a2), d3); });
      const auto ab = product(A, B), cd = product(C, D);
      std::array<Rational, 6> F;
      for (int k = 0; k < 6; ++k) F[k] = ab[k] - cd[k];
      if (all_zero(F)) {
        ++eee_zero;
        continue;
      }
      if (tr.linear) {
        // A degenerate section: the conic F = 0 on the plane contains the trace line. Check F at
        // the trace's points (on the plane, independent of the library's line).
        for (const Rational& t : sample_params(tr)) {
          const auto p = trace_point(tr, t);
          EXPECT_EQ(conic_value(F, p->first, p->second), 0) << what;
        }
        ++eee_linear;
        continue;
      }
      EXPECT_TRUE(proportional(F, tr.conic)) << what << " vs the transversal quadric on z = 0: " << conic_str(F);
      ++eee;
    }
  }
  std::cout << "[ implicit ] ev " << ev << ", eee conics " << eee << ", eee lines " << eee_linear
            << ", eee with F = 0 on the plane " << eee_zero << "\n";
  EXPECT_GT(ev, 50u);
  EXPECT_GT(eee, 10u);
}

TEST(Traces, RelevantArcsAreCoveredOncePerArrangementAndLightWithTightIntervals) {
  std::size_t ev_arcs = 0, eee_pieces = 0, merged = 0;
  for (const Case& c : cases()) {
    const Scene& s = c.scene;
    const std::vector<int> lights = s.light_indices();
    // Traces containing each arc.
    std::map<int, std::vector<int>> by_arc;
    for (std::size_t i = 0; i < c.traces.size(); ++i) {
      std::set<int> seen;
      for (int a : c.traces[i].arcs) {
        EXPECT_TRUE(seen.insert(a).second) << c.name << " trace " << i << " lists arc " << a << " twice";
        by_arc[a].push_back(static_cast<int>(i));
      }
      if (c.traces[i].arcs.size() > 1) ++merged;
    }
    // The families of an arc's non-empty parts and their exact extents.
    struct Part {
      std::vector<Feature> family;
      Quadratic_number lo, hi;
    };
    const auto parts_of = [&](const Skeleton_arc& arc) {
      std::vector<Part> parts;
      if (arc.kind == Arc_kind::ev) {
        if (arc.tau[0] != arc.tau[1]) {
          Part p;
          p.family = arc.features;
          p.lo.a = CGAL::min(arc.tau[0], arc.tau[1]);
          p.hi.a = CGAL::max(arc.tau[0], arc.tau[1]);
          parts.push_back(p);
        }
      } else {
        for (const Eee_piece& pc : arc.pieces) {
          if (cmp_qq(pc.t_from, pc.t_to) == 0) continue;
          Part p;
          p.family.assign(pc.edges.begin(), pc.edges.end());
          std::tie(p.lo, p.hi) = piece_range(pc);
          parts.push_back(p);
        }
      }
      return parts;
    };
    for (int ai = 0; ai < static_cast<int>(c.sk.arcs.size()); ++ai) {
      const Skeleton_arc& arc = c.sk.arcs[ai];
      const std::string what = c.name + " arc " + std::to_string(ai) + " " + arc_descriptor(s, c.sk, arc);
      const std::vector<int>& ts = by_arc[ai];
      const std::vector<Part> parts = parts_of(arc);
      // Any trace listing the arc has the family of one of its parts and contains that part's
      // exact extent; one trace at most per (arrangement, light, family).
      std::set<std::tuple<int, int, std::vector<Feature>>> keys;
      for (int ti : ts) {
        const Trace& tr = c.traces[ti];
        EXPECT_TRUE(keys.insert({static_cast<int>(tr.arrangement), tr.light_rank, tr.family}).second)
            << what << ": listed by two traces of one (arrangement, light, family)";
        int found = 0;
        for (const Part& p : parts) {
          if (p.family != tr.family) continue;
          ++found;
          EXPECT_TRUE(cmp_qr(p.lo, tr.t0) >= 0 && cmp_qr(p.hi, tr.t1) <= 0)
              << what << ": extent [" << str(p.lo) << ", " << str(p.hi) << "] not in [" << tr.t0 << ", " << tr.t1 << "]";
        }
        if (arc.kind == Arc_kind::eee) EXPECT_GE(found, 1) << what << ": trace " << ti << " has none of the arc's triples";
        else EXPECT_EQ(found, 1) << what << ": trace " << ti << " has another family or the arc is empty";
      }
      // A relevant arc (the skeleton's flags) is in the trace of its arrangement and light.
      const bool relevant = (arc.relevant_a || arc.relevant_b) && arc.up >= 0 && arc.light_object >= 0;
      if (!relevant) continue;
      const int li = static_cast<int>(std::find(lights.begin(), lights.end(), arc.light_object) - lights.begin());
      ASSERT_LT(li, static_cast<int>(lights.size())) << what;
      const Trace_arrangement which = arc.relevant_a ? Trace_arrangement::a : Trace_arrangement::b;
      for (const Part& p : parts) {
        (arc.kind == Arc_kind::ev ? ev_arcs : eee_pieces)++;
        int found = 0;
        for (int ti : ts) {
          const Trace& tr = c.traces[ti];
          if (tr.family == p.family && tr.arrangement == which && tr.light_rank == li) ++found;
        }
        EXPECT_EQ(found, 1) << what << ": relevant for arrangement " << (which == Trace_arrangement::a ? "a" : "b")
                            << " light " << li << " but covered there by " << found << " traces";
      }
    }
    // The recorded germ type: when every arc of a trace is a relevant arc of the trace's
    // arrangement and light with one germ type, that is the trace's type.
    for (std::size_t i = 0; i < c.traces.size(); ++i) {
      const Trace& tr = c.traces[i];
      std::set<int> types;
      bool all_relevant = true;
      for (int a : tr.arcs) {
        const Skeleton_arc& arc = c.sk.arcs[a];
        const bool rel = (arc.relevant_a || arc.relevant_b) && arc.up >= 0 && arc.light_object >= 0 && arc.germ_known &&
                         (arc.relevant_a ? Trace_arrangement::a : Trace_arrangement::b) == tr.arrangement &&
                         lights[tr.light_rank] == arc.light_object;
        if (!rel) all_relevant = false;
        else types.insert(germ_type(arc.germ[arc.up]));
      }
      if (all_relevant && types.size() == 1) {
        EXPECT_EQ(tr.type, *types.begin()) << c.name << " trace " << i;
      }
      EXPECT_TRUE(tr.type >= 0 && tr.type <= 3) << c.name << " trace " << i;
      // (a) holds type 1 and type 3 arcs, (b) type 2 arcs (docs/method.md 5); 0: germ unknown.
      if (tr.arrangement == Trace_arrangement::b) EXPECT_TRUE(tr.type == 2 || tr.type == 0) << c.name << " trace " << i << " type " << tr.type;
      else EXPECT_TRUE(tr.type == 1 || tr.type == 3 || tr.type == 0) << c.name << " trace " << i << " type " << tr.type;
    }
    // Tightness: each end of a trace's interval is the extreme end of a covered piece, rounded
    // outward by at most 1e-9 (|t| + 1) (traces.h; twice that is allowed for the enclosures of
    // the exact ends); ev ends are exact.
    for (std::size_t i = 0; i < c.traces.size(); ++i) {
      const Trace& tr = c.traces[i];
      const std::string what = c.name + " trace " + std::to_string(i);
      if (tr.candidate) {  // a degenerate configuration's candidate (TracesDegenerate below): no arc
        EXPECT_TRUE(tr.arcs.empty()) << what;
        continue;
      }
      ASSERT_FALSE(tr.arcs.empty()) << what;
      if (is_ev(tr)) {
        Rational lo = tr.t1, hi = tr.t0;
        for (int a : tr.arcs) {
          const auto& tau = c.sk.arcs[a].tau;
          lo = CGAL::min(lo, CGAL::min(tau[0], tau[1]));
          hi = CGAL::max(hi, CGAL::max(tau[0], tau[1]));
        }
        EXPECT_EQ(tr.t0, lo) << what;
        EXPECT_EQ(tr.t1, hi) << what;
        continue;
      }
      const Rational eps0 = Rational(2, 1000000000) * (CGAL::abs(tr.t0) + 1);
      const Rational eps1 = Rational(2, 1000000000) * (CGAL::abs(tr.t1) + 1);
      bool lo_reached = false, hi_reached = false;
      for (int a : tr.arcs)
        for (const Eee_piece& pc : c.sk.arcs[a].pieces) {
          if (std::vector<Feature>(pc.edges.begin(), pc.edges.end()) != tr.family) continue;
          const auto [lo, hi] = piece_range(pc);
          if (cmp_qr(lo, tr.t0 + eps0) <= 0) lo_reached = true;
          if (cmp_qr(hi, tr.t1 - eps1) >= 0) hi_reached = true;
        }
      EXPECT_TRUE(lo_reached) << what << ": t0 = " << tr.t0 << " is more than 1e-9 (|t0| + 1) below every covered piece";
      EXPECT_TRUE(hi_reached) << what << ": t1 = " << tr.t1 << " is more than 1e-9 (|t1| + 1) above every covered piece";
    }
  }
  std::cout << "[ coverage ] ev arcs " << ev_arcs << ", eee pieces " << eee_pieces << ", merged traces " << merged << "\n";
  EXPECT_GT(ev_arcs, 50u);
  EXPECT_GT(eee_pieces, 10u);
}

TEST(Traces, MergedIntervalsHaveNoGaps) {
  // A trace's interval is the union of its arcs' extents: no point of [t0, t1] is more than the
  // rounding away from every covered extent (checked at the extents' ends).
  for (const Case& c : cases()) {
    for (std::size_t i = 0; i < c.traces.size(); ++i) {
      const Trace& tr = c.traces[i];
      if (tr.arcs.size() < 2) continue;
      std::vector<std::pair<double, double>> iv;
      for (int a : tr.arcs) {
        const Skeleton_arc& arc = c.sk.arcs[a];
        if (arc.kind == Arc_kind::ev) {
          iv.emplace_back(to_double(CGAL::min(arc.tau[0], arc.tau[1])), to_double(CGAL::max(arc.tau[0], arc.tau[1])));
        } else {
          for (const Eee_piece& pc : arc.pieces) {
            if (std::vector<Feature>(pc.edges.begin(), pc.edges.end()) != tr.family) continue;
            iv.emplace_back(std::min(pc.t_from.approx(), pc.t_to.approx()), std::max(pc.t_from.approx(), pc.t_to.approx()));
          }
        }
      }
      std::sort(iv.begin(), iv.end());
      double reach = iv[0].second;
      for (std::size_t k = 1; k < iv.size(); ++k) {
        EXPECT_LE(iv[k].first, reach + 1e-9 * std::max(1.0, std::abs(reach))) << c.name << " trace " << i << ": gap";
        reach = std::max(reach, iv[k].second);
      }
    }
  }
}

// A trace as comparable text (its identity and extent), independent of the output order.
std::string trace_key(const Trace& tr) {
  std::ostringstream os;
  os << static_cast<int>(tr.arrangement) << " L" << tr.light_rank << " [";
  for (const Feature& f : tr.family) os << f.object << (f.is_vertex ? "v" : "e") << f.index << " ";
  os << "] " << tr.t0 << " " << tr.t1 << " arcs";
  std::vector<int> a = tr.arcs;
  std::sort(a.begin(), a.end());
  for (int x : a) os << " " << x;
  os << " " << conic_str(tr.conic);
  return os.str();
}

TEST(Traces, PerLightTracesPartitionTheTracesOfAllLights) {
  for (const Case& c : cases()) {
    std::multiset<std::string> all, joined;
    for (const Trace& tr : c.traces) all.insert(trace_key(tr));
    const int nl = static_cast<int>(c.scene.light_indices().size());
    for (int l = 0; l < nl; ++l)
      for (const Trace& tr : traces_on_plane(c.scene, c.sk, l)) {
        EXPECT_EQ(tr.light_rank, l) << c.name;
        joined.insert(trace_key(tr));
      }
    EXPECT_EQ(all, joined) << c.name;
  }
}

// The shadows-scope skeleton (Skeleton_scope::shadows) leaves out what step 2 cannot use; its
// traces must be the full skeleton's: every trace it gives is a trace of the full skeleton
// (same family, interval, curve, parametrisation, type), every full trace with a light feature
// is there too, and a full trace it lacks can only be part of a type 3 arc of three occluders
// (a piece past a joint whose lines cannot reach a light).
std::string trace_content(const Trace& tr) {
  std::ostringstream os;
  os << static_cast<int>(tr.arrangement) << " L" << tr.light_rank << " type " << tr.type << " [";
  for (const Feature& f : tr.family) os << f.object << (f.is_vertex ? "v" : "e") << f.index << " ";
  os << "] " << tr.t0 << " " << tr.t1 << " " << conic_str(tr.conic);
  for (const Poly_t* p : {&tr.X, &tr.Y, &tr.W}) os << " (" << p->c[0] << "," << p->c[1] << "," << p->c[2] << ")";
  return os.str();
}

// Whether the line of eee trace `tr` at parameter t (through the point t of the first edge and
// the trace point) meets a light's bounding box outside the segment between its extreme contacts
// with the family's three edge lines (exact slab test).
bool line_reaches_a_light_box(const Scene& s, const Trace& tr, const Rational& t, int only_light_rank = -1) {
  const auto [a0, u0] = edge_of(s, tr.family[0]);
  const V3 p = add(a0, V3{u0[0] * t, u0[1] * t, u0[2] * t});
  const Rational w = tr.W(t);
  const V3 q{tr.X(t) / w, tr.Y(t) / w, Rational(0)};
  const V3 d = sub(q, p);
  Rational cmin = 0, cmax = 0;
  for (const Feature& f : tr.family) {
    const auto [a, u] = edge_of(s, f);
    const V3 du = cross(d, u);
    const Rational lam = dot(cross(sub(a, p), u), du) / dot(du, du);
    cmin = CGAL::min(cmin, lam);
    cmax = CGAL::max(cmax, lam);
  }
  const std::vector<int> lights = s.light_indices();
  for (int li = 0; li < static_cast<int>(lights.size()); ++li) {
    if (only_light_rank >= 0 && li != only_light_rank) continue;
    const auto& vs = s.objects[lights[li]].shape.vertices;
    V3 lo = v3(vs[0]), hi = lo;
    for (const Point_3& x : vs)
      for (int k = 0; k < 3; ++k) {
        lo[k] = CGAL::min(lo[k], v3(x)[k]);
        hi[k] = CGAL::max(hi[k], v3(x)[k]);
      }
    bool empty = false, bounded = false;
    Rational lin = 0, lout = 0;
    for (int k = 0; k < 3 && !empty; ++k) {
      if (d[k] == 0) {
        empty = p[k] < lo[k] || p[k] > hi[k];
        continue;
      }
      Rational l0 = (lo[k] - p[k]) / d[k], l1 = (hi[k] - p[k]) / d[k];
      if (l1 < l0) std::swap(l0, l1);
      if (!bounded || l0 > lin) lin = l0;
      if (!bounded || l1 < lout) lout = l1;
      bounded = true;
      empty = lout < lin;
    }
    if (!empty && (lin < cmin || lout > cmax)) return true;
  }
  return false;
}

// Compares the traces of the light of rank `light_rank` (-1: every light) from the full skeleton
// (`full`) and from a shadows-scope one.
void compare_scoped(const Case& c, const std::vector<Trace>& full_traces, const Skeleton& small, int light_rank,
                    std::size_t& missing_checked) {
  const std::string what = c.name + (light_rank >= 0 ? " light " + std::to_string(light_rank) : "");
  std::multiset<std::string> full, part;
  for (const Trace& tr : full_traces) full.insert(trace_content(tr));
  for (const Trace& tr : traces_on_plane(c.scene, small, light_rank)) part.insert(trace_content(tr));
  for (const std::string& k : part) EXPECT_TRUE(full.count(k)) << what << ": extra trace " << k;
  const std::vector<int> lights = c.scene.light_indices();
  for (const Trace& tr : full_traces) {
    if (part.count(trace_content(tr))) continue;
    bool light_feature = false;  // a feature of a light the scope is for
    for (const Feature& f : tr.family)
      light_feature = light_feature || (c.scene.objects[f.object].light && (light_rank < 0 || lights[light_rank] == f.object));
    EXPECT_FALSE(light_feature) << what << ": missing trace " << trace_content(tr);
    EXPECT_EQ(tr.type, 3) << what << ": missing trace " << trace_content(tr);
    // And its lines cannot reach the light: at sampled parameters, the line of the family meets
    // the light's bounding box (if at all) only between its extreme contacts.
    for (const Rational& t : sample_params(tr)) {
      ++missing_checked;
      EXPECT_FALSE(line_reaches_a_light_box(c.scene, tr, t, light_rank)) << what << ": missing trace " << trace_content(tr) << " at t = " << t;
    }
  }
}

TEST(Traces, ShadowsScopeSkeletonGivesTheFullSkeletonsTraces) {
  std::size_t compared = 0, fewer_arcs = 0, missing_checked = 0, per_light = 0;
  for (const Case& c : cases()) {
    Skeleton_options o;
    o.scope = Skeleton_scope::shadows;
    const Skeleton small = compute_skeleton(c.scene, o);
    EXPECT_EQ(small.scope, Skeleton_scope::shadows);
    // It meets no degeneracy the full computation does not meet (hand scenes may have some).
    std::set<std::string> full_deg;
    for (const Degeneracy& d : c.sk.degeneracies) full_deg.insert(d.kind + ": " + d.description);
    for (const Degeneracy& d : small.degeneracies) EXPECT_TRUE(full_deg.count(d.kind + ": " + d.description)) << c.name << ": " << d.description;
    EXPECT_LE(small.arcs.size(), c.sk.arcs.size()) << c.name;
    fewer_arcs += small.arcs.size() < c.sk.arcs.size();
    compare_scoped(c, c.traces, small, -1, missing_checked);
    // With several lights, the scope of one light (`penumbra shadows --light`): its traces.
    const int nl = static_cast<int>(c.scene.light_indices().size());
    for (int l = 0; nl > 1 && l < nl; ++l) {
      o.light_rank = l;
      const Skeleton one = compute_skeleton(c.scene, o);
      EXPECT_LE(one.arcs.size(), small.arcs.size()) << c.name;
      compare_scoped(c, traces_on_plane(c.scene, c.sk, l), one, l, missing_checked);
      ++per_light;
    }
    o.light_rank = -1;
    ++compared;
  }
  EXPECT_GE(compared, 20u);
  EXPECT_GE(per_light, 10u);
  EXPECT_GE(fewer_arcs, compared / 2);  // the scope leaves out something on most scenes
}

// trim_by_light_vertices drops only what cannot be a boundary point, checked here with an
// independent exact test at sampled parameters: a dropped point of an (a) trace sees some vertex of
// its light past every occluder (so it is lit, with all points near it: not on the umbra
// boundary); a dropped point of a (b) trace has some vertex of its light hidden by an occluder
// (not fully lit). Kept pieces lie inside their trace's interval, on the same curve.
bool segment_meets_solid(const Polytope& P, const V3& a, const V3& b) {
  Rational lo = 0, hi = 1;
  for (const Face& f : P.faces) {
    const V3 n{f.plane.a(), f.plane.b(), f.plane.c()};
    const Rational fa = dot(n, a) + f.plane.d(), fb = dot(n, b) + f.plane.d(), slope = fb - fa;
    if (slope == 0) {
      if (fa > 0) return false;
      continue;
    }
    const Rational t = -fa / slope;
    if (slope > 0) hi = CGAL::min(hi, t);
    else lo = CGAL::max(lo, t);
    if (hi < lo) return false;
  }
  return true;
}

TEST(Traces, TrimmingByLightVerticesDropsOnlyWhatCannotBeABoundary) {
  std::size_t dropped_checked = 0, kept_pieces = 0, traces_seen = 0;
  for (const Case& c : cases()) {
    const Scene& s = c.scene;
    bool flat = false;
    for (const auto& o : s.objects) flat = flat || (!o.light && o.shape.flat);
    if (flat) continue;  // the independent test below handles solids only
    const std::vector<Trace> trimmed = trim_by_light_vertices(s, c.traces);
    std::map<std::string, std::vector<const Trace*>> by_curve;
    for (const Trace& t : trimmed) {
      std::ostringstream k;
      k << static_cast<int>(t.arrangement) << " " << t.light_rank << " " << conic_str(t.conic);
      for (const Feature& f : t.family) k << " " << f.object << "." << f.index;
      by_curve[k.str()].push_back(&t);
    }
    for (const Trace& tr : c.traces) {
      ++traces_seen;
      std::ostringstream k;
      k << static_cast<int>(tr.arrangement) << " " << tr.light_rank << " " << conic_str(tr.conic);
      for (const Feature& f : tr.family) k << " " << f.object << "." << f.index;
      const auto& pieces = by_curve[k.str()];
      for (const Trace* p : pieces) {
        ++kept_pieces;
        EXPECT_TRUE(p->t0 < p->t1) << c.name;
        EXPECT_EQ(p->X.c, tr.X.c);
        EXPECT_EQ(p->W.c, tr.W.c);
      }
      const int L = s.light_indices()[tr.light_rank];
      for (int i = 1; i < 10; ++i) {
        const Rational t = tr.t0 + (tr.t1 - tr.t0) * Rational(i, 10) + (tr.t1 - tr.t0) * Rational(1, 977);
        if (t >= tr.t1 || tr.W(t) == 0) continue;
        bool covered = false;
        for (const Trace* p : pieces) covered = covered || (p->t0 <= t && t <= p->t1);
        if (covered) continue;
        ++dropped_checked;
        const V3 q{tr.X(t) / tr.W(t), tr.Y(t) / tr.W(t), Rational(0)};
        // The statement to check: (a) some vertex visible, (b) some vertex hidden.
        const bool want_visible = tr.arrangement == Trace_arrangement::a;
        bool some_visible = false, some_hidden = false;
        for (const Point_3& lv : s.objects[L].shape.vertices) {
          if (want_visible ? some_visible : some_hidden) break;
          bool hidden = false;
          for (int o = 0; o < static_cast<int>(s.objects.size()) && !hidden; ++o)
            if (o != L) hidden = segment_meets_solid(s.objects[o].shape, q, v3(lv));
          (hidden ? some_hidden : some_visible) = true;
        }
        if (want_visible) EXPECT_TRUE(some_visible) << c.name << ": dropped umbra candidate at t = " << t;
        else EXPECT_TRUE(some_hidden) << c.name << ": dropped full-light candidate at t = " << t;
      }
    }
  }
  EXPECT_GT(dropped_checked, 100u);  // trimming does drop things on these scenes
  EXPECT_GT(kept_pieces, traces_seen / 4);
}

// The trim's candidate polygons from a Box_index per light point (traces.cpp) against every
// polygon: the same pieces, on the test scenes and on two larger ones (k = 40).
void expect_same_traces(const std::vector<Trace>& a, const std::vector<Trace>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].t0 == b[i].t0 && a[i].t1 == b[i].t1) << what << ": trace " << i;
    EXPECT_EQ(a[i].conic, b[i].conic) << what << ": trace " << i;
    EXPECT_EQ(a[i].light_rank, b[i].light_rank) << what << ": trace " << i;
    EXPECT_EQ(a[i].arrangement, b[i].arrangement) << what << ": trace " << i;
    EXPECT_EQ(a[i].arcs, b[i].arcs) << what << ": trace " << i;
  }
}

TEST(Traces, TrimmingWithTheIndexEqualsTrimmingAgainstEveryPolygon) {
  std::size_t pieces = 0;
  for (const Case& c : cases()) {
    const std::vector<Trace> fast = detail::trim_by_light_vertices(c.scene, c.traces, false);
    const std::vector<Trace> all = detail::trim_by_light_vertices(c.scene, c.traces, true);
    expect_same_traces(fast, all, c.name);
    pieces += fast.size();
  }
  for (int i = 0; i < 2; ++i) {
    Generator_options o;
    o.family = i == 0 ? Scene_family::cube : Scene_family::slices;
    o.k = 40;
    o.p = 6;
    o.seed = 31 + i;
    o.lights = 1 + i;
    const Scene s = generate_scene(o);
    Skeleton_options so;
    so.scope = Skeleton_scope::shadows;
    const std::vector<Trace> traces = traces_on_plane(s, compute_skeleton(s, so));
    const std::vector<Trace> fast = detail::trim_by_light_vertices(s, traces, false);
    expect_same_traces(fast, detail::trim_by_light_vertices(s, traces, true), family_name(o.family) + " k=40");
    pieces += fast.size();
  }
  EXPECT_GT(pieces, 100u);
}

namespace {
struct Q {
  Rational a, b, d;
};
Rational pow2(int e) { return e >= 0 ? Rational(CGAL::Gmpz(1) << e) : Rational(1) / Rational(CGAL::Gmpz(1) << -e); }
std::vector<Q> enclose_cases() {
  const Rational big = pow2(100), tiny = pow2(-100);
  std::vector<Q> qs = {
      {Rational(1), Rational(1), Rational(2)},
      {Rational(0), Rational(-1), Rational(2)},
      {Rational(3, 7), Rational(-5, 11), Rational(13, 3)},
      {Rational(-2), Rational(1, 3), Rational(5)},
      {Rational(7), Rational(2), Rational(9)},         // a square: value 13
      {Rational(1, 2), Rational(-1), Rational(1, 4)},  // value 0 exactly
      {big, Rational(-3), big * 17},                   // large
      {tiny, tiny, Rational(3)},                       // tiny
      {Rational(0), Rational(1), tiny * tiny},         // sqrt of 2^-200
      {Rational(0), Rational(1), big * big * 2},       // sqrt of 2^201
      {Rational(12345, 1000), Rational(-1, 1000000), Rational(1000003)},
      {Rational(-5), Rational(0), Rational(2)},  // rational
      {Rational(4), Rational(3), Rational(0)},   // rational
      // Near-cancellations: a + b sqrt(d) small while a and b sqrt(d) are large.
      {Rational(1000000), Rational(-1), Rational(CGAL::Gmpz("1000000000001"))},
      {Rational(-99999, 100000), Rational(1), Rational(CGAL::Gmpz("9999800001"), CGAL::Gmpz("10000000000"))},  // = 0
  };
  return qs;
}
Quadratic_number qn(const Q& q) {
  Quadratic_number n;
  n.a = q.a;
  n.b = q.b;
  n.d = q.d;
  return n;
}
}  // namespace

TEST(Traces, EncloseBracketsExactly) {
  for (const Q& q : enclose_cases()) {
    const Quadratic_number n = qn(q);
    const auto t0 = std::chrono::steady_clock::now();
    const auto [lo, hi] = enclose(n);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string what = str(n);
    EXPECT_LT(secs, 1.0) << what;
    EXPECT_LE(lo, hi) << what;
    EXPECT_GE(cmp_qr(n, lo), 0) << what << ": lo = " << lo << " is above the value";
    EXPECT_LE(cmp_qr(n, hi), 0) << what << ": hi = " << hi << " is below the value";
    if (q.b == 0 || q.d == 0) {
      EXPECT_EQ(lo, hi) << what;
    }
    // Small: far below the 1e-12 the traces promise for their stubs (relative to the terms).
    const Rational scale = CGAL::abs(q.a) + CGAL::abs(q.b) * (q.d > 1 ? q.d : Rational(1)) + 1;
    EXPECT_LE(hi - lo, scale * pow2(-55)) << what << ": width " << to_double(hi - lo);
  }
  // A negative radicand is rejected.
  Quadratic_number bad;
  bad.a = 1;
  bad.b = 1;
  bad.d = -2;
  penumbra::testing::expect_error_kind([&] { enclose(bad); }, Error_kind::internal, "negative radicand");
}

TEST(Traces, EncloseWidthMeetsTheDocumentedBound) {
  // traces.h: "hi - lo <= 2^-60 (1 + |a| + |b| sqrt(d))". |b| sqrt(d) = |value - a| is at least
  // min(|lo - a|, |hi - a|) when the bracket does not straddle a, so that bound is sufficient.
  for (const Q& q : enclose_cases()) {
    const Quadratic_number n = qn(q);
    const auto [lo, hi] = enclose(n);
    const Rational m = (lo - n.a >= 0) == (hi - n.a >= 0) ? CGAL::min(CGAL::abs(lo - n.a), CGAL::abs(hi - n.a)) : Rational(0);
    const Rational bound = (1 + CGAL::abs(n.a) + m) * pow2(-60);
    EXPECT_LE(hi - lo, bound) << str(n) << ": width " << to_double(hi - lo) << " > 2^-60 (1 + |a| + |b| sqrt d) = "
                              << to_double(bound) << " (value ~ " << n.approx() << ")";
  }
}

// Radicands outside the double range: enclose starts from std::sqrt(to_double(d)) and then scales
// by 1023/1024 or 1025/1024 until the bracket holds, which never ends in practice (or crashes)
// when to_double(d) under- or overflows. Each case runs in a child process with a 5 s alarm.
TEST(TracesDeathTest, EncloseTerminatesForRadicandsOutsideTheDoubleRange) {
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  for (int e : {-1100, 1100}) {
    Quadratic_number n;
    n.a = 0;
    n.b = 1;
    n.d = pow2(e);  // sqrt(d) = 2^(e/2) exactly
    const auto run = [&] {
      alarm(5);
      const std::pair<Rational, Rational> r = enclose(n);
      const Rational s = pow2(e / 2);
      std::exit(r.first <= s && s <= r.second && r.second - r.first <= (1 + s) * pow2(-60) ? 0 : 3);
    };
    EXPECT_EXIT(run(), ::testing::ExitedWithCode(0), "")
        << "enclose does not terminate, crashes or is wrong: a = 0, b = 1, d = 2^" << e;
  }
}

// Degenerate scenes: the skeleton's ev_plane candidates (skeleton.h, Candidate_curve) become
// linear traces in (a) and (b) of their light, flagged and without arcs; an unbounded one is
// cut to a range covering the window given (both its ends outside the window).
TEST(TracesDegenerate, CandidatesBecomeLinearTracesInBothArrangements) {
  const Scene s = penumbra::testing::load("single_occluder.json");
  const Skeleton sk = compute_skeleton(s);
  ASSERT_EQ(sk.candidates.size(), 8u);
  int a = 0, b = 0;
  for (const Trace& tr : traces_on_plane(s, sk)) {
    if (!tr.candidate) continue;
    EXPECT_TRUE(tr.linear);
    EXPECT_TRUE(tr.arcs.empty());
    EXPECT_EQ(tr.light_rank, 0);
    EXPECT_LT(tr.t0, tr.t1);
    for (const Rational& t : {tr.t0, tr.t1, (tr.t0 + tr.t1) / 2}) {
      const auto p = trace_point(tr, t);
      ASSERT_TRUE(p.has_value());
      EXPECT_EQ(conic_value(tr.conic, p->first, p->second), 0);
      // On one of the lines x = +-1, +-3, y = +-1, +-3, within the square of side 6.
      EXPECT_LE(CGAL::abs(p->first), Rational(3));
      EXPECT_LE(CGAL::abs(p->second), Rational(3));
    }
    (tr.arrangement == Trace_arrangement::a ? a : b)++;
  }
  EXPECT_EQ(a, 8);
  EXPECT_EQ(b, 8);

  const Scene c = penumbra::testing::load("degenerate/coplanar_light_face.json");
  const Skeleton skc = compute_skeleton(c);
  const Window w{Rational(-20), Rational(-20), Rational(20), Rational(20)};
  int unbounded = 0;
  for (const Candidate_curve& cc : skc.candidates) unbounded += cc.unbounded;
  ASSERT_GT(unbounded, 0);
  int outside = 0;
  for (const Trace& tr : traces_on_plane(c, skc, -1, &w)) {
    if (!tr.candidate) continue;
    const auto p0 = trace_point(tr, tr.t0), p1 = trace_point(tr, tr.t1);
    ASSERT_TRUE(p0 && p1);
    if (!w.contains(p0->first, p0->second) && !w.contains(p1->first, p1->second)) ++outside;
  }
  EXPECT_EQ(outside, 2 * unbounded) << "each unbounded candidate, in (a) and (b), spans the window";
}
