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

#include "penumbra/generate.h"

namespace {

// Degree of each node by arc kind.
struct Degrees {
  std::vector<int> ev, eee;
};
Degrees degrees(const Skeleton& sk) {
  Degrees d{std::vector<int>(sk.nodes.size(), 0), std::vector<int>(sk.nodes.size(), 0)};
  for (const Skeleton_arc& a : sk.arcs)
    for (int n : a.ends)
      if (n >= 0) (a.kind == Arc_kind::ev ? d.ev : d.eee)[n]++;
  return d;
}

// Position of the feature's object in the node's contact order.
int position(const Skeleton_node& n, int object) {
  for (std::size_t i = 0; i < n.order.size(); ++i)
    if (n.order[i].object == object) return static_cast<int>(i);
  return -1;
}

// Local structure of the skeleton, derived independently of the arc computation:
//  - vv(a, b): one ev arc per (vertex, incident edge of the other vertex) whose plane supports
//    both objects;
//  - vee(v, e1, e2): two eee arcs (the tangency passes from one silhouette edge at v to the
//    other); per edge e_i whose plane with v supports both objects, the ev family (v, e_i) is
//    split by the node: two arcs if the third contact lies outside the segment [v, c_i], one if
//    it lies between them (then the third object blocks one side);
//  - eeee: per triple, two eee arcs if the dropped contact is extreme along the line, else one.
void check_local_structure(const Scene& s, const Skeleton& sk, const std::string& what) {
  const Degrees d = degrees(sk);
  for (std::size_t i = 0; i < sk.nodes.size(); ++i) {
    const Skeleton_node& n = sk.nodes[i];
    const std::string name = what + ": " + node_descriptor(s, n);
    if (n.kind == Node_kind::vv) {
      int expect = 0;
      for (int side = 0; side < 2; ++side) {
        const Feature& v = n.features[side];
        const Feature& w = n.features[1 - side];
        const Polytope& PV = s.objects[v.object].shape;
        const Polytope& PW = s.objects[w.object].shape;
        for (const Edge& e : PW.edges) {
          if (e.v0 != w.index && e.v1 != w.index) continue;
          if (supports(PV, PV.vertices[v.index], PW.vertices[e.v0], PW.vertices[e.v1]) &&
              supports(PW, PV.vertices[v.index], PW.vertices[e.v0], PW.vertices[e.v1]))
            ++expect;
        }
      }
      EXPECT_EQ(d.ev[i], expect) << name;
      EXPECT_EQ(d.eee[i], 0) << name;
    } else if (n.kind == Node_kind::vee) {
      EXPECT_EQ(d.eee[i], 2) << name;
      std::vector<Feature> edges;
      Feature v;
      for (const Feature& f : n.features) (f.is_vertex ? v : (edges.push_back(f), edges.back())) = f;
      ASSERT_TRUE(v.is_vertex) << name;
      ASSERT_EQ(edges.size(), 2u) << name;
      const Polytope& PV = s.objects[v.object].shape;
      int expect = 0;
      for (int k = 0; k < 2; ++k) {
        const Feature& e = edges[k];
        const Feature& other = edges[1 - k];
        const Polytope& PE = s.objects[e.object].shape;
        const Edge& E = PE.edges[e.index];
        if (!(supports(PV, PV.vertices[v.index], PE.vertices[E.v0], PE.vertices[E.v1]) &&
              supports(PE, PV.vertices[v.index], PE.vertices[E.v0], PE.vertices[E.v1])))
          continue;
        const int pv = position(n, v.object), pe = position(n, e.object), po = position(n, other.object);
        const bool between = (pv < po && po < pe) || (pe < po && po < pv);
        expect += between ? 1 : 2;
      }
      EXPECT_EQ(d.ev[i], expect) << name;
    } else {
      int expect = 0;
      for (const Feature& f : n.features) {
        const int p = position(n, f.object);
        expect += (p == 0 || p == 3) ? 2 : 1;
      }
      EXPECT_EQ(d.eee[i], expect) << name;
      EXPECT_EQ(d.ev[i], 0) << name;
    }
  }
  for (const Skeleton_arc& a : sk.arcs) {
    EXPECT_GE(a.ends[0], 0) << what << ": " << arc_descriptor(s, sk, a);
    EXPECT_GE(a.ends[1], 0) << what << ": " << arc_descriptor(s, sk, a);
  }
}

}  // namespace

TEST(Skeleton, LocalStructureOnHandMadeScenes) {
  for (const char* name : {"two_triangles.json", "four_triangles.json"}) {
    const Scene s = load(name);
    const Skeleton sk = brute_force_skeleton(s);
    EXPECT_TRUE(sk.degeneracies.empty()) << name << ": " << sk.degeneracies[0].description;
    check_local_structure(s, sk, name);
  }
}

TEST(Skeleton, LocalStructureOnRandomScenes) {
  std::size_t nodes = 0, vee = 0, eeee = 0, eee = 0;
  for (const char* fam : {"cube", "slices", "cone"})
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      Generator_options g;
      g.family = parse_family(fam);
      g.k = 4 + static_cast<int>(seed % 2);
      g.p = 5 + static_cast<int>(seed % 3);
      g.seed = seed;
      const Scene s = generate_scene(g);
      const Skeleton sk = brute_force_skeleton(s);
      const std::string what = std::string(fam) + " seed " + std::to_string(seed);
      EXPECT_TRUE(sk.degeneracies.empty()) << what << ": " << sk.degeneracies[0].description;
      check_local_structure(s, sk, what);
      const auto st = sk.stats();
      nodes += sk.nodes.size();
      vee += st.vee;
      eeee += st.eeee;
      eee += st.eee;
    }
  {
    // A scene known to have lines tangent to four objects along edges (found by search).
    Generator_options g;
    g.k = 5;
    g.p = 6;
    g.seed = 8;
    const Scene s = generate_scene(g);
    const Skeleton sk = brute_force_skeleton(s);
    EXPECT_TRUE(sk.degeneracies.empty());
    check_local_structure(s, sk, "cube k=5 p=6 seed 8");
    eeee += sk.stats().eeee;
    nodes += sk.nodes.size();
  }
  EXPECT_GT(vee, 0u);
  EXPECT_GT(eeee, 0u);
  EXPECT_GT(eee, 0u);
  std::cout << nodes << " nodes, " << vee << " vee, " << eeee << " eeee, " << eee << " eee arcs checked\n";
}

namespace {

std::multiset<std::string> node_set(const Scene& s, const Skeleton& sk) {
  std::multiset<std::string> out;
  for (const auto& n : sk.nodes) out.insert(node_descriptor(s, n));
  return out;
}
std::multiset<std::string> arc_set(const Scene& s, const Skeleton& sk) {
  std::multiset<std::string> out;
  for (const auto& a : sk.arcs) out.insert(arc_descriptor(s, sk, a));
  return out;
}

// The product algorithm against the reference on `count` random scenes of one family
// (k <= 5, p <= 8), comparing node and arc sets by their combinatorial descriptors.
void compare_family(const char* family, int count) {
  std::mt19937 rng(2024);
  std::size_t nodes = 0, arcs = 0, eeee = 0, eee = 0;
  for (int i = 0; i < count; ++i) {
    Generator_options g;
    g.family = parse_family(family);
    g.k = std::uniform_int_distribution<int>(2, 5)(rng);
    g.p = std::uniform_int_distribution<int>(4, 8)(rng);
    g.seed = static_cast<std::uint64_t>(i + 1);
    g.lights = 1;
    const Scene s = generate_scene(g);
    const Skeleton ref = brute_force_skeleton(s);
    const Skeleton prod = compute_skeleton(s);
    const std::string what = std::string(family) + " k=" + std::to_string(g.k) + " p=" + std::to_string(g.p) +
                             " seed=" + std::to_string(g.seed);
    ASSERT_EQ(node_set(s, ref), node_set(s, prod)) << what;
    ASSERT_EQ(arc_set(s, ref), arc_set(s, prod)) << what;
    EXPECT_EQ(ref.degeneracies.size(), prod.degeneracies.size()) << what;
    nodes += ref.nodes.size();
    arcs += ref.arcs.size();
    eeee += ref.stats().eeee;
    eee += ref.stats().eee;
  }
  std::cout << family << ": " << count << " scenes, " << nodes << " nodes (" << eeee << " eeee), " << arcs << " arcs ("
            << eee << " eee) identical\n";
  EXPECT_GT(eee, 0u);
}

}  // namespace

TEST(SkeletonProduct, SameAsReferenceOnRandomCubeScenes) { compare_family("cube", 200); }
TEST(SkeletonProduct, SameAsReferenceOnRandomSlicesScenes) { compare_family("slices", 200); }
TEST(SkeletonProduct, SameAsReferenceOnRandomConeScenes) { compare_family("cone", 200); }

TEST(SkeletonProduct, SameAsReferenceOnHandMadeScenes) {
  for (const char* name : {"two_triangles.json", "four_triangles.json", "joint_umbra.json", "boxes.json",
                           "triangle_light.json", "light_behind_light.json", "high_occluder.json",
                           "light_between.json", "crossing_planes.json"}) {
    const Scene s = load(name);
    const Skeleton ref = brute_force_skeleton(s);
    const Skeleton prod = compute_skeleton(s);
    EXPECT_EQ(node_set(s, ref), node_set(s, prod)) << name;
    EXPECT_EQ(arc_set(s, ref), arc_set(s, prod)) << name;
  }
}

TEST(SkeletonProduct, OutputDoesNotDependOnThreads) {
  Generator_options g;
  g.k = 7;
  g.p = 6;
  g.seed = 2;
  const Scene s = generate_scene(g);
  Skeleton_options one, two;
  one.threads = 1;
  two.threads = 2;
  const Skeleton a = compute_skeleton(s, one), b = compute_skeleton(s, two);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  ASSERT_EQ(a.arcs.size(), b.arcs.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(node_descriptor(s, a.nodes[i]), node_descriptor(s, b.nodes[i]));
    EXPECT_EQ(a.nodes[i].approx_point, b.nodes[i].approx_point);
  }
  for (std::size_t i = 0; i < a.arcs.size(); ++i) {
    EXPECT_EQ(arc_descriptor(s, a, a.arcs[i]), arc_descriptor(s, b, b.arcs[i]));
    EXPECT_EQ(a.arcs[i].sample.point, b.arcs[i].sample.point);
    EXPECT_EQ(a.arcs[i].sample.direction, b.arcs[i].sample.direction);
  }
  // Byte for byte.
  EXPECT_EQ(skeleton_to_json(s, a), skeleton_to_json(s, b));
}

// A light and one occluder: an ev arc whose plane has both triangles on one side (a supporting
// plane) has type 1 or 4, one whose plane separates them has type 2 (docs/method.md section 5);
// light relevance follows: (a) takes the type-1 arcs with the light last, (b) the type-2 arcs
// with the light behind.
TEST(Skeleton, GermTypesOfALightAndOneOccluder) {
  const Scene s = load("two_triangles.json");
  const Skeleton sk = compute_skeleton(s);
  ASSERT_FALSE(sk.arcs.empty());
  int supporting = 0, separating = 0;
  for (const Skeleton_arc& a : sk.arcs) {
    ASSERT_TRUE(a.germ_known);
    ASSERT_GE(a.up, 0);
    const Feature& v = a.features[0];
    const Feature& e = a.features[1];
    const Polytope& PV = s.objects[v.object].shape;
    const Polytope& PE = s.objects[e.object].shape;
    const Edge& E = PE.edges[e.index];
    // Side of each triangle's other vertices relative to plane(v, e), independently.
    auto side = [&](const Polytope& P) {
      int sgn = 0;
      for (const Point_3& w : P.vertices) {
        const auto o = CGAL::orientation(PV.vertices[v.index], PE.vertices[E.v0], PE.vertices[E.v1], w);
        if (o != CGAL::COPLANAR) sgn = o == CGAL::POSITIVE ? 1 : -1;
      }
      return sgn;
    };
    const int type = germ_type(a.germ[a.up]);
    if (side(PV) == side(PE)) {
      ++supporting;
      EXPECT_TRUE(type == 1 || type == 4) << germ_name(a.germ[a.up]);
    } else {
      ++separating;
      EXPECT_EQ(type, 2) << germ_name(a.germ[a.up]);
    }
    // The light is the higher triangle: in the upward orientation it is last.
    EXPECT_TRUE(a.light_last);
    EXPECT_EQ(a.relevant_a, type == 1);
    EXPECT_EQ(a.relevant_b, type == 2);
    // Reversing the ray swaps ev-1/ev-2 and ev-3/ev-4 (the depth order flips).
    const int g0 = static_cast<int>(a.germ[0]), g1 = static_cast<int>(a.germ[1]);
    EXPECT_EQ(g0 ^ 1, g1);
  }
  EXPECT_GT(supporting, 0);
  EXPECT_GT(separating, 0);
}

#include "penumbra/view.h"

namespace {

// Whether the closed segment [a, b] meets object o (exact, independent of the skeleton code).
bool segment_meets_object(const Scene& s, int o, const Point_3& a, const Point_3& b) {
  return penumbra::testing::closed_segment_meets(s.objects[o].shape, a, b);
}

}  // namespace

// The germ types against the exact classifier's local view: from points just on either side of
// an arc's trace, near the arc's sample ray (leaving the plane), a piece of the light appears or
// vanishes exactly for the arcs of arrangement (a) (type 1 with the light last, type 3 ending on
// the light), the light starts being hidden exactly for those of arrangement (b) (type 2, light
// behind), and for every other arc that touches or reaches a light nothing changes.
TEST(Skeleton, GermTypesAgreeWithTheClassifiersLocalView) {
  int checked_a = 0, checked_b = 0, checked_other = 0;
  for (const char* fam : {"cube", "slices", "cone"})
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      Generator_options g;
      g.family = parse_family(fam);
      g.k = 5;
      g.p = 6;
      g.seed = seed;
      const Scene s = generate_scene(g);
      const Skeleton sk = compute_skeleton(s);
      const View_classifier vc(s);
      // The local window must be small against the configuration (other visible parts of the
      // light must stay out of it): 10^-6 in projected coordinates, offsets of 10^-10.
      const Rational r(1, 1000000), delta(1, 10000000000LL);
      for (const Skeleton_arc& a : sk.arcs) {
        if (!a.germ_known || a.up < 0 || !(a.tangent_to_light || a.ends_on_light)) continue;
        const Vector_3 D = a.up == 0 ? a.sample.direction : -a.sample.direction;
        const Point_3& P = a.sample.point;
        const Point_3 q0 = P - (P.z() / D.z()) * D;  // where the upward ray leaves the plane
        // The ray from the plane must see the configuration: free up to the farthest contact
        // (contact objects are tangent and meet the line only at their contacts).
        std::set<int> contacts;
        Point_3 last = q0;
        Rational last_pos = 0;
        for (const Feature& f : a.sample_order) {
          contacts.insert(f.object);
          const Polytope& PF = s.objects[f.object].shape;
          Point_3 c;
          if (f.is_vertex) {
            c = PF.vertices[f.index];
          } else {
            const Edge& E = PF.edges[f.index];
            const Vector_3 u = PF.vertices[E.v1] - PF.vertices[E.v0];
            const Vector_3 ud = CGAL::cross_product(u, D);
            const Rational tau = (CGAL::cross_product(P - PF.vertices[E.v0], D) * ud) / ud.squared_length();
            c = PF.vertices[E.v0] + tau * u;
          }
          const Rational pos = (c - q0) * D;
          if (pos > last_pos) {
            last_pos = pos;
            last = c;
          }
        }
        // From the plane to the farthest contact nothing else may stand in the way (past it, the
        // first object entered is a light exactly when ends_on_light).
        bool blocked = false;
        for (int o = 0; o < static_cast<int>(s.objects.size()); ++o) {
          if (contacts.count(o)) continue;
          if (segment_meets_object(s, o, q0, last)) blocked = true;
        }
        if (blocked) continue;
        // Across the trace: along the normal of plane(v, e) for ev arcs, a fixed transverse
        // direction for eee arcs.
        Vector_3 w(1, 2, 0);
        if (a.kind == Arc_kind::ev) {
          const Polytope& PV = s.objects[a.features[0].object].shape;
          const Polytope& PE = s.objects[a.features[1].object].shape;
          const Edge& E = PE.edges[a.features[1].index];
          const Vector_3 n = CGAL::cross_product(PE.vertices[E.v1] - PE.vertices[E.v0],
                                                 PV.vertices[a.features[0].index] - PE.vertices[E.v0]);
          w = Vector_3(n.x(), n.y(), 0);
          if (w == CGAL::NULL_VECTOR) continue;
          const Rational m = std::max(CGAL::abs(w.x()), CGAL::abs(w.y()));
          w = w / m;
        }
        const Point_3 qp = q0 + delta * w, qm = q0 - delta * w;
        const auto lp = vc.local_visibility(0, qp.x(), qp.y(), D, r);
        const auto lm = vc.local_visibility(0, qm.x(), qm.y(), D, r);
        using L = View_classifier::Local;
        const std::string what = std::string(fam) + " seed " + std::to_string(seed) + ": " +
                                 arc_descriptor(s, sk, a) + " " + germ_name(a.germ[a.up]);
        if (a.relevant_a) {
          EXPECT_TRUE((lp == L::hidden && lm == L::partly) || (lp == L::partly && lm == L::hidden)) << what << " lp " << int(lp) << " lm " << int(lm);
          ++checked_a;
        } else if (a.relevant_b) {
          EXPECT_TRUE((lp == L::fully && lm == L::partly) || (lp == L::partly && lm == L::fully)) << what;
          ++checked_b;
        } else {
          EXPECT_EQ(static_cast<int>(lp), static_cast<int>(lm)) << what;
          ++checked_other;
        }
      }
    }
  std::cout << checked_a << " arcs of (a), " << checked_b << " of (b), " << checked_other << " others checked\n";
  EXPECT_GT(checked_a, 5);
  EXPECT_GT(checked_b, 5);
  EXPECT_GT(checked_other, 5);
}

TEST(Skeleton, ClassicalCountByHand) {
  // tests/data/crossing_planes.json: the counts are derived in the file's comment.
  const Scene s = load("crossing_planes.json");
  Skeleton_options opt;
  opt.classical = true;
  const Skeleton sk = compute_skeleton(s, opt);
  ASSERT_TRUE(sk.classical.computed);
  EXPECT_EQ(sk.classical.vv, 9u);
  EXPECT_EQ(sk.classical.vee, 0u);
  EXPECT_EQ(sk.classical.eeee, 0u);
  EXPECT_EQ(sk.classical.fve, 12u);
  EXPECT_EQ(sk.classical.fee, 0u);
  EXPECT_EQ(sk.classical.ff, 1u);
  EXPECT_EQ(sk.classical.degenerate, 0u);
  EXPECT_EQ(sk.classical.total(), 22u);
  // Two parallel triangles: no face plane meets the other triangle, so only the 9 VV lines.
  const Scene t = load("two_triangles.json");
  const Skeleton st = compute_skeleton(t, opt);
  EXPECT_EQ(st.classical.total(), 9u);
  EXPECT_EQ(st.classical.fve + st.classical.fee + st.classical.ff, 0u);
}

TEST(Skeleton, ClassicalCountsContainTheTopologicalOnes) {
  // Every topological node is a classical one; the classical VV count includes the vv lines no
  // arc reaches; face nodes exist in random scenes.
  std::size_t face_nodes = 0;
  for (const char* fam : {"cube", "slices", "cone"}) {
    Generator_options g;
    g.family = parse_family(fam);
    g.k = 6;
    g.p = 8;
    Skeleton_options opt;
    opt.classical = true;
    const Scene s = generate_scene(g);
    const Skeleton sk = compute_skeleton(s, opt);
    const Skeleton_stats st = sk.stats();
    EXPECT_GE(sk.classical.vv, st.vv) << fam;
    EXPECT_EQ(sk.classical.vv, sk.vv_lines) << fam;
    EXPECT_EQ(sk.classical.vee, st.vee) << fam;
    EXPECT_GE(sk.classical.total(), sk.nodes.size()) << fam;
    EXPECT_EQ(sk.classical.degenerate, 0u) << fam;
    face_nodes += sk.classical.fve + sk.classical.fee + sk.classical.ff;
    // An FEE line (in a face plane, through two edges of two other objects, crossing the face) is
    // exactly an edge-to-edge joint of an eee arc: two independent computations of one set.
    std::size_t joints = 0;
    for (const Skeleton_arc& a : sk.arcs)
      for (const auto& ch : a.chains) joints += ch.size() - 1;
    EXPECT_EQ(sk.classical.fee, joints) << fam;
    // The reference algorithm finds the same vv lines, before dropping those without arcs.
    EXPECT_EQ(brute_force_skeleton(s).vv_lines, sk.vv_lines) << fam;
  }
  EXPECT_GT(face_nodes, 0u);
}

// The exact extent of each arc (used by the traces of step 2): an ev arc's tau range ends on its
// end nodes; an eee arc's pieces follow each other through joints (one edge changes) and the
// sample lies in the first piece.
TEST(Skeleton, ArcExtentsMatchTheirEnds) {
  Generator_options g;
  g.k = 7;
  g.p = 6;
  g.seed = 2;
  const Scene s = generate_scene(g);
  const Skeleton sk = compute_skeleton(s);
  int ev = 0, eee = 0, joints = 0;
  for (const Skeleton_arc& a : sk.arcs) {
    if (a.kind == Arc_kind::ev) {
      ++ev;
      const Polytope& PV = s.objects[a.features[0].object].shape;
      const Polytope& PE = s.objects[a.features[1].object].shape;
      const Point_3& v = PV.vertices[a.features[0].index];
      const Edge& E = PE.edges[a.features[1].index];
      EXPECT_LT(a.tau[0], a.tau[1]);
      for (int end = 0; end < 2; ++end) {
        const Point_3 q = PE.vertices[E.v0] + a.tau[end] * (PE.vertices[E.v1] - PE.vertices[E.v0]);
        const Skeleton_node& n = sk.nodes[a.ends[end]];
        // The fan's line at tau passes through (vertex) or meets (edge) every feature of the node.
        for (const Feature& f : n.features) {
          const Polytope& P = s.objects[f.object].shape;
          if (f.is_vertex) {
            EXPECT_TRUE(CGAL::collinear(v, q, P.vertices[f.index])) << node_descriptor(s, n);
          } else {
            const Edge& F = P.edges[f.index];
            EXPECT_EQ(CGAL::orientation(v, q, P.vertices[F.v0], P.vertices[F.v1]), CGAL::COPLANAR) << node_descriptor(s, n);
          }
        }
      }
    } else {
      ++eee;
      ASSERT_FALSE(a.pieces.empty());
      for (std::size_t i = 0; i + 1 < a.pieces.size(); ++i) {
        int changed = 0;
        for (int k = 0; k < 3; ++k) changed += !(a.pieces[i].edges[k] == a.pieces[i + 1].edges[k]);
        EXPECT_EQ(changed, 1);
        ++joints;
      }
      for (const Eee_piece& p : a.pieces) EXPECT_NE(p.t_from.approx(), p.t_to.approx());
    }
  }
  EXPECT_GT(ev, 0);
  EXPECT_GT(eee, 0);
  EXPECT_GT(joints, 0);
}

#include "interval_filter.h"
#include "parallel.h"

#include <mutex>
#include <stdexcept>
#include <type_traits>

// The relevance rule of step 2, written once (skeleton.h), on its whole table.
TEST(Skeleton, RelevanceRule) {
  for (int type = 1; type <= 4; ++type)
    for (int last = 0; last < 2; ++last)
      for (int end = 0; end < 2; ++end) {
        const Arc_relevance r = relevance_of(type, last, end);
        EXPECT_EQ(r.a, (type == 1 && last) || (type == 3 && end)) << type << last << end;
        EXPECT_EQ(r.b, type == 2 && last) << type << last << end;
        const Relevant_light want = !(r.a || r.b) ? Relevant_light::none
                                    : type == 3    ? Relevant_light::ray_end
                                                   : Relevant_light::last_contact;
        EXPECT_EQ(r.light, want) << type << last << end;
      }
}

// Every arc's relevance follows the rule, and gain2 counts the arcs it keeps.
TEST(Skeleton, ArcsFollowTheRelevanceRuleAndGain2CountsThem) {
  Generator_options g;
  g.k = 6;
  g.p = 8;
  g.seed = 3;
  g.lights = 2;
  const Scene s = generate_scene(g);
  const Skeleton sk = compute_skeleton(s);
  std::size_t used = 0;
  for (const Skeleton_arc& a : sk.arcs) {
    if (a.up < 0 || !a.germ_known) continue;
    const Arc_relevance r = relevance_of(germ_type(a.germ[a.up]), a.light_last, a.ends_on_light);
    EXPECT_EQ(a.relevant_a, r.a);
    EXPECT_EQ(a.relevant_b, r.b);
    EXPECT_EQ(a.light_object >= 0, r.a || r.b);
    if (a.light_object >= 0) EXPECT_TRUE(s.objects[a.light_object].light);
    used += r.a || r.b;
  }
  ASSERT_FALSE(sk.arcs.empty());
  EXPECT_DOUBLE_EQ(sk.stats().gain2(), 1.0 - static_cast<double>(used) / sk.arcs.size());
  EXPECT_EQ(Skeleton_stats().gain2(), 0.0);
}

// The interval filter: certain answers in intervals, the fallback when a comparison is uncertain.
TEST(Skeleton, IntervalFilterFallsBackWhenUncertain) {
  const Interval x(1, 2), y(1.5, 3);
  EXPECT_TRUE(detail::filtered([&]() -> bool { return x < Interval(3); }, [] { return false; }));
  EXPECT_EQ(detail::filtered([&]() -> int { return x < y ? 1 : 2; }, [] { return 3; }), 3);  // uncertain
  EXPECT_FALSE(detail::maybe([&]() -> bool { return x > Interval(5); }));
  EXPECT_TRUE(detail::maybe([&]() -> bool { return x > y; }));
  EXPECT_EQ(detail::interval_then_exact([](auto nt) { return std::is_same<decltype(nt), Rational>::value ? 1 : 0; }), 0);
}

// parallel_for_workers: every index once, worker ids in range, the smallest failing index's
// exception rethrown.
TEST(Skeleton, ParallelForWorkers) {
  for (int workers : {1, 2, 5}) {
    std::vector<int> hits(1000, 0);
    std::vector<int> by_worker(workers, 0);
    std::mutex m;
    detail::parallel_for_workers(workers, hits.size(), [&](int w, std::size_t i) {
      ASSERT_GE(w, 0);
      ASSERT_LT(w, workers);
      ++hits[i];
      std::lock_guard<std::mutex> lock(m);
      ++by_worker[w];
    });
    for (int h : hits) EXPECT_EQ(h, 1);
    int total = 0;
    for (int c : by_worker) total += c;
    EXPECT_EQ(total, 1000);
  }
  try {
    detail::parallel_for_workers(3, 100, [&](int, std::size_t i) {
      if (i == 17 || i == 60) throw std::runtime_error(std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "17");
  }
}

// Degenerate configurations of the ev level (docs/skeleton.md, "Degenerate configurations"): the
// rule ev-plane-through-vertex emits one ev_plane candidate per (objects, plane); the product
// algorithm and the reference emit the same ones, and every such configuration says how it was
// resolved.
namespace {

std::set<std::string> candidate_set(const Skeleton& sk) {
  std::set<std::string> out;
  for (const Candidate_curve& c : sk.candidates) {
    std::string t = c.kind + " " + std::to_string(c.objects[0]) + " " + std::to_string(c.objects[1]) + " [";
    for (const Rational& x : c.plane) t += to_string(x) + " ";
    t += c.unbounded ? std::string("] unbounded") : "] s " + to_string(c.s0) + " " + to_string(c.s1);
    for (int l : c.light_objects) t += " L" + std::to_string(l);
    out.insert(t);
  }
  return out;
}

}  // namespace

TEST(SkeletonDegenerate, SingleOccluderEvPlanesByHand) {
  // Light [-1,1]^2 at z = 10, occluder [-1,1]^2 at z = 5 (tests/data/single_occluder.json): the
  // planes through a light edge and a parallel occluder edge supporting both squares meet z = 0
  // in x = +-1, y = +-1 (umbra sides) and x = +-3, y = +-3 (penumbra/full sides); on each line
  // the lines of the plane through the two edges trace the points 2 (occluder) - (light), so the
  // coordinate along the line runs over [-3, 3].
  const Scene s = load("single_occluder.json");
  const Skeleton sk = compute_skeleton(s);
  ASSERT_EQ(sk.candidates.size(), 8u);
  std::multiset<std::string> lines;
  for (const Candidate_curve& c : sk.candidates) {
    EXPECT_EQ(c.kind, "ev_plane");
    EXPECT_FALSE(c.unbounded);
    EXPECT_EQ(c.s0, Rational(-3));
    EXPECT_EQ(c.s1, Rational(3));
    ASSERT_EQ(c.light_objects, std::vector<int>{0});
    // The line plane[0] x + plane[1] y = plane[3]: one of x, y is +-1 or +-3.
    EXPECT_TRUE((c.plane[0] == 0) != (c.plane[1] == 0));
    lines.insert((c.plane[0] != 0 ? "x=" : "y=") + to_string(c.plane[3] / (c.plane[0] != 0 ? c.plane[0] : c.plane[1])));
    // The trace points at s0 and s1 lie on the plane (z = 0).
    for (const Rational& t : {c.s0, c.s1}) {
      const Rational x = c.point[0] + t * c.direction[0], y = c.point[1] + t * c.direction[1];
      EXPECT_EQ(c.plane[0] * x + c.plane[1] * y, c.plane[3]);
    }
  }
  EXPECT_EQ(lines, (std::multiset<std::string>{"x=-3", "x=-1", "x=1", "x=3", "y=-3", "y=-1", "y=1", "y=3"}));
  for (const Degeneracy& d : sk.degeneracies)
    EXPECT_NE(d.description.find("; resolved: "), std::string::npos) << d.kind << ": " << d.description;
}

TEST(SkeletonDegenerate, ProductAndReferenceEmitTheSameCandidates) {
  for (const char* name : {"single_occluder.json", "boxes.json", "degenerate/point_umbra.json", "degenerate/segment_umbra.json",
                           "degenerate/flat_light_over_boxes.json", "degenerate/coplanar_light_face.json",
                           "degenerate/three_collinear.json"}) {
    const Scene s = load(name);
    const Skeleton ref = brute_force_skeleton(s);
    const Skeleton prod = compute_skeleton(s);
    // three_collinear: its ev planes through further vertices are all of two occluders (no
    // ev_plane candidate of a light), and none of the planes of its occluders' parallel edges
    // (rule window-plane) meets the light where lines from it pass both edges: no candidate.
    EXPECT_EQ(ref.candidates.empty(), std::string(name) == "degenerate/three_collinear.json") << name;
    // Window candidates (both objects occluders) go to one light each.
    for (const Candidate_curve& c : ref.candidates)
      if (!s.objects[c.objects[0]].light && !s.objects[c.objects[1]].light && c.kind == "ev_plane")
        EXPECT_EQ(c.light_objects.size(), 1u) << name;
    EXPECT_EQ(candidate_set(ref), candidate_set(prod)) << name;
    EXPECT_EQ(node_set(s, ref), node_set(s, prod)) << name;
    EXPECT_EQ(arc_set(s, ref), arc_set(s, prod)) << name;
    // Every candidate has a light among its objects (ev families of two occluders bound no
    // shadow) and the shadows scope emits the same ones.
    for (const Candidate_curve& c : ref.candidates) EXPECT_FALSE(c.light_objects.empty()) << name;
    Skeleton_options so;
    so.scope = Skeleton_scope::shadows;
    EXPECT_EQ(candidate_set(compute_skeleton(s, so)), candidate_set(ref)) << name;
    for (const Degeneracy& d : ref.degeneracies)
      if (d.kind == "ev-plane-through-vertex" || d.kind == "vv-in-face-plane")
        EXPECT_NE(d.description.find("; resolved: "), std::string::npos) << name << ": " << d.description;
  }
}

// Touching objects (free_span's blocking rule) and objects resting on the plane (footprint
// candidates): both algorithms give the same nodes, arcs and candidates; a resting scene has a
// footprint candidate per footprint edge, to every light.
TEST(SkeletonDegenerate, ProductAndReferenceAgreeOnTouchingAndRestingScenes) {
  for (const char* name : {"degenerate/stack.json", "degenerate/edge_touch.json", "degenerate/corner_touch.json",
                           "degenerate/light_touch.json", "degenerate/table.json", "touching/squares_edge.json",
                           "touching/triangle_on_face.json", "degenerate/on_floor_face.json", "degenerate/on_floor_vertex.json",
                           "resting/panel.json", "resting/floor_lamp.json", "degenerate/panel_under_light.json",
                           "resting/lamp_on_edge.json"}) {
    const Scene s = load(name);
    const Skeleton ref = brute_force_skeleton(s);
    const Skeleton prod = compute_skeleton(s);
    EXPECT_EQ(candidate_set(ref), candidate_set(prod)) << name;
    EXPECT_EQ(node_set(s, ref), node_set(s, prod)) << name;
    EXPECT_EQ(arc_set(s, ref), arc_set(s, prod)) << name;
    std::size_t edges_on_plane = 0, footprints = 0;
    for (const Scene_object& o : s.objects)
      for (const Edge& e : o.shape.edges) edges_on_plane += o.shape.vertices[e.v0].z() == 0 && o.shape.vertices[e.v1].z() == 0;
    for (const Candidate_curve& c : prod.candidates)
      if (c.kind == "footprint") {
        ++footprints;
        EXPECT_EQ(c.light_objects, s.light_indices()) << name;
      }
    if (std::string(name) != "degenerate/on_floor_vertex.json") EXPECT_EQ(footprints, edges_on_plane) << name;
    else EXPECT_EQ(footprints, 2u) << name;  // two segments crossing at the apex
  }
}

TEST(SkeletonDegenerate, GenericScenesHaveNoCandidates) {
  for (const char* family : {"cube", "slices", "cone"}) {
    Generator_options g;
    g.family = parse_family(family);
    g.k = 6;
    g.p = 8;
    g.seed = 3;
    const Scene s = generate_scene(g);
    EXPECT_TRUE(compute_skeleton(s).candidates.empty()) << family;
    EXPECT_TRUE(compute_skeleton(s).degeneracies.empty()) << family;
  }
}
