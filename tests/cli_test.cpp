// The command-line tool: outputs, exit statuses, error messages, and no output file on failure.
#include "test_support.h"

#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <set>
#include <fstream>
#include <nlohmann/json.hpp>

#include <filesystem>

using penumbra::testing::data;
using penumbra::testing::run_cli;

using penumbra::Rational;

// An axis-parallel boundary side of a hand-derived answer: kind, ends (x0 <= x1, y0 <= y1).
struct Axis_side {
  std::string kind;
  Rational x0, y0, x1, y1;
};

// Every boundary curve of `light` in result.json lies on exactly one of `sides` (of its kind), and
// the pieces on each side add up to the side's whole length (the output splits sides at
// arrangement vertices); axis-parallel, so lengths are |dx| + |dy|, exact. At least `min_pieces`.
void expect_boundaries_are_sides(const nlohmann::json& res, const std::string& light, const std::vector<Axis_side>& sides,
                                 int min_pieces) {
  std::vector<Rational> covered(sides.size(), Rational(0));
  const auto on = [](const Axis_side& sd, const Rational& x, const Rational& y) {
    return sd.x0 <= x && x <= sd.x1 && sd.y0 <= y && y <= sd.y1;  // the side is its own bounding box
  };
  int pieces = 0;
  for (const auto& b : res["boundaries"]) {
    if (b["light"] != light) continue;
    for (const auto& cv : b["curves"]) {
      ++pieces;
      const Rational px = penumbra::parse_rational(cv["source"]["x"]["interval"][0]);
      const Rational py = penumbra::parse_rational(cv["source"]["y"]["interval"][0]);
      const Rational qx = penumbra::parse_rational(cv["target"]["x"]["interval"][0]);
      const Rational qy = penumbra::parse_rational(cv["target"]["y"]["interval"][0]);
      int found = 0;
      for (std::size_t i = 0; i < sides.size(); ++i)
        if (sides[i].kind == b["kind"] && on(sides[i], px, py) && on(sides[i], qx, qy)) {
          ++found;
          covered[i] += CGAL::abs(qx - px) + CGAL::abs(qy - py);
        }
      EXPECT_EQ(found, 1) << b["kind"] << " (" << px << ", " << py << ") - (" << qx << ", " << qy << ")";
    }
  }
  EXPECT_GE(pieces, min_pieces);
  for (std::size_t i = 0; i < sides.size(); ++i)
    EXPECT_EQ(covered[i], (sides[i].x1 - sides[i].x0) + (sides[i].y1 - sides[i].y0))
        << sides[i].kind << " (" << sides[i].x0 << ", " << sides[i].y0 << ") - (" << sides[i].x1 << ", " << sides[i].y1 << ")";
}

TEST(Cli, ClassifyReadsPointsAndPrintsLabels) {
  const auto r = run_cli("classify " + data("single_occluder.json"), "0 0\n# a comment\n\n2 0.5\n3 0\n7/2 1/3\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "0 0 umbra L=umbra\n2 0.5 penumbra L=penumbra\n3 0 penumbra/full L=penumbra/full\n7/2 1/3 full L=full\n");
}

TEST(Cli, ClassifyTwoLights) {
  const auto r = run_cli("classify " + data("light_behind_light.json"), "0 0\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "0 0 penumbra L1=full L2=umbra\n");
}

// classify --method map (exact maps, exact location, classifier on boundaries) prints what
// --method classifier prints, byte for byte, on a scene with a conic boundary and points on a
// fine grid (many of them exactly on boundaries: the scene's lines go through short rationals);
// --threads changes nothing; a scene the map cannot handle is refused with the reason (exit 2),
// and a bad --method is a usage error.
TEST(Cli, ClassifyMapMethodPrintsTheClassifiersLabels) {
  std::string pts;
  for (int i = -40; i <= 40; ++i)
    for (int j = -40; j <= 40; ++j) pts += std::to_string(i) + "/8 " + std::to_string(j) + "/8\n";
  pts += "1/3 1/7\n0.125 -2.5\n";
  for (const char* scene : {"three_occluder_window.json", "four_triangles.json"}) {
    const auto c = run_cli("classify " + data(scene) + " --method classifier --threads 1", pts);
    ASSERT_EQ(c.status, 0) << c.err;
    const auto m = run_cli("classify " + data(scene) + " --method map --threads 2 --stats", pts);
    ASSERT_EQ(m.status, 0) << m.err;
    EXPECT_EQ(m.out, c.out) << scene;
    EXPECT_NE(m.err.find("method map"), std::string::npos) << m.err;
    const auto a = run_cli("classify " + data(scene), pts);
    EXPECT_EQ(a.out, c.out) << scene;
  }
  const auto t = run_cli("classify " + data("touching/squares_edge.json") + " --method map", "0 0\n");
  EXPECT_EQ(t.status, 2);
  EXPECT_NE(t.err.find("touch"), std::string::npos) << t.err;
  EXPECT_EQ(t.out, "");
  const auto ta = run_cli("classify " + data("touching/squares_edge.json") + " --method auto", "0 0\n");
  EXPECT_EQ(ta.status, 0) << ta.err;
  const auto b = run_cli("classify " + data("single_occluder.json") + " --method grid", "0 0\n");
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.err.find("--method: 'grid' is not auto, classifier or map"), std::string::npos) << b.err;
}

TEST(Cli, ClassifyRejectsBadPointLines) {
  const auto r = run_cli("classify " + data("single_occluder.json"), "0 0\n1 x\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("<stdin>:2:"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");  // nothing printed for the good lines either
}

TEST(Cli, InvalidSceneExitsWithStatus2AndWritesNoFile) {
  const std::string out = penumbra::testing::temp_dir() + "/ref.png";
  const auto r = run_cli("raster " + data("invalid/intersecting.json") + " --window -1 -1 1 1 --size 8 -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("intersecting.json:5: object 'O'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Touching objects: check lists the contacts, classify labels them (the blocking rule), shadows
// gives the exact boundaries of the union: the two squares make the rectangle [-3, 3] x [-2, 2]
// at z = 5 under the light [-1, 1]^2 at z = 10, so the light's image from q, (q + l) / 2, lies in
// it for every l iff |x| <= 5 and |y| <= 3 (umbra), and misses it iff |x| > 7 or |y| > 5
// (derived by hand; the file's comment gives three labels); no boundary on the shared side x = 0.
TEST(Cli, TouchingObjects) {
  const std::string scene = data("touching/squares_edge.json");
  const auto c = run_cli("check " + scene);
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("contact: 'A' and 'B' touch"), std::string::npos) << c.out;
  const auto k = run_cli("classify " + scene, "0 0\n1/2 0\n10 0\n");
  EXPECT_EQ(k.status, 0) << k.err;
  EXPECT_EQ(k.out, "0 0 umbra L=umbra\n1/2 0 umbra L=umbra\n10 0 full L=full\n");
  const std::string dir = penumbra::testing::temp_dir();
  const auto s = run_cli("shadows " + scene + " -o " + dir + "/result.json");
  ASSERT_EQ(s.status, 0) << s.err;
  std::ifstream in(dir + "/result.json");
  const nlohmann::json res = nlohmann::json::parse(in);
  // The sides of the two rectangles (derived above): no boundary on the shared side x = 0.
  std::vector<Axis_side> sides;
  for (int sx : {-1, 1}) {
    sides.push_back({"umbra-penumbra", Rational(5 * sx), Rational(-3), Rational(5 * sx), Rational(3)});
    sides.push_back({"umbra-penumbra", Rational(-5), Rational(3 * sx), Rational(5), Rational(3 * sx)});
    sides.push_back({"penumbra-full", Rational(7 * sx), Rational(-5), Rational(7 * sx), Rational(5)});
    sides.push_back({"penumbra-full", Rational(-7), Rational(5 * sx), Rational(7), Rational(5 * sx)});
  }
  expect_boundaries_are_sides(res, "L", sides, 8);
  const auto sk = run_cli("skeleton " + scene + " -o " + dir + "/skeleton.json");
  EXPECT_EQ(sk.status, 0) << sk.err;
  const auto r = run_cli("raster " + scene + " --window -4 -4 4 4 --size 8 -o " + dir + "/ref.png");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/ref.png"));
}

// Degenerate scenes whose exact answer is derived by hand (the scene files' comments):
// - panel_under_light: the vertical panel x in [-1, 1], y = 0, z in [0, 2] under the light [-2, 2]^2
//   at z = 6. From the light point l = (l_x, l_y, 6) a panel point p = (p_x, 0, p_z) falls at
//   q = l + 6 (p - l) / (6 - p_z): the foot (p_z = 0) stays where it is and the top edge (p_z = 2) falls on
//   y = -l_y / 2, x in [-3/2 - l_x / 2, 3/2 - l_x / 2]; the union of these quadrilaterals over the light is
//   the rectangle |x| <= 5/2, |y| <= 1 (penumbra: each point of it is reached with the top at its own height,
//   l_y = -2y, and l_x = -2 or 2 for the far ends); no point has the whole light hidden (no umbra of positive
//   area), and the footprint y = 0, |x| <= 1 is umbra (the footprint rule): a lower-dimensional
//   umbra between two penumbra faces. The sides x = +-5/2 come from ev fans whose middle sample line
//   lies in the panel's plane (the sample is moved off it).
// - joint_umbra: O1 = [-2, 0] x [-2, 2] at z = 5, O2 = [0, 2] x [-2, 2] at z = 4, light [-1, 1]^2 at z = 10.
//   From q = (x, y), O1 hides the light points with l_x <= -x (and l_x >= -4 - x, |y + l_y| <= 4),
//   O2 those with l_x >= -3x/2 (and l_x <= 5 - 3x/2, |3y/2 + l_y| <= 5). Umbra: O1's own [-3, -1] x [-3, 3],
//   and [0, 8/3] x [-8/3, 8/3], where O2 hides the half l_x >= -3x/2 and O1 the rest (for x >= 0) and O2
//   alone everything from x = 2/3 on; its side x = 0 lies in the plane of the two occluders' parallel edges
//   (an eee family of two coplanar edges). Penumbra: the union of the shadows, [-5, 1] x [-5, 5] (O1:
//   q = 2p - l) and [-2/3, 4] x [-4, 4] (O2: q = (5p - 2l) / 3).
TEST(Cli, DegenerateScenesHaveTheirHandDerivedBoundaries) {
  const std::string dir = penumbra::testing::temp_dir();
  const auto result_of = [&](const std::string& scene) {
    const auto s = run_cli("shadows " + data(scene) + " -o " + dir + "/result.json");
    EXPECT_EQ(s.status, 0) << scene << ": " << s.err;
    std::ifstream in(dir + "/result.json");
    return nlohmann::json::parse(in);
  };
  const Rational h(5, 2);
  {
    SCOPED_TRACE("panel_under_light");
    const nlohmann::json res = result_of("degenerate/panel_under_light.json");
    expect_boundaries_are_sides(res, "L",
                                {{"penumbra-full", -h, Rational(-1), -h, Rational(1)},
                                 {"penumbra-full", h, Rational(-1), h, Rational(1)},
                                 {"penumbra-full", -h, Rational(-1), h, Rational(-1)},
                                 {"penumbra-full", -h, Rational(1), h, Rational(1)}},
                                4);
    // The footprint: one lower-dimensional umbra segment of L from (-1, 0) to (1, 0).
    Rational length(0);
    int segments = 0;
    for (const auto& ld : res["lower_dimensional"]) {
      if (ld["light"] != "L") continue;
      EXPECT_EQ(ld["kind"], "umbra");
      for (const auto& cv : ld["exact"]) {
        ++segments;
        const Rational px = penumbra::parse_rational(cv["source"]["x"]["interval"][0]);
        const Rational py = penumbra::parse_rational(cv["source"]["y"]["interval"][0]);
        const Rational qx = penumbra::parse_rational(cv["target"]["x"]["interval"][0]);
        const Rational qy = penumbra::parse_rational(cv["target"]["y"]["interval"][0]);
        EXPECT_EQ(py, 0);
        EXPECT_EQ(qy, 0);
        EXPECT_TRUE(CGAL::abs(px) <= 1 && CGAL::abs(qx) <= 1) << px << " " << qx;
        length += CGAL::abs(qx - px);
      }
    }
    EXPECT_GE(segments, 1);
    EXPECT_EQ(length, 2);
  }
  {
    SCOPED_TRACE("joint_umbra");
    const nlohmann::json res = result_of("joint_umbra.json");
    const Rational e(8, 3);
    std::vector<Axis_side> sides{
        {"umbra-penumbra", Rational(-3), Rational(-3), Rational(-3), Rational(3)},
        {"umbra-penumbra", Rational(-1), Rational(-3), Rational(-1), Rational(3)},
        {"umbra-penumbra", Rational(-3), Rational(-3), Rational(-1), Rational(-3)},
        {"umbra-penumbra", Rational(-3), Rational(3), Rational(-1), Rational(3)},
        {"umbra-penumbra", Rational(0), -e, Rational(0), e},
        {"umbra-penumbra", e, -e, e, e},
        {"umbra-penumbra", Rational(0), -e, e, -e},
        {"umbra-penumbra", Rational(0), e, e, e},
        {"penumbra-full", Rational(-5), Rational(-5), Rational(-5), Rational(5)},
        {"penumbra-full", Rational(-5), Rational(-5), Rational(1), Rational(-5)},
        {"penumbra-full", Rational(-5), Rational(5), Rational(1), Rational(5)},
        {"penumbra-full", Rational(1), Rational(-5), Rational(1), Rational(-4)},
        {"penumbra-full", Rational(1), Rational(4), Rational(1), Rational(5)},
        {"penumbra-full", Rational(1), Rational(-4), Rational(4), Rational(-4)},
        {"penumbra-full", Rational(1), Rational(4), Rational(4), Rational(4)},
        {"penumbra-full", Rational(4), Rational(-4), Rational(4), Rational(4)}};
    expect_boundaries_are_sides(res, "L", sides, 16);
  }
  {
    // edge_touching_boxes (its comment): the joint umbra strip's side x = 5/7 runs from y = 2 (below,
    // a ray beside B1's corner (1, 2, 2) would pass inside B1 before it clears x = 1) to y = 22/7
    // (where B0 alone hides the light: the lower side 7y/9 - 4/9 of the light's image at z = 2
    // reaches B0's bottom y = 2), as an umbra/penumbra boundary.
    SCOPED_TRACE("edge_touching_boxes");
    const nlohmann::json res = result_of("degenerate/edge_touching_boxes.json");
    Rational covered(0), lo(100), hi(-100);
    for (const auto& b : res["boundaries"]) {
      if (b["light"] != "L") continue;
      for (const auto& cv : b["curves"]) {
        const Rational px = penumbra::parse_rational(cv["source"]["x"]["interval"][0]);
        const Rational qx = penumbra::parse_rational(cv["target"]["x"]["interval"][0]);
        if (px != Rational(5, 7) || qx != Rational(5, 7)) continue;
        EXPECT_EQ(b["kind"], "umbra-penumbra");
        const Rational py = penumbra::parse_rational(cv["source"]["y"]["interval"][0]);
        const Rational qy = penumbra::parse_rational(cv["target"]["y"]["interval"][0]);
        covered += CGAL::abs(qy - py);
        lo = CGAL::min(lo, CGAL::min(py, qy));
        hi = CGAL::max(hi, CGAL::max(py, qy));
      }
    }
    EXPECT_EQ(lo, 2);
    EXPECT_EQ(hi, Rational(22, 7));
    EXPECT_EQ(covered, Rational(8, 7));
  }
}

// penumbra irradiance: at points (zero exactly in the umbra; the closed form of a lone square
// light at height 2 over its centre, 4 c atan(c) with c = 1/sqrt(5), tests/data/irradiance/
// square_light.json), and images (OpenEXR + PNG written together; usage errors write nothing).
TEST(Cli, Irradiance) {
  const auto u = run_cli("irradiance " + data("single_occluder.json"), "1/2 0\n");
  EXPECT_EQ(u.status, 0) << u.err;
  EXPECT_EQ(u.out, "1/2 0 0 L=0\n");
  const auto b = run_cli("irradiance " + data("irradiance/square_light.json") + " --bounds", "0 0\n");
  EXPECT_EQ(b.status, 0) << b.err;
  double total = 0, lo = 0, hi = 0;
  ASSERT_EQ(std::sscanf(b.out.c_str(), "0 0 %lf[%lf,%lf]", &total, &lo, &hi), 3) << b.out;
  const double c = 1 / std::sqrt(5.0), want = 4 * c * std::atan(c);
  EXPECT_NEAR(total, want, 1e-10);
  EXPECT_LE(lo, want + 1e-15);
  EXPECT_GE(hi, want - 1e-15);
  EXPECT_LE(hi - lo, 1e-9 * want);
  const std::string dir = penumbra::testing::temp_dir();
  const auto img = run_cli("irradiance " + data("single_occluder.json") + " --window -4 -4 4 4 --size 16 12 -o " + dir +
                           "/e.exr --error --png " + dir + "/e.png");
  EXPECT_EQ(img.status, 0) << img.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/e.exr"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/e.png"));
  for (const std::string& bad : std::vector<std::string>{" --window -4 -4 4 4 --size 16 -o " + dir + "/x.png",  // not .exr
                                std::string(" --window -4 -4 4 4 --size 16"),           // no output
                                " --size 16 -o " + dir + "/x.exr",                      // no window
                                " --window 4 -4 -4 4 --size 16 -o " + dir + "/x.exr",   // empty window
                                " --window -4 -4 4 4 --size 16 --light nope -o " + dir + "/x.exr",
                                " --points - --window -4 -4 4 4 --size 16 -o " + dir + "/x.exr",
                                " --window -4 -4 4 4 --size 16 --error --png " + dir + "/x.png"}) {
    const auto r = run_cli("irradiance " + data("single_occluder.json") + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.exr")) << bad;
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.png")) << bad;
  }
}

// Objects resting on the plane: check lists them, classify labels them (the footprint rule; the
// scene's comment derives the labels), raster draws them, shadows gives the boundaries the
// comment derives, skeleton lists the footprint's edges as candidates; a table (touching and
// resting) too.
TEST(Cli, RestingObjects) {
  const std::string scene = data("resting/cube_small_light.json");
  const auto c = run_cli("check " + scene);
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("resting: 'cube' rests on the receiving plane by a face"), std::string::npos) << c.out;
  const auto k = run_cli("classify " + scene, "1/2 1/2\n1 1/2\n-3/5 1/2\n-2/3 1/2\n20 20\n");
  EXPECT_EQ(k.status, 0) << k.err;
  EXPECT_EQ(k.out,
            "1/2 1/2 umbra L=umbra\n1 1/2 umbra L=umbra\n-3/5 1/2 penumbra L=penumbra\n"
            "-2/3 1/2 penumbra/full L=penumbra/full\n20 20 full L=full\n");
  const std::string dir = penumbra::testing::temp_dir();
  // shadows: the boundaries the scene's comment derives, with their exact end points: umbra up to
  // x = -5/9 over the footprint's width, full light from x = 1 (the face towards the light: an
  // umbra/full boundary) and beyond x = -2/3.
  const auto s = run_cli("shadows " + scene + " -o " + dir + "/result.json");
  ASSERT_EQ(s.status, 0) << s.err;
  const auto json_of = [](const std::string& file) {
    std::ifstream f(file);
    return nlohmann::json::parse(f);
  };
  const nlohmann::json res = json_of(dir + "/result.json");
  std::multiset<std::string> segments;  // "kind: (x0, y0) - (x1, y1)", ends sorted
  for (const auto& b : res["boundaries"]) {
    if (b["light"] != "L") continue;
    for (const auto& c : b["curves"]) {
      std::string p = std::string(c["source"]["x"]["interval"][0]) + " " + std::string(c["source"]["y"]["interval"][0]);
      std::string q = std::string(c["target"]["x"]["interval"][0]) + " " + std::string(c["target"]["y"]["interval"][0]);
      if (q < p) std::swap(p, q);
      segments.insert(std::string(b["kind"]) + ": " + p + " - " + q);
    }
  }
  for (const char* want : {"umbra-penumbra: -5/9 0 - -5/9 1", "umbra-full: 1 0 - 1 1", "umbra-penumbra: -5/9 0 - 0 0",
                           "umbra-penumbra: 0 0 - 1 0"})
    EXPECT_EQ(segments.count(want), 1u) << want;
  bool minus_two_thirds = false;  // the penumbra/full side x = -2/3
  for (const std::string& t : segments) minus_two_thirds = minus_two_thirds || t.rfind("penumbra-full: -2/3 ", 0) == 0;
  EXPECT_TRUE(minus_two_thirds);
  // skeleton: the footprint's four edges are candidates, by both algorithms.
  for (const char* how : {"skeleton ", "skeleton --brute-force "}) {
    const auto sk = run_cli(std::string(how) + scene + " -o " + dir + "/skeleton.json");
    ASSERT_EQ(sk.status, 0) << sk.err;
    int footprints = 0;
    const nlohmann::json skj = json_of(dir + "/skeleton.json");
    for (const auto& c : skj["candidates"]) footprints += c["kind"] == "footprint";
    EXPECT_EQ(footprints, 4) << how;
  }
  const auto r = run_cli("raster " + scene + " --window -2 -2 3 3 --size 8 -o " + dir + "/ref.png");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/ref.png"));
  // A resting light: check names it, classify works.
  const std::string lamp = data("resting/floor_lamp.json");
  const auto cl = run_cli("check " + lamp);
  EXPECT_EQ(cl.status, 0) << cl.err;
  EXPECT_NE(cl.out.find("resting: 'lamp' rests on the receiving plane by a face"), std::string::npos) << cl.out;
  EXPECT_NE(cl.out.find("resting: 'wall' rests on the receiving plane by a face"), std::string::npos) << cl.out;
  const auto kl = run_cli("classify " + lamp, "1/2 1/2\n4 0\n4 11\n4 20\n");
  EXPECT_EQ(kl.status, 0) << kl.err;
  EXPECT_EQ(kl.out, "1/2 1/2 umbra lamp=umbra\n4 0 umbra lamp=umbra\n4 11 penumbra lamp=penumbra\n4 20 full lamp=full\n");
  // The table touches and rests.
  const auto st = run_cli("shadows " + data("degenerate/table.json") + " -o " + dir + "/result.json");
  EXPECT_EQ(st.status, 0) << st.err;
}

// skeleton --stats-only: the JSON's stats and degeneracies equal the full output's, without the
// nodes, arcs and candidates (a generic scene, and the README's degenerate one, which has
// candidates); --stats-only without -o is a usage error.
TEST(Cli, SkeletonStatsOnly) {
  const std::string dir = penumbra::testing::temp_dir();
  const auto load_json = [](const std::string& path) {
    std::ifstream f(path);
    return nlohmann::json::parse(f);
  };
  for (const char* name : {"four_triangles.json", "single_occluder.json"}) {
    const std::string scene = data(name);
    const auto full = run_cli("skeleton " + scene + " --classical -o " + dir + "/full.json");
    ASSERT_EQ(full.status, 0) << full.err;
    const auto stats = run_cli("skeleton " + scene + " --classical --stats-only -o " + dir + "/stats.json");
    ASSERT_EQ(stats.status, 0) << stats.err;
    const nlohmann::json f = load_json(dir + "/full.json"), s = load_json(dir + "/stats.json");
    EXPECT_EQ(s["stats"], f["stats"]) << name;
    EXPECT_EQ(s["degeneracies"], f["degeneracies"]) << name;
    EXPECT_EQ(s["scene"], f["scene"]) << name;
    EXPECT_EQ(s["stats_only"], true) << name;
    for (const char* key : {"nodes", "arcs", "candidates"}) EXPECT_FALSE(s.contains(key)) << name << " " << key;
    EXPECT_FALSE(f.contains("stats_only")) << name;
    EXPECT_EQ(f["nodes"].size(), f["stats"]["nodes"].get<std::size_t>()) << name;
    EXPECT_GT(f["stats"]["classical"]["nodes"].get<int>(), 0) << name;
  }
  EXPECT_TRUE(load_json(dir + "/full.json").contains("candidates"));  // single_occluder's ev_plane candidates
  const auto bad = run_cli("skeleton " + data("four_triangles.json") + " --stats-only");
  EXPECT_EQ(bad.status, 2) << bad.err;
}

TEST(Cli, EveryInvalidFileIsRejectedWithStatus2) {
  for (const auto& e : std::filesystem::directory_iterator(data("invalid"))) {
    const auto r = run_cli("check " + e.path().string());
    EXPECT_EQ(r.status, 2) << e.path();
    EXPECT_NE(r.err.find(e.path().filename().string()), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  }
}

TEST(Cli, RasterWritesAPng) {
  const std::string out = penumbra::testing::temp_dir() + "/ref.png";
  const auto r = run_cli("raster " + data("single_occluder.json") + " --window -4 -4 4 4 --size 16 8 -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_NE(r.err.find("16x8"), std::string::npos);
}

TEST(Cli, RasterUnknownLightIsAUsageError) {
  const std::string out = penumbra::testing::temp_dir() + "/ref.png";
  const auto r = run_cli("raster " + data("single_occluder.json") + " --window -4 -4 4 4 --size 8 --light X -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'X' is not a light"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, GenerateIsDeterministic) {
  const std::string d = penumbra::testing::temp_dir();
  const auto a = run_cli("generate cube --k 5 --p 8 --seed 7 -o " + d + "/a.json");
  const auto b = run_cli("generate cube --k 5 --p 8 --seed 7 -o " + d + "/b.json");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto ca = run_cli("check " + d + "/a.json");
  EXPECT_EQ(ca.status, 0) << ca.err;
  EXPECT_NE(ca.out.find("5 objects (1 lights)"), std::string::npos) << ca.out;
  std::ifstream fa(d + "/a.json"), fb(d + "/b.json");
  std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(sa, sb);
  EXPECT_FALSE(sa.empty());
}

// The degenerate families (generate.h): byte-identical files for the same options, `check`
// accepts them (contacts and resting objects reported), --p refused with a message, no file.
TEST(Cli, GenerateBoxesAndCity) {
  const std::string d = penumbra::testing::temp_dir();
  for (const char* fam : {"boxes", "city"}) {
    SCOPED_TRACE(fam);
    const std::string f = fam;
    const auto a = run_cli("generate " + f + " --k 6 --seed 3 -o " + d + "/" + f + "_a.json");
    const auto b = run_cli("generate " + f + " --k 6 --seed 3 -o " + d + "/" + f + "_b.json");
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    std::ifstream fa(d + "/" + f + "_a.json"), fb(d + "/" + f + "_b.json");
    std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_EQ(sa, sb);
    EXPECT_FALSE(sa.empty());
    const auto c = run_cli("check " + d + "/" + f + "_a.json");
    EXPECT_EQ(c.status, 0) << c.err;
    EXPECT_NE(c.out.find("7 objects (1 lights)"), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("resting: "), std::string::npos) << c.out;
    const auto p = run_cli("generate " + f + " --k 6 --p 8 --seed 3 -o " + d + "/" + f + "_p.json");
    EXPECT_EQ(p.status, 2);
    EXPECT_NE(p.err.find("--p has no meaning for the " + f + " family"), std::string::npos) << p.err;
    EXPECT_FALSE(std::filesystem::exists(d + "/" + f + "_p.json"));
  }
  // A negative seed was read modulo 2^64 (-1 became 18446744073709551615) without a word.
  const auto neg = run_cli("generate boxes --k 3 --seed -1 -o " + d + "/neg.json");
  EXPECT_EQ(neg.status, 2);
  EXPECT_NE(neg.err.find("--seed: '-1' is negative"), std::string::npos) << neg.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/neg.json"));
  const auto l = run_cli("generate city --k 6 --lights 2 -o " + d + "/l.json");
  EXPECT_EQ(l.status, 2);
  EXPECT_NE(l.err.find("lights must be 1"), std::string::npos) << l.err;
}

TEST(Cli, UnknownCommandAndOption) {
  EXPECT_EQ(run_cli("frobnicate").status, 2);
  const auto r = run_cli("classify " + data("single_occluder.json") + " --pionts x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown option '--pionts'"), std::string::npos);
}

TEST(Cli, DemoWritesItsFiles) {
  const std::string d = penumbra::testing::temp_dir();
  const auto r = run_cli("demo --out " + d);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"/scene.json", "/result.json", "/shadows.svg", "/shadows.png"})
    EXPECT_TRUE(std::filesystem::exists(d + f)) << f;
  EXPECT_NE(r.out.find("result.json"), std::string::npos) << "the demo says where it wrote";
  EXPECT_NE(r.out.find("shadows.png"), std::string::npos);
}

TEST(Cli, ShadowsWritesADocumentedResult) {
  const std::string d = penumbra::testing::temp_dir();
  const auto r = run_cli("shadows " + penumbra::testing::data("four_triangles.json") + " -o " + d + "/r.json --svg " + d +
                         "/r.svg --png " + d + "/r.png --curves --tolerance 0.01");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(d + "/r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["tolerance"], 0.01);
  ASSERT_EQ(j["window"].size(), 4u);
  std::set<std::string> kinds;
  for (const auto& reg : j["regions"]) {
    EXPECT_EQ(reg["geometry"]["type"], "MultiPolygon");
    if (reg["light"] == "*") kinds.insert(reg["kind"].get<std::string>());
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"umbra", "penumbra", "full"}));
  bool segment = false, up = false;
  for (const auto& b : j["boundaries"]) {
    if (b["kind"] == "umbra-penumbra" && !b["curves"].empty()) up = true;
    for (const auto& c : b["curves"]) {
      segment = segment || c["type"] == "segment";
      EXPECT_EQ(c["conic"].size(), 6u);
      EXPECT_TRUE(c["source"]["x"].contains("polynomial"));
    }
  }
  EXPECT_TRUE(segment && up);
  std::ifstream svg(d + "/r.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("arrangement (a)"), std::string::npos) << "--curves draws the arrangements";
  EXPECT_TRUE(std::filesystem::file_size(d + "/r.png") > 100);
}

TEST(Cli, ShadowsRejectsBadInputWithoutWriting) {
  const std::string d = penumbra::testing::temp_dir();
  const std::string out = d + "/r.json";
  const std::string scene = penumbra::testing::data("four_triangles.json");
  for (const std::string& args : {"shadows " + d + "/missing.json -o " + out, "shadows " + scene + " --light nobody -o " + out,
                                  "shadows " + scene + " --window 1 0 0 1 -o " + out, "shadows " + scene + " --tolerance -1 -o " + out,
                                  "shadows " + scene}) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << args;
    EXPECT_FALSE(std::filesystem::exists(out)) << args << ": no partial output";
  }
  // A scene the self-check refuses gives exit 2 and no file either; no scene of tests/data is
  // refused any more (Pipeline.AnIncompleteSkeletonIsRefusedNamingWhatItSkipped makes one).
}

// The README's example (single_occluder.json, degenerate at the ev level: issue 13 step 4) now
// succeeds, also with a window beyond the penumbra (once an internal error, exit 1), and
// `penumbra skeleton` says how each degenerate configuration was resolved.
TEST(Cli, ResolvedDegenerateSceneSucceeds) {
  const std::string d = penumbra::testing::temp_dir();
  for (const std::string& w : {std::string(), std::string(" --window -6 -6 6 6")}) {
    const auto r = run_cli("shadows " + penumbra::testing::data("single_occluder.json") + w + " -o " + d + "/r.json");
    EXPECT_EQ(r.status, 0) << w << "\n" << r.err;
    EXPECT_TRUE(std::filesystem::exists(d + "/r.json")) << w;
  }
  const auto sk = run_cli("skeleton " + penumbra::testing::data("single_occluder.json"));
  EXPECT_EQ(sk.status, 0) << sk.err;
  EXPECT_NE(sk.out.find("degenerate: ev-plane-through-vertex:"), std::string::npos) << sk.out;
  EXPECT_NE(sk.out.find("resolved: emitted 1 candidate (ev_plane on the line"), std::string::npos) << sk.out;
}

// Every output of one command is written all or nothing (issue 14): a picture that cannot be
// written leaves no result.json either, and no temporary file.
TEST(Cli, ShadowsOutputsAreAllOrNothing) {
  const std::string d = penumbra::testing::temp_dir();
  const std::string scene = penumbra::testing::data("four_triangles.json");
  for (const std::string& bad : {"-o " + d + "/r.json --svg " + d + "/r.svg --png " + d + "/missing_dir/x.png",
                                 "-o " + d + "/r.json --png " + d + "/r.png --svg " + d + "/missing_dir/x.svg",
                                 "-o " + d + "/missing_dir/r.json --png " + d + "/r.png --svg " + d + "/r.svg"}) {
    const auto r = run_cli("shadows " + scene + " " + bad);
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.err;
    EXPECT_NE(r.err.find("missing_dir"), std::string::npos) << r.err;
    for (const auto& e : std::filesystem::directory_iterator(d)) ADD_FAILURE() << bad << ": left behind: " << e.path();
  }
  const auto ok = run_cli("shadows " + scene + " -o " + d + "/r.json --svg " + d + "/r.svg --png " + d + "/r.png");
  ASSERT_EQ(ok.status, 0) << ok.err;
  for (const char* f : {"/r.json", "/r.svg", "/r.png"}) EXPECT_TRUE(std::filesystem::exists(d + f)) << f;
  // The same path for two outputs is refused, and the earlier file stays as it was.
  const auto before = std::filesystem::file_size(d + "/r.json");
  const auto twice = run_cli("shadows " + scene + " -o " + d + "/r.json --svg " + d + "/r.json");
  EXPECT_EQ(twice.status, 2) << twice.err;
  EXPECT_EQ(std::filesystem::file_size(d + "/r.json"), before);
}

// Bad options: exit 2, a message naming the option and the bound, no file written.
TEST(Cli, ShadowsRejectsBadOptions) {
  const std::string d = penumbra::testing::temp_dir();
  const std::string out = d + "/r.json", png = d + "/r.png";
  const std::string scene = penumbra::testing::data("four_triangles.json") + " -o " + out + " --png " + png;
  const std::pair<std::string, std::string> cases[] = {
      {"--threads -3", "--threads: -3 is not 0 (every core) or 1 .. 1024"},
      {"--threads 100000", "--threads: 100000"},
      {"--threads x", "--threads"},
      {"--tolerance 1e-12", "tolerance: 1e-12 is below 1e-07 of the window's diagonal"},
      {"--tolerance 1e-300", "below 1e-07 of the window's diagonal"},
      {"--tolerance 1e99999", "--tolerance: '1e99999' is too large or too small in magnitude"},
      {"--tolerance 1e-400", "--tolerance: '1e-400' is out of the range"},
      {"--tolerance 0", "--tolerance: must be positive"},
      {"--window -1 -1 1 -1", "X0 < X1 and Y0 < Y1"},
      {"--window 0 0 1e30 1", "window: x1 = 1e+30 is outside the coordinate range"},
      {"--window 0 0 1e308 1", "window: x1 = 1e+308 is outside the coordinate range"},
      {"--window 0 0 1 1e-400", "window: y1"},
      {"--window 0 0 1 1e-7", "window: the height 1e-07 is below 1e-06 of the window's size"},
      {"--window -8 -100000 8 100000", "drawing: the window's aspect ratio"},
  };
  for (const auto& [opt, words] : cases) {
    const auto r = run_cli("shadows " + scene + " " + opt);
    EXPECT_EQ(r.status, 2) << opt << "\n" << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << opt << "\n" << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << opt << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << opt;
    EXPECT_FALSE(std::filesystem::exists(png)) << opt;
  }
  for (const std::string& cmd : {"raster " + penumbra::testing::data("four_triangles.json") + " --window -1 -1 1 1 --size 4 --threads -1 -o " + png,
                                 "skeleton " + penumbra::testing::data("four_triangles.json") + " --threads -1 -o " + out}) {
    const auto r = run_cli(cmd);
    EXPECT_EQ(r.status, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("--threads: -1"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out) || std::filesystem::exists(png)) << cmd;
  }
}

// A degenerate scene with a window of its own (an internal error, exit 1, before issue 13; then
// the tests' example of a refusal, exit 2, until 2026-12-22): degenerate/packed_boxes.json, seven
// packed boxes, many touching, four on the floor, is answered with the default window and with
// --window -2 -1 3 5, its map passing the self-check (its agreement with the classifier:
// ShadowsDegenerate.ScenesBeyondTheEvLevelAgreeWithTheClassifier).
TEST(Cli, PackedBoxesAreAnsweredWithAnyWindow) {
  const std::string d = penumbra::testing::temp_dir();
  for (const std::string& window : {std::string(), std::string(" --window -2 -1 3 5")}) {
    const auto r = run_cli("shadows " + penumbra::testing::data("degenerate/packed_boxes.json") + window + " -o " + d + "/r.json");
    EXPECT_EQ(r.status, 0) << window << ": " << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("passed the self-check"), std::string::npos) << r.err;
    EXPECT_TRUE(std::filesystem::exists(d + "/r.json")) << window;
    std::filesystem::remove(d + "/r.json");
  }
}

TEST(Cli, ClassifyReadsPointsFromAFileOrStandardInput) {
  const std::string d = penumbra::testing::temp_dir();
  { std::ofstream(d + "/p.txt") << "0 0\n7/2 1/3 # full\n"; }
  const std::string want = "0 0 umbra L=umbra\n7/2 1/3 full L=full\n";
  const auto f = run_cli("classify " + data("single_occluder.json") + " --points " + d + "/p.txt");
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_EQ(f.out, want);
  const auto s = run_cli("classify " + data("single_occluder.json") + " --points -", "0 0\n7/2 1/3\n");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(s.out, want);
}

TEST(Cli, ClassifyRefusesANulByteInThePointsFile) {
  const std::string d = penumbra::testing::temp_dir();
  { std::ofstream(d + "/p.txt", std::ios::binary) << std::string("0 0\n3 0\0 1\n7 7\n", 14); }
  const auto r = run_cli("classify " + data("single_occluder.json") + " --points " + d + "/p.txt -o " + d + "/out.txt");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("p.txt:2: the file contains a NUL byte"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/out.txt"));
}
