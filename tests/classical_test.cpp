// The classical skeleton's face-node count (src/skeleton_classical.cpp: FvE, FEE, FF) against an
// independent brute force (tests/classical_brute.h: every feature tuple, half-space chords, no
// filters), on the hand-counted scene, generated scenes of the three families and random scenes
// of triangles and tetrahedra in general position; on 1 and 2 threads.
#include "classical_brute.h"
#include "penumbra/generate.h"
#include "penumbra/polytope.h"
#include "penumbra/scene.h"
#include "penumbra/skeleton.h"
#include "skeleton_builder.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>
#include <string>

using namespace penumbra;
using penumbra::testing::load;

namespace {

Classical_counts library_counts(const Scene& s, int threads) {
  const auto geo = detail::object_geometry(s);
  const auto spheres = detail::bounding_spheres(geo);
  return detail::classical_counts(s, geo, spheres, Skeleton{}, threads);
}

// The brute force's counts (to check that the scenes are not empty of face nodes).
test::Brute_classical expect_same(const Scene& s, const std::string& what) {
  const test::Brute_classical b = test::brute_classical_counts(s);
  EXPECT_EQ(b.degenerate, 0u) << what << ": the scene is not in general position";
  for (int threads : {1, 2}) {
    const Classical_counts c = library_counts(s, threads);
    EXPECT_EQ(c.fve, b.fve) << what << ", threads " << threads;
    EXPECT_EQ(c.fee, b.fee) << what << ", threads " << threads;
    EXPECT_EQ(c.ff, b.ff) << what << ", threads " << threads;
    EXPECT_EQ(c.degenerate, 0u) << what << ", threads " << threads;
  }
  return b;
}

// A random scene of `k` objects, each in its own cell of a 3 x 3 x 2 grid of 10-unit cells above
// the plane z = 0 (so they are disjoint): triangles (flat) and tetrahedra to hexahedra, with
// coordinates of odd numerators over 1001 (general position in practice; the brute force counts
// what is not).
Scene random_cell_scene(std::mt19937& rng, int k, double flat_share) {
  std::vector<int> cells(18);
  for (int i = 0; i < 18; ++i) cells[i] = i;
  std::shuffle(cells.begin(), cells.end(), rng);
  std::uniform_int_distribution<int> coord(500, 4500);  // numerator / 1001 in about [0.5, 4.5] (x2)
  std::uniform_real_distribution<double> u(0, 1);
  Scene s;
  s.source = "random cells";
  for (int o = 0; o < k; ++o) {
    const int c = cells[o], cx = c % 3, cy = (c / 3) % 3, cz = c / 9;
    const int n = u(rng) < flat_share ? 3 : 4 + static_cast<int>(u(rng) * 3);
    std::vector<Point_3> pts;
    for (int i = 0; i < n; ++i) {
      const auto r = [&](int base) { return Rational(base * 10010 + 2 * coord(rng) + 1, 1001); };
      pts.push_back(Point_3(r(cx), r(cy), r(cz) + Rational(1)));
    }
    Scene_object ob;
    ob.name = "o" + std::to_string(o);
    ob.light = o == 0;
    ob.shape = make_polytope(pts);
    ob.origin = "generated";
    s.objects.push_back(std::move(ob));
  }
  s.contacts = validate_scene(s);
  return s;
}

}  // namespace

TEST(Classical, BruteForceAgreesWithTheHandCount) {
  // tests/data/crossing_planes.json: 12 FvE, 0 FEE, 1 FF (derived in its comment).
  const Scene s = load("crossing_planes.json");
  const test::Brute_classical b = test::brute_classical_counts(s);
  EXPECT_EQ(b.fve, 12u);
  EXPECT_EQ(b.fee, 0u);
  EXPECT_EQ(b.ff, 1u);
  EXPECT_EQ(b.degenerate, 0u);
  expect_same(s, "crossing_planes.json");
}

TEST(Classical, GeneratedScenesMatchTheBruteForce) {
  // 24 scenes: the three families, k = 3 ... 6, p = 4 ... 10.
  std::size_t nodes = 0, fee = 0;
  int n = 0;
  for (const char* fam : {"cube", "slices", "cone"})
    for (int i = 0; i < 8; ++i) {
      Generator_options g;
      g.family = parse_family(fam);
      g.k = 3 + i % 4;
      g.p = 4 + (3 * i) % 7;
      g.seed = 100 + i;
      const Scene s = generate_scene(g);
      const std::string what = std::string(fam) + " k=" + std::to_string(g.k) + " p=" + std::to_string(g.p) + " seed=" +
                               std::to_string(g.seed);
      const test::Brute_classical b = expect_same(s, what);
      nodes += b.fve + b.fee + b.ff;
      fee += b.fee;
      ++n;
    }
  EXPECT_EQ(n, 24);
  std::cout << nodes << " face nodes, " << fee << " FEE\n";
  EXPECT_GT(nodes, 100u);
  EXPECT_GT(fee, 0u);
}

TEST(Classical, RandomTrianglesAndPolytopesMatchTheBruteForce) {
  // 24 scenes of 4 to 9 objects, a third of them flat triangles (a flat polygon's plane counts
  // once), in random position.
  std::mt19937 rng(17);
  std::size_t nodes = 0, fee = 0, ff = 0;
  for (int i = 0; i < 24; ++i) {
    const Scene s = random_cell_scene(rng, 4 + i % 6, 1.0 / 3);
    const test::Brute_classical b = expect_same(s, "random cells #" + std::to_string(i));
    nodes += b.fve + b.fee + b.ff;
    fee += b.fee;
    ff += b.ff;
  }
  std::cout << nodes << " face nodes, " << fee << " FEE, " << ff << " FF\n";
  EXPECT_GT(nodes, 100u);
  EXPECT_GT(fee, 0u);
  EXPECT_GT(ff, 0u);
}
