// The topological visibility skeleton: hand-checked structures and invariants of every node and
// arc (lines through their features, tangent, free), checked with code independent of the
// implementation's predicates where it matters.
#include "penumbra/io.h"
#include "penumbra/skeleton.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

using namespace penumbra;
using penumbra::testing::load;

namespace {

// Independent support test: all vertices of the object on one closed side of the plane.
bool supports(const Polytope& P, const Point_3& a, const Point_3& b, const Point_3& c) {
  int pos = 0, neg = 0;
  for (const Point_3& v : P.vertices) {
    const auto o = CGAL::orientation(a, b, c, v);
    if (o == CGAL::POSITIVE) ++pos;
    if (o == CGAL::NEGATIVE) ++neg;
  }
  return pos == 0 || neg == 0;
}

}  // namespace

TEST(Skeleton, TwoTrianglesHaveNineVvNodesAndOneEvArcPerSupportingPlane) {
  const Scene s = load("two_triangles.json");
  const Skeleton sk = brute_force_skeleton(s);
  const Skeleton_stats st = sk.stats();
  EXPECT_EQ(st.vv, 9u);
  EXPECT_EQ(st.vee, 0u);
  EXPECT_EQ(st.eeee, 0u);
  EXPECT_EQ(st.eee, 0u);
  EXPECT_TRUE(sk.degeneracies.empty());
  // Expected ev arcs, counted independently: (vertex of one, edge of the other) with a plane
  // supporting both (for a triangle edge the edge's own triangle is always supported).
  std::set<std::string> expected;
  for (int A = 0; A < 2; ++A) {
    const int B = 1 - A;
    const Polytope& PA = s.objects[A].shape;
    const Polytope& PB = s.objects[B].shape;
    for (int v = 0; v < 3; ++v)
      for (const Edge& e : PB.edges)
        if (supports(PA, PA.vertices[v], PB.vertices[e.v0], PB.vertices[e.v1]) &&
            supports(PB, PA.vertices[v], PB.vertices[e.v0], PB.vertices[e.v1]))
          expected.insert(s.objects[A].name + std::to_string(v) + "/" + s.objects[B].name +
                          std::to_string(std::min(e.v0, e.v1)) + std::to_string(std::max(e.v0, e.v1)));
  }
  std::set<std::string> found;
  for (const Skeleton_arc& a : sk.arcs) {
    ASSERT_EQ(a.kind, Arc_kind::ev);
    const Feature& v = a.features[0];
    const Feature& e = a.features[1];
    const Edge& E = s.objects[e.object].shape.edges[e.index];
    found.insert(s.objects[v.object].name + std::to_string(v.index) + "/" + s.objects[e.object].name +
                 std::to_string(std::min(E.v0, E.v1)) + std::to_string(std::max(E.v0, E.v1)));
    // Its ends are the vv nodes through v and the two ends of e.
    std::set<std::string> ends, want;
    for (int n : a.ends) {
      ASSERT_GE(n, 0);
      ends.insert(node_descriptor(s, sk.nodes[n]));
    }
    for (int w : {E.v0, E.v1}) {
      Skeleton_node n;
      n.kind = Node_kind::vv;
      n.features = {v, {e.object, true, w}};
      std::sort(n.features.begin(), n.features.end());
      want.insert(node_descriptor(s, n));
    }
    EXPECT_EQ(ends, want);
  }
  EXPECT_EQ(found, expected);
  EXPECT_GT(expected.size(), 0u);
}

TEST(Skeleton, NodesLieOnTheirFeatures) {
  for (const char* name : {"four_triangles.json", "joint_umbra.json", "boxes.json"}) {
    const Scene s = load(name);
    const Skeleton sk = brute_force_skeleton(s);
    for (const Skeleton_node& n : sk.nodes) {
      if (n.kind == Node_kind::eeee) continue;  // irrational lines: checked in the eeee test
      const Point_3& p = n.line.point;
      const Vector_3& d = n.line.direction;
      for (const Feature& f : n.features) {
        const Polytope& P = s.objects[f.object].shape;
        if (f.is_vertex) {
          EXPECT_EQ(CGAL::cross_product(P.vertices[f.index] - p, d), CGAL::NULL_VECTOR) << name;
        } else {
          const Edge& e = P.edges[f.index];
          // The line meets the edge's line: coplanar.
          EXPECT_EQ(CGAL::orientation(p, p + d, P.vertices[e.v0], P.vertices[e.v1]), CGAL::COPLANAR) << name;
        }
      }
    }
  }
}
