// Classification of many points (locate.h): the map method (exact maps, grid of free cells, exact
// point location, classifier fallback) against the exact classifier point by point, on generated
// and hand-made scenes, at random rational points and at points exactly on the maps' boundaries.
#include "test_support.h"

#include "penumbra/io.h"
#include "penumbra/locate.h"
#include "penumbra/shadows.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

using namespace penumbra;
using penumbra::testing::data;
using penumbra::testing::load;

namespace {

using Points = std::vector<std::pair<Rational, Rational>>;

// Random rational points of the window, on a grid of step 1/997 of its sides (not dyadic, so
// not aligned with the grid of cells).
Points grid_points(const Window& w, int n, std::mt19937& rng) {
  Points q;
  std::uniform_int_distribution<int> d(0, 997);
  for (int i = 0; i < n; ++i)
    q.emplace_back(w.x0 + (w.x1 - w.x0) * Rational(d(rng), 997), w.y0 + (w.y1 - w.y0) * Rational(d(rng), 997));
  return q;
}

// Points exactly on the boundaries of the maps: on each linear edge, at a rational x inside its
// x-range (the middle of its polyline's), the exact point of its line; the window's corners and
// the middles of its sides. Returns them with the index of the light map whose edge they lie on
// (-1 for the window's points).
std::vector<std::pair<std::pair<Rational, Rational>, int>> boundary_points(const Shadow_locator& loc) {
  std::vector<std::pair<std::pair<Rational, Rational>, int>> out;
  const Shadow_result& r = loc.result();
  for (std::size_t l = 0; l + 1 < r.maps.size(); ++l) {
    const Plane_arrangement& m = r.maps[l];
    for (const Boundary_edge& e : m.edges(r.tolerance, false)) {
      const Curve_info& c = m.curves()[static_cast<std::size_t>(e.curve)];
      if (!c.linear || c.conic[4] == 0 || e.polyline.size() < 2) continue;
      const double xa = e.polyline.front()[0], xb = e.polyline.back()[0];
      if (!(std::abs(xb - xa) > 1e-6)) continue;
      const Rational x = (Rational(xa) + Rational(xb)) / 2;
      const Rational y = -(c.conic[3] * x + c.conic[5]) / c.conic[4];
      out.push_back({{x, y}, static_cast<int>(l)});
    }
  }
  const Window& w = loc.window();
  for (const Rational& x : {w.x0, (w.x0 + w.x1) / 2, w.x1})
    for (const Rational& y : {w.y0, (w.y0 + w.y1) / 2, w.y1})
      if (x != (w.x0 + w.x1) / 2 || y != (w.y0 + w.y1) / 2) out.push_back({{x, y}, -1});
  return out;
}

struct Check_counts {
  std::size_t located = 0, on_edges = 0, free = 0, boundary = 0;
};

// The three answers of the map at `pts` against the classifier's: exact location in each light's
// map (where it finds a face), the grid (where the point is in a free cell), classify_many.
Check_counts check_scene(const Scene& s, const std::string& what, int n, std::uint32_t seed, std::size_t cells) {
  Check_counts k;
  const View_classifier vc(s);
  const Window w = default_window(vc);
  const Shadow_locator loc(vc, w, 1, cells);
  EXPECT_TRUE(loc.consistent()) << what;
  EXPECT_GT(loc.groups(), 0u) << what;
  std::mt19937 rng(seed);
  Points pts = grid_points(w, n, rng);
  const auto bps = boundary_points(loc);
  for (const auto& b : bps) pts.push_back(b.first);
  const std::size_t nl = vc.lights().size();
  const auto exact = loc.map_labels(pts);
  std::vector<Classification> want;
  for (const auto& p : pts) want.push_back(vc.classify(p.first, p.second));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::string at = what + " at (" + to_string(pts[i].first) + ", " + to_string(pts[i].second) + ")";
    for (std::size_t l = 0; l < nl; ++l) {
      const int v = exact[l][i];
      if (v >= 0) {
        ++k.located;
        EXPECT_EQ(v, static_cast<int>(want[i].per_light[l])) << at << " light " << l;
      } else {
        ++k.on_edges;
      }
    }
    const int g = loc.group_of(pts[i].first, pts[i].second);
    if (g >= 0) {
      ++k.free;
      EXPECT_EQ(loc.group_labels(g), want[i].per_light) << at;
      for (std::size_t l = 0; l < nl; ++l) EXPECT_GE(exact[l][i], 0) << at << ": a free cell's point on an edge";
    }
  }
  // The boundary points: on an edge of their map (located nowhere), never in a free cell.
  for (std::size_t b = 0; b < bps.size(); ++b) {
    const std::size_t i = pts.size() - bps.size() + b;
    const std::string at = what + " boundary point (" + to_string(pts[i].first) + ", " + to_string(pts[i].second) + ")";
    EXPECT_LT(loc.group_of(pts[i].first, pts[i].second), 0) << at;
    if (bps[b].second >= 0) {
      EXPECT_EQ(exact[static_cast<std::size_t>(bps[b].second)][i], -2) << at;
      ++k.boundary;
    }
  }
  // classify_many: every method, the labels of the classifier exactly.
  for (Locate_method m : {Locate_method::classifier, Locate_method::map, Locate_method::automatic})
    for (int threads : {1, 2}) {
      Locate_options o;
      o.method = m;
      o.threads = threads;
      o.window = w;
      o.spot_check = 7;
      Locate_stats st;
      const auto got = classify_many(vc, pts, o, &st);
      EXPECT_EQ(got.size(), pts.size());
      if (got.size() != pts.size()) return k;
      EXPECT_FALSE(st.mismatch) << what;
      if (m == Locate_method::map) {
        EXPECT_EQ(st.used, Locate_method::map) << what;
        EXPECT_EQ(st.located + st.fallbacks, pts.size()) << what;
        EXPECT_GE(st.fallbacks, bps.size()) << what << ": the boundary points are not in free cells";
        EXPECT_GE(st.on_boundaries, bps.size()) << what << ": the boundary points go to the classifier";
      }
      for (std::size_t i = 0; i < pts.size(); ++i) {
        EXPECT_EQ(got[i].per_light, want[i].per_light) << what << " " << locate_method_name(m) << " point " << i;
        EXPECT_EQ(got[i].combined, want[i].combined) << what << " " << locate_method_name(m) << " point " << i;
      }
    }
  return k;
}

Scene generated(Scene_family f, int k, int p, std::uint64_t seed, int lights) {
  return generate_scene(penumbra::testing::generator_options(f, k, p, seed, lights));
}

}  // namespace

// Hand-made scenes (each file's comment says what it exercises): coarse grids (many cells near
// edges, many groups) and the default one.
TEST(Locate, HandMadeScenesMatchTheClassifier) {
  for (const char* name : {"four_triangles.json", "joint_umbra_generic.json", "three_occluder_window.json",
                           "triangle_light_generic.json", "light_between.json", "high_occluder_generic.json"}) {
    for (std::size_t cells : {std::size_t(256), std::size_t(1) << 16}) {
      const auto k = check_scene(load(name), std::string(name) + " cells " + std::to_string(cells), 1500, 11, cells);
      EXPECT_GT(k.located, 1000u) << name;
      EXPECT_GT(k.boundary, 0u) << name << ": points on the map's edges were tested";
      if (cells > 256) EXPECT_GT(k.free, 500u) << name;
    }
  }
}

TEST(Locate, GeneratedScenesOneAndTwoLightsMatchTheClassifier) {
  struct Case {
    Scene_family f;
    int k, p, lights;
    std::uint64_t seed;
  };
  for (const Case& c : {Case{Scene_family::cube, 6, 8, 1, 1}, Case{Scene_family::cube, 5, 8, 2, 2},
                        Case{Scene_family::slices, 5, 8, 1, 3}, Case{Scene_family::cone, 5, 8, 2, 4}}) {
    const std::string what = family_name(c.f) + " k=" + std::to_string(c.k) + " lights=" + std::to_string(c.lights);
    const auto k = check_scene(generated(c.f, c.k, c.p, c.seed, c.lights), what, 2500, 21, std::size_t(1) << 16);
    EXPECT_GT(k.free, 1000u) << what;
    EXPECT_GT(k.boundary, 0u) << what;
  }
}

// The default window (the points' bounding box, widened) and automatic's threshold.
TEST(Locate, DefaultWindowAndAutomatic) {
  const Points pts = {{Rational(-3, 2), Rational(1, 3)}, {Rational(2), Rational(-1)}, {Rational(0), Rational(5, 7)}};
  const Window w = locate_window(pts);
  for (const auto& p : pts) {
    EXPECT_LT(w.x0, p.first);
    EXPECT_GT(w.x1, p.first);
    EXPECT_LT(w.y0, p.second);
    EXPECT_GT(w.y1, p.second);
  }
  EXPECT_EQ((w.x0 * 64).denominator(), 1);
  EXPECT_EQ((w.y1 * 64).denominator(), 1);
  const Scene s = load("four_triangles.json");
  const View_classifier vc(s);
  Locate_options o;
  Locate_stats st;
  classify_many(vc, pts, o, &st);
  EXPECT_EQ(st.used, Locate_method::classifier) << "3 points: below the threshold";
  o.map_points_per_object = 0;
  const auto got = classify_many(vc, pts, o, &st);
  EXPECT_EQ(st.used, Locate_method::map) << st.map_refused;
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(got[i].per_light, vc.classify(pts[i].first, pts[i].second).per_light);
  EXPECT_EQ(parse_locate_method("auto"), Locate_method::automatic);
  penumbra::testing::expect_error_kind([] { parse_locate_method("grid"); }, Error_kind::bad_input, "is not auto, classifier or map");
}

// Scenes the shadows pipeline refuses: the map method says why (not_supported); automatic
// answers with the classifier and records the reason.
TEST(Locate, UnsupportedScenes) {
  for (const char* name : {"touching/squares_edge.json", "resting/panel.json"}) {
    const Scene s = load(name);
    const View_classifier vc(s);
    std::mt19937 rng(5);
    const Points pts = grid_points(Window{Rational(-3), Rational(-3), Rational(3), Rational(3)}, 200, rng);
    Locate_options o;
    o.method = Locate_method::map;
    try {
      classify_many(vc, pts, o);
      ADD_FAILURE() << name << ": the map method accepted the scene";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), Error_kind::not_supported) << name << ": " << e.what();
    }
    o.method = Locate_method::automatic;
    o.map_points_per_object = 1;
    Locate_stats st;
    const auto got = classify_many(vc, pts, o, &st);
    EXPECT_EQ(st.used, Locate_method::classifier) << name;
    for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(got[i].per_light, vc.classify(pts[i].first, pts[i].second).per_light);
  }
}

// A degenerate scene the shadows pipeline now answers (tests/data/degenerate/segment_umbra.json:
// the umbra holds the segment x = 0, |y| <= 3/2 inside penumbra, which the map does not hold):
// the map method refuses it and automatic answers by the classifier, on the segment too.
TEST(Locate, DegenerateScenesUseTheClassifier) {
  const Scene s = load("degenerate/segment_umbra.json");
  const View_classifier vc(s);
  Points pts;
  for (int j = -15; j <= 15; ++j) pts.emplace_back(Rational(0), Rational(j, 10));  // on the segment
  std::mt19937 rng(7);
  for (const auto& p : grid_points(Window{Rational(-4), Rational(-4), Rational(4), Rational(4)}, 400, rng)) pts.push_back(p);
  ASSERT_EQ(vc.classify(Rational(0), Rational(1)).combined, Label::umbra);  // the scene's comment
  ASSERT_EQ(vc.classify(Rational(1, 1000), Rational(1)).combined, Label::penumbra);
  Locate_options o;
  o.method = Locate_method::map;
  EXPECT_THROW(
      {
        try {
          classify_many(vc, pts, o);
        } catch (const Error& e) {
          EXPECT_EQ(e.kind(), Error_kind::not_supported) << e.what();
          throw;
        }
      },
      Error);
  o.method = Locate_method::automatic;
  o.map_points_per_object = 1;
  Locate_stats st;
  const auto got = classify_many(vc, pts, o, &st);
  EXPECT_EQ(st.used, Locate_method::classifier);
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(got[i].per_light, vc.classify(pts[i].first, pts[i].second).per_light);
}

// The parallel reader gives read_points' points and errors.
TEST(Locate, ParallelReaderMatchesReadPoints) {
  const std::string dir = penumbra::testing::temp_dir();
  std::ostringstream text;
  std::mt19937 rng(3);
  for (int i = 0; i < 30000; ++i) {
    switch (i % 7) {
      case 0: text << "1/3 -2/7\n"; break;
      case 1: text << "  0.125\t-3.5  # a comment\n"; break;
      case 2: text << "\n"; break;
      case 3: text << "1e-3 2E2\n"; break;
      case 4: text << "-0.123456789012345 12345678.9\n"; break;  // 15 and 9 digits: the long path
      default: text << (static_cast<int>(rng() % 20000) - 10000) << "." << rng() % 1000 << " " << rng() % 100 << "\n";
    }
  }
  const std::string good = dir + "/good.txt";
  std::ofstream(good) << text.str();
  const auto a = read_points(good), b = read_points_threads(good, 2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].x_text, b[i].x_text);
    EXPECT_EQ(a[i].y_text, b[i].y_text);
    EXPECT_EQ(a[i].line, b[i].line) << i;
  }
  const std::string bad = dir + "/bad.txt";
  std::ofstream(bad) << text.str() << "1 2\n3 x\n";
  std::string want, got;
  try {
    read_points(bad);
  } catch (const Error& e) {
    want = e.what();
  }
  try {
    read_points_threads(bad, 2);
  } catch (const Error& e) {
    got = e.what();
    EXPECT_EQ(e.kind(), Error_kind::bad_input);
  }
  EXPECT_FALSE(want.empty());
  EXPECT_EQ(got, want);
}
