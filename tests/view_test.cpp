// The exact classifier: labels at points whose answer is known by hand (including points exactly
// on boundaries), and agreement with the independent brute-force oracle.
#include "penumbra/io.h"
#include "penumbra/view.h"
#include "test_support.h"

#include <gtest/gtest.h>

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
