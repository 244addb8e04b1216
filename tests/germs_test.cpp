// Germs of ev and eee rays (include/penumbra/germs.h, docs/germs.md).
//
// 1. Hand-made scenes (tests/data/germs/*.json), one per germ: the germ, its type, the germ of the
//    reversed ray, invariance under the order of the edges, the ray's point, positive scaling of
//    the direction and rational affine maps (orientation-preserving or not).
// 2. Preconditions: every violated one throws Precondition_error with a message naming it.
// 3. An independent brute-force check of what the germs mean: exact rational ray casting against
//    the closed convex objects, (a) of the picture at the event (origin on the line, samples on a
//    small square around the direction) and (b) of the change of the picture when the origin moves
//    across the event surface (a grid of directions over a window at the scale of the change).
//    Nothing of src/germs.cpp is used there: only the scene's vertices and face planes.
#include "penumbra/generate.h"
#include "penumbra/germs.h"
#include "penumbra/skeleton.h"
#include "penumbra/io.h"
#include "penumbra/polytope.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

using namespace penumbra;

namespace {

Rational R(const char* s) { return parse_rational(s); }
Point_3 P(const char* x, const char* y, const char* z) { return Point_3(R(x), R(y), R(z)); }

Scene germ_scene(const std::string& file) { return penumbra::testing::load("germs/" + file); }

int object_named(const Scene& s, const std::string& name) {
  const int i = s.find(name);
  if (i < 0) throw std::runtime_error("no object " + name);
  return i;
}

Feature vertex_at(const Scene& s, const std::string& name, const Point_3& p) {
  const int o = object_named(s, name);
  const auto& V = s.objects[o].shape.vertices;
  for (int i = 0; i < static_cast<int>(V.size()); ++i)
    if (V[i] == p) return {o, true, i};
  throw std::runtime_error("no such vertex on " + name);
}

Feature edge_between(const Scene& s, const std::string& name, const Point_3& p, const Point_3& q) {
  const int o = object_named(s, name);
  const Polytope& S = s.objects[o].shape;
  for (int i = 0; i < static_cast<int>(S.edges.size()); ++i) {
    const Point_3& a = S.vertices[S.edges[i].v0];
    const Point_3& b = S.vertices[S.edges[i].v1];
    if ((a == p && b == q) || (a == q && b == p)) return {o, false, i};
  }
  throw std::runtime_error("no such edge on " + name);
}

Point_3 centroid_of(const std::vector<Point_3>& pts) {
  Vector_3 s(0, 0, 0);
  for (const Point_3& p : pts) s = s + (p - CGAL::ORIGIN);
  return CGAL::ORIGIN + s / static_cast<int>(pts.size());
}

// The point where the line meets the segment [p, q] (assumed coplanar, not parallel).
Point_3 meet(const Point_3& o, const Vector_3& d, const Point_3& p, const Point_3& q) {
  const Vector_3 u = q - p;
  const Vector_3 uxd = CGAL::cross_product(u, d);
  const Rational tau = (CGAL::cross_product(o - p, d) * uxd) / uxd.squared_length();
  return p + tau * u;
}

// One hand-made configuration.
struct Case {
  std::string file;
  bool ev = false;
  // ev: {vertex object, {v}}, {edge object, {e0, e1}}; eee: three {edge object, {e0, e1}}.
  std::vector<std::pair<std::string, std::vector<Point_3>>> features;
  Point_3 point;
  Vector_3 dir;
  Germ expected, reversed;
};

const Vector_3 X(1, 0, 0);

std::vector<Case> cases() {
  const Point_3 p2 = P("2", "0", "5");
  return {
      {"ev1.json", true, {{"V", {P("2", "0", "5")}}, {"E", {P("3.8", "-1", "5"), P("4.2", "1", "5")}}}, p2, X,
       Germ::ev1, Germ::ev2},
      {"ev2.json", true, {{"V", {P("4", "0", "5")}}, {"E", {P("1.8", "-1", "5"), P("2.2", "1", "5")}}}, p2, X,
       Germ::ev2, Germ::ev1},
      {"ev3.json", true, {{"V", {P("2", "0", "5")}}, {"E", {P("3.8", "-1", "5"), P("4.2", "1", "5")}}}, p2, X,
       Germ::ev3, Germ::ev4},
      {"ev4.json", true, {{"V", {P("4", "0", "5")}}, {"E", {P("1.8", "-1", "5"), P("2.2", "1", "5")}}}, p2, X,
       Germ::ev4, Germ::ev3},
      {"eee_V.json", false,
       {{"A", {P("2", "0", "4"), P("2.2", "0", "6")}},
        {"B", {P("3.8", "-1", "5"), P("4.2", "1", "5")}},
        {"C", {P("6", "-1", "6"), P("6", "1", "4")}}},
       p2, X, Germ::eee_V, Germ::eee_F1},
      {"eee_W.json", false,
       {{"A", {P("1.9", "-1", "5"), P("2.1", "1", "5")}},
        {"B", {P("4", "-1", "4"), P("4", "1", "6")}},
        {"C", {P("6", "-1", "6"), P("6", "1", "4")}}},
       p2, X, Germ::eee_W, Germ::eee_W},
      {"eee_F1.json", false,
       {{"A", {P("2", "1", "4"), P("2", "-1", "6")}},
        {"B", {P("3.9", "0", "4"), P("4.1", "0", "6")}},
        {"C", {P("6", "-1", "5"), P("6.2", "1", "5")}}},
       p2, X, Germ::eee_F1, Germ::eee_V},
      {"eee_F2.json", false,
       {{"A", {P("1.9", "0", "4"), P("2.1", "0", "6")}},
        {"B", {P("4", "-1", "6"), P("4", "1", "4")}},
        {"C", {P("6", "-1", "5"), P("6", "1", "5")}}},
       p2, X, Germ::eee_F2, Germ::eee_F2},
  };
}

std::vector<Feature> features_of(const Scene& s, const Case& c) {
  std::vector<Feature> f;
  for (const auto& [name, pts] : c.features)
    f.push_back(pts.size() == 1 ? vertex_at(s, name, pts[0]) : edge_between(s, name, pts[0], pts[1]));
  return f;
}

Germ germ_of(const Scene& s, const Case& c, const Oriented_line& ray) {
  const auto f = features_of(s, c);
  return c.ev ? ev_germ(s, ray, f[0], f[1]) : eee_germ(s, ray, f[0], f[1], f[2]);
}

// The reversal rules of docs/germs.md.
Germ reversed_germ(Germ g) {
  switch (g) {
    case Germ::ev1: return Germ::ev2;
    case Germ::ev2: return Germ::ev1;
    case Germ::ev3: return Germ::ev4;
    case Germ::ev4: return Germ::ev3;
    case Germ::eee_V: return Germ::eee_F1;
    case Germ::eee_F1: return Germ::eee_V;
    case Germ::eee_W: return Germ::eee_W;
    case Germ::eee_F2: return Germ::eee_F2;
  }
  return g;
}

// The scene and the case under a rational affine map x -> M x + t.
struct Affine {
  std::array<std::array<Rational, 3>, 3> M;
  Vector_3 t;
  Vector_3 lin(const Vector_3& v) const {
    return Vector_3(M[0][0] * v.x() + M[0][1] * v.y() + M[0][2] * v.z(), M[1][0] * v.x() + M[1][1] * v.y() + M[1][2] * v.z(),
                    M[2][0] * v.x() + M[2][1] * v.y() + M[2][2] * v.z());
  }
  Point_3 operator()(const Point_3& p) const { return CGAL::ORIGIN + lin(p - CGAL::ORIGIN) + t; }
};

Scene transformed(const Scene& s, const Affine& a) {
  Scene out;
  out.source = s.source + " (mapped)";
  for (const Scene_object& o : s.objects) {
    Scene_object m = o;
    std::vector<Point_3> pts;
    for (const Point_3& p : o.shape.vertices) pts.push_back(a(p));
    m.shape = make_polytope(pts);
    out.objects.push_back(std::move(m));
  }
  return out;
}

Case transformed(const Case& c, const Affine& a) {
  Case m = c;
  for (auto& f : m.features)
    for (Point_3& p : f.second) p = a(p);
  m.point = a(c.point);
  m.dir = a.lin(c.dir);
  return m;
}

std::vector<Affine> affine_maps() {
  std::vector<Affine> maps;
  auto add = [&](std::array<std::array<const char*, 3>, 3> m, Vector_3 t) {
    Affine a;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a.M[i][j] = R(m[i][j]);
    a.t = t;
    maps.push_back(a);
  };
  add({{{"2", "1", "0"}, {"0", "1", "3"}, {"1", "0", "1"}}}, Vector_3(1, -2, 3));        // det 5
  add({{{"1", "2", "0"}, {"3", "1", "1"}, {"0", "1", "2"}}}, Vector_3(0, 0, 7));         // det -11
  add({{{"1/2", "1/3", "0"}, {"0", "1", "1/5"}, {"1/7", "0", "-1"}}}, Vector_3(R("1/3"), 0, 0));  // det < 0
  add({{{"0", "0", "1"}, {"0", "1", "0"}, {"-1", "0", "0"}}}, Vector_3(0, 0, 0));        // rotation
  // An exact rotation in general position (product of two Pythagorean rotations), det 1.
  add({{{"3/5", "-20/65", "48/65"}, {"4/5", "15/65", "-36/65"}, {"0", "12/13", "5/13"}}}, Vector_3(2, -1, 1));
  return maps;
}

// ---------------------------------------------------------------------------------------------
// Brute force: exact ray casting against closed convex objects given by inequalities n.x + c <= 0.

struct Halfspaces {
  std::vector<std::pair<Vector_3, Rational>> h;
};

Halfspaces halfspaces(const Polytope& S) {
  Halfspaces out;
  for (const Face& f : S.faces) out.h.push_back({f.plane.orthogonal_vector(), f.plane.d()});
  if (S.flat) {
    // Walls through each side of the polygon, orthogonal to its plane, interior inside.
    const Vector_3 n = S.faces[0].plane.orthogonal_vector();
    const auto& cyc = S.faces[0].vertices;
    const Point_3 inside = CGAL::centroid(S.vertices[cyc[0]], S.vertices[cyc[1]], S.vertices[cyc[2]]);
    for (std::size_t i = 0; i < cyc.size(); ++i) {
      const Point_3& a = S.vertices[cyc[i]];
      const Point_3& b = S.vertices[cyc[(i + 1) % cyc.size()]];
      Vector_3 w = CGAL::cross_product(b - a, n);
      if (w * (inside - a) > 0) w = -w;
      out.h.push_back({w, -(w * (a - CGAL::ORIGIN))});
    }
  }
  return out;
}

// Entry parameter s >= 0 of the ray o + s dir into the object, if it meets it.
std::optional<Rational> entry(const Halfspaces& H, const Point_3& o, const Vector_3& dir) {
  Rational lo = 0, hi;
  bool has_hi = false;
  for (const auto& [n, c] : H.h) {
    const Rational f0 = n * (o - CGAL::ORIGIN) + c;
    const Rational f1 = n * dir;
    if (f1 == 0) {
      if (f0 > 0) return std::nullopt;
      continue;
    }
    const Rational s = -f0 / f1;
    if (f1 > 0) {
      if (!has_hi || s < hi) hi = s;
      has_hi = true;
    } else if (s > lo) {
      lo = s;
    }
    if (has_hi && lo > hi) return std::nullopt;
  }
  return lo;
}

struct Sample {
  int label = -1;    // nearest object hit, -1 for none
  unsigned mask = 0;  // every object hit
};

Sample cast(const std::vector<Halfspaces>& objs, const Point_3& o, const Vector_3& dir) {
  Sample s;
  std::optional<Rational> best;
  for (int i = 0; i < static_cast<int>(objs.size()); ++i) {
    const auto e = entry(objs[i], o, dir);
    if (!e) continue;
    s.mask |= 1u << i;
    if (!best || *e < *best) {
      best = e;
      s.label = i;
    }
  }
  return s;
}

// Two vectors spanning the plane orthogonal to d.
std::pair<Vector_3, Vector_3> frame(const Vector_3& d) {
  Vector_3 k(0, 0, 1);
  if (CGAL::cross_product(d, k) == CGAL::NULL_VECTOR) k = Vector_3(0, 1, 0);
  Vector_3 U = CGAL::cross_product(d, k);
  Vector_3 W = CGAL::cross_product(d, U);
  // Any scale works; the same largest |coordinate| as d keeps the window roughly square.
  auto maxabs = [](const Vector_3& v) {
    Rational m = 0;
    for (int i = 0; i < 3; ++i) m = std::max(m, CGAL::abs(v[i]));
    return m;
  };
  const Rational sd = maxabs(d);
  U = U * (sd / maxabs(U));
  W = W * (sd / maxabs(W));
  return {U, W};
}

// The picture at the event: from a point of the line before every contact, the nearest object hit
// by 64 directions d + a U + b W with (a, b) on the boundary of the square of half-size eps, in
// cyclic order, with repetitions merged.
std::vector<int> event_cycle(const std::vector<Halfspaces>& objs, const Point_3& o, const Vector_3& d,
                             const Rational& eps) {
  const auto [U, W] = frame(d);
  std::vector<int> seq;
  const int per_side = 16;
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < per_side; ++k) {
      const Rational s = eps * Rational(2 * k - per_side, per_side);  // -eps .. eps, exclusive end
      Rational a, b;
      switch (side) {
        case 0: a = s; b = -eps; break;
        case 1: a = eps; b = s; break;
        case 2: a = -s; b = eps; break;
        default: a = -eps; b = -s; break;
      }
      const int l = cast(objs, o, d + a * U + b * W).label;
      if (seq.empty() || seq.back() != l) seq.push_back(l);
    }
  while (seq.size() > 1 && seq.front() == seq.back()) seq.pop_back();
  return seq;
}

// Whether two cyclic sequences are equal up to rotation and reflection.
bool same_cycle(std::vector<int> a, const std::vector<int>& b) {
  if (a.size() != b.size()) return false;
  for (int flip = 0; flip < 2; ++flip) {
    for (std::size_t r = 0; r < a.size(); ++r) {
      std::rotate(a.begin(), a.begin() + 1, a.end());
      if (a == b) return true;
    }
    std::reverse(a.begin(), a.end());
  }
  return false;
}

// The picture from one origin over a square window of directions.
struct Picture {
  int n = 0;
  std::vector<Sample> px;
  std::set<int> visible;                    // labels present (-1 = nothing hit)
  std::map<int, int> components;            // label -> number of pieces (see kMinPiece)
  std::set<std::pair<int, int>> adjacent;   // unordered label pairs that touch
  std::set<std::pair<int, int>> overlapping;  // object pairs hit by one same ray
  std::set<int> seen_in_overlap(int a, int b) const {
    std::set<int> r;
    for (const Sample& s : px)
      if ((s.mask >> a & 1u) && (s.mask >> b & 1u)) r.insert(s.label);
    return r;
  }
};

// Rays from a fixed origin o with directions C + a U + b W (C, U, W fixed): per half-space the
// values at o and along C, U, W are computed once, so that each sample costs two products per
// half-space. Exact; the same answers as cast().
struct Caster {
  struct H {
    Rational f0, fc, fu, fw;
  };
  std::vector<std::vector<H>> objs;
  Caster(const std::vector<Halfspaces>& hs, const Point_3& o, const Vector_3& C, const Vector_3& U, const Vector_3& W) {
    for (const Halfspaces& h : hs) {
      std::vector<H> v;
      for (const auto& [n, c] : h.h) v.push_back({n * (o - CGAL::ORIGIN) + c, n * C, n * U, n * W});
      objs.push_back(std::move(v));
    }
  }
  Sample operator()(const Rational& a, const Rational& b) const {
    Sample s;
    std::optional<Rational> best;
    for (int i = 0; i < static_cast<int>(objs.size()); ++i) {
      Rational lo = 0, hi;
      bool has_hi = false, miss = false;
      for (const H& h : objs[i]) {
        const Rational f1 = h.fc + a * h.fu + b * h.fw;
        if (f1 == 0) {
          if (h.f0 > 0) { miss = true; break; }
          continue;
        }
        const Rational t = -h.f0 / f1;
        if (f1 > 0) {
          if (!has_hi || t < hi) hi = t;
          has_hi = true;
        } else if (t > lo) {
          lo = t;
        }
        if (has_hi && lo > hi) { miss = true; break; }
      }
      if (miss) continue;
      s.mask |= 1u << i;
      if (!best || lo < *best) {
        best = lo;
        s.label = i;
      }
    }
    return s;
  }
};

constexpr int kMinPiece = 8;

// Directions proportional to centre + h (a U + b W), (U, W) = frame(d), on an n x n grid of
// (a, b) over about [-half, half]^2 (h = half / (n - 1)).
Picture picture(const std::vector<Halfspaces>& objs, const Point_3& o, const Vector_3& d, const Vector_3& centre,
                const Rational& half, int n) {
  const auto [U, W] = frame(d);
  const Rational h = half / (n - 1);
  const Caster cast(objs, o, centre / h, U, W);  // direction scaled by 1/h: the same rays
  Picture pic;
  pic.n = n;
  pic.px.resize(n * n);
  // Small offsets keep the samples off the symmetric positions (e.g. the line's own direction).
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      pic.px[i * n + j] = cast(Rational(2 * i - (n - 1)) + Rational(1, 5), Rational(2 * j - (n - 1)) + Rational(1, 7));
  std::vector<int> seen(n * n, 0);
  for (int i = 0; i < n * n; ++i) {
    const Sample& s = pic.px[i];
    pic.visible.insert(s.label);
    for (int a = 0; a < 32; ++a)
      for (int b = a + 1; b < 32; ++b)
        if ((s.mask >> a & 1u) && (s.mask >> b & 1u)) pic.overlapping.insert({a, b});
    const int x = i / n, y = i % n;
    if (x + 1 < n && pic.px[i + n].label != s.label)
      pic.adjacent.insert(std::minmax(s.label, pic.px[i + n].label));
    if (y + 1 < n && pic.px[i + 1].label != s.label)
      pic.adjacent.insert(std::minmax(s.label, pic.px[i + 1].label));
    if (seen[i]) continue;
    int size = 0;
    std::queue<int> q;
    q.push(i);
    seen[i] = 1;
    while (!q.empty()) {
      ++size;
      const int c = q.front();
      q.pop();
      const int cx = c / n, cy = c % n;
      const int nb[4][2] = {{cx + 1, cy}, {cx - 1, cy}, {cx, cy + 1}, {cx, cy - 1}};
      for (const auto& v : nb) {
        if (v[0] < 0 || v[0] >= n || v[1] < 0 || v[1] >= n) continue;
        const int k = v[0] * n + v[1];
        if (!seen[k] && pic.px[k].label == s.label) {
          seen[k] = 1;
          q.push(k);
        }
      }
    }
    // Pieces: 4-connected components of at least kMinPiece samples. The regions whose pieces are
    // counted (ev-1, eee-F1/F2) all reach the window's border, so smaller components are only
    // samples cut off near the sharp tip of a region, not pieces.
    if (size >= kMinPiece) ++pic.components[s.label];
    else pic.components.emplace(s.label, 0);
  }
  return pic;
}

std::string ascii(const Picture& p, const Scene& s) {
  std::string out;
  for (int j = p.n - 1; j >= 0; --j) {
    for (int i = 0; i < p.n; ++i) {
      const int l = p.px[i * p.n + j].label;
      out += l < 0 ? '.' : s.objects[l].name[0];
    }
    out += '\n';
  }
  return out;
}

// The type that the brute-force pictures on the two sides of the event show:
//   3 if the empty label is seen on one side only (a window);
//   1 if an object is visible on one side only;
//   2 if a pair of objects overlaps (is hit by one same ray) on one side only;
//   4 otherwise.
int observed_type(const Picture& p, const Picture& q, int* which = nullptr) {
  const bool e1 = p.visible.count(-1), e2 = q.visible.count(-1);
  if (e1 != e2) return 3;
  std::set<int> all(p.visible);
  all.insert(q.visible.begin(), q.visible.end());
  for (int l : all)
    if (l >= 0 && p.visible.count(l) != q.visible.count(l)) {
      if (which) *which = l;
      return 1;
    }
  if (p.overlapping != q.overlapping) return 2;
  return 4;
}

template <class T>
bool on_exactly_one_side(const std::set<T>& p, const std::set<T>& q, const T& x) {
  return p.count(x) != q.count(x);
}

std::pair<int, int> pr(int a, int b) { return std::minmax(a, b); }

// Everything the brute force checks for one case and one orientation of the ray.
void check_meaning(const Scene& scene, const Case& c, const Vector_3& d, Germ g) {
  SCOPED_TRACE(c.file + " direction (" + to_string(d.x()) + "," + to_string(d.y()) + "," + to_string(d.z()) +
               ") germ " + germ_name(g));
  std::vector<Halfspaces> objs;
  for (const Scene_object& o : scene.objects) objs.push_back(halfspaces(o.shape));
  // Contacts and roles, from the case's own data.
  std::vector<std::pair<Rational, int>> order;  // (position along d, object)
  std::vector<Point_3> contact;
  std::vector<int> role_obj;
  for (const auto& [name, pts] : c.features) {
    const Point_3 k = pts.size() == 1 ? pts[0] : meet(c.point, d, pts[0], pts[1]);
    contact.push_back(k);
    role_obj.push_back(object_named(scene, name));
    order.push_back({(k - c.point) * d, role_obj.back()});
  }
  std::sort(order.begin(), order.end());
  const Rational dd = d.squared_length();
  // Origin on the line, one unit of d before the nearest contact.
  const Point_3 o = c.point + (order.front().first / dd - 1) * d;

  // (a) The picture at the event.
  const auto cyc = event_cycle(objs, o, d, Rational(1, 100));
  std::vector<int> want;
  if (c.ev) {
    const int V = role_obj[0], E = role_obj[1];
    switch (g) {
      case Germ::ev1: want = {E, V, E, -1}; break;
      case Germ::ev2: want = {E, -1}; break;
      default: want = {E, -1, V, -1}; break;  // ev-3 and ev-4 look the same at the event
    }
  } else {
    const int A = order[0].second, B = order[1].second, C = order[2].second;
    switch (g) {
      case Germ::eee_V: want = {A, B, -1}; break;
      case Germ::eee_W: want = {A, B, C}; break;
      case Germ::eee_F1: want = {A, B, -1, C}; break;  // background between B and C
      default: want = {A, B, C, -1}; break;            // F2: C between B and background
    }
  }
  EXPECT_TRUE(same_cycle(cyc, want)) << "event picture differs";

  // (b) Across the event surface: move the origin by +-delta along the surface's normal m.
  // ev: the surface is plane(v, e). eee: the surface of the origins of lines meeting the three edge
  // lines, F(x) = det[n_1(x), n_2(x), n_3(x)] = 0 with n_i(x) = u_i x (e_i - x) the normal of the
  // plane through x and edge line i (x is on a line meeting lines 1 and 2 in direction
  // n_1 x n_2, which meets line 3 iff F(x) = 0); m = grad F at o, exactly.
  const Rational delta(1, 1000);
  auto F = [&](const Point_3& x) {
    std::vector<Vector_3> n;
    for (const auto& f : c.features) n.push_back(CGAL::cross_product(f.second[1] - f.second[0], f.second[0] - x));
    return CGAL::cross_product(n[0], n[1]) * n[2];
  };
  Vector_3 m;
  if (c.ev) {
    const auto& e = c.features[1].second;
    m = CGAL::cross_product(e[1] - e[0], contact[0] - e[0]);  // normal of plane(v, e)
  } else {
    std::vector<Vector_3> n, u;
    for (const auto& f : c.features) {
      u.push_back(f.second[1] - f.second[0]);
      n.push_back(CGAL::cross_product(u.back(), f.second[0] - o));
    }
    Rational g[3];
    for (int k = 0; k < 3; ++k) {
      const Vector_3 ek(k == 0, k == 1, k == 2);
      g[k] = 0;
      for (int i = 0; i < 3; ++i) {
        std::vector<Vector_3> dn = n;
        dn[i] = -CGAL::cross_product(u[i], ek);  // derivative of n_i(x) along e_k
        g[k] += CGAL::cross_product(dn[0], dn[1]) * dn[2];
      }
    }
    m = Vector_3(g[0], g[1], g[2]);
    ASSERT_EQ(F(o), 0);
    ASSERT_EQ(m * d, 0) << "the line lies on the surface, so grad F is orthogonal to it";
  }
  ASSERT_NE(m, CGAL::NULL_VECTOR);
  // Make |m| about 1: first to max |coordinate| = 1, then by the largest k/16 with (k/16)^2 <= |m|^2.
  {
    Rational mm = 0;
    for (int i = 0; i < 3; ++i) mm = std::max(mm, CGAL::abs(m[i]));
    m = m / mm;
    const Rational m2 = m.squared_length();
    Rational s(1);
    while ((s + Rational(1, 16)) * (s + Rational(1, 16)) <= m2) s += Rational(1, 16);
    m = m / s;
  }
  const Point_3 o1 = o + delta * m, o2 = o - delta * m;
  if (!c.ev) {
    ASSERT_NE(sign_of(F(o1)), sign_of(F(o2))) << "the origin does not cross the eee surface";
  }
  // Window: the change happens within about delta of its centre, but for ev a thin sector between
  // E's boundary and a side of V's wedge (down to about 26 degrees in the random configurations)
  // only shows at a few times that distance, hence the larger window.
  const int N = c.ev ? 64 : 48;
  const Rational half = (c.ev ? Rational(4) : Rational(3, 2)) * delta;
  // The window is centred on the direction, from the displaced origin, of the vertex (ev) or of
  // the middle contact (eee): the change happens within about delta of it.
  const Point_3 focus = c.ev ? contact[0] : contact[std::find(role_obj.begin(), role_obj.end(), order[1].second) -
                                                   role_obj.begin()];
  auto centre = [&](const Point_3& from) { return (focus - from) / (((focus - from) * d) / dd); };
  const Picture p1 = picture(objs, o1, d, centre(o1), half, N), p2 = picture(objs, o2, d, centre(o2), half, N);
  const std::string show = "side +:\n" + ascii(p1, scene) + "side -:\n" + ascii(p2, scene);
  // PENUMBRA_GERMS_DUMP=1 prints every pair of pictures (for looking at them by hand).
  if (std::getenv("PENUMBRA_GERMS_DUMP")) std::cout << c.file << " " << germ_name(g) << "\n" << show;
  std::string config;
  for (const Scene_object& ob : scene.objects) {
    config += ob.name + ":";
    for (const Point_3& v : ob.shape.vertices)
      config += " (" + to_string(v.x()) + "," + to_string(v.y()) + "," + to_string(v.z()) + ")";
    config += "\n";
  }
  SCOPED_TRACE(config);
  int which = -2;
  const int t = observed_type(p1, p2, &which);
  EXPECT_EQ(t, germ_type(g)) << show;
  if (c.ev) {
    const int V = role_obj[0], E = role_obj[1];
    switch (g) {
      case Germ::ev1: {  // E's visible part pinches in two.
        const std::set<int> pieces = {p1.components.at(E), p2.components.at(E)};
        EXPECT_EQ(pieces, (std::set<int>{1, 2})) << show;
        EXPECT_EQ(p1.components.at(V), 1);
        EXPECT_EQ(p2.components.at(V), 1);
        break;
      }
      case Germ::ev2:  // V's tip is visible on one side only.
        EXPECT_EQ(which, V) << show;
        break;
      case Germ::ev3:  // V starts occluding E: where both are hit, V is seen.
      case Germ::ev4: {  // E starts occluding V.
        EXPECT_TRUE(on_exactly_one_side(p1.overlapping, p2.overlapping, pr(V, E))) << show;
        const Picture& ov = p1.overlapping.count(pr(V, E)) ? p1 : p2;
        EXPECT_EQ(ov.seen_in_overlap(V, E), (std::set<int>{g == Germ::ev3 ? V : E})) << show;
        break;
      }
      default: ADD_FAILURE() << "not an ev germ";
    }
  } else {
    const int A = order[0].second, B = order[1].second, C = order[2].second;
    switch (g) {
      case Germ::eee_V: EXPECT_EQ(which, C) << show; break;
      case Germ::eee_W: EXPECT_TRUE(on_exactly_one_side(p1.visible, p2.visible, -1)) << show; break;
      case Germ::eee_F1:
      case Germ::eee_F2: {
        // The same pieces on both sides; one contact between regions is traded for another:
        // F1: A|background  <->  B|C;   F2: A|C  <->  B|background.
        EXPECT_EQ(p1.visible, p2.visible);
        EXPECT_EQ(p1.components, p2.components);
        for (const Picture* p : {&p1, &p2})
          for (const auto& [l, k] : p->components) EXPECT_EQ(k, 1) << "label " << l << "\n" << show;
        const auto x = g == Germ::eee_F1 ? pr(A, -1) : pr(A, C);
        const auto y = g == Germ::eee_F1 ? pr(B, C) : pr(B, -1);
        EXPECT_TRUE(on_exactly_one_side(p1.adjacent, p2.adjacent, x)) << show;
        EXPECT_TRUE(on_exactly_one_side(p1.adjacent, p2.adjacent, y)) << show;
        EXPECT_EQ(p1.adjacent.count(x), p2.adjacent.count(y)) << "traded contacts must be on opposite sides\n" << show;
        // Every other contact is on both sides.
        std::set<std::pair<int, int>> s1 = p1.adjacent, s2 = p2.adjacent;
        s1.erase(x); s1.erase(y); s2.erase(x); s2.erase(y);
        EXPECT_EQ(s1, s2) << show;
        break;
      }
      default: ADD_FAILURE() << "not an eee germ";
    }
  }
}

}  // namespace

TEST(Germs, NamesAndTypes) {
  const std::vector<std::tuple<Germ, const char*, int>> table = {
      {Germ::ev1, "ev-1", 4},     {Germ::ev2, "ev-2", 1},     {Germ::ev3, "ev-3", 2},
      {Germ::ev4, "ev-4", 2},     {Germ::eee_V, "eee-V", 1},  {Germ::eee_W, "eee-W", 3},
      {Germ::eee_F1, "eee-F1", 4}, {Germ::eee_F2, "eee-F2", 4}};
  for (const auto& [g, name, type] : table) {
    EXPECT_STREQ(germ_name(g), name);
    EXPECT_EQ(germ_type(g), type);
  }
}

TEST(Germs, HandMadeConfigurations) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.file);
    const Scene s = germ_scene(c.file);
    EXPECT_EQ(germ_of(s, c, {c.point, c.dir}), c.expected);
    EXPECT_EQ(germ_type(germ_of(s, c, {c.point, c.dir})), germ_type(c.expected));
    // Reversed direction: the germ of the other orientation (docs/germs.md).
    EXPECT_EQ(germ_of(s, c, {c.point, -c.dir}), c.reversed);
    EXPECT_EQ(reversed_germ(c.expected), c.reversed);
    // The line's point and the direction's length do not matter.
    EXPECT_EQ(germ_of(s, c, {c.point + Rational(7, 3) * c.dir, Rational(5, 2) * c.dir}), c.expected);
    EXPECT_EQ(germ_of(s, c, {c.point - 10 * c.dir, Rational(1, 9) * c.dir}), c.expected);
    EXPECT_EQ(germ_of(s, c, {c.point + 100 * c.dir, -3 * c.dir}), c.reversed);
    if (!c.ev) {  // eee: the order in which the edges are given does not matter.
      auto f = features_of(s, c);
      std::sort(f.begin(), f.end());
      do {
        EXPECT_EQ(eee_germ(s, {c.point, c.dir}, f[0], f[1], f[2]), c.expected);
      } while (std::next_permutation(f.begin(), f.end()));
    }
  }
}

TEST(Germs, AffineInvariance) {
  for (const Case& c : cases()) {
    const Scene s = germ_scene(c.file);
    for (const Affine& a : affine_maps()) {
      SCOPED_TRACE(c.file);
      const Scene ts = transformed(s, a);
      const Case tc = transformed(c, a);
      EXPECT_EQ(germ_of(ts, tc, {tc.point, tc.dir}), c.expected);
      EXPECT_EQ(germ_of(ts, tc, {tc.point, -tc.dir}), c.reversed);
    }
  }
}

TEST(Germs, ReversalRules) {
  for (Germ g : {Germ::ev1, Germ::ev2, Germ::ev3, Germ::ev4, Germ::eee_V, Germ::eee_W, Germ::eee_F1, Germ::eee_F2}) {
    EXPECT_EQ(reversed_germ(reversed_germ(g)), g);
    // ev germs keep their side relation; eee germs stay eee germs.
    EXPECT_EQ(germ_name(reversed_germ(g))[1], germ_name(g)[1]);
  }
  // Reversal swaps nearest and farthest: types 1 and 4 trade places for V/F1 and ev-1/ev-2, and the
  // type-2 and type-3 germs keep their type.
  EXPECT_EQ(germ_type(reversed_germ(Germ::ev3)), 2);
  EXPECT_EQ(germ_type(reversed_germ(Germ::eee_W)), 3);
}

// ev_germs / eee_germs (one computation for both orientations) give what two calls of ev_germ /
// eee_germ with opposite directions give, on the sample lines of every arc of random scenes.
TEST(Germs, BothOrientationsAtOnceEqualTwoCalls) {
  std::size_t ev = 0, eee = 0;
  for (Scene_family fam : {Scene_family::cube, Scene_family::slices, Scene_family::cone}) {
    Generator_options o;
    o.family = fam;
    o.k = 6;
    o.p = 8;
    o.seed = 31;
    const Scene s = generate_scene(o);
    const Skeleton sk = compute_skeleton(s);
    for (const Skeleton_arc& a : sk.arcs) {
      if (!a.germ_known) continue;
      const Oriented_line fwd = a.sample, back{a.sample.point, -a.sample.direction};
      if (a.kind == Arc_kind::ev) {
        const auto g = ev_germs(s, fwd, a.features[0], a.features[1]);
        EXPECT_EQ(g[0], ev_germ(s, fwd, a.features[0], a.features[1]));
        EXPECT_EQ(g[1], ev_germ(s, back, a.features[0], a.features[1]));
        ++ev;
      } else {
        const auto g = eee_germs(s, fwd, a.features[0], a.features[1], a.features[2]);
        EXPECT_EQ(g[0], eee_germ(s, fwd, a.features[0], a.features[1], a.features[2]));
        EXPECT_EQ(g[1], eee_germ(s, back, a.features[0], a.features[1], a.features[2]));
        ++eee;
      }
    }
  }
  EXPECT_GT(ev, 100u);
  EXPECT_GT(eee, 20u);
}

// The interval filter of ev_germs / eee_germs never changes an answer: on the sample lines of
// every arc of random scenes of the three families (both orientations, and lines through the
// same contacts with the direction scaled by a large and a tiny factor, whose enclosures differ),
// the filtered germs equal the germs computed with rationals only.
TEST(Germs, IntervalFilterAgreesWithExactSigns) {
  std::size_t ev = 0, eee = 0;
  for (Scene_family fam : {Scene_family::cube, Scene_family::slices, Scene_family::cone})
    for (int seed : {5, 6}) {
      Generator_options o;
      o.family = fam;
      o.k = 7;
      o.p = 8;
      o.seed = seed;
      const Scene s = generate_scene(o);
      const Skeleton sk = compute_skeleton(s);
      for (const Skeleton_arc& a : sk.arcs) {
        if (!a.germ_known) continue;
        for (const Rational& f : {Rational(1), Rational(-1), Rational(1000003), Rational(1, 999983)}) {
          const Oriented_line ray{a.sample.point, a.sample.direction * f};
          if (a.kind == Arc_kind::ev) {
            EXPECT_EQ(ev_germs(s, ray, a.features[0], a.features[1]), ev_germs_exact(s, ray, a.features[0], a.features[1]));
            ++ev;
          } else {
            EXPECT_EQ(eee_germs(s, ray, a.features[0], a.features[1], a.features[2]),
                      eee_germs_exact(s, ray, a.features[0], a.features[1], a.features[2]));
            ++eee;
          }
        }
      }
    }
  EXPECT_GT(ev, 400u);
  EXPECT_GT(eee, 80u);
}

namespace {
// Expects fn() to throw a Precondition_error (bad input) whose message contains `part`.
template <class F>
void expect_rejected(F fn, const std::string& part) {
  penumbra::testing::expect_error_kind<Precondition_error>(fn, Error_kind::bad_input, part);
}
}  // namespace

TEST(Germs, Preconditions) {
  const Scene ev1 = germ_scene("ev1.json");
  const Feature v = vertex_at(ev1, "V", P("2", "0", "5"));
  const Feature e = edge_between(ev1, "E", P("3.8", "-1", "5"), P("4.2", "1", "5"));
  const Oriented_line good{P("2", "0", "5"), X};
  ASSERT_EQ(ev_germ(ev1, good, v, e), Germ::ev1);

  // The line does not pass through the vertex.
  expect_rejected([&] { ev_germ(ev1, {P("2", "0.01", "5"), X}, v, e); }, "does not pass through vertex");
  // Zero direction.
  expect_rejected([&] { ev_germ(ev1, {good.point, Vector_3(0, 0, 0)}, v, e); }, "zero vector");
  // Through v and an endpoint of e (edge parameter 0), and through v and a point of e's line
  // beyond the edge.
  expect_rejected([&] { ev_germ(ev1, {good.point, P("3.8", "-1", "5") - good.point}, v, e); }, "relative interior");
  expect_rejected([&] { ev_germ(ev1, {good.point, P("4.4", "2", "5") - good.point}, v, e); }, "relative interior");
  // Skew: through v, missing the edge's line.
  expect_rejected([&] { ev_germ(ev1, {good.point, Vector_3(1, 0, R("0.01"))}, v, e); }, "does not meet");
  // Not tangent at the vertex: the line through v and the centroid of V crosses V's interior.
  {
    const auto& vs = ev1.objects[v.object].shape.vertices;
    const Point_3 g = centroid_of(vs);
    expect_rejected([&] { ev_germ(ev1, {good.point, g - good.point}, v, e); }, "not tangent");
  }
  // Same object; wrong kinds of features.
  const Feature e_on_v = {v.object, false, 0};
  expect_rejected([&] { ev_germ(ev1, good, v, e_on_v); }, "same object");
  expect_rejected([&] { ev_germ(ev1, good, e, v); }, "is required");
  expect_rejected([&] { ev_germ(ev1, good, v, Feature{e.object, false, 99}); }, "does not exist");
  expect_rejected([&] { ev_germ(ev1, good, v, Feature{7, false, 0}); }, "does not exist");

  // plane(v, e) does not support V.
  {
    const Scene s = germ_scene("ev_straddle.json");
    const Feature sv = vertex_at(s, "V", P("2", "0", "5"));
    const Feature se = edge_between(s, "E", P("3.8", "-1", "5"), P("4.2", "1", "5"));
    expect_rejected([&] { ev_germ(s, good, sv, se); }, "does not support the vertex object");
  }

  // eee: not tangent at an edge (a line through an edge point and the object's centroid).
  const Scene w = germ_scene("eee_W.json");
  const Feature wa = edge_between(w, "A", P("1.9", "-1", "5"), P("2.1", "1", "5"));
  const Feature wb = edge_between(w, "B", P("4", "-1", "4"), P("4", "1", "6"));
  const Feature wc = edge_between(w, "C", P("6", "-1", "6"), P("6", "1", "4"));
  ASSERT_EQ(eee_germ(w, good, wa, wb, wc), Germ::eee_W);
  {
    const Polytope& B = w.objects[wb.object].shape;
    const Point_3 g = centroid_of(B.vertices);
    const Point_3 k = P("4", "0", "5");
    expect_rejected([&] { eee_germ(w, {k, g - k}, wb, wa, wc); }, "not tangent");
  }
  // eee: the line lies in the plane of the flat polygon A (through its edge point, towards its
  // third vertex): degenerate.
  {
    const Point_3 k = P("2", "0", "5");
    expect_rejected([&] { eee_germ(w, {k, P("2", "-0.2", "6") - k}, wa, wb, wc); }, "degenerate");
  }
  // eee: misses one of the edges.
  expect_rejected([&] { eee_germ(w, {good.point, Vector_3(1, R("0.001"), 0)}, wa, wb, wc); }, "does not meet");
  // eee: two edges of one object.
  {
    const Polytope& B = w.objects[wb.object].shape;
    const Feature other{wb.object, false, wb.index == 0 ? 1 : 0};
    ASSERT_LT(other.index, static_cast<int>(B.edges.size()));
    expect_rejected([&] { eee_germ(w, good, wa, wb, other); }, "same object");
  }
  // eee: D_AB = 0 (the planes through the line and the edges of A and B coincide).
  {
    const Scene s = germ_scene("eee_degenerate.json");
    const Feature a = edge_between(s, "A", P("1.9", "-1", "5"), P("2.1", "1", "5"));
    const Feature b = edge_between(s, "B", P("3.8", "-1", "5"), P("4.2", "1", "5"));
    const Feature c = edge_between(s, "C", P("6", "-1", "6"), P("6", "1", "4"));
    expect_rejected([&] { eee_germ(s, good, a, b, c); }, "D_XY = 0");
  }
}

TEST(Germs, BruteForceMeaning) {
  // The germs computed by ev_germ / eee_germ (equal to the expected ones: HandMadeConfigurations)
  // must mean what the brute force sees.
  for (const Case& c : cases()) {
    const Scene s = germ_scene(c.file);
    check_meaning(s, c, c.dir, germ_of(s, c, {c.point, c.dir}));
    check_meaning(s, c, -c.dir, germ_of(s, c, {c.point, -c.dir}));
  }
}

namespace {

// Random tangent configurations along the line y = 0, z = 5 (direction +x or -x), for the brute
// force: the germ is computed by ev_germ / eee_germ and its meaning checked by ray casting.
// Only mt19937's raw output is used (standardised), so the configurations are the same everywhere.
struct Random_case {
  Scene scene;
  Case c;
};

Rational pick(std::mt19937& rng, std::initializer_list<const char*> values) {
  const auto* p = values.begin() + rng() % values.size();
  return R(*p);
}

// Normals of the planes through the line and an edge, as (y, z) directions 45 degrees apart.
const int kDirs[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};

Scene_object make_object(const std::string& name, const std::vector<Point_3>& pts) {
  Scene_object o;
  o.name = name;
  o.shape = make_polytope(pts);
  o.origin = "generated";
  return o;
}

Random_case random_eee(std::mt19937& rng, int k) {
  int dir[3];
  for (;;) {
    for (int& x : dir) x = rng() % 8;
    bool ok = true;
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        if (dir[i] == dir[j] || (dir[i] - dir[j] + 8) % 8 == 4) ok = false;  // D_XY = 0
    if (ok) break;
  }
  std::vector<int> t = {2, 4, 6};
  std::shuffle(t.begin(), t.end(), rng);
  Random_case r;
  r.c.file = "random eee #" + std::to_string(k);
  r.c.ev = false;
  r.scene.source = r.c.file;
  const char* names[3] = {"P", "Q", "S"};
  for (int i = 0; i < 3; ++i) {
    const Vector_3 n(0, kDirs[dir[i]][0], kDirs[dir[i]][1]);   // object side
    const Vector_3 w(0, -kDirs[dir[i]][1], kDirs[dir[i]][0]);  // edge direction in the (y, z) plane
    const Point_3 c(t[i], 0, 5);
    const Vector_3 u = pick(rng, {"1", "1.25", "1.5", "-1", "-1.25", "-1.5"}) * w +
                       pick(rng, {"-0.25", "-0.125", "0", "0.125", "0.25"}) * X;
    std::vector<Point_3> pts = {c - u, c + u};
    const int extra = rng() % 2 ? 1 : 2;  // a flat triangle or a tetrahedron
    while (static_cast<int>(pts.size()) < 2 + extra) {
      const Point_3 q = c + pick(rng, {"0.5", "1", "1.5"}) * n + pick(rng, {"-1", "-0.5", "0", "0.5", "1"}) * w +
                        pick(rng, {"-0.25", "-0.125", "0.125", "0.25"}) * X;
      if (pts.size() == 3 && CGAL::orientation(pts[0], pts[1], pts[2], q) == CGAL::COPLANAR) continue;
      pts.push_back(q);
    }
    r.scene.objects.push_back(make_object(names[i], pts));
    r.c.features.push_back({names[i], {pts[0], pts[1]}});
  }
  r.c.point = Point_3(0, 0, 5);
  r.c.dir = rng() % 2 ? X : -X;
  return r;
}

Random_case random_ev(std::mt19937& rng, int k) {
  const int de = rng() % 8;
  const Vector_3 n(0, kDirs[de][0], kDirs[de][1]);
  const Vector_3 w(0, -kDirs[de][1], kDirs[de][0]);
  const int sV = rng() % 2 ? 1 : -1, sE = rng() % 2 ? 1 : -1;
  const bool v_first = rng() % 2;
  const Point_3 v(v_first ? 2 : 4, 0, 5), c(v_first ? 4 : 2, 0, 5);
  Random_case r;
  r.c.file = "random ev #" + std::to_string(k);
  r.c.ev = true;
  r.scene.source = r.c.file;
  // V: apex v, generators a n + r a w + x X with a of sign sV and distinct ratios r in
  // {-2, ..., 2} spanning at least 2 (no face plane at v contains the line's direction; V's wedge
  // is at least 63 degrees wide and its sides at least 26 degrees from E's boundary, so that the
  // pictures stay resolvable by the sampling grid).
  std::vector<Point_3> vp;
  const int gens = rng() % 2 ? 2 : 3;
  for (;;) {
    std::set<int> r;
    while (static_cast<int>(r.size()) < gens) r.insert(static_cast<int>(rng() % 5) - 2);
    if (*r.rbegin() - *r.begin() < 2) continue;
    vp = {v};
    for (int ratio : r) {
      const Rational a = pick(rng, {"0.5", "1", "1.5"});
      vp.push_back(v + (sV * a) * n + (ratio * a) * w + pick(rng, {"-0.25", "-0.125", "0.125", "0.25"}) * X);
    }
    break;
  }
  // E: edge through c along w (tilted in x), the rest on side sE.
  const Vector_3 u = pick(rng, {"1", "1.25", "1.5", "-1", "-1.5"}) * w + pick(rng, {"-0.25", "0", "0.25"}) * X;
  std::vector<Point_3> ep = {c - u, c + u};
  const int extra = rng() % 2 ? 1 : 2;
  while (static_cast<int>(ep.size()) < 2 + extra) {
    const Point_3 q = c + (sE * pick(rng, {"0.5", "1", "1.5"})) * n + pick(rng, {"-1", "0", "1"}) * w +
                      pick(rng, {"-0.25", "0.125", "0.25"}) * X;
    if (ep.size() == 3 && CGAL::orientation(ep[0], ep[1], ep[2], q) == CGAL::COPLANAR) continue;
    ep.push_back(q);
  }
  r.scene.objects.push_back(make_object("V", vp));
  r.scene.objects.push_back(make_object("E", ep));
  r.c.features = {{"V", {v}}, {"E", {ep[0], ep[1]}}};
  r.c.point = Point_3(0, 0, 5);
  r.c.dir = rng() % 2 ? X : -X;
  return r;
}

}  // namespace

TEST(Germs, BruteForceMeaningRandomConfigurations) {
  // PENUMBRA_GERMS_SEED overrides the seed (for exploring more configurations by hand).
  const char* seed = std::getenv("PENUMBRA_GERMS_SEED");
  std::mt19937 rng(seed ? static_cast<unsigned>(std::stoul(seed)) : 20240611u);
  std::map<Germ, int> seen;
  for (int k = 0; k < 40; ++k) {
    const Random_case r = k < 24 ? random_eee(rng, k) : random_ev(rng, k);
    const Germ g = germ_of(r.scene, r.c, {r.c.point, r.c.dir});
    ++seen[g];
    EXPECT_EQ(germ_of(r.scene, r.c, {r.c.point, -r.c.dir}), reversed_germ(g)) << r.c.file;
    check_meaning(r.scene, r.c, r.c.dir, g);
  }
  for (Germ g : {Germ::ev1, Germ::ev2, Germ::ev3, Germ::ev4, Germ::eee_V, Germ::eee_W, Germ::eee_F1, Germ::eee_F2}) {
    EXPECT_GT(seen[g], 0) << germ_name(g) << " never drawn: change the seed";
    if (std::getenv("PENUMBRA_GERMS_DUMP")) std::cout << germ_name(g) << ": " << seen[g] << "\n";
  }
}

TEST(Germs, BruteForceMeaningAfterAffineMap) {
  // The same meaning checks in a general frame (direction and windows not axis-aligned).
  // An exact rotation, so that the window of directions (orthogonal to d) is not distorted.
  const Affine a = affine_maps().back();
  for (const Case& c : cases()) {
    const Scene s = transformed(germ_scene(c.file), a);
    const Case tc = transformed(c, a);
    const Germ g = germ_of(s, tc, {tc.point, tc.dir});
    EXPECT_EQ(g, c.expected);
    check_meaning(s, tc, tc.dir, g);
  }
}
