// Tests of the random scene families (penumbra/generate.h): exactness of the sphere points,
// disjointness, the layouts of the three families, the choice of lights, determinism and
// option checking.
#include "penumbra/generate.h"
#include "test_support.h"

#include "penumbra/io.h"
#include "penumbra/separation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace penumbra {
namespace {

// Output of generate_scene_with_centres(cube, k=2, p=4, seed=1): both centres, then the sorted
// vertices of S0 (checked by hand: each vertex minus its centre is an integer vector over
// N = 1048573 of length exactly N).
const char* const GOLDEN_TINY =
    "c 111/50 527/200 2\n"
    "c 1501/1000 2269/1000 5787/1000\n"
    "v 89948553/52428650 403127571/209714600 1585994/1048573\n"
    "v 93257853/52428650 740467571/209714600 2152486/1048573\n"
    "v 102533853/52428650 676205971/209714600 1296698/1048573\n"
    "v 134076553/52428650 545455571/209714600 1110674/1048573\n";

Generator_options options(Scene_family f, int k, int p, std::uint64_t seed, int lights = 1) {
  return penumbra::testing::generator_options(f, k, p, seed, lights);
}

std::string describe(const Generator_options& o) {
  return family_name(o.family) + " k=" + std::to_string(o.k) + " p=" + std::to_string(o.p) +
         " seed=" + std::to_string(o.seed) + " lights=" + std::to_string(o.lights);
}

std::vector<std::tuple<Rational, Rational, Rational>> sorted_vertices(const Polytope& P) {
  std::vector<std::tuple<Rational, Rational, Rational>> v;
  for (const Point_3& q : P.vertices) v.emplace_back(q.x(), q.y(), q.z());
  std::sort(v.begin(), v.end());
  return v;
}

// The Polytope invariants of polytope.h, after the generator's canonical renumbering.
void check_structure(const Polytope& P, const std::string& name) {
  for (const Face& f : P.faces) {
    ASSERT_GE(f.vertices.size(), 3u) << name;
    for (int v : f.vertices) EXPECT_EQ(f.plane.oriented_side(P.vertices[v]), CGAL::ON_ORIENTED_BOUNDARY) << name;
    for (const Point_3& q : P.vertices) EXPECT_NE(f.plane.oriented_side(q), CGAL::ON_POSITIVE_SIDE) << name;
  }
  auto has_step = [&](int face, int a, int b) {
    const std::vector<int>& c = P.faces[face].vertices;
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c[i] == a && c[(i + 1) % c.size()] == b) return true;
    return false;
  };
  for (const Edge& e : P.edges) {
    ASSERT_TRUE(e.v0 >= 0 && e.v1 >= 0 && e.v0 != e.v1 && e.face_left >= 0 && e.face_right >= 0) << name;
    EXPECT_TRUE(has_step(e.face_left, e.v0, e.v1)) << name;
    EXPECT_TRUE(has_step(e.face_right, e.v1, e.v0)) << name;
  }
}

bool is_thousandths(const Rational& r) {
  const Rational s = r * 1000;
  return s.denominator() == 1;
}

// Checks every invariant common to the three families; returns the generated scene.
Generated_scene check_common(const Generator_options& opt) {
  SCOPED_TRACE(describe(opt));
  const Generated_scene g = generate_scene_with_centres(opt);
  const Scene& s = g.scene;
  EXPECT_EQ(static_cast<int>(s.objects.size()), opt.k);
  EXPECT_EQ(static_cast<int>(g.centres.size()), opt.k);
  EXPECT_NO_THROW(validate_scene(s));
  // Default receiving plane z = 0.
  EXPECT_EQ(s.plane.origin, Point_3(0, 0, 0));
  EXPECT_EQ(s.plane.u, Vector_3(1, 0, 0));
  EXPECT_EQ(s.plane.v, Vector_3(0, 1, 0));
  EXPECT_EQ(s.source.rfind("generated: " + family_name(opt.family) + " k=" + std::to_string(opt.k) +
                               " p=" + std::to_string(opt.p) + " seed=" + std::to_string(opt.seed),
                           0),
            0u)
      << s.source;

  Rational zmin = g.centres.empty() ? Rational(0) : g.centres[0].z();
  for (int i = 0; i < static_cast<int>(s.objects.size()); ++i) {
    const Scene_object& o = s.objects[i];
    const Point_3& c = g.centres[i];
    EXPECT_EQ(o.name, "S" + std::to_string(i));
    EXPECT_EQ(o.origin, "generated");
    EXPECT_TRUE(is_thousandths(c.x()) && is_thousandths(c.y()) && is_thousandths(c.z())) << o.name;
    if (c.z() < zmin) zmin = c.z();
    // p points on a sphere are in convex position: all p are hull vertices; the hull is solid.
    EXPECT_FALSE(o.shape.flat) << o.name;
    EXPECT_EQ(static_cast<int>(o.shape.vertices.size()), opt.p) << o.name;
    EXPECT_EQ(o.shape.points_not_extreme, 0) << o.name;
    std::set<std::tuple<Rational, Rational, Rational>> distinct;
    for (const Point_3& v : o.shape.vertices) {
      const Vector_3 d = v - c;
      EXPECT_EQ(d.squared_length(), Rational(1)) << o.name << " vertex not exactly on its unit sphere";
      EXPECT_GT(v.z(), Rational(0)) << o.name;
      EXPECT_GE(v.z(), Rational(1)) << o.name;  // lowest sphere point is at z >= 1
      distinct.emplace(v.x(), v.y(), v.z());
      // One common denominator: every coordinate times 1000 N is an integer (N = 2^20 - 3).
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ((v[k] * Rational(1000LL * 1048573LL)).denominator(), CGAL::Gmpz(1)) << o.name << " coordinate " << k;
    }
    EXPECT_EQ(static_cast<int>(distinct.size()), opt.p) << o.name << " has repeated vertices";
    check_structure(o.shape, o.name);
    // Euler: a simplicial-or-merged convex polytope has V - E + F = 2.
    EXPECT_EQ(static_cast<int>(o.shape.vertices.size()) - static_cast<int>(o.shape.edges.size()) +
                  static_cast<int>(o.shape.faces.size()),
              2)
        << o.name;
  }
  EXPECT_EQ(zmin, Rational(2)) << "the lowest centre must be at z = 2";

  // Pairwise: centres strictly more than sqrt(4.1) apart, and the hulls exactly separable.
  for (int i = 0; i < opt.k; ++i)
    for (int j = i + 1; j < opt.k; ++j) {
      EXPECT_GT((g.centres[i] - g.centres[j]).squared_length(), Rational(41, 10)) << i << " " << j;
      const Separation sep = separate(s.objects[i].shape, s.objects[j].shape);
      EXPECT_TRUE(sep.disjoint) << "S" << i << " and S" << j << " are not disjoint";
      if (!sep.disjoint) continue;
      for (const Point_3& v : s.objects[i].shape.vertices)
        EXPECT_EQ(sep.plane.oriented_side(v), CGAL::ON_NEGATIVE_SIDE);
      for (const Point_3& v : s.objects[j].shape.vertices)
        EXPECT_EQ(sep.plane.oriented_side(v), CGAL::ON_POSITIVE_SIDE);
    }

  EXPECT_EQ(static_cast<int>(s.light_indices().size()), opt.lights);
  return g;
}

// Lights of cube / slices: the highest centres, ties to the lower index.
void check_highest_lights(const Generated_scene& g, int lights) {
  std::vector<int> order(g.centres.size());
  for (int i = 0; i < static_cast<int>(order.size()); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return g.centres[a].z() > g.centres[b].z(); });
  std::set<int> expected(order.begin(), order.begin() + lights);
  const std::vector<int> got = g.scene.light_indices();
  EXPECT_EQ(std::set<int>(got.begin(), got.end()), expected);
  for (int l : got)
    for (int i = 0; i < static_cast<int>(g.centres.size()); ++i)
      if (!g.scene.objects[i].light) {
        EXPECT_GE(g.centres[l].z(), g.centres[i].z()) << "light S" << l;
      }
}

int smallest_root(int v, int e) {
  int s = 1;
  for (;;) {
    long long pw = 1;
    for (int i = 0; i < e; ++i) pw *= s;
    if (pw >= v) return s;
    ++s;
  }
}

TEST(GenerateTest, CubeSideMatchesTheDocumentedSizes) {
  EXPECT_EQ(smallest_root(42 * 10, 3), 8);
  EXPECT_EQ(smallest_root(42 * 30, 3), 11);
  EXPECT_EQ(smallest_root(42 * 50, 3), 13);
}

TEST(GenerateTest, CubeFamily) {
  const std::vector<std::tuple<int, int, std::uint64_t, int>> cases = {
      {1, 4, 1, 1}, {2, 5, 3, 2}, {10, 16, 1, 1}, {10, 8, 7, 3}, {30, 12, 2, 1}, {50, 6, 5, 4}};
  for (const auto& [k, p, seed, lights] : cases) {
    const Generator_options opt = options(Scene_family::cube, k, p, seed, lights);
    SCOPED_TRACE(describe(opt));
    const Generated_scene g = check_common(opt);
    check_highest_lights(g, lights);
    // Centres in a cube of side s = smallest integer with s^3 >= 42 k.
    const Rational side = smallest_root(42 * k, 3);
    Rational zmax = g.centres[0].z();
    for (const Point_3& c : g.centres) {
      EXPECT_GE(c.x(), Rational(0));
      EXPECT_LE(c.x(), side);
      EXPECT_GE(c.y(), Rational(0));
      EXPECT_LE(c.y(), side);
      zmax = std::max(zmax, c.z());
    }
    EXPECT_LE(zmax - 2, side);
  }
}

TEST(GenerateTest, SlicesFamily) {
  const std::vector<std::tuple<int, int, std::uint64_t, int>> cases = {
      {1, 4, 1, 1}, {2, 6, 9, 1}, {10, 16, 1, 1}, {11, 8, 4, 2}, {30, 10, 2, 1}, {50, 6, 3, 5}};
  for (const auto& [k, p, seed, lights] : cases) {
    const Generator_options opt = options(Scene_family::slices, k, p, seed, lights);
    SCOPED_TRACE(describe(opt));
    const Generated_scene g = check_common(opt);
    check_highest_lights(g, lights);
    int side = 1;
    while (2 * side * side < 7 * k) ++side;  // s^2 >= 3.5 k
    std::map<Rational, int> per_height;
    for (const Point_3& c : g.centres) {
      ++per_height[c.z()];
      EXPECT_GE(c.x(), Rational(0));
      EXPECT_LE(c.x(), Rational(side));
      EXPECT_GE(c.y(), Rational(0));
      EXPECT_LE(c.y(), Rational(side));
    }
    // Slices at z = 2, 5, 8 with k/3 spheres each, the remainder to the lowest slices.
    for (int j = 0; j < 3; ++j) {
      const int n = k / 3 + (j < k % 3 ? 1 : 0);
      const Rational z = 2 + 3 * j;
      EXPECT_EQ(per_height.count(z) ? per_height[z] : 0, n) << "slice " << j;
    }
    EXPECT_LE(per_height.size(), 3u);
    // Generation order: slice by slice from the bottom.
    for (int i = 1; i < k; ++i) EXPECT_LE(g.centres[i - 1].z(), g.centres[i].z());
  }
}

TEST(GenerateTest, ConeFamily) {
  const std::vector<std::tuple<int, int, std::uint64_t, int>> cases = {
      {2, 4, 1, 1}, {3, 5, 2, 2}, {10, 16, 1, 1}, {15, 8, 6, 1}, {30, 10, 2, 3}, {50, 6, 3, 1}, {101, 4, 1, 1}};
  for (const auto& [k, p, seed, lights] : cases) {
    const Generator_options opt = options(Scene_family::cone, k, p, seed, lights);
    SCOPED_TRACE(describe(opt));
    const Generated_scene g = check_common(opt);
    const Point_3& apex = g.centres[k - 1];
    EXPECT_TRUE(g.scene.objects[k - 1].light) << "the apex sphere is the light";
    // d0 = max(3, ceil(sqrt(k - 1) / 2)).
    int d0 = 0;
    while (4 * d0 * d0 < k - 1) ++d0;
    d0 = std::max(3, d0);
    EXPECT_EQ(apex.z(), Rational(2 + 3 * d0));
    int count[3] = {0, 0, 0};
    for (int i = 0; i < k - 1; ++i) {
      const Point_3& c = g.centres[i];
      EXPECT_GT(apex.z(), c.z()) << "the apex is the highest centre";
      const Rational depth = apex.z() - c.z();
      bool on_slice = false;
      for (int j = 0; j < 3; ++j)
        if (depth == Rational(d0 * (j + 1))) {
          ++count[j];
          on_slice = true;
        }
      EXPECT_TRUE(on_slice) << "S" << i << " depth " << to_string(depth);
      // Inside the 45-degree cone: horizontal distance to the axis <= depth.
      const Rational dx = c.x() - apex.x(), dy = c.y() - apex.y();
      EXPECT_LE(dx * dx + dy * dy, depth * depth) << "S" << i;
    }
    // Shares proportional to 1 : 4 : 9 (largest remainder): within one of the exact share.
    for (int j = 0; j < 3; ++j) {
      const Rational share = Rational((k - 1) * (j + 1) * (j + 1), 14);
      EXPECT_LT(share - count[j], Rational(1)) << "slice " << j;
      EXPECT_LT(count[j] - share, Rational(1)) << "slice " << j;
    }
    EXPECT_EQ(count[0] + count[1] + count[2], k - 1);
    // Further lights: the highest other spheres (ties to the lower index).
    std::vector<int> others;
    for (int i = 0; i < k - 1; ++i) others.push_back(i);
    std::stable_sort(others.begin(), others.end(),
                     [&](int a, int b) { return g.centres[a].z() > g.centres[b].z(); });
    std::set<int> expected(others.begin(), others.begin() + (lights - 1));
    expected.insert(k - 1);
    const std::vector<int> got = g.scene.light_indices();
    EXPECT_EQ(std::set<int>(got.begin(), got.end()), expected);
  }
}

TEST(GenerateTest, DeterministicAndSeedDependent) {
  for (Scene_family f : {Scene_family::cube, Scene_family::slices, Scene_family::cone}) {
    const Generator_options a = options(f, 8, 10, 42);
    SCOPED_TRACE(describe(a));
    const std::string j1 = scene_to_json(generate_scene(a));
    const std::string j2 = scene_to_json(generate_scene(a));
    EXPECT_EQ(j1, j2);
    EXPECT_EQ(generate_scene(a).source, generate_scene(a).source);
    // The whole combinatorial structure is canonical too, not only the JSON.
    const Scene s1 = generate_scene(a), s2 = generate_scene(a);
    for (std::size_t i = 0; i < s1.objects.size(); ++i) {
      const Polytope &P = s1.objects[i].shape, &Q = s2.objects[i].shape;
      EXPECT_EQ(P.vertices, Q.vertices);
      ASSERT_EQ(P.faces.size(), Q.faces.size());
      for (std::size_t f = 0; f < P.faces.size(); ++f) {
        EXPECT_EQ(P.faces[f].vertices, Q.faces[f].vertices);
        EXPECT_EQ(P.faces[f].plane, Q.faces[f].plane);
      }
      ASSERT_EQ(P.edges.size(), Q.edges.size());
      for (std::size_t e = 0; e < P.edges.size(); ++e) {
        EXPECT_EQ(std::make_tuple(P.edges[e].v0, P.edges[e].v1, P.edges[e].face_left, P.edges[e].face_right),
                  std::make_tuple(Q.edges[e].v0, Q.edges[e].v1, Q.edges[e].face_left, Q.edges[e].face_right));
      }
    }
    Generator_options b = a;
    b.seed = 43;
    EXPECT_NE(j1, scene_to_json(generate_scene(b)));
    Generator_options c = a;
    c.p = 11;
    EXPECT_NE(j1, scene_to_json(generate_scene(c)));
  }
  // Different families with the same numbers differ too.
  EXPECT_NE(scene_to_json(generate_scene(options(Scene_family::cube, 6, 6, 1))),
            scene_to_json(generate_scene(options(Scene_family::slices, 6, 6, 1))));
}

// "Same seed, same file, on every machine" can only be checked against a value pinned on one
// machine: the centres and the first object's sorted vertices of cube k=2 p=4 seed=1, recorded
// once. Independently of the pin, the invariants of these values (on the unit sphere, thousandths
// grid) are checked by the family tests above.
TEST(GenerateTest, GoldenTinyScene) {
  const Generated_scene g = generate_scene_with_centres(options(Scene_family::cube, 2, 4, 1));
  std::string text;
  for (const Point_3& c : g.centres)
    text += "c " + to_string(c.x()) + " " + to_string(c.y()) + " " + to_string(c.z()) + "\n";
  for (const auto& [x, y, z] : sorted_vertices(g.scene.objects[0].shape))
    text += "v " + to_string(x) + " " + to_string(y) + " " + to_string(z) + "\n";
  // Recompute twice in this process: identical.
  const Generated_scene h = generate_scene_with_centres(options(Scene_family::cube, 2, 4, 1));
  std::string text2;
  for (const Point_3& c : h.centres)
    text2 += "c " + to_string(c.x()) + " " + to_string(c.y()) + " " + to_string(c.z()) + "\n";
  for (const auto& [x, y, z] : sorted_vertices(h.scene.objects[0].shape))
    text2 += "v " + to_string(x) + " " + to_string(y) + " " + to_string(z) + "\n";
  EXPECT_EQ(text, text2);
  EXPECT_EQ(text, GOLDEN_TINY) << text;
}

TEST(GenerateTest, JsonRoundTripKeepsVerticesExactly) {
  for (Scene_family f : {Scene_family::cube, Scene_family::slices, Scene_family::cone}) {
    const Scene s = generate_scene(options(f, 5, 7, 3, 2));
    SCOPED_TRACE(family_name(f));
    const std::string json = scene_to_json(s);
    const Scene r = parse_scene(json, "x");
    ASSERT_EQ(r.objects.size(), s.objects.size());
    EXPECT_TRUE(r.warnings.empty());
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      EXPECT_EQ(r.objects[i].name, s.objects[i].name);
      EXPECT_EQ(r.objects[i].light, s.objects[i].light);
      EXPECT_EQ(sorted_vertices(r.objects[i].shape), sorted_vertices(s.objects[i].shape)) << s.objects[i].name;
    }
    // And writing the parsed scene again gives the same vertex sets (the text may list a hull's
    // vertices in another order only if make_polytope reorders them; it does not here).
    const Scene r2 = parse_scene(scene_to_json(r), "y");
    for (std::size_t i = 0; i < s.objects.size(); ++i)
      EXPECT_EQ(sorted_vertices(r2.objects[i].shape), sorted_vertices(s.objects[i].shape));
  }
}

TEST(GenerateTest, DirectionsAreNearlyUniform) {
  // One sphere with many points: the vertex centroid is near the centre and each half-space
  // through the centre holds about half of the points.
  const int p = 400;
  const Generated_scene g = generate_scene_with_centres(options(Scene_family::cube, 1, p, 11));
  const Point_3& c = g.centres[0];
  double sum[3] = {0, 0, 0};
  int positive[3] = {0, 0, 0};
  for (const Point_3& v : g.scene.objects[0].shape.vertices) {
    const Vector_3 d = v - c;
    for (int i = 0; i < 3; ++i) {
      sum[i] += to_double(d[i]);
      if (d[i] > 0) ++positive[i];
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(sum[i] / p), 0.12) << "axis " << i;  // sd of the mean is about 0.029
    EXPECT_GT(positive[i], p * 4 / 10) << "axis " << i;
    EXPECT_LT(positive[i], p * 6 / 10) << "axis " << i;
  }
}

TEST(GenerateTest, LargeScene) {
  // The largest scene of the paper's experiments; timings live in bench/, not here.
  const Generated_scene g = generate_scene_with_centres(options(Scene_family::cube, 50, 128, 1));
  ASSERT_EQ(g.scene.objects.size(), 50u);
  for (const Scene_object& o : g.scene.objects) EXPECT_EQ(o.shape.vertices.size(), 128u);
}

TEST(GenerateTest, BadOptionsThrow) {
  const auto bad = [](const Generator_options& o, const std::string& part) {
    testing::expect_error_kind([&] { generate_scene(o); }, Error_kind::bad_input, part);
  };
  bad(options(Scene_family::cube, 10, 3, 1), "p must be at least 4");
  bad(options(Scene_family::cube, 0, 8, 1), "k must be at least 1");
  bad(options(Scene_family::slices, -1, 8, 1), "k must be at least 1");
  bad(options(Scene_family::cone, 1, 8, 1), "k >= 2");
  bad(options(Scene_family::cube, 5, 8, 1, 0), "lights must be between 1 and k");
  bad(options(Scene_family::cube, 5, 8, 1, 6), "lights must be between 1 and k");
  bad(options(Scene_family::cone, 5, 8, 1, 6), "lights must be between 1 and k");
  EXPECT_NO_THROW(generate_scene(options(Scene_family::cube, 5, 4, 1, 5)));
  bad(options(Scene_family::cube, 10, 2, 1), "p must be at least 4");
}

// ---- boxes and city (generate.h): checked from the written vertices, independently of the
// generator's own bookkeeping, and against validate_scene's exact contacts -----------------------

// The closed axis-aligned box of an object's vertices, with integer bounds (fails otherwise).
struct Read_box {
  std::array<Rational, 3> lo, hi;
};

Read_box read_box(const Scene_object& o) {
  Read_box b;
  for (int a = 0; a < 3; ++a) b.lo[a] = b.hi[a] = o.shape.vertices.at(0)[a];
  for (const Point_3& v : o.shape.vertices)
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(v[a].denominator(), CGAL::Gmpz(1)) << o.name << ": integer coordinates";
      b.lo[a] = std::min(b.lo[a], v[a]);
      b.hi[a] = std::max(b.hi[a], v[a]);
    }
  // Axis-aligned: the vertices are exactly the corners of the box (8, or 4 for a flat rectangle).
  std::set<std::tuple<Rational, Rational, Rational>> corners, got;
  for (const Rational& x : {b.lo[0], b.hi[0]})
    for (const Rational& y : {b.lo[1], b.hi[1]})
      for (const Rational& z : {b.lo[2], b.hi[2]}) corners.emplace(x, y, z);
  for (const Point_3& v : o.shape.vertices) got.emplace(v.x(), v.y(), v.z());
  EXPECT_EQ(got, corners) << o.name << " is not an axis-aligned box";
  EXPECT_EQ(o.shape.flat, b.lo[2] == b.hi[2]) << o.name;
  EXPECT_TRUE(b.lo[0] < b.hi[0] && b.lo[1] < b.hi[1]) << o.name;
  return b;
}

// Dimension of the intersection of two closed boxes: -1 empty, 0 a corner, 1 an edge, 2 a face
// (part of one), 3 interiors meet.
int meet_dimension(const Read_box& a, const Read_box& b) {
  int dim = 0;
  for (int i = 0; i < 3; ++i) {
    const Rational lo = std::max(a.lo[i], b.lo[i]), hi = std::min(a.hi[i], b.hi[i]);
    if (lo > hi) return -1;
    if (lo < hi) ++dim;
  }
  return dim;
}

struct Family_counts {
  int scenes = 0, contacts = 0, faces = 0, edges = 0, corners = 0, resting = 0, floating = 0, flat_lights = 0,
      box_lights = 0;
};

// Every invariant of the boxes and city families on one scene; adds to `n`.
void check_boxes_scene(const Generator_options& opt, Family_counts& n) {
  SCOPED_TRACE(describe(opt));
  const Generated_scene g = generate_scene_with_centres(opt);
  const Scene& s = g.scene;
  ASSERT_EQ(static_cast<int>(s.objects.size()), opt.k + opt.lights);
  ASSERT_EQ(g.centres.size(), s.objects.size());
  EXPECT_EQ(s.source.rfind("generated: " + family_name(opt.family) + " k=" + std::to_string(opt.k) + " seed=", 0), 0u)
      << s.source;
  // The generator ran validate_scene (it throws on overlapping interiors) and stored its contacts;
  // once more here on the small scenes (the exact pairwise test is the cost of the large ones).
  if (opt.k <= 40) EXPECT_EQ(validate_scene(s), s.contacts);
  EXPECT_EQ(resting_objects(s), s.resting);
  std::vector<Read_box> boxes;
  Rational top = 0;
  for (int i = 0; i < static_cast<int>(s.objects.size()); ++i) {
    const Scene_object& o = s.objects[i];
    const bool light = i >= opt.k;
    EXPECT_EQ(o.light, light);
    EXPECT_EQ(o.name, (light ? "L" : "B") + std::to_string(light ? i - opt.k : i));
    EXPECT_EQ(o.origin, "generated");
    boxes.push_back(read_box(o));
    const Read_box& b = boxes.back();
    EXPECT_EQ(g.centres[i], Point_3((b.lo[0] + b.hi[0]) / 2, (b.lo[1] + b.hi[1]) / 2, (b.lo[2] + b.hi[2]) / 2));
    EXPECT_GE(b.lo[2], Rational(0));
    if (!light) {
      EXPECT_FALSE(o.shape.flat) << o.name;
      top = std::max(top, b.hi[2]);
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(b.hi[a] - b.lo[a], Rational(1));
        if (opt.family == Scene_family::boxes) EXPECT_LE(b.hi[a] - b.lo[a], Rational(3)) << o.name;
      }
      if (opt.family == Scene_family::city) {
        EXPECT_EQ(b.lo[2], Rational(0)) << o.name << ": buildings stand on the floor";
        EXPECT_LE(b.hi[2], Rational(6)) << o.name;
      }
      if (b.lo[2] == 0) ++n.resting;
      else ++n.floating;
    } else {
      (o.shape.flat ? n.flat_lights : n.box_lights)++;
    }
  }
  if (opt.family == Scene_family::boxes) {
    EXPECT_EQ(boxes[0].lo[2], Rational(0)) << "B0 stands on the floor";
    if (opt.k >= 2) EXPECT_EQ(meet_dimension(boxes[0], boxes[1]) >= 0, true) << "B1 is against B0";
  }
  // Lights above every box top, touching nothing.
  for (int i = opt.k; i < static_cast<int>(boxes.size()); ++i) EXPECT_GT(boxes[i].lo[2], top) << s.objects[i].name;
  if (opt.family == Scene_family::city) {
    // The sky covers the city's bounding box, as high above the tallest building as it is wide.
    const Read_box& sky = boxes.back();
    Rational x1 = 0, y1 = 0;
    for (int i = 0; i < opt.k; ++i) x1 = std::max(x1, boxes[i].hi[0]), y1 = std::max(y1, boxes[i].hi[1]);
    EXPECT_EQ(sky.lo[0], Rational(0));
    EXPECT_EQ(sky.lo[1], Rational(0));
    EXPECT_EQ(sky.hi[0], x1);
    EXPECT_EQ(sky.hi[1], y1);
    EXPECT_EQ(sky.lo[2], top + std::max(x1, y1));
  }
  // No two interiors meet, and the touching pairs are exactly the validator's contacts.
  std::vector<Contact> meeting;
  for (int i = 0; i < static_cast<int>(boxes.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(boxes.size()); ++j) {
      const int d = meet_dimension(boxes[i], boxes[j]);
      EXPECT_LT(d, 3) << s.objects[i].name << " and " << s.objects[j].name << " overlap";
      if (d < 0) continue;
      meeting.push_back(Contact{i, j});
      ++n.contacts;
      (d == 2 ? n.faces : d == 1 ? n.edges : n.corners)++;
    }
  EXPECT_EQ(meeting, s.contacts);
  ++n.scenes;
}

#ifdef PENUMBRA_SANITIZE_BUILD
constexpr std::uint64_t kBoxSeeds = 4;  // the sanitizers' run is 3-5x slower: a subset
constexpr bool kLargeBoxScenes = false;
#else
constexpr std::uint64_t kBoxSeeds = 12;
constexpr bool kLargeBoxScenes = true;
#endif

TEST(GenerateTest, BoxesFamily) {
  Family_counts n;
  for (int k : {1, 2, 3, 5, 12, 40})
    for (std::uint64_t seed = 1; seed <= kBoxSeeds; ++seed) {
      const int lights = 1 + static_cast<int>(seed % 3) % std::min(k, 3);
      check_boxes_scene(options(Scene_family::boxes, k, 4, seed, lights), n);
    }
  if (kLargeBoxScenes) check_boxes_scene(options(Scene_family::boxes, 200, 4, 1, 3), n);
  std::cout << "boxes: " << n.scenes << " scenes, " << n.contacts << " contacts (" << n.faces << " faces, " << n.edges
            << " edges, " << n.corners << " corners), " << n.resting << " resting and " << n.floating << " floating boxes, "
            << n.flat_lights << " flat and " << n.box_lights << " box lights\n";
  // Every kind of degeneracy the family is for occurs.
  EXPECT_GT(n.faces, 0);
  EXPECT_GT(n.edges, 0);
  EXPECT_GT(n.corners, 0);
  EXPECT_GT(n.floating, 0);
  EXPECT_GT(n.flat_lights, 0);
  EXPECT_GT(n.box_lights, 0);
}

TEST(GenerateTest, CityFamily) {
  Family_counts n;
  for (int k : {1, 2, 3, 5, 12, 40})
    for (std::uint64_t seed = 1; seed <= kBoxSeeds; ++seed) check_boxes_scene(options(Scene_family::city, k, 4, seed, 1), n);
  if (kLargeBoxScenes) check_boxes_scene(options(Scene_family::city, 200, 4, 1, 1), n);
  std::cout << "city: " << n.scenes << " scenes, " << n.contacts << " shared walls (" << n.faces << " faces, " << n.edges
            << " edges, " << n.corners << " corners)\n";
  EXPECT_GT(n.faces, 0) << "some buildings share a wall";
  EXPECT_EQ(n.edges + n.corners, 0) << "buildings of different blocks are apart (streets)";
  EXPECT_EQ(n.floating, 0);
  EXPECT_EQ(n.flat_lights, n.scenes);
}

TEST(GenerateTest, BoxesAndCityAreDeterministicAndIgnoreP) {
  for (Scene_family f : {Scene_family::boxes, Scene_family::city}) {
    SCOPED_TRACE(family_name(f));
    const std::string a = scene_to_json(generate_scene(options(f, 9, 4, 42)));
    EXPECT_EQ(a, scene_to_json(generate_scene(options(f, 9, 4, 42))));
    EXPECT_EQ(a, scene_to_json(generate_scene(options(f, 9, 999, 42)))) << "p is ignored";
    EXPECT_NE(a, scene_to_json(generate_scene(options(f, 9, 4, 43))));
    EXPECT_NE(a, scene_to_json(generate_scene(options(f, 10, 4, 42))));
    const Scene r = parse_scene(a, "x");
    EXPECT_EQ(scene_to_json(r), a) << "JSON round trip";
  }
  // More lights do not move the boxes.
  const Scene one = generate_scene(options(Scene_family::boxes, 7, 4, 5, 1)),
              three = generate_scene(options(Scene_family::boxes, 7, 4, 5, 3));
  for (int i = 0; i < 7; ++i) EXPECT_EQ(sorted_vertices(one.objects[i].shape), sorted_vertices(three.objects[i].shape));
  EXPECT_NE(scene_to_json(generate_scene(options(Scene_family::boxes, 6, 4, 1))),
            scene_to_json(generate_scene(options(Scene_family::city, 6, 4, 1))));
}

TEST(GenerateTest, BoxesAndCityBadOptions) {
  const auto bad = [](const Generator_options& o, const std::string& part) {
    testing::expect_error_kind([&] { generate_scene(o); }, Error_kind::bad_input, part);
  };
  bad(options(Scene_family::boxes, 0, 4, 1), "k must be at least 1 (the number of boxes)");
  bad(options(Scene_family::city, 0, 4, 1), "k must be at least 1 (the number of buildings)");
  bad(options(Scene_family::boxes, 3, 4, 1, 4), "lights must be between 1 and k");
  bad(options(Scene_family::boxes, 3, 4, 1, 0), "lights must be between 1 and k");
  bad(options(Scene_family::city, 5, 4, 1, 2), "the city family has one light");
  EXPECT_NO_THROW(generate_scene(options(Scene_family::boxes, 3, 0, 1, 3)));  // p is not checked
}

TEST(GenerateTest, FamilyNames) {
  EXPECT_EQ(parse_family("cube"), Scene_family::cube);
  EXPECT_EQ(parse_family("slices"), Scene_family::slices);
  EXPECT_EQ(parse_family("cone"), Scene_family::cone);
  EXPECT_EQ(parse_family("boxes"), Scene_family::boxes);
  EXPECT_EQ(parse_family("city"), Scene_family::city);
  for (Scene_family f : {Scene_family::cube, Scene_family::slices, Scene_family::cone, Scene_family::boxes, Scene_family::city})
    EXPECT_EQ(parse_family(family_name(f)), f);
  for (const std::string bad : {"", "Cube", "slice", "sphere", "cone "}) {
    SCOPED_TRACE("'" + bad + "'");
    testing::expect_error_kind([&] { parse_family(bad); }, Error_kind::bad_input,
                               "'" + bad + "' (expected one of: cube, slices, cone, boxes, city)");
  }
}

}  // namespace
}  // namespace penumbra
