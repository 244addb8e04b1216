// Acceptance tests of the exact shadows (shadows.h): the regions and boundaries against the exact
// point classifier (an independent computation: it never builds an arrangement), against the
// union of the per-occluder not-fully-lit regions (regions.h, a second independent path), and the
// written result.json read back as a user would (GeoJSON polygons, boundary polylines).
#include "penumbra/generate.h"
#include "penumbra/regions.h"
#include "penumbra/shadows.h"
#include "penumbra/shadows_drawing.h"
#include "penumbra/traces.h"
#include "penumbra/skeleton.h"
#include "shadow_checks.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>
#include <random>
#include <set>

using namespace penumbra;
using penumbra::testing::check_exact_maps;
using penumbra::testing::check_json_regions;
using penumbra::testing::compute;
using penumbra::testing::Computed;
using penumbra::testing::load;
using penumbra::testing::P2d;
using penumbra::testing::random_point;
using penumbra::testing::truth;

namespace {

// First-order distance of p to the curve F = 0, relative to the window size.
double curve_distance(const nlohmann::json& conic, const P2d& p) {
  double c[6];
  for (int i = 0; i < 6; ++i) c[i] = CGAL::to_double(parse_rational(conic[i].get<std::string>()));
  const double x = p[0], y = p[1];
  const double F = c[0] * x * x + c[1] * y * y + c[2] * x * y + c[3] * x + c[4] * y + c[5];
  const double gx = 2 * c[0] * x + c[2] * y + c[3], gy = 2 * c[1] * y + c[2] * x + c[4];
  return std::abs(F) / std::hypot(gx, gy);
}

// 3. Boundaries: polylines on their exact curves within the tolerance; points just off a
// boundary (on both sides) have the two labels its kind names; penumbra-full curves are segments.
int check_boundaries(const Computed& c, const std::string& what) {
  const nlohmann::json& j = c.json;
  const double tol = j["tolerance"];
  const double W = double(j["window"][2]) - double(j["window"][0]), H = double(j["window"][3]) - double(j["window"][1]);
  const double diag = std::hypot(W, H), delta = 1e-7 * diag;
  // End points of every curve: sides are checked away from them (junctions).
  std::vector<P2d> ends;
  for (const auto& b : j["boundaries"])
    for (const auto& cv : b["curves"]) {
      ends.push_back({cv["source_approx"][0], cv["source_approx"][1]});
      ends.push_back({cv["target_approx"][0], cv["target_approx"][1]});
    }
  int sides = 0, marks = 0;
  for (const auto& b : j["boundaries"]) {
    const std::string kind = b["kind"], light = b["light"];
    std::set<Label> expect;
    if (kind == "umbra-penumbra") expect = {Label::umbra, Label::penumbra};
    else if (kind == "penumbra-full") expect = {Label::penumbra, Label::full};
    else expect = {Label::umbra, Label::full};
    for (const auto& cv : b["curves"]) {
      if (kind == "penumbra-full") EXPECT_EQ(cv["type"], "segment") << what << ": the penumbra/full boundary is made of segments";
      const auto& pl = cv["polyline"];
      EXPECT_GE(pl.size(), 2u);
      if (pl.size() < 2) continue;
      EXPECT_NEAR(double(pl[0][0]), double(cv["source_approx"][0]), 1e-9 * diag);
      EXPECT_NEAR(double(pl[pl.size() - 1][1]), double(cv["target_approx"][1]), 1e-9 * diag);
      for (std::size_t k = 0; k < pl.size(); ++k) {
        const P2d p{pl[k][0], pl[k][1]};
        EXPECT_LT(curve_distance(cv["conic"], p), 1e-9 * diag) << what << ": polyline vertex off its curve";
        if (k + 1 < pl.size()) {
          const P2d q{pl[k + 1][0], pl[k + 1][1]};
          const P2d m{(p[0] + q[0]) / 2, (p[1] + q[1]) / 2};
          EXPECT_LT(curve_distance(cv["conic"], m), tol * 1.01 + 1e-9 * diag) << what << ": chord farther than the tolerance";
          // Both sides of the chord's midpoint, when it is (nearly) on the curve and away from junctions.
          if (curve_distance(cv["conic"], m) > 1e-9 * diag) continue;
          bool junction = false;
          for (const P2d& e : ends) junction = junction || std::hypot(e[0] - m[0], e[1] - m[1]) < 1e4 * delta;
          if (junction) continue;
          const double dx = q[0] - p[0], dy = q[1] - p[1], len = std::hypot(dx, dy);
          if (len < 1e5 * delta) continue;
          const Rational x1(m[0] - dy / len * delta), y1(m[1] + dx / len * delta), x2(m[0] + dy / len * delta),
              y2(m[1] - dx / len * delta);
          const Label a = truth(c, light, x1, y1), bb = truth(c, light, x2, y2);
          EXPECT_TRUE(a != bb && expect.count(a) && expect.count(bb))
              << what << ": " << kind << " curve of layer " << light << " near (" << m[0] << ", " << m[1] << "): sides "
              << label_name(a) << " / " << label_name(bb);
          ++sides;
          // The side mark (from the exact local view at one point of the trace) names the
          // lighter side of the boundary (from the classifier, far from that point).
          if (!cv["lit_side"].is_null() && a != bb) {
            std::array<Rational, 6> co;
            for (int i = 0; i < 6; ++i) co[i] = parse_rational(cv["conic"][i].get<std::string>());
            const auto sign_at = [&](const Rational& x, const Rational& y) {
              return CGAL::sign(co[0] * x * x + co[1] * y * y + co[2] * x * y + co[3] * x + co[4] * y + co[5]);
            };
            const int want = cv["lit_side"] == "+" ? 1 : -1;
            const int s1 = sign_at(x1, y1), s2 = sign_at(x2, y2);
            if (s1 != 0 && s2 != 0 && s1 != s2) {
              const Label lit = s1 == want ? a : bb, dark = s1 == want ? bb : a;
              EXPECT_GT(static_cast<int>(lit), static_cast<int>(dark))
                  << what << ": the side mark of a " << kind << " curve near (" << m[0] << ", " << m[1] << ") points to "
                  << label_name(lit) << ", away from " << label_name(dark);
              ++marks;
            }
          }
        }
      }
    }
  }
  (void)sides;
  return marks;
}

// 4. The second path: per light, the union of the not-fully-lit regions has the same
// penumbra/full-light boundary (exactly: rational end points, midpoints on its boundary) and
// the same inside at random points.
void check_cross_path(const Computed& c, int n, std::mt19937& rng, const std::string& what) {
  const Scene& s = c.vc->scene();
  const auto lights = s.light_indices();
  for (std::size_t L = 0; L < c.result.layers.size(); ++L) {
    const Shadow_layer& layer = c.result.layers[L];
    if (layer.light == "*") continue;
    int li = -1;
    for (std::size_t i = 0; i < lights.size(); ++i)
      if (s.objects[lights[i]].name == layer.light) li = static_cast<int>(i);
    ASSERT_GE(li, 0);
    const Region_set nf = not_fully_lit(*c.vc, li, c.result.window);
    for (const Shadow_boundary_curve& cv : layer.penumbra_full) {
      ASSERT_FALSE(cv.conic);
      for (const auto* e : {&cv.source, &cv.target}) {
        ASSERT_EQ((*e)[0].lo, (*e)[0].hi) << what << ": penumbra/full end points are rational";
        ASSERT_EQ((*e)[1].lo, (*e)[1].hi);
      }
      const Kernel::Point_2 a(parse_rational(cv.source[0].lo), parse_rational(cv.source[1].lo));
      const Kernel::Point_2 b(parse_rational(cv.target[0].lo), parse_rational(cv.target[1].lo));
      const Kernel::Point_2 m((a.x() + b.x()) / 2, (a.y() + b.y()) / 2);
      EXPECT_EQ(nf.oriented_side(m), CGAL::ON_ORIENTED_BOUNDARY)
          << what << ": a penumbra/full boundary segment of light " << layer.light << " is not on the union's boundary";
    }
    std::vector<std::pair<Rational, Rational>> pts;
    for (int i = 0; i < n; ++i) pts.push_back(random_point(c.result.window, rng));
    const auto got = c.result.maps[L].labels_at(pts);
    for (int i = 0; i < n; ++i) {
      if (got[i] < 0) continue;
      const auto side = nf.oriented_side(Kernel::Point_2(pts[i].first, pts[i].second));
      if (side == CGAL::ON_ORIENTED_BOUNDARY) continue;
      EXPECT_EQ(got[i] == static_cast<int>(Label::full), side == CGAL::ON_NEGATIVE_SIDE)
          << what << ": light " << layer.light << " at (" << CGAL::to_double(pts[i].first) << ", "
          << CGAL::to_double(pts[i].second) << ")";
    }
  }
}

void check_stats(const Computed& c, const std::string& what) {
  const auto& layers = c.json["stats"]["layers"];
  ASSERT_EQ(layers.size(), c.result.layers.size());
  for (std::size_t L = 0; L < c.result.layers.size(); ++L) {
    const Shadow_layer& l = c.result.layers[L];
    EXPECT_EQ(layers[L]["boundary_curves"]["umbra-penumbra"], l.umbra_penumbra.size());
    EXPECT_EQ(layers[L]["boundary_curves"]["penumbra-full"], l.penumbra_full.size());
    if (l.light == "*") continue;
    EXPECT_LE(l.a.kept_edges, l.a.edges) << what;
    EXPECT_LE(l.b.kept_edges, l.b.edges) << what;
    // gain2 counts the arcs of the whole skeleton: reported only when the full one was computed.
    const bool full = c.json["stats"]["skeleton_scope"] == "full";
    EXPECT_EQ(full, c.skeleton.scope == Skeleton_scope::full) << what;
    for (const char* g : {"gain2_a", "gain2_b", "gain3_a", "gain3_b"}) {
      const bool gain2 = g[4] == '2';
      ASSERT_EQ(layers[L].contains(g), full || !gain2) << what << " " << g;
      if (!layers[L].contains(g)) continue;
      const double v = layers[L][g];
      EXPECT_TRUE(v >= 0 && v <= 1) << what << " " << g << " = " << v;
    }
  }
}

// A generated scene of the paper's families.
Scene generated(Scene_family family, int k, int p, std::uint64_t seed, int lights) {
  return generate_scene(penumbra::testing::generator_options(family, k, p, seed, lights));
}

// Returns how many side marks were checked against the classifier.
int check_all(const Scene& s, const std::string& what, int points, std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto c = compute(s);
  check_exact_maps(*c, points, rng, what);
  check_json_regions(*c, points, rng, what);
  const int marks = check_boundaries(*c, what);
  check_cross_path(*c, points / 2, rng, what);
  check_stats(*c, what);
  return marks;
}

}  // namespace

// Hand-made scenes (each file's comment says what it exercises).
TEST(Shadows, FourTrianglesOneOfThemTheLight) {
  EXPECT_GT(check_all(load("four_triangles.json"), "four_triangles", 3000, 1), 10) << "side marks checked";
}
TEST(Shadows, JointUmbraOfTwoOccluders) {
  const Scene s = load("joint_umbra_generic.json");
  check_all(s, "joint_umbra_generic", 3000, 2);
  // The origin is in the joint umbra (the file's comment derives it): the exact map agrees.
  auto c = compute(s);
  EXPECT_EQ(c->result.maps.back().labels_at({{Rational(0), Rational(0)}})[0], static_cast<int>(Label::umbra));
}
TEST(Shadows, WindowBetweenThreeOccluders) {
  const Scene s = load("three_occluder_window.json");
  check_all(s, "three_occluder_window", 3000, 3);
  // The hole shows a conic umbra/penumbra boundary (eee traces of type 3).
  auto c = compute(s);
  bool conic = false;
  for (const auto& cv : c->result.layers.back().umbra_penumbra) conic = conic || cv.conic;
  EXPECT_TRUE(conic) << "the window between three occluders has a curved umbra boundary";
}
// With one occluder the penumbra/full boundary is one convex loop made of all the traces of (b),
// so the filter keeps every edge of (b) and gain3_b is 0 (the window's sides are no edges of the
// arrangement: counting them would make gain3 positive here); two_triangles.json has no umbra,
// hence no traces in (a) and nothing to count there.
TEST(Shadows, Gain3CountsTheTracesEdgesOnly) {
  for (const char* name : {"two_triangles.json", "triangle_light_generic.json"}) {
    const auto c = compute(load(name));
    const Shadow_layer& l = c->result.layers.front();
    ASSERT_GT(l.b.traces, 0u) << name;
    EXPECT_EQ(l.b.kept_edges, l.b.edges) << name;
    EXPECT_GE(l.b.edges, l.b.traces) << name;
    EXPECT_EQ(c->json["stats"]["layers"][0]["gain3_b"], 0.0) << name;
  }
  const auto c = compute(load("two_triangles.json"));
  EXPECT_EQ(c->result.layers.front().a.traces, 0u);
  EXPECT_EQ(c->result.layers.front().a.edges, 0u);
  EXPECT_EQ(c->json["stats"]["layers"][0]["gain3_a"], 0.0);
}

TEST(Shadows, FlatTriangleLight) { check_all(load("triangle_light_generic.json"), "triangle_light_generic", 3000, 4); }
TEST(Shadows, OccluderReachingAboveTheLight) {
  check_all(load("high_occluder_generic.json"), "high_occluder_generic", 3000, 5);
}
TEST(Shadows, LightBetweenOccluders) { check_all(load("light_between.json"), "light_between", 2000, 6); }

// The full skeleton and the shadows-scope one give the same exact maps (and the full one's
// stats carry gain2).
TEST(Shadows, FullAndShadowsScopeSkeletonsGiveTheSameMaps) {
  const Scene s = generated(Scene_family::cube, 8, 10, 77, 2);
  auto full = compute(s, Skeleton_scope::full), part = compute(s);
  EXPECT_LT(part->skeleton.arcs.size(), full->skeleton.arcs.size());
  check_stats(*full, "full skeleton");
  ASSERT_EQ(full->result.maps.size(), part->result.maps.size());
  std::mt19937 rng(78);
  for (std::size_t L = 0; L < full->result.maps.size(); ++L) {
    std::vector<std::pair<Rational, Rational>> pts;
    for (int i = 0; i < 2000; ++i) pts.push_back(random_point(full->result.window, rng));
    EXPECT_EQ(full->result.maps[L].labels_at(pts), part->result.maps[L].labels_at(pts)) << "layer " << L;
    EXPECT_EQ(full->result.maps[L].edge_count(), part->result.maps[L].edge_count()) << "layer " << L;
  }
}

// A scene outside general position that the skeleton does not resolve yet (a 3 x 3 grid of
// cubes: vee-level degeneracies) is not silently answered: the self-check finds the missing
// boundary and says so (exit 2, never an internal error).
TEST(Shadows, DegenerateSceneIsReportedNotAnsweredWrongly) {
  const Scene s = load("degenerate/grid_3x3.json");
  const Skeleton sk = compute_skeleton(s, Skeleton_options());
  View_classifier vc(s);
  try {
    const Shadow_result r = compute_shadows(s, sk, vc, Shadow_options());
    // If it does succeed, it must be right: compare with the classifier everywhere on a grid.
    std::mt19937 rng(7);
    for (std::size_t L = 0; L < r.layers.size(); ++L) {
      std::vector<std::pair<Rational, Rational>> pts;
      for (int i = 0; i < 500; ++i) pts.push_back(random_point(r.window, rng));
      const auto got = r.maps[L].labels_at(pts);
      for (int i = 0; i < 500; ++i) {
        const Label want = vc.classify_light(0, pts[i].first, pts[i].second);
        if (got[i] >= 0 && want != Label::penumbra_full) ASSERT_EQ(got[i], static_cast<int>(want));
      }
    }
  } catch (const Inconsistent_shadows& e) {
    EXPECT_TRUE(std::string(e.what()).find("classifier says") != std::string::npos ||
                std::string(e.what()).find("not in the arrangement") != std::string::npos)
        << e.what();
  }
}

// Degenerate scenes resolved at the ev level (ev_plane candidates, docs/skeleton.md "Degenerate
// configurations"): every check of the generic scenes, at 1500 random points per layer (exact
// maps and result.json against the classifier, both sides of every boundary, the second path).
TEST(ShadowsDegenerate, EvLevelScenesAgreeWithTheClassifier) {
  std::uint32_t seed = 40;
  for (const char* name : {"single_occluder.json", "boxes.json", "degenerate/point_umbra.json", "degenerate/segment_umbra.json",
                           "degenerate/flat_light_over_boxes.json", "degenerate/coplanar_light_face.json"}) {
    SCOPED_TRACE(name);
    const Scene s = load(name);
    check_all(s, name, 1500, seed++);
    // The full skeleton gives the same maps.
    auto full = compute(s, Skeleton_scope::full), part = compute(s);
    EXPECT_FALSE(part->skeleton.candidates.empty());
    std::mt19937 rng(seed++);
    for (std::size_t L = 0; L < full->result.maps.size(); ++L) {
      std::vector<std::pair<Rational, Rational>> pts;
      for (int i = 0; i < 500; ++i) pts.push_back(random_point(full->result.window, rng));
      EXPECT_EQ(full->result.maps[L].labels_at(pts), part->result.maps[L].labels_at(pts)) << "layer " << L;
    }
  }
}

// Degenerate scenes beyond the ev level (vee, eee configurations; some still skipped, the others
// resolved: two coplanar edge lines, ev samples in a face plane): answered (a refusal fails the
// test), and right at 1500 random points per layer, maps and result.json. packed_boxes.json was
// the tests' example of a refused scene until the rules window-plane and contact-fan-window; no
// scene is refused now (the refusal itself: Pipeline.AnIncompleteSkeletonIsRefusedNamingWhatItSkipped).
TEST(ShadowsDegenerate, ScenesBeyondTheEvLevelAgreeWithTheClassifier) {
  std::uint32_t seed = 60;
  for (const char* name : {"degenerate/grid_3x3.json", "degenerate/equal_heights.json", "degenerate/three_collinear.json",
                           "degenerate/slit.json", "degenerate/L_mesh.json", "degenerate/U_mesh.json",
                           "degenerate/roof_mesh.json", "joint_umbra.json", "crossing_planes.json", "high_occluder.json",
                           "triangle_light.json", "light_behind_light.json", "tilted_plane.json",
                           "degenerate/panel_under_light.json", "resting/lamp_on_edge.json",
                           "degenerate/coplanar_box_faces.json", "degenerate/edge_touching_boxes.json",
                           "degenerate/trace_parameter_at_infinity.json", "degenerate/packed_boxes.json"}) {
    SCOPED_TRACE(name);
    const Scene s = load(name);
    std::unique_ptr<Computed> c;
    try {
      c = compute(s, Skeleton_scope::shadows, 40);  // with the self-check, as penumbra shadows
    } catch (const Inconsistent_shadows& e) {
      ADD_FAILURE() << name << ": refused: " << e.what();
      continue;
    }
    std::mt19937 rng(seed++);
    check_exact_maps(*c, 1500, rng, name);
    check_json_regions(*c, 1500, rng, name);
  }
}

// Objects resting on the receiving plane (docs/shadows.md, "Resting objects"): their footprints
// are umbra for every light (the classifier's footprint rule, an independent computation), and
// the footprints' outlines are candidates of every light. Every check of the generic scenes at
// 1500 random points per layer; the full skeleton gives the same maps; the footprint's exact
// points (its vertices and the midpoints of its edges) are umbra in every map.
TEST(ShadowsResting, RestingObjectsAgreeWithTheClassifier) {
  std::uint32_t seed = 80;
  for (const char* name : {"degenerate/on_floor_face.json", "degenerate/on_floor_edge.json", "degenerate/on_floor_vertex.json",
                           "degenerate/two_lights_floor.json", "resting/cube_small_light.json", "resting/floor_lamp.json",
                           "resting/panel.json", "resting/triangle_on_vertex.json"}) {
    SCOPED_TRACE(name);
    const Scene s = load(name);
    ASSERT_FALSE(s.resting.empty());
    check_all(s, name, 1500, seed++);
    auto full = compute(s, Skeleton_scope::full), part = compute(s);
    std::size_t footprints = 0;
    for (const Candidate_curve& cc : part->skeleton.candidates) footprints += cc.kind == "footprint";
    EXPECT_GT(footprints, 0u);
    std::mt19937 rng(seed++);
    for (std::size_t L = 0; L < full->result.maps.size(); ++L) {
      std::vector<std::pair<Rational, Rational>> pts;
      for (int i = 0; i < 500; ++i) pts.push_back(random_point(full->result.window, rng));
      EXPECT_EQ(full->result.maps[L].labels_at(pts), part->result.maps[L].labels_at(pts)) << "layer " << L;
    }
    // Points of a face footprint's interior (the mean of its vertices) are umbra in every map.
    for (int o : s.resting) {
      std::vector<Point_3> on;
      for (const Point_3& p : s.objects[o].shape.vertices)
        if (p.z() == 0) on.push_back(p);
      if (on.size() < 3) continue;
      Rational x = 0, y = 0;
      for (const Point_3& p : on) x += p.x() / static_cast<int>(on.size()), y += p.y() / static_cast<int>(on.size());
      for (const Plane_arrangement& m : part->result.maps)
        EXPECT_EQ(m.labels_at({{x, y}})[0], static_cast<int>(Label::umbra)) << s.objects[o].name;
    }
  }
}

// Objects that touch (docs/classifier.md, the blocking rule): a segment is blocked by a touching
// object only when it meets its interior or crosses it (segment_blocked in the skeleton's
// free_span), so lines grazing a shared face or edge stay candidates. Every check of the
// generic scenes at 1500 random points per layer against the classifier (which never builds an
// arrangement), the full skeleton's maps equal to the shadows scope's. Stacks, walls, a table
// (touching and resting), a light resting on a box, polygons sharing a side or lying on a face.
TEST(ShadowsTouching, TouchingObjectsAgreeWithTheClassifier) {
  std::uint32_t seed = 100;
  for (const char* name : {"degenerate/corner_touch.json", "degenerate/edge_touch.json", "degenerate/light_touch.json",
                           "degenerate/stack.json", "degenerate/table.json", "degenerate/window_wall.json",
                           "touching/light_wall.json", "touching/squares_edge.json", "touching/table_raised.json",
                           "touching/triangle_on_face.json", "degenerate/L_mesh.json", "degenerate/U_mesh.json",
                           "degenerate/roof_mesh.json", "degenerate/chair.json"}) {
    SCOPED_TRACE(name);
    const Scene s = load(name);
    ASSERT_FALSE(s.contacts.empty());
    check_all(s, name, 1500, seed++);
    auto full = compute(s, Skeleton_scope::full), part = compute(s);
    std::mt19937 rng(seed++);
    for (std::size_t L = 0; L < full->result.maps.size(); ++L) {
      std::vector<std::pair<Rational, Rational>> pts;
      for (int i = 0; i < 500; ++i) pts.push_back(random_point(full->result.window, rng));
      EXPECT_EQ(full->result.maps[L].labels_at(pts), part->result.maps[L].labels_at(pts)) << "layer " << L;
    }
  }
}

// Scenes of boxes that the rules of 2026-12-22 resolved (each comment says which configuration
// bounds the shadow there and derives its labels): answered with the self-check, right at random
// points (maps and result.json), and at the hand-derived points beside the boundary that was
// missing, where the map, the classifier and the derivation must agree. Such a strip is too thin
// for random points to find: these points are what would fail without the rule.
TEST(ShadowsDegenerate, BoxScenesWithSlotsAndParallelEdgesHaveTheirHandDerivedLabels) {
  struct Expected {
    const char* x;
    const char* y;
    Label label;
  };
  struct Case {
    const char* name;
    const char* light;
    std::vector<Expected> points;
  };
  const std::vector<Case> cases{
      {"degenerate/fourth_edge_parallel.json", "L0",
       {{"301284/100000", "319984/100000", Label::umbra},
        {"1897/600", "318/100", Label::umbra},
        {"1903/600", "318/100", Label::penumbra}}},
      {"degenerate/contact_slot.json", "L0",
       {{"997/300", "4/5", Label::umbra}, {"1003/300", "4/5", Label::penumbra}}},
      {"degenerate/parallel_window.json", "L0", {{"46326/10000", "78351/100000", Label::penumbra}}},
  };
  std::uint32_t seed = 90;
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    const Scene s = load(k.name);
    std::unique_ptr<Computed> c;
    try {
      c = compute(s, Skeleton_scope::shadows, 40);  // with the self-check, as penumbra shadows
    } catch (const Inconsistent_shadows& e) {
      ADD_FAILURE() << k.name << ": refused: " << e.what();
      continue;
    }
    std::size_t layer = 0;
    while (layer < c->result.layers.size() && c->result.layers[layer].light != k.light) ++layer;
    ASSERT_LT(layer, c->result.layers.size()) << k.light;
    for (const Expected& e : k.points) {
      const Rational x = parse_rational(e.x), y = parse_rational(e.y);
      EXPECT_EQ(truth(*c, k.light, x, y), e.label) << "classifier at " << e.x << " " << e.y;
      EXPECT_EQ(c->result.maps[layer].labels_at({{x, y}})[0], static_cast<int>(e.label)) << "map at " << e.x << " " << e.y;
    }
    std::mt19937 rng(seed++);
    check_exact_maps(*c, 1500, rng, k.name);
    check_json_regions(*c, 1500, rng, k.name);
    // The full skeleton gives the same labels there.
    const auto full = compute(s, Skeleton_scope::full, 40);
    for (const Expected& e : k.points)
      EXPECT_EQ(full->result.maps[layer].labels_at({{parse_rational(e.x), parse_rational(e.y)}})[0], static_cast<int>(e.label))
          << "full skeleton, at " << e.x << " " << e.y;
  }
}

// The README's example (tests/data/single_occluder.json, exact answer in its comment): umbra
// the square max(|x|, |y|) <= 1, penumbra up to max(|x|, |y|) = 3, full light beyond; each
// boundary is the four sides of its square, with exact rational corners. Also with a window
// beyond the penumbra (once an internal error: a face sample on the missing boundary x = 3).
TEST(ShadowsDegenerate, SingleOccluderExactly) {
  const Scene s = load("single_occluder.json");
  for (bool own_window : {false, true}) {
    Skeleton_options so;
    so.scope = Skeleton_scope::shadows;
    const Skeleton sk = compute_skeleton(s, so);
    View_classifier vc(s);
    Shadow_options o;
    if (own_window) o.window = Window{Rational(-6), Rational(-6), Rational(6), Rational(6)};
    const Shadow_result r = compute_shadows(s, sk, vc, o);
    const Shadow_layer& l = r.layers.front();
    ASSERT_EQ(l.umbra_penumbra.size(), 4u);
    ASSERT_EQ(l.penumbra_full.size(), 4u);
    EXPECT_TRUE(l.umbra_full.empty());
    for (const auto* curves : {&l.umbra_penumbra, &l.penumbra_full}) {
      const Rational side = curves == &l.umbra_penumbra ? Rational(1) : Rational(3);
      for (const Shadow_boundary_curve& cv : *curves) {
        EXPECT_FALSE(cv.conic);
        for (const auto* e : {&cv.source, &cv.target}) {
          ASSERT_EQ((*e)[0].lo, (*e)[0].hi);
          ASSERT_EQ((*e)[1].lo, (*e)[1].hi);
          EXPECT_EQ(CGAL::abs(parse_rational((*e)[0].lo)), side);
          EXPECT_EQ(CGAL::abs(parse_rational((*e)[1].lo)), side);
        }
      }
    }
    const auto at = [&](const char* x, const char* y) {
      return r.maps.front().labels_at({{parse_rational(x), parse_rational(y)}})[0];
    };
    EXPECT_EQ(at("0", "0"), static_cast<int>(Label::umbra));
    EXPECT_EQ(at("99/100", "-99/100"), static_cast<int>(Label::umbra));
    EXPECT_EQ(at("101/100", "0"), static_cast<int>(Label::penumbra));
    EXPECT_EQ(at("-2", "299/100"), static_cast<int>(Label::penumbra));
    EXPECT_EQ(at("301/100", "0"), static_cast<int>(Label::full));
    EXPECT_EQ(at("0", "-7/2"), static_cast<int>(Label::full));
    EXPECT_EQ(at("3", "0"), -2) << "on the penumbra/full boundary";
  }
}

// Random scenes of the three families, one and two lights (k up to 10, p up to 16).
class Shadows_random : public ::testing::TestWithParam<std::tuple<Scene_family, int>> {};

TEST_P(Shadows_random, AgreeWithTheClassifier) {
  const auto [family, lights] = GetParam();
  const int configs[][3] = {{4, 8, 11}, {7, 12, 12}, {10, 16, 13}};
  for (const auto& cfg : configs) {
    const Scene s = generated(family, cfg[0], cfg[1], static_cast<std::uint64_t>(cfg[2] + 100 * lights), lights);
    check_all(s, s.source, 800, static_cast<std::uint32_t>(cfg[2]));
  }
}

INSTANTIATE_TEST_SUITE_P(Families, Shadows_random,
                         ::testing::Combine(::testing::Values(Scene_family::cube, Scene_family::slices, Scene_family::cone),
                                            ::testing::Values(1, 2)));

// One light of two (--light): its layer and "*" (which then equals it) only, and the labels are
// that light's, not the combined ones.
TEST(Shadows, OneLightOfTwo) {
  const Scene s = generated(Scene_family::cone, 6, 8, 21, 2);
  const Skeleton sk = compute_skeleton(s, Skeleton_options());
  View_classifier vc(s);
  Shadow_options o;
  o.light_rank = 1;
  const Shadow_result r = compute_shadows(s, sk, vc, o);
  ASSERT_EQ(r.layers.size(), 2u);
  EXPECT_EQ(r.layers[0].light, s.objects[s.light_indices()[1]].name);
  EXPECT_EQ(r.layers[1].light, "*");
  std::mt19937 rng(9);
  std::vector<std::pair<Rational, Rational>> pts;
  for (int i = 0; i < 1500; ++i) pts.push_back(random_point(r.window, rng));
  const auto a = r.maps[0].labels_at(pts), b = r.maps[1].labels_at(pts);
  int differs_from_combined = 0;
  for (int i = 0; i < 1500; ++i) {
    const Label want = vc.classify_light(1, pts[i].first, pts[i].second);
    if (want == Label::penumbra_full) continue;
    if (a[i] >= 0) ASSERT_EQ(a[i], static_cast<int>(want));
    if (b[i] >= 0) ASSERT_EQ(b[i], static_cast<int>(want));
    const Label combined = vc.classify(pts[i].first, pts[i].second).combined;
    if (a[i] >= 0 && combined != want) ++differs_from_combined;
  }
  EXPECT_GT(differs_from_combined, 0) << "the scene should tell one light from the combination";
  EXPECT_THROW(
      {
        Shadow_options bad;
        bad.light_rank = 2;
        compute_shadows(s, sk, vc, bad);
      },
      penumbra::Error);
}

// The per-face self-check (shadows.h, detail::verify_faces) against maps with a boundary
// deliberately removed. A correct map of a small degenerate scene (every boundary a segment
// with rational ends) is rebuilt from its kept edges as linear traces, once with all of them
// (both checks pass) and once without each edge in turn: the rebuilt map is labelled and
// filtered by the classifier like a light's map, so it misses that boundary piece, as a map
// does when the skeleton skips the configuration behind it. The 40 x 40 grid lets some of
// those wrong maps through; the per-face check must refuse at least one of those, and it may
// never refuse a correct map. Its cost stays within 6 points per edge (window sides included).
namespace {

std::optional<Rational> rational_of(const Exact_coordinate& e) {
  if (e.lo == e.hi) return parse_rational(e.lo);
  if (e.polynomial.size() == 2) return -parse_rational(e.polynomial[0]) / parse_rational(e.polynomial[1]);
  return std::nullopt;
}

struct Dropped_edge_counts {
  int edges = 0, wrong = 0, grid_caught = 0, faces_caught = 0, only_faces = 0;
};

// The window: the default one widened `widen` times about its centre (a coarser grid, as with
// `--window`: the grid's cells grow, the faces do not).
Dropped_edge_counts drop_each_edge(const std::string& name, int layer, int widen) {
  Dropped_edge_counts n;
  // "boxes K SEED" or "city K SEED": a generated scene (generate.h), else a file of tests/data.
  Scene s;
  if (name.rfind("boxes ", 0) == 0 || name.rfind("city ", 0) == 0) {
    std::istringstream is(name);
    std::string family;
    int k = 0, seed = 0;
    is >> family >> k >> seed;
    s = generate_scene(penumbra::testing::generator_options(family == "boxes" ? Scene_family::boxes : Scene_family::city, k, 4,
                                                            static_cast<std::uint64_t>(seed), 1));
  } else {
    s = load(name);
  }
  Computed computed;
  Computed* c = &computed;
  Skeleton_options so;
  so.scope = Skeleton_scope::shadows;
  c->skeleton = compute_skeleton(s, so);
  c->vc = std::make_unique<View_classifier>(s);
  Shadow_options o;
  o.verify_grid = 0;
  const Window d = default_window(*c->vc);
  const Rational cx = (d.x0 + d.x1) / 2, cy = (d.y0 + d.y1) / 2, hx = (d.x1 - d.x0) * widen / 2, hy = (d.y1 - d.y0) * widen / 2;
  o.window = Window{cx - hx, cy - hy, cx + hx, cy + hy};
  c->result = compute_shadows(s, c->skeleton, *c->vc, o);
  const Plane_arrangement& map = c->result.maps.at(layer);
  const Window& w = c->result.window;
  const auto truth_of = [&](const Rational& x, const Rational& y) { return truth(*c, c->result.layers.at(layer).light, x, y); };
  std::vector<Trace> traces;
  for (const Boundary_edge& e : map.edges(c->result.tolerance, true)) {
    const Curve_info& ci = map.curves().at(e.curve);
    const auto sx = rational_of(e.source[0]), sy = rational_of(e.source[1]);
    const auto tx = rational_of(e.target[0]), ty = rational_of(e.target[1]);
    if (!ci.linear || !sx || !sy || !tx || !ty) {
      ADD_FAILURE() << name << ": an edge that is not a segment with rational ends";
      return n;
    }
    Trace tr;
    tr.linear = true;
    tr.conic = ci.conic;
    tr.X.c[0] = *sx;
    tr.X.c[1] = *tx - *sx;
    tr.Y.c[0] = *sy;
    tr.Y.c[1] = *ty - *sy;
    tr.W.c[0] = Rational(1);
    tr.t0 = Rational(0);
    tr.t1 = Rational(1);
    traces.push_back(tr);
  }
  const auto rebuilt = [&](std::size_t without) {
    std::vector<Trace> kept;
    for (std::size_t i = 0; i < traces.size(); ++i)
      if (i != without) kept.push_back(traces[i]);
    Plane_arrangement m(w);
    m.insert_traces(kept);
    m.label_faces([&](const Rational& x, const Rational& y) {
      const Label l = truth_of(x, y);
      EXPECT_NE(l, Label::penumbra_full) << "a face sample on a boundary";
      return static_cast<int>(l);
    });
    m.remove_unlabelled_edges();
    return m;
  };
  const auto refuses = [](const auto& check) {
    try {
      check();
    } catch (const Inconsistent_shadows& e) {
      return true;
    }
    return false;
  };
  {
    const Plane_arrangement whole = rebuilt(traces.size());
    EXPECT_EQ(whole.edge_count(), map.edge_count()) << name;
    EXPECT_FALSE(refuses([&] { detail::verify_on_grid(whole, w, 40, "L", truth_of); })) << name;
    std::size_t points = 0;
    EXPECT_FALSE(refuses([&] { points = detail::verify_faces(whole, "L", truth_of); })) << name;
    EXPECT_GT(points, whole.edge_count()) << name;
    EXPECT_LE(points, 6 * whole.stats().edges) << name;  // stats().edges counts the window's sides
  }
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const Plane_arrangement m = rebuilt(i);
    ++n.edges;
    // The dropped edge separated two different labels: one of them now covers both sides, so
    // the map is wrong on an open set (the face beside the dropped edge that lost its label).
    EXPECT_LT(m.edge_count(), map.edge_count()) << name;
    ++n.wrong;
    const bool grid = refuses([&] { detail::verify_on_grid(m, w, 40, "L", truth_of); });
    const bool faces = refuses([&] { detail::verify_faces(m, "L", truth_of); });
    n.grid_caught += grid;
    n.faces_caught += faces;
    n.only_faces += faces && !grid;
  }
  return n;
}

}  // namespace

TEST(ShadowsSelfCheck, PerFaceCheckRefusesAMapWithABoundaryTheGridMisses) {
  // A generated boxes scene (k = 4, seed 2: 42 kept edges in the light's map) in a window 30
  // times the default one: the grid's cells are then wider than many of its faces, as with a
  // wide `--window`. On 2026-12-22: the grid refused 23 of the 42 damaged maps, the per-face
  // check all 42.
  const Dropped_edge_counts n = drop_each_edge("boxes 4 2", 0, 30);
  std::cout << n.edges << " edges dropped one at a time: " << n.wrong << " wrong maps, the grid refuses " << n.grid_caught
            << ", the per-face check " << n.faces_caught << ", only the per-face check " << n.only_faces << "\n";
  EXPECT_GT(n.edges, 10);
  EXPECT_GT(n.only_faces, 0) << "no wrong map that the grid accepts and the per-face check refuses";
  EXPECT_GE(n.faces_caught, n.grid_caught);
}
