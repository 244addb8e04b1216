// The exact classifier: labels at points whose answer is known by hand (including points exactly
// on boundaries), and agreement with the independent brute-force oracle.
#include "penumbra/io.h"
#include "penumbra/shadows.h"
#include "penumbra/view.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <tuple>

using namespace penumbra;
using penumbra::testing::brute_force;
using penumbra::testing::consistent;
using penumbra::testing::load;

namespace {
Label at(const View_classifier& vc, const char* x, const char* y, int light_rank = 0) {
  return vc.classify_light(light_rank, parse_rational(x), parse_rational(y));
}
Label combined(const View_classifier& vc, const char* x, const char* y) {
  return vc.classify(parse_rational(x), parse_rational(y)).combined;
}
}  // namespace

TEST(View, SingleOccluderUnderSquareLight) {
  // single_occluder.json: umbra |x|,|y| <= 1, penumbra up to max(|x|,|y|) = 3, full beyond.
  const Scene s = load("single_occluder.json");
  const View_classifier vc(s);
  EXPECT_EQ(at(vc, "0", "0"), Label::umbra);
  EXPECT_EQ(at(vc, "0.999", "-0.5"), Label::umbra);
  EXPECT_EQ(at(vc, "1", "0"), Label::umbra);  // exactly on the umbra boundary: the umbra is closed
  EXPECT_EQ(at(vc, "1", "1"), Label::umbra);
  EXPECT_EQ(at(vc, "1.001", "0"), Label::penumbra);
  EXPECT_EQ(at(vc, "-2", "2"), Label::penumbra);
  EXPECT_EQ(at(vc, "2.999", "0"), Label::penumbra);
  EXPECT_EQ(at(vc, "3", "0"), Label::penumbra_full);  // exactly on the penumbra/full boundary
  EXPECT_EQ(at(vc, "-3", "2"), Label::penumbra_full);
  EXPECT_EQ(at(vc, "3", "3"), Label::penumbra_full);  // corner contact
  EXPECT_EQ(at(vc, "3.001", "0"), Label::full);
  EXPECT_EQ(at(vc, "0", "-3.0000001"), Label::full);
  EXPECT_EQ(at(vc, "1/3", "-2/7"), Label::umbra);
  EXPECT_EQ(at(vc, "100", "100"), Label::full);
}

TEST(View, GeneralReceivingPlaneGivesTheSameLabels) {
  const Scene a = load("single_occluder.json");
  const Scene b = load("tilted_plane.json");
  const View_classifier va(a), vb(b);
  for (const char* x : {"0", "1", "1.5", "3", "3.5", "-2.25"})
    for (const char* y : {"0", "-1", "2.5", "3"}) EXPECT_EQ(at(va, x, y), at(vb, x, y)) << x << " " << y;
}

TEST(View, JointUmbraThatNeitherOccluderCastsAlone) {
  const Scene s = load("joint_umbra.json");
  const View_classifier vc(s);
  EXPECT_EQ(at(vc, "0", "0"), Label::umbra);
  // Remove one occluder at a time: the origin is in the penumbra of each alone.
  for (const char* keep : {"O1", "O2"}) {
    Scene t = s;
    t.objects.erase(t.objects.begin() + t.find(keep == std::string("O1") ? "O2" : "O1"));
    const View_classifier one(t);
    EXPECT_EQ(at(one, "0", "0"), Label::penumbra) << "only " << keep;
  }
}

TEST(View, FlatTriangleLight) {
  const Scene s = load("triangle_light.json");
  const View_classifier vc(s);
  EXPECT_EQ(at(vc, "0", "0"), Label::umbra);
  EXPECT_EQ(at(vc, "1", "1"), Label::umbra);
  EXPECT_EQ(at(vc, "3", "3"), Label::penumbra);
  EXPECT_EQ(at(vc, "10", "10"), Label::full);
  // Umbra iff q + T lies in 2 occ: x >= -4, y >= -4, x + y + 4 <= 8, i.e. x + y <= 4 here.
  EXPECT_EQ(at(vc, "2", "2"), Label::umbra);
  EXPECT_EQ(at(vc, "2", "2.001"), Label::penumbra);
}

TEST(View, LightHiddenBehindAnotherLight) {
  const Scene s = load("light_behind_light.json");
  const View_classifier vc(s);
  ASSERT_EQ(vc.lights().size(), 2u);
  const Classification c = vc.classify(0, 0);
  EXPECT_EQ(c.per_light[0], Label::full);   // L1 sees nothing in front of it
  EXPECT_EQ(c.per_light[1], Label::umbra);  // L2 is hidden by L1
  EXPECT_EQ(c.combined, Label::penumbra);
  const Classification far = vc.classify(40, 0);
  EXPECT_EQ(far.per_light[0], Label::full);
  EXPECT_EQ(far.per_light[1], Label::full);
  EXPECT_EQ(far.combined, Label::full);
}

TEST(View, OccluderHigherThanTheLightCastsAShadowReachingFarAway) {
  const Scene s = load("high_occluder.json");
  const View_classifier vc(s);
  EXPECT_EQ(at(vc, "2", "0"), Label::full);
  EXPECT_EQ(at(vc, "2.999", "0"), Label::full);
  EXPECT_EQ(at(vc, "3", "0"), Label::penumbra_full);
  EXPECT_EQ(at(vc, "3.001", "0"), Label::penumbra);
  EXPECT_EQ(at(vc, "1000", "0"), Label::penumbra);
  EXPECT_EQ(at(vc, "1000000000", "3"), Label::penumbra);
  EXPECT_EQ(at(vc, "-5", "0"), Label::full);
}

TEST(View, SolidBoxes) {
  const Scene s = load("boxes.json");
  const View_classifier vc(s);
  EXPECT_EQ(at(vc, "0", "0"), Label::umbra);
  EXPECT_EQ(at(vc, "50", "0"), Label::full);
}

// Two light vertices with the same x and z project with the same x from every plane point: the
// interval filter orders such twins exactly, so no query needs the rational rerun (with a plain
// interval sort, every query whose view contains the light did). The labels themselves are
// checked against brute force in ViewBrute (same scene).
TEST(View, TwinVerticesDoNotForceTheExactFallback) {
  const Scene s = load("twin_vertices.json");
  const View_classifier vc(s);
  int near = 0;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      // Odd numerators over 16: off the integer boundaries of the boxes' shadows.
      const Rational x(2 * i + 1, 16), y(2 * j + 1, 16);
      if (vc.classify_light(0, x, y) != Label::full) ++near;
    }
  EXPECT_GT(near, 100);  // the queries did meet the occluder
  EXPECT_EQ(vc.exact_fallbacks(), 0u);
}

TEST(View, CombineLabels) {
  using L = Label;
  EXPECT_EQ(combine_labels({L::umbra, L::umbra}), L::umbra);
  EXPECT_EQ(combine_labels({L::full, L::full}), L::full);
  EXPECT_EQ(combine_labels({L::full, L::penumbra_full}), L::penumbra_full);
  EXPECT_EQ(combine_labels({L::umbra, L::full}), L::penumbra);
  EXPECT_EQ(combine_labels({L::penumbra, L::full}), L::penumbra);
}

// The classifier against brute force on every test scene, at many exact points.
class ViewBrute : public ::testing::TestWithParam<const char*> {};

TEST_P(ViewBrute, AgreesWithBruteForce) {
  const Scene s = load(GetParam());
  const View_classifier vc(s);
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> coord(-4000, 4000);
  int conclusive = 0, penumbra_checked = 0;
  for (int k = 0; k < 300; ++k) {
    // Odd numerators over 800: never exactly on the integer boundaries of the hand-made scenes.
    const Rational x(2 * coord(rng) + 1, 800), y(2 * coord(rng) + 1, 800);
    for (std::size_t li = 0; li < vc.lights().size(); ++li) {
      const Label l = vc.classify_light(static_cast<int>(li), x, y);
      const auto b = brute_force(s, vc.lights()[li], x, y, 60, rng);
      ASSERT_TRUE(consistent(l, b)) << GetParam() << " at (" << x << ", " << y << "): " << label_name(l) << " but "
                                    << b.blocked << "/" << b.meets << "/" << b.samples
                                    << " sample segments blocked/meeting an object/in all";
      if (penumbra::testing::both_witnesses(b)) {
        ++conclusive;
        if (l == Label::penumbra) ++penumbra_checked;
      }
    }
  }
  // The brute force must have been conclusive (both blocked and free samples) somewhere.
  EXPECT_GT(conclusive, 5) << GetParam();
  EXPECT_EQ(penumbra_checked, conclusive) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Scenes, ViewBrute,
                         ::testing::Values("single_occluder.json", "joint_umbra.json", "triangle_light.json",
                                           "light_behind_light.json", "high_occluder.json", "four_triangles.json",
                                           "boxes.json", "mesh_scene.json", "twin_vertices.json"));

// Touching objects (the blocking rule, docs/classifier.md): the same brute force, which tests
// segments against interiors (blocked) and closed objects (meets) separately.
INSTANTIATE_TEST_SUITE_P(Touching, ViewBrute,
                         ::testing::Values("degenerate/stack.json", "degenerate/edge_touch.json",
                                           "degenerate/corner_touch.json", "degenerate/window_wall.json",
                                           "degenerate/light_touch.json", "touching/squares_edge.json",
                                           "touching/table_raised.json", "touching/triangle_on_face.json",
                                           "touching/light_wall.json"));

// Objects resting on the plane (the footprint rule and the homogeneous projection,
// docs/classifier.md): the same brute force, which makes every point of a footprint umbra
// (test_support.h), at points of a window around each scene's shadows, so that the penumbra (thin
// next to objects standing on the floor) is met often enough to be checked.
struct Resting_case {
  const char* file;
  int x0, y0, x1, y1;  // the window
};
void PrintTo(const Resting_case& c, std::ostream* os) { *os << c.file; }
class ViewBruteResting : public ::testing::TestWithParam<Resting_case> {};

TEST_P(ViewBruteResting, AgreesWithBruteForce) {
  const Resting_case rc = GetParam();
  const Scene s = load(rc.file);
  const View_classifier vc(s);
  std::mt19937 rng(4242);
  std::uniform_int_distribution<int> u(0, 100000);
  int conclusive = 0, penumbra_checked = 0, footprint = 0, one_sided = 0, suspicious = 0;
  for (int k = 0; k < 400; ++k) {
    // Odd numerators over 200002: off the short rationals of the boundaries.
    const Rational x = rc.x0 + (rc.x1 - rc.x0) * Rational(2 * u(rng) + 1, 200002);
    const Rational y = rc.y0 + (rc.y1 - rc.y0) * Rational(2 * u(rng) + 1, 200002);
    for (std::size_t li = 0; li < vc.lights().size(); ++li) {
      const Label l = vc.classify_light(static_cast<int>(li), x, y);
      const auto b = brute_force(s, vc.lights()[li], x, y, 60, rng);
      ASSERT_TRUE(consistent(l, b)) << rc.file << " at (" << x << ", " << y << "): " << label_name(l) << " but "
                                    << (b.footprint ? "in a footprint, " : "") << b.blocked << "/" << b.meets << "/"
                                    << b.samples << " sample segments blocked/meeting an object/in all";
      if (b.footprint) ++footprint;
      if (penumbra::testing::both_witnesses(b)) {
        ++conclusive;
        if (l == Label::penumbra) ++penumbra_checked;
      }
      // Not a proof either way, but a classifier that loses part of a front (say a cone clipped
      // too tightly) turns umbra into penumbra where every sample is blocked, or full into
      // penumbra where none meets anything: such points, still one-sided with 1500 samples,
      // must stay rare (they lie next to a boundary, where a hidden or seen sliver escapes the
      // samples). Measured: at most 2 per scene here; with the clipping triangle shrunk into the
      // light's image by 2 % of its size, 11 to 99.
      const auto one_sided_result = [](const penumbra::testing::Brute_result& r) {
        return !r.footprint && r.samples > 0 && (r.blocked == r.samples || r.meets == 0);
      };
      if (one_sided_result(b)) {
        ++one_sided;
        // A second look with many more samples before counting it.
        if (l == Label::penumbra && one_sided_result(brute_force(s, vc.lights()[li], x, y, 1500, rng))) ++suspicious;
      }
    }
  }
  EXPECT_LE(suspicious, std::max(3, one_sided / 50)) << rc.file << ": " << suspicious << " of " << one_sided;
  // Exact points of every footprint (segments and points have no area to sample): its vertices
  // and the midpoints of their pairs (on an edge of the footprint or inside it).
  for (const Scene_object& o : s.objects) {
    std::vector<Point_3> on;
    for (const Point_3& p : o.shape.vertices)
      if (p.z() == 0) on.push_back(p);
    for (std::size_t i = 0; i < on.size(); ++i)
      for (std::size_t j = i; j < on.size(); ++j) {
        const Rational x = (on[i].x() + on[j].x()) / 2, y = (on[i].y() + on[j].y()) / 2;
        for (std::size_t li = 0; li < vc.lights().size(); ++li) {
          const Label l = vc.classify_light(static_cast<int>(li), x, y);
          const auto b = brute_force(s, vc.lights()[li], x, y, 60, rng);
          EXPECT_TRUE(b.footprint) << rc.file << " at (" << x << ", " << y << ")";
          EXPECT_TRUE(consistent(l, b)) << rc.file << " at (" << x << ", " << y << "): " << label_name(l);
          ++footprint;
        }
      }
  }
  EXPECT_GT(conclusive, 10) << rc.file;
  EXPECT_GT(footprint, 0) << rc.file;
  EXPECT_EQ(penumbra_checked, conclusive) << rc.file;
}

INSTANTIATE_TEST_SUITE_P(
    Resting, ViewBruteResting,
    ::testing::Values(Resting_case{"degenerate/on_floor_face.json", -2, -2, 2, 2},
                      Resting_case{"degenerate/on_floor_edge.json", -2, -2, 2, 2},
                      Resting_case{"degenerate/on_floor_vertex.json", -2, -2, 2, 2},
                      Resting_case{"degenerate/two_lights_floor.json", -7, -5, 7, 6},
                      Resting_case{"degenerate/table.json", -4, -4, 4, 4},
                      Resting_case{"degenerate/coplanar_lights.json", -8, -8, 12, 10},
                      Resting_case{"resting/cube_small_light.json", -1, -1, 2, 2},
                      Resting_case{"resting/floor_lamp.json", -7, -7, 8, 13},
                      Resting_case{"resting/lamp_on_edge.json", -4, -4, 7, 6},
                      Resting_case{"resting/panel.json", -3, -3, 3, 2},
                      Resting_case{"resting/triangle_on_vertex.json", -1, -1, 2, 2}));

// Labels known by construction (each scene's comment derives them).
TEST(ViewResting, LabelsKnownByConstruction) {
  using L = Label;
  const auto check = [](const char* file, const std::vector<std::tuple<const char*, const char*, L>>& cases) {
    const Scene s = load(file);
    const View_classifier vc(s);
    for (const auto& [x, y, want] : cases)
      EXPECT_EQ(at(vc, x, y), want) << file << " at (" << x << ", " << y << "): " << label_name(at(vc, x, y));
  };
  check("resting/cube_small_light.json",
        {{"1/2", "1/2", L::umbra}, {"1", "1/2", L::umbra}, {"0", "0", L::umbra}, {"1", "1", L::umbra},
         {"101/100", "1/2", L::full}, {"-1/100", "1/2", L::umbra}, {"-1/2", "1/2", L::umbra},
         {"-5/9", "1/2", L::umbra}, {"-3/5", "1/2", L::penumbra}, {"-2/3", "1/2", L::penumbra_full},
         {"-1", "1/2", L::full}, {"1/2", "-1/100", L::penumbra}, {"20", "20", L::full}});
  check("resting/floor_lamp.json",
        {{"1/2", "1/2", L::umbra}, {"1", "1/2", L::umbra}, {"-1/2", "1/2", L::full}, {"3/2", "1/2", L::full},
         {"4", "0", L::umbra}, {"4", "20", L::full}, {"4", "11", L::penumbra}, {"-5", "1/2", L::penumbra}});
  check("resting/panel.json",
        {{"0", "0", L::umbra}, {"1/2", "0", L::umbra}, {"1", "0", L::umbra}, {"2", "0", L::full},
         {"0", "1/2", L::full}, {"0", "-1/2", L::umbra}, {"0", "-1", L::penumbra}, {"0", "-3", L::full}});
  check("resting/lamp_on_edge.json",
        {{"0", "0", L::umbra}, {"0", "1/2", L::umbra}, {"1/2", "0", L::full}, {"-3", "0", L::umbra},
         {"-3", "5", L::full}, {"5", "0", L::penumbra}});
  check("resting/triangle_on_vertex.json", {{"0", "0", L::umbra}, {"30", "30", L::full}});
  // The footprints of degenerate/: a face, a segment (one-dimensional umbra), a point.
  check("degenerate/on_floor_face.json", {{"1", "1", L::umbra}, {"0", "-1", L::umbra}, {"1/3", "1/7", L::umbra}});
  check("degenerate/on_floor_edge.json", {{"0", "1", L::umbra}, {"0", "-1/3", L::umbra}, {"30", "0", L::full}});
  check("degenerate/on_floor_vertex.json", {{"0", "0", L::umbra}, {"30", "0", L::full}});
  {
    // Every light is umbra at a footprint point, and the combined label too.
    const Scene s = load("degenerate/two_lights_floor.json");
    const View_classifier vc(s);
    for (const auto& [x, y] : std::vector<std::pair<const char*, const char*>>{{"-1", "0"}, {"0", "0"}, {"4", "-5/2"}, {"-4", "3"}}) {
      const Classification c = vc.classify(parse_rational(x), parse_rational(y));
      EXPECT_EQ(c.combined, L::umbra) << x << " " << y;
      for (const L l : c.per_light) EXPECT_EQ(l, L::umbra) << x << " " << y;
    }
    EXPECT_EQ(combined(vc, "50", "50"), L::full);
  }
  {
    // A table (touching and resting): below the top every segment to the light is hidden; the legs'
    // footprints are umbra; far away full.
    const Scene s = load("degenerate/table.json");
    const View_classifier vc(s);
    EXPECT_EQ(at(vc, "0", "0"), L::umbra);
    EXPECT_EQ(at(vc, "-7/4", "-7/4"), L::umbra);
    EXPECT_EQ(at(vc, "2", "2"), L::umbra);
    EXPECT_EQ(at(vc, "40", "0"), L::full);
  }
}

// The interval filter decides most queries near resting objects (the exact rerun stays rare), and
// both paths agree (the filter can only throw; its answers are the rational ones).
// (Points on the plane are drawn with an exact coordinate in the chart of a resting light, and the
// fronts are clipped to a triangle, not a box: both avoid structural zeros the filter could not
// decide; view_detail.h.)
TEST(ViewResting, IntervalFilterDecidesMostQueries) {
  for (const char* file : {"resting/floor_lamp.json", "resting/cube_small_light.json", "resting/panel.json"}) {
    const Scene s = load(file);
    const View_classifier vc(s);
    int n = 0;
    for (int i = -30; i <= 30; ++i)
      for (int j = -30; j <= 30; ++j) {
        const Rational x(2 * i + 1, 8), y(2 * j + 1, 8);
        if (vc.classify_light(0, x, y) != Label::full) ++n;
      }
    EXPECT_GT(n, 20) << file;
    EXPECT_LT(vc.exact_fallbacks(), static_cast<std::uint64_t>(n / 5)) << file << ": " << n << " queries not full";
  }
}

// default_window spans every vertex, so the footprints too.
TEST(ViewResting, DefaultWindowContainsTheFootprints) {
  for (const char* file : {"degenerate/table.json", "resting/floor_lamp.json", "degenerate/two_lights_floor.json"}) {
    const Scene s = load(file);
    const View_classifier vc(s);
    const Window w = default_window(vc);
    for (const Scene_object& o : s.objects)
      for (const Point_3& p : o.shape.vertices)
        if (p.z() == 0) EXPECT_TRUE(w.contains(p.x(), p.y())) << file << " " << o.name;
  }
}

// The default window frames the occluders and their shadows, not a far light's own position
// (tests/data/far_sun.json: the sun is 1.4e6 away, the shadow about 5 units from the occluder),
// and says what it leaves out; with lights only, it frames the lights.
TEST(DefaultWindow, FramesTheShadowsNotAFarLight) {
  const Scene s = load("far_sun.json");
  const View_classifier vc(s);
  std::vector<std::string> notes;
  const Window w = default_window(vc, &notes);
  EXPECT_LT(CGAL::to_double(w.x1 - w.x0), 50) << "the window spans the far light";
  EXPECT_LT(CGAL::to_double(w.y1 - w.y0), 50);
  for (const Point_3& p : s.objects[1].shape.vertices) EXPECT_TRUE(w.contains(p.x(), p.y()));
  for (const Point_3& p : s.objects[0].shape.vertices) EXPECT_FALSE(w.contains(p.x(), p.y()));
  // The shadow of the occluder's centroid (derived in the scene's comment) is umbra and framed.
  const Point_3 c(1, Rational(4, 3), Rational(11, 2)), l(Rational(3000002, 3), Rational(2, 3), Rational(3000014, 3));
  const Rational t = c.z() / (l.z() - c.z());
  const Rational sx = c.x() - t * (l.x() - c.x()), sy = c.y() - t * (l.y() - c.y());
  EXPECT_TRUE(w.contains(sx, sy));
  EXPECT_EQ(vc.classify_light(0, sx, sy), Label::umbra);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("light 'sun' lies (partly) outside it"), std::string::npos) << notes[0];
  // Without the occluder, the window frames the light.
  Scene alone = s;
  alone.objects.pop_back();
  const View_classifier va(alone);
  const Window wa = default_window(va);
  for (const Point_3& p : alone.objects[0].shape.vertices) EXPECT_TRUE(wa.contains(p.x(), p.y()));
}

// What is seen of a light past a resting occluder, and the refusals for a resting light.
TEST(ViewResting, LightViewAndVisiblePieces) {
  {
    const Scene s = load("resting/cube_small_light.json");
    const View_classifier vc(s);
    // At a footprint point nothing of the light reaches q.
    const auto lv = vc.light_view(0, Rational(1, 2), Rational(1, 2));
    EXPECT_EQ(lv.label, Label::umbra);
    EXPECT_TRUE(lv.light.empty());
    EXPECT_TRUE(vc.visible_pieces(0, Rational(1, 2), Rational(1, 2)).pieces.empty());
    // Beside the cube (penumbra): the visible part has area, smaller than the light's image; the
    // cube's clipped image is one front.
    const auto pv = vc.light_view(0, Rational(1, 2), Rational(-1, 100));
    EXPECT_EQ(pv.label, Label::penumbra);
    ASSERT_EQ(pv.fronts.size(), 1u);
    const auto vp = vc.visible_pieces(0, Rational(1, 2), Rational(-1, 100), View_classifier::Tier::exact);
    const auto area = [](const std::vector<View_classifier::Image_point>& r) {
      Rational a = 0;
      for (std::size_t i = 0; i < r.size(); ++i) {
        const auto& p = r[i];
        const auto& q = r[(i + 1) % r.size()];
        a += p[0] * q[1] - p[1] * q[0];
      }
      return a / 2;
    };
    Rational seen = 0;
    for (const auto& pc : vp.pieces) seen += area(pc);
    // By hand: the light's image is [9/20, 11/20] x [1/1000, 101/1000] (s = (lx - 1/2) / 10,
    // t = (ly + 1/100) / 10); the cube's image point (s, t) needs some z in (0, 1] with
    // x = 1/2 + s z in [0, 1] and y = t z - 1/100 in [0, 1]: it covers t >= max(1/100, s/50). The
    // rest has area 9/20000 (s <= 1/2) + 19/40000 (s >= 1/2).
    EXPECT_EQ(seen, Rational(37, 40000));
    EXPECT_EQ(area(pv.light), Rational(1, 100));
    // The filtered tiers find the same pieces.
    const auto vd = vc.visible_pieces(0, Rational(1, 2), Rational(-1, 100));
    EXPECT_EQ(vd.exact ? vd.pieces.size() : vd.fine ? vd.fine_boxes.size() : vd.boxes.size(), vp.pieces.size());
    const auto vf = vc.visible_pieces(0, Rational(1, 2), Rational(-1, 100), View_classifier::Tier::mpfi);
    EXPECT_EQ(vf.exact ? vf.pieces.size() : vf.fine_boxes.size(), vp.pieces.size());
  }
  {
    const Scene s = load("resting/floor_lamp.json");
    const View_classifier vc(s);
    try {
      vc.light_view(0, Rational(-1, 2), Rational(1, 2));
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), Error_kind::not_supported);
      EXPECT_NE(std::string(e.what()).find("rests on the receiving plane"), std::string::npos) << e.what();
    }
    EXPECT_THROW(vc.visible_pieces(0, Rational(-1, 2), Rational(1, 2)), Error);
  }
}

// Labels known by construction (each scene's comment says why).
TEST(ViewTouching, LabelsKnownByConstruction) {
  {
    const Scene s = load("touching/squares_edge.json");
    const View_classifier vc(s);
    // Behind the common side of two touching squares: umbra (measure-zero slit), not penumbra
    // as for the perturbed, disjoint squares of degenerate/slit.json.
    EXPECT_EQ(vc.classify_light(0, 0, 0), Label::umbra);
    EXPECT_EQ(vc.classify_light(0, Rational(1, 2), 0), Label::umbra);
    EXPECT_EQ(vc.classify_light(0, 10, 0), Label::full);
    const Scene slit = load("degenerate/slit.json");
    EXPECT_EQ(View_classifier(slit).classify_light(0, 0, 0), Label::penumbra);
  }
  {
    const Scene s = load("touching/table_raised.json");
    EXPECT_EQ(View_classifier(s).classify_light(0, 0, 0), Label::umbra);
  }
  {
    // The light box rests on box a, wider than it: from below its centre only the bottom face
    // faces q, and it lies on a's top: umbra. Far to the side (20, 0) the side face x = 1 is
    // seen above a near its top, hidden near its bottom: penumbra.
    const Scene s = load("degenerate/light_touch.json");
    const View_classifier vc(s);
    EXPECT_EQ(vc.classify_light(0, 0, 0), Label::umbra);
    EXPECT_EQ(vc.classify_light(0, 20, 0), Label::penumbra);
  }
  {
    // A light set against a wall: the line x = 0 (the weakly separating plane's trace) is the
    // penumbra/full boundary, and its points are penumbra/full.
    const Scene s = load("touching/light_wall.json");
    const View_classifier vc(s);
    EXPECT_EQ(vc.classify_light(0, Rational(1, 2), 0), Label::full);
    EXPECT_EQ(vc.classify_light(0, 0, 0), Label::penumbra_full);
    EXPECT_EQ(vc.classify_light(0, 0, Rational(1, 3)), Label::penumbra_full);
    EXPECT_EQ(vc.classify_light(0, Rational(-1, 2), 0), Label::penumbra);
  }
}

// The classifier against brute force on random scenes of the three families, one and two lights.
#include "penumbra/generate.h"

TEST(ViewBruteGenerated, AllFamiliesOneAndTwoLights) {
  std::mt19937 rng(777);
  int conclusive = 0, checked = 0;
  for (const char* fam : {"cube", "slices", "cone"})
    for (int lights = 1; lights <= 2; ++lights)
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        Generator_options g;
        g.family = parse_family(fam);
        g.k = 5;
        g.p = 7;
        g.seed = seed;
        g.lights = lights;
        const Generated_scene gs = generate_scene_with_centres(g);
        const View_classifier vc(gs.scene);
        // Points in the square spanned by the centres, widened (where the shadows are).
        std::uniform_int_distribution<int> coord(-12000, 12000);
        for (int k = 0; k < 40; ++k) {
          const Rational x(2 * coord(rng) + 1, 1000), y(2 * coord(rng) + 1, 1000);
          const Classification c = vc.classify(x, y);
          for (std::size_t li = 0; li < vc.lights().size(); ++li) {
            const auto b = brute_force(gs.scene, vc.lights()[li], x, y, 30, rng);
            ++checked;
            ASSERT_TRUE(consistent(c.per_light[li], b))
                << fam << " seed " << seed << " lights " << lights << " at (" << x << ", " << y
                << "): " << label_name(c.per_light[li]) << " but " << b.blocked << "/" << b.meets << "/" << b.samples
                << " blocked/meeting/in all";
            if (penumbra::testing::both_witnesses(b)) {
              ++conclusive;
              EXPECT_EQ(c.per_light[li], Label::penumbra);
            }
          }
        }
      }
  EXPECT_GT(conclusive, 50) << "of " << checked;
  std::cout << conclusive << " conclusive brute-force checks of " << checked << "\n";
}
