// The second path to the penumbra/full-light boundary: the union of the per-occluder
// not-fully-lit regions, against hand-computed areas, the point classifier (inside the union its
// projection test runs) and the brute force (outside it).
#include "penumbra/generate.h"
#include "penumbra/regions.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace penumbra;

namespace {
Rational area(const Region_set& r) {
  std::vector<Region_set::Polygon_with_holes_2> pwh;
  r.polygons_with_holes(std::back_inserter(pwh));
  Rational a = 0;
  for (const auto& p : pwh) {
    a += p.outer_boundary().area();
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) a += h->area();  // holes are clockwise
  }
  return a;
}

// Random generic points of the window: label full exactly outside the region.
void agree(const Scene& s, const Window& w, const std::string& what, int points, std::mt19937& rng) {
  const View_classifier vc(s);
  int inside = 0, outside = 0;  // over all lights (a light may have nothing in front of it)
  for (int l = 0; l < static_cast<int>(vc.lights().size()); ++l) {
    const Region_set r = not_fully_lit(vc, l, w);
    std::uniform_int_distribution<int> u(0, 100000);
    for (int k = 0; k < points; ++k) {
      const Rational x = w.x0 + (w.x1 - w.x0) * Rational(2 * u(rng) + 1, 200002);
      const Rational y = w.y0 + (w.y1 - w.y0) * Rational(2 * u(rng) + 1, 200002);
      const Label lab = vc.classify_light(l, x, y);
      const auto side = r.oriented_side(Kernel::Point_2(x, y));
      if (side == CGAL::ON_ORIENTED_BOUNDARY) {
        EXPECT_EQ(lab, Label::penumbra_full) << what;
        continue;
      }
      const bool in = side == CGAL::ON_POSITIVE_SIDE;
      (in ? inside : outside)++;
      EXPECT_EQ(lab == Label::full, !in) << what << " light " << l << " at (" << x << ", " << y << "): " << label_name(lab);
      // Outside the union the classifier's filter answers from the same regions; the brute force
      // (exact segments to sample points of the light) checks those answers independently.
      if (!in && k % 3 == 0) {
        const auto b = penumbra::testing::brute_force(s, vc.lights()[l], x, y, 24, rng);
        EXPECT_EQ(b.meets, 0) << what << " light " << l << " at (" << x << ", " << y << ")";
      }
    }
  }
  EXPECT_GT(inside, 0) << what;
  EXPECT_GT(outside, 0) << what;
}
}  // namespace

TEST(Regions, SingleOccluderNotFullyLitIsTheSquareOfSide6) {
  // single_occluder.json: not fully lit exactly where max(|x|, |y|) <= 3.
  const Scene s = penumbra::testing::load("single_occluder.json");
  const View_classifier vc(s);
  const Region_set r = not_fully_lit(vc, 0, {-5, -5, 5, 5});
  EXPECT_EQ(area(r), Rational(36));
  EXPECT_EQ(r.oriented_side(Kernel::Point_2(3, 0)), CGAL::ON_ORIENTED_BOUNDARY);
  EXPECT_EQ(r.oriented_side(Kernel::Point_2(Rational(29, 10), 0)), CGAL::ON_POSITIVE_SIDE);
  // The window clips: a window inside the region is covered entirely.
  EXPECT_EQ(area(not_fully_lit(vc, 0, {-1, -1, 1, 1})), Rational(4));
}

TEST(Regions, AgreesWithTheClassifierOnHandMadeScenes) {
  std::mt19937 rng(5);
  for (const char* name : {"single_occluder.json", "joint_umbra.json", "triangle_light.json", "light_behind_light.json",
                           "high_occluder.json", "four_triangles.json", "boxes.json", "light_between.json"})
    agree(penumbra::testing::load(name), {-12, -12, 12, 12}, name, 300, rng);
}

TEST(Regions, AgreesWithTheClassifierOnRandomScenes) {
  std::mt19937 rng(6);
  for (const char* fam : {"cube", "slices", "cone"})
    for (int lights = 1; lights <= 2; ++lights) {
      Generator_options g;
      g.family = parse_family(fam);
      g.k = 8;
      g.p = 10;
      g.seed = 3;
      g.lights = lights;
      agree(generate_scene(g), {-10, -10, 20, 20}, std::string(fam) + " lights " + std::to_string(lights), 200, rng);
    }
}
