// Convex hulls, scene validation (exact), general-position reports, the receiving-plane map.
#include "penumbra/generate.h"
#include "penumbra/io.h"
#include "penumbra/polytope.h"
#include "penumbra/scene.h"
#include "penumbra/separation.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <set>

using namespace penumbra;
using penumbra::testing::expect_error_kind;

namespace {
std::vector<Point_3> cube_points(const Rational& lo, const Rational& hi, const Rational& z0, const Rational& z1) {
  std::vector<Point_3> p;
  for (const Rational& x : {lo, hi})
    for (const Rational& y : {lo, hi})
      for (const Rational& z : {z0, z1}) p.emplace_back(x, y, z);
  return p;
}
}  // namespace

TEST(Polytope, CubeHasSixQuadFacesTwelveEdges) {
  auto pts = cube_points(0, 1, 1, 2);
  pts.emplace_back(Rational(1, 2), Rational(1, 2), 2);  // centre of the top face: not extreme
  pts.emplace_back(Rational(1, 2), 0, 1);               // midpoint of an edge: not extreme
  pts.emplace_back(Rational(1, 2), Rational(1, 2), Rational(3, 2));  // interior
  const Polytope P = make_polytope(pts);
  EXPECT_FALSE(P.flat);
  EXPECT_EQ(P.vertices.size(), 8u);
  EXPECT_EQ(P.faces.size(), 6u);
  EXPECT_EQ(P.edges.size(), 12u);
  EXPECT_EQ(P.points_not_extreme, 3);
  for (const Face& f : P.faces) {
    EXPECT_EQ(f.vertices.size(), 4u);
    // Outward: every vertex is on the closed negative side, and some strictly.
    int strict = 0;
    for (const Point_3& v : P.vertices) {
      EXPECT_NE(f.plane.oriented_side(v), CGAL::ON_POSITIVE_SIDE);
      if (f.plane.oriented_side(v) == CGAL::ON_NEGATIVE_SIDE) ++strict;
    }
    EXPECT_EQ(strict, 4);
  }
  for (const Edge& e : P.edges) {
    EXPECT_NE(e.face_left, e.face_right);
    // The edge's endpoints lie on both of its faces.
    for (int f : {e.face_left, e.face_right}) {
      EXPECT_TRUE(P.faces[f].plane.has_on(P.vertices[e.v0]));
      EXPECT_TRUE(P.faces[f].plane.has_on(P.vertices[e.v1]));
    }
  }
}

TEST(Polytope, FlatPolygonHasTwoOppositeFaces) {
  std::vector<Point_3> pts{{0, 0, 5}, {2, 0, 5}, {2, 2, 5}, {0, 2, 5}, {1, 0, 5}, {1, 1, 5}};
  const Polytope P = make_polytope(pts);
  EXPECT_TRUE(P.flat);
  EXPECT_EQ(P.vertices.size(), 4u);
  ASSERT_EQ(P.faces.size(), 2u);
  EXPECT_EQ(P.faces[0].plane.opposite(), P.faces[1].plane);
  EXPECT_EQ(P.edges.size(), 4u);
  EXPECT_EQ(P.points_not_extreme, 2);
}

TEST(Polytope, RejectsDegeneratePointSets) {
  expect_error_kind([] { make_polytope({{0, 0, 1}, {1, 1, 1}}); }, Error_kind::bad_input, "fewer than 3 points");
  expect_error_kind([] { make_polytope({{0, 0, 1}, {1, 1, 1}, {2, 2, 1}, {3, 3, 1}}); }, Error_kind::bad_input,
                    "collinear");
  expect_error_kind([] { make_polytope({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}}); }, Error_kind::bad_input, "all points coincide");
}

TEST(Separation, DisjointBoxesGetAStrictlySeparatingPlane) {
  // Boxes close along a diagonal: bounding boxes overlap in every axis.
  const Polytope A = make_polytope(cube_points(0, 2, 1, 3));
  std::vector<Point_3> b;
  for (const Point_3& p : cube_points(0, 2, 1, 3))
    b.emplace_back(p.x() + Rational(21, 10), p.y() + Rational(1, 2), p.z() + Rational(1, 3));
  const Polytope B = make_polytope(b);
  const Separation s = separate(A, B);
  ASSERT_TRUE(s.disjoint);
  for (const Point_3& p : A.vertices) EXPECT_EQ(s.plane.oriented_side(p), CGAL::ON_NEGATIVE_SIDE);
  for (const Point_3& p : B.vertices) EXPECT_EQ(s.plane.oriented_side(p), CGAL::ON_POSITIVE_SIDE);
}

TEST(Separation, TouchingAndIntersectingAreNotDisjoint) {
  const Polytope A = make_polytope(cube_points(0, 1, 1, 2));
  std::vector<Point_3> touching, crossing;
  for (const Point_3& p : cube_points(0, 1, 1, 2)) {
    touching.emplace_back(p.x() + 1, p.y() + Rational(1, 2), p.z());  // shares part of a face
    crossing.emplace_back(p.x() + Rational(1, 2), p.y(), p.z());
  }
  EXPECT_FALSE(separate(A, make_polytope(touching)).disjoint);
  EXPECT_FALSE(separate(A, make_polytope(crossing)).disjoint);
  // Touching at a single point: a tetrahedron whose apex is the cube's corner (1,1,2).
  const Polytope T = make_polytope({{1, 1, 2}, {2, 2, 3}, {3, 1, 3}, {1, 3, 3}});
  EXPECT_FALSE(separate(A, T).disjoint);
  // The same tetrahedron lifted by 1/1000000 is disjoint.
  const Polytope T2 = make_polytope({{1, 1, Rational(2000001, 1000000)}, {2, 2, 3}, {3, 1, 3}, {1, 3, 3}});
  EXPECT_TRUE(separate(A, T2).disjoint);
}

TEST(ReceivingPlane, MapsBackAndForthExactly) {
  Receiving_plane pl;
  pl.origin = Point_3(1, 2, 3);
  pl.u = Vector_3(2, 1, 0);
  pl.v = Vector_3(Rational(1, 3), 0, 5);
  const Point_3 c(Rational(7, 5), -2, Rational(1, 9));
  EXPECT_EQ(pl.to_canonical(pl.to_world(c)), c);
  const Point_3 w(4, -1, Rational(2, 7));
  EXPECT_EQ(pl.to_world(pl.to_canonical(w)), w);
}

TEST(GeneralPosition, ReportsCollinearAndCoplanarVertices) {
  // A's vertex (0,0,5) and B's vertices (1,1,6), (2,2,7) are collinear (direction (1,1,1)), and
  // A's plane z = 5 contains B's vertex (3,0,5). A and B are disjoint (A has x <= 0).
  const Scene s = parse_scene(R"({"objects": [
      {"name": "A", "light": true, "vertices": [[0,0,5],[-1,0,5],[0,-1,5]]},
      {"name": "B", "vertices": [[1,1,6],[2,2,7],[3,0,5]]}]})",
                              "gp.json");
  const General_position_report r = general_position_report(s);
  bool collinear = false, coplanar = false;
  for (const auto& d : r.defects) {
    if (d.kind == "collinear-vertices") {
      collinear = true;
      EXPECT_NE(d.description.find("'A' vertex"), std::string::npos) << d.description;
    }
    if (d.kind == "coplanar-vertices") coplanar = true;
  }
  EXPECT_TRUE(collinear);
  EXPECT_TRUE(coplanar);  // A's three vertices and B's (3,0,5) lie in z = 5
  EXPECT_TRUE(r.skipped.empty());
}

TEST(GeneralPosition, GenericSceneHasNoDefect) {
  const Scene s = parse_scene(R"({"objects": [
      {"name": "A", "light": true, "vertices": [[0,0,10],[3,1,11],[1,4,12]]},
      {"name": "B", "vertices": [[1,2,5],[4,1,6],[2,7,4.5]]}]})",
                              "generic.json");
  const General_position_report r = general_position_report(s);
  EXPECT_TRUE(r.defects.empty()) << r.defects[0].description;
  EXPECT_TRUE(r.complete);
}

// Lights are found by name among the lights only, at their position in light_indices().
TEST(Scene, LightPositionByName) {
  Generator_options g;
  g.k = 5;
  g.p = 4;
  g.lights = 2;
  const Scene s = generate_scene(g);
  const std::vector<int> lights = s.light_indices();
  ASSERT_EQ(lights.size(), 2u);
  ASSERT_EQ(s.objects.size(), 5u);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(s.light_position(s.objects[lights[i]].name), i);
  for (int o = 0; o < static_cast<int>(s.objects.size()); ++o)
    if (!s.objects[o].light) EXPECT_EQ(s.light_position(s.objects[o].name), -1) << s.objects[o].name;
  EXPECT_EQ(s.light_position("no such object"), -1);
  EXPECT_EQ(s.light_names(), s.objects[lights[0]].name + ", " + s.objects[lights[1]].name);
}

// validate_scene's contacts (decided across a face plane when one separates weakly, else by
// separate + weak_separate) equal the brute force: weak_separate on every pair, none
// overlapping. Hand-made touching scenes (shared faces, edges, corners, flat objects on faces and
// along edges) and generated boxes, some touching, some resting, with flat lights.
TEST(Scene, ContactsEqualWeakSeparationOfEveryPair) {
  std::vector<Scene> scenes;
  for (const char* f : {"touching/light_wall.json", "touching/squares_edge.json", "touching/table_raised.json",
                        "touching/triangle_on_face.json", "degenerate/corner_touch.json", "degenerate/edge_touch.json",
                        "degenerate/light_touch.json", "degenerate/stack.json", "degenerate/table.json",
                        "degenerate/window_wall.json", "degenerate/chair.json", "degenerate/edge_touching_boxes.json",
                        "degenerate/L_mesh.json", "degenerate/U_mesh.json", "degenerate/roof_mesh.json"})
    scenes.push_back(read_scene(penumbra::testing::data(f)));
  for (int k = 2; k <= 9; ++k)
    for (std::uint64_t seed = 1; seed <= 25; ++seed) {
      Generator_options o;
      o.family = (seed % 2) ? Scene_family::boxes : Scene_family::city;
      o.k = k;
      o.seed = seed;
      scenes.push_back(generate_scene(o));
    }
  std::size_t touching_pairs = 0;
  for (const Scene& s : scenes) {
    SCOPED_TRACE(s.source);
    std::set<std::pair<int, int>> want, got;
    const int n = static_cast<int>(s.objects.size());
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const Contact_kind kind = weak_separate(s.objects[i].shape, s.objects[j].shape).kind;
        ASSERT_NE(kind, Contact_kind::overlapping) << i << " " << j;
        if (kind == Contact_kind::touching) want.insert({i, j});
      }
    for (const Contact& c : validate_scene(s)) got.insert({c.a, c.b});
    EXPECT_EQ(got, want);
    touching_pairs += want.size();
  }
  EXPECT_GT(touching_pairs, 100u);  // the scenes do exercise contacts
}
