// classical_brute.cpp (tests) -- see classical_brute.h.
#include "classical_brute.h"

#include "penumbra/kernel.h"

#include <array>
#include <optional>
#include <utility>

namespace penumbra::test {
namespace {

using V = std::array<Rational, 3>;

V vec(const Point_3& p) { return {p.x(), p.y(), p.z()}; }
V minus(const V& a, const V& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V plus(const V& a, const V& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V times(const V& a, const Rational& s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Rational dotp(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V crossp(const V& a, const V& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
bool zero(const V& a) { return a[0] == 0 && a[1] == 0 && a[2] == 0; }

struct Half {  // n.x + c <= 0
  V n;
  Rational c;
};

struct Body {
  std::vector<Half> halves;
  std::vector<V> verts;
  std::vector<std::pair<int, int>> edges;
  std::vector<std::pair<Half, std::vector<int>>> planes;  // one per distinct face plane (flat: one), its face's vertices
};

Body body_of(const Polytope& P) {
  Body b;
  for (const Point_3& p : P.vertices) b.verts.push_back(vec(p));
  for (const Edge& e : P.edges) b.edges.push_back({e.v0, e.v1});
  for (const Face& f : P.faces) {
    // The face's plane, interior on its negative side (polytope.h; a flat polygon: its plane in
    // both orientations, from its two faces).
    const Half h{{f.plane.a(), f.plane.b(), f.plane.c()}, f.plane.d()};
    b.halves.push_back(h);
  }
  if (P.flat) {
    const std::vector<int>& cyc = P.faces[0].vertices;
    const V n = b.halves[0].n;
    for (std::size_t i = 0; i < cyc.size(); ++i) {
      const V& a = b.verts[cyc[i]];
      const V& c = b.verts[cyc[(i + 1) % cyc.size()]];
      V w = crossp(minus(c, a), n);
      // Orient by a vertex off this side.
      for (int v : cyc) {
        const Rational s = dotp(w, minus(b.verts[v], a));
        if (s == 0) continue;
        if (s > 0) w = times(w, Rational(-1));
        break;
      }
      b.halves.push_back({w, -dotp(w, a)});
    }
    b.planes.push_back({b.halves[0], cyc});
  } else {
    for (std::size_t f = 0; f < P.faces.size(); ++f) b.planes.push_back({b.halves[f], P.faces[f].vertices});
  }
  return b;
}

// The chord of the line p + s d (d != 0) in the closed body: [lo, hi] in s, or nothing.
std::optional<std::pair<Rational, Rational>> chord(const Body& b, const V& p, const V& d) {
  bool has_lo = false, has_hi = false;
  Rational lo, hi;
  for (const Half& h : b.halves) {
    const Rational f0 = dotp(h.n, p) + h.c, f1 = dotp(h.n, d);
    if (f1 == 0) {
      if (f0 > 0) return std::nullopt;
      continue;
    }
    const Rational t = -f0 / f1;
    if (f1 > 0) {
      if (!has_hi || t < hi) hi = t;
      has_hi = true;
    } else {
      if (!has_lo || t > lo) lo = t;
      has_lo = true;
    }
  }
  if (!has_lo || !has_hi || hi < lo) return std::nullopt;  // (a bounded body: both ends exist)
  return std::make_pair(lo, hi);
}

// Whether no body other than those in `mine` meets the closed segment [lo, hi] of the line.
bool free_segment(const std::vector<Body>& bodies, const std::vector<int>& mine, const V& p, const V& d, const Rational& lo,
                  const Rational& hi) {
  for (int o = 0; o < static_cast<int>(bodies.size()); ++o) {
    bool is_mine = false;
    for (int m : mine) is_mine = is_mine || m == o;
    if (is_mine) continue;
    const auto c = chord(bodies[o], p, d);
    if (c && !(c->second < lo) && !(hi < c->first)) return false;
  }
  return true;
}

int sign(const Rational& x) { return x > 0 ? 1 : x < 0 ? -1 : 0; }

}  // namespace

Brute_classical brute_classical_counts(const Scene& scene) {
  std::vector<Body> bodies;
  for (const auto& o : scene.objects) bodies.push_back(body_of(o.shape));
  const int k = static_cast<int>(bodies.size());
  Brute_classical out;
  for (int A = 0; A < k; ++A)
    for (const auto& [pl, face] : bodies[A].planes) {
      // Every edge of another object crossing the plane strictly, with its crossing point.
      struct Cross {
        int object;
        V x;
      };
      std::vector<Cross> cross;
      for (int B = 0; B < k; ++B) {
        if (B == A) continue;
        for (const auto& [v0, v1] : bodies[B].edges) {
          const V &a = bodies[B].verts[v0], &b = bodies[B].verts[v1];
          const Rational sa = dotp(pl.n, a) + pl.c, sb = dotp(pl.n, b) + pl.c;
          if (sign(sa) == 0 || sign(sb) == 0) {
            if (sign(sa) != sign(sb)) ++out.degenerate;
            continue;
          }
          if (sign(sa) == sign(sb)) continue;
          cross.push_back({B, plus(a, times(minus(b, a), sa / (sa - sb)))});
        }
      }
      // FvE: a vertex w of the face and a crossing point x; tangent to B at x alone.
      for (int wv : face) {
        const V& w = bodies[A].verts[wv];
        for (const Cross& c : cross) {
          const V d = minus(c.x, w);
          const auto cb = chord(bodies[c.object], w, d);
          if (!cb || cb->first != cb->second) continue;  // (a chord through x: not tangent)
          const auto ca = chord(bodies[A], w, d);       // contains s = 0
          Rational lo = 0, hi = 1;
          if (ca) {
            if (ca->first < lo) lo = ca->first;
            if (hi < ca->second) hi = ca->second;
          }
          if (free_segment(bodies, {A, c.object}, w, d, lo, hi)) ++out.fve;
        }
      }
      // FEE: two crossing points of two other objects; the line meets the face; tangent at both.
      for (std::size_t i = 0; i < cross.size(); ++i)
        for (std::size_t j = i + 1; j < cross.size(); ++j) {
          const Cross &c1 = cross[i], &c2 = cross[j];
          if (c1.object == c2.object) continue;
          const V d = minus(c2.x, c1.x);
          const auto ca = chord(bodies[A], c1.x, d);
          if (!ca) continue;
          if (ca->first == ca->second) {
            ++out.degenerate;
            continue;
          }
          const auto cb = chord(bodies[c1.object], c1.x, d), cc = chord(bodies[c2.object], c1.x, d);
          if (!cb || cb->first != cb->second || !cc || cc->first != cc->second) continue;
          Rational lo = 0, hi = 1;
          if (ca->first < lo) lo = ca->first;
          if (hi < ca->second) hi = ca->second;
          if (free_segment(bodies, {A, c1.object, c2.object}, c1.x, d, lo, hi)) ++out.fee;
        }
      // FF: with a face plane of an object after A; the common line meets both faces.
      for (int B = A + 1; B < k; ++B)
        for (const auto& [pl2, face2] : bodies[B].planes) {
          const V d = crossp(pl.n, pl2.n);
          if (zero(d)) continue;
          // A point of both planes: p = (c2 n1 - c1 n2) x d / |d|^2 solves n1.p = -c1, n2.p = -c2.
          const V p = times(crossp(minus(times(pl.n, pl2.c), times(pl2.n, pl.c)), d), Rational(1) / dotp(d, d));
          const auto ca = chord(bodies[A], p, d), cb = chord(bodies[B], p, d);
          if (!ca || !cb) continue;
          if (ca->first == ca->second || cb->first == cb->second) {
            ++out.degenerate;
            continue;
          }
          const Rational lo = ca->first < cb->first ? ca->first : cb->first;
          const Rational hi = ca->second < cb->second ? cb->second : ca->second;
          if (free_segment(bodies, {A, B}, p, d, lo, hi)) ++out.ff;
        }
    }
  return out;
}

}  // namespace penumbra::test
