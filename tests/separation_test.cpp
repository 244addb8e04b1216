// Tests of separation.h: strict and weak separation of two convex objects, exactly.
// 1. Hand-made pairs whose relation is known by construction (the comment of each says why):
//    disjoint, touching (a face, an edge, a vertex, a polygon on a face, coplanar polygons
//    sharing a side or a corner), overlapping (an X of polygons, a polygon piercing a box,
//    coplanar polygons overlapping, boxes overlapping).
// 2. Every answer's plane is checked against its contract on the vertices (exactly).
// 3. Random axis-aligned boxes and rectangles on a small integer grid (so that many touch),
//    against an independent oracle: boxes are products of intervals, so their relative
//    interiors meet iff they meet on every axis, and they meet iff their closed intervals do.
#include "penumbra/polytope.h"
#include "penumbra/separation.h"

#include <gtest/gtest.h>

#include <random>

using namespace penumbra;

namespace {

Polytope box(Rational x0, Rational y0, Rational z0, Rational x1, Rational y1, Rational z1) {
  std::vector<Point_3> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1 ? x1 : x0, i & 2 ? y1 : y0, i & 4 ? z1 : z0);
  return make_polytope(v);
}

Polytope poly(const std::vector<Point_3>& v) { return make_polytope(v); }

// The contract of the plane: disjoint: A strictly negative, B strictly positive; touching: A
// closed negative, B closed positive, not both inside the plane.
void expect_plane_contract(const Polytope& a, const Polytope& b, const Weak_separation& w) {
  int a_on = 0, b_on = 0;
  for (const Point_3& p : a.vertices) {
    const auto s = w.plane.oriented_side(p);
    if (w.kind == Contact_kind::disjoint) EXPECT_EQ(s, CGAL::ON_NEGATIVE_SIDE);
    else EXPECT_NE(s, CGAL::ON_POSITIVE_SIDE);
    a_on += s == CGAL::ON_ORIENTED_BOUNDARY;
  }
  for (const Point_3& p : b.vertices) {
    const auto s = w.plane.oriented_side(p);
    if (w.kind == Contact_kind::disjoint) EXPECT_EQ(s, CGAL::ON_POSITIVE_SIDE);
    else EXPECT_NE(s, CGAL::ON_NEGATIVE_SIDE);
    b_on += s == CGAL::ON_ORIENTED_BOUNDARY;
  }
  if (w.kind == Contact_kind::touching) {
    EXPECT_GT(a_on, 0);  // they meet, so both reach the plane
    EXPECT_GT(b_on, 0);
    EXPECT_FALSE(a_on == static_cast<int>(a.vertices.size()) && b_on == static_cast<int>(b.vertices.size()));
  }
}

void expect_kind(const Polytope& a, const Polytope& b, Contact_kind want, const char* what) {
  for (int swap = 0; swap < 2; ++swap) {
    const Polytope& p = swap ? b : a;
    const Polytope& q = swap ? a : b;
    const Weak_separation w = weak_separate(p, q);
    EXPECT_EQ(static_cast<int>(w.kind), static_cast<int>(want)) << what << (swap ? " (swapped)" : "");
    if (w.kind != Contact_kind::overlapping) expect_plane_contract(p, q, w);
    EXPECT_EQ(separate(p, q).disjoint, want == Contact_kind::disjoint) << what;
  }
}

}  // namespace

TEST(Separation, HandMadePairs) {
  const Polytope a = box(-1, -1, 1, 1, 1, 3);
  // b stacked on a: the common face z = 3.
  expect_kind(a, box(-1, -1, 3, 1, 1, 5), Contact_kind::touching, "stacked boxes");
  // A gap of 1/10^9 between them.
  expect_kind(a, box(-1, -1, Rational(3) + Rational(1, 1000000000), 1, 1, 5), Contact_kind::disjoint, "a thin gap");
  // Only the vertical edge x = 1, y = 1 is shared.
  expect_kind(a, box(1, 1, 1, 2, 2, 3), Contact_kind::touching, "boxes sharing an edge");
  // Only the corner (1, 1, 3).
  expect_kind(a, box(1, 1, 3, 2, 2, 4), Contact_kind::touching, "boxes sharing a corner");
  // A part of a face: b's bottom [0,2]^2 x {3} meets a's top in [0,1]^2.
  expect_kind(a, box(0, 0, 3, 2, 2, 4), Contact_kind::touching, "boxes sharing part of a face");
  // Overlapping boxes: (0,1)^2 x (2,3) is inside both.
  expect_kind(a, box(0, 0, 2, 2, 2, 4), Contact_kind::overlapping, "overlapping boxes");
  // A square lying inside a's top face.
  const Polytope on_top = poly({{Rational(-1, 2), Rational(-1, 2), 3}, {Rational(1, 2), Rational(-1, 2), 3},
                                {Rational(1, 2), Rational(1, 2), 3}, {Rational(-1, 2), Rational(1, 2), 3}});
  expect_kind(a, on_top, Contact_kind::touching, "a square on a face");
  // A vertical square standing on a's top face along the segment y = 0, x in [0, 1/2].
  expect_kind(a, poly({{0, 0, 3}, {Rational(1, 2), 0, 3}, {Rational(1, 2), 0, 4}, {0, 0, 4}}), Contact_kind::touching,
              "a square standing on a face");
  // A vertical square piercing a's top: it reaches down to z = 2, inside a.
  expect_kind(a, poly({{0, 0, 2}, {Rational(1, 2), 0, 2}, {Rational(1, 2), 0, 4}, {0, 0, 4}}), Contact_kind::overlapping,
              "a square piercing a box");
  // A triangle with one edge inside a's side x = 1 (tests/data/invalid/touching.json).
  expect_kind(box(0, 0, 4, 1, 1, 6), poly({{1, Rational(1, 3), 4}, {1, Rational(1, 3), 6}, {3, 2, 5}}),
              Contact_kind::touching, "a triangle's edge on a face");
  // Coplanar squares in z = 5.
  const auto sq = [](Rational x0, Rational y0, Rational x1, Rational y1) {
    return poly({{x0, y0, 5}, {x1, y0, 5}, {x1, y1, 5}, {x0, y1, 5}});
  };
  expect_kind(sq(-3, -2, 0, 2), sq(0, -2, 3, 2), Contact_kind::touching, "coplanar squares sharing a side");
  expect_kind(sq(-3, -2, 0, 2), sq(0, 2, 3, 4), Contact_kind::touching, "coplanar squares sharing a corner");
  expect_kind(sq(-3, -2, 0, 2), sq(0, 1, 3, 4), Contact_kind::touching, "coplanar squares sharing part of a side");
  expect_kind(sq(-3, -2, 0, 2), sq(-1, -1, 3, 4), Contact_kind::overlapping, "coplanar squares overlapping");
  expect_kind(sq(-3, -3, 3, 3), sq(-1, -1, 1, 1), Contact_kind::overlapping, "a square inside another");
  expect_kind(sq(-3, -2, 0, 2), sq(Rational(1, 1000), -2, 3, 2), Contact_kind::disjoint, "coplanar squares apart");
  // An X: two vertical squares crossing along the segment x = y = 0, z in [4, 6].
  expect_kind(poly({{-1, 0, 4}, {1, 0, 4}, {1, 0, 6}, {-1, 0, 6}}), poly({{0, -1, 4}, {0, 1, 4}, {0, 1, 6}, {0, -1, 6}}),
              Contact_kind::overlapping, "an X of two squares");
  // A T: the second square ends on the first one's plane (its side x = 0 ... meets y = 0).
  expect_kind(poly({{-1, 0, 4}, {1, 0, 4}, {1, 0, 6}, {-1, 0, 6}}), poly({{0, 0, 4}, {0, 1, 4}, {0, 1, 6}, {0, 0, 6}}),
              Contact_kind::touching, "a T of two squares");
}

// Axis-aligned boxes, some flat (zero extent on one axis), with integer corners in [0, 4]:
// the oracle works per axis on intervals [lo, hi] (relative interior (lo, hi), or {lo} when
// lo == hi).
TEST(Separation, RandomGridBoxesAgainstIntervals) {
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> c(0, 2), len(1, 2), flat_axis(-6, 2);  // a third flat
  int counts[3] = {0, 0, 0};
  for (int trial = 0; trial < 600; ++trial) {
    int lo[2][3], hi[2][3];
    for (int k = 0; k < 2; ++k) {
      const int f = flat_axis(rng);  // < 0: a solid box; else the flat axis
      for (int i = 0; i < 3; ++i) {
        lo[k][i] = c(rng);
        hi[k][i] = i == f ? lo[k][i] : lo[k][i] + len(rng);
      }
    }
    bool meet = true, relints = true;
    for (int i = 0; i < 3; ++i) {
      const int a0 = lo[0][i], a1 = hi[0][i], b0 = lo[1][i], b1 = hi[1][i];
      meet = meet && a0 <= b1 && b0 <= a1;
      bool ri;
      if (a0 < a1 && b0 < b1) ri = a0 < b1 && b0 < a1;
      else if (a0 == a1 && b0 == b1) ri = a0 == b0;
      else if (a0 == a1) ri = b0 < a0 && a0 < b1;
      else ri = a0 < b0 && b0 < a1;
      relints = relints && ri;
    }
    const Contact_kind want = !meet ? Contact_kind::disjoint : relints ? Contact_kind::overlapping : Contact_kind::touching;
    ++counts[static_cast<int>(want)];
    const auto make = [&](int k) {
      std::vector<Point_3> v;
      for (int m = 0; m < 8; ++m)
        v.emplace_back(m & 1 ? hi[k][0] : lo[k][0], m & 2 ? hi[k][1] : lo[k][1], m & 4 ? hi[k][2] : lo[k][2]);
      return make_polytope(v);  // repeated points of a flat box are merged by the hull
    };
    const Polytope A = make(0), B = make(1);
    const Weak_separation w = weak_separate(A, B);
    ASSERT_EQ(static_cast<int>(w.kind), static_cast<int>(want)) << "trial " << trial;
    if (w.kind != Contact_kind::overlapping) expect_plane_contract(A, B, w);
  }
  // The grid is small enough that every kind occurs often.
  for (int k = 0; k < 3; ++k) EXPECT_GT(counts[k], 30) << k;
}
