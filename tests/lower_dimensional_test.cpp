// Lower-dimensional regions (docs/shadows.md "Lower-dimensional regions"; result.json
// "lower_dimensional"): points and curve pieces whose own label, read by the exact classifier on
// them, differs from the label of the faces around them.
//
// Independent checks: every listed entry is re-classified at exact rational points of it (its
// points; several points of each of its segments) and must carry its kind, while the map's face
// at those points (Plane_arrangement::labels_at, a point location, not the code under test) and
// the classifier slightly off the entry carry another label. The expected entries of
// point_umbra.json, segment_umbra.json and gap_penumbra_full.json are derived by hand in their
// comments (the point (0, 0); the segments x = 0, |y| <= 3/2 (umbra) and |y| <= 7 (penumbra/full)). Generic scenes must have no "lower_dimensional" key at all.
// Plane_arrangement::lower_dimensional is checked on hand-made curves whose own labels are "which
// curves pass through the point" (exact conic values), with the vertices derived by hand.
#include "penumbra/arrangements.h"
#include "penumbra/shadows.h"
#include "penumbra/skeleton.h"
#include "penumbra/traces.h"
#include "shadow_checks.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <map>
#include <set>

using namespace penumbra;
using penumbra::testing::load;

namespace {

using penumbra::testing::Computed;
using penumbra::testing::truth;

// As `penumbra shadows` computes it (shadows scope, the 40 x 40 self-check on), by the shared
// checks (shadow_checks.h). The classifier keeps a reference to its scene: each file's scene is
// loaded once and kept for the whole test binary.
std::unique_ptr<Computed> compute(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Scene>> scenes;
  std::unique_ptr<Scene>& s = scenes[name];
  if (!s) s = std::make_unique<Scene>(load(name));
  return penumbra::testing::compute(*s, Skeleton_scope::shadows, 40);
}

std::size_t layer_index(const Computed& c, const std::string& layer) {
  for (std::size_t i = 0; i < c.result.layers.size(); ++i)
    if (c.result.layers[i].light == layer) return i;
  ADD_FAILURE() << "no layer " << layer;
  return 0;
}

// A rational EXACT of result.json (lo == hi), or nothing.
std::optional<Rational> rational_of(const nlohmann::json& e) {
  const std::string lo = e["interval"][0], hi = e["interval"][1];
  if (lo != hi) return std::nullopt;
  return parse_rational(lo);
}

struct Entry_check {
  std::size_t points = 0, segment_points = 0, unsampled_curves = 0;
};

// Every lower_dimensional entry of c's result.json, checked against the classifier and the maps.
void check_entries_into(const Computed& c, const std::string& name, Entry_check& n) {
  if (!c.json.contains("lower_dimensional")) return;
  const Rational d(1, 1000000);  // "slightly off": far below the scenes' feature sizes
  for (const auto& e : c.json["lower_dimensional"]) {
    const std::string layer = e["light"], kind = e["kind"];
    SCOPED_TRACE(name + " layer " + layer + " kind " + kind);
    const Plane_arrangement& map = c.result.maps.at(layer_index(c, layer));
    const auto check_point = [&](const Rational& x, const Rational& y, bool on_segment) {
      EXPECT_EQ(label_name(truth(c, layer, x, y)), kind) << CGAL::to_double(x) << ", " << CGAL::to_double(y);
      // The map's face there (when the point is not on one of its edges) has another label.
      const int f = map.labels_at({{x, y}})[0];
      if (f >= 0) EXPECT_NE(label_name(static_cast<Label>(f)), kind);
      // Slightly off the entry (on each side of a segment, around a point), another label.
      if (!on_segment)
        for (const auto& [dx, dy] : {std::pair{d, Rational(0)}, {-d, Rational(0)}, {Rational(0), d}, {Rational(0), -d}})
          EXPECT_NE(label_name(truth(c, layer, x + dx, y + dy)), kind);
    };
    const std::string type = e["geometry"]["type"];
    if (type == "MultiPoint") {
      ASSERT_EQ(e["exact"].size(), e["geometry"]["coordinates"].size());
      for (const auto& p : e["exact"]) {
        const auto x = rational_of(p["x"]), y = rational_of(p["y"]);
        ASSERT_TRUE(x && y) << "points are rational";
        check_point(*x, *y, false);
        ++n.points;
      }
      continue;
    }
    ASSERT_EQ(type, "MultiLineString");
    ASSERT_EQ(e["exact"].size(), e["geometry"]["coordinates"].size());
    for (const auto& cv : e["exact"]) {
      const auto ax = rational_of(cv["source"]["x"]), ay = rational_of(cv["source"]["y"]);
      const auto bx = rational_of(cv["target"]["x"]), by = rational_of(cv["target"]["y"]);
      if (cv["type"] != "segment" || !ax || !ay || !bx || !by) {
        ++n.unsampled_curves;
        continue;
      }
      // Normal of the segment, for the points slightly off it on both sides.
      const Rational nx = -(*by - *ay), ny = *bx - *ax;
      const Rational m = CGAL::max(CGAL::abs(nx), CGAL::abs(ny));
      for (int k = 1; k < 8; ++k) {
        const Rational s(k, 8);
        const Rational x = *ax + s * (*bx - *ax), y = *ay + s * (*by - *ay);
        check_point(x, y, true);
        for (int side : {1, -1})
          EXPECT_NE(label_name(truth(c, layer, x + side * d * nx / m, y + side * d * ny / m)), kind);
        ++n.segment_points;
      }
    }
  }
}

Entry_check check_entries(const Computed& c, const std::string& name) {
  Entry_check n;
  check_entries_into(c, name, n);
  return n;
}

}  // namespace

// tests/data/degenerate/point_umbra.json: the umbra is the single point (0, 0) (its comment).
TEST(LowerDimensional, PointUmbra) {
  const auto c = compute("degenerate/point_umbra.json");
  ASSERT_TRUE(c->json.contains("lower_dimensional"));
  EXPECT_EQ(c->vc->classify_light(0, Rational(0), Rational(0)), Label::umbra);
  EXPECT_NE(c->vc->classify_light(0, Rational(1, 1000), Rational(0)), Label::umbra);
  std::set<std::string> layers_with_origin;
  for (const auto& e : c->json["lower_dimensional"]) {
    if (e["kind"] != "umbra") continue;
    ASSERT_EQ(e["geometry"]["type"], "MultiPoint") << "the umbra is a point, no segment";
    for (const auto& p : e["exact"])
      if (rational_of(p["x"]) == Rational(0) && rational_of(p["y"]) == Rational(0)) layers_with_origin.insert(e["light"]);
  }
  EXPECT_EQ(layers_with_origin, (std::set<std::string>{"L", "*"}));
  const Entry_check n = check_entries(*c, "point_umbra");
  EXPECT_GE(n.points, 2u);
  // The regions are unchanged: no umbra region of positive area.
  for (const auto& r : c->json["regions"])
    if (r["kind"] == "umbra") EXPECT_TRUE(r["geometry"]["coordinates"].empty());
}

// The entries of `kind` in layers L and "*" are segments of x = 0 that cover y in [lo, hi]
// exactly, without gap or overlap (total length hi - lo), their ends labelled `kind` by the
// classifier (both regions are closed); every entry passes check_entries.
void expect_vertical_segment(const Computed& c, const std::string& name, const std::string& kind, const Rational& lo_want,
                             const Rational& hi_want, const std::vector<std::string>& layers = {"L", "*"}) {
  ASSERT_TRUE(c.json.contains("lower_dimensional"));
  for (const std::string& layer : layers) {
    SCOPED_TRACE(layer);
    Rational lo(100), hi(-100), length(0);
    int curves = 0;
    for (const auto& e : c.json["lower_dimensional"]) {
      if (e["light"] != layer || e["geometry"]["type"] != "MultiLineString") continue;
      EXPECT_EQ(e["kind"], kind);
      for (const auto& cv : e["exact"]) {
        ASSERT_EQ(cv["type"], "segment");
        const auto ax = rational_of(cv["source"]["x"]), ay = rational_of(cv["source"]["y"]);
        const auto bx = rational_of(cv["target"]["x"]), by = rational_of(cv["target"]["y"]);
        ASSERT_TRUE(ax && ay && bx && by);
        EXPECT_EQ(*ax, 0);
        EXPECT_EQ(*bx, 0);
        lo = CGAL::min(lo, CGAL::min(*ay, *by));
        hi = CGAL::max(hi, CGAL::max(*ay, *by));
        length += CGAL::abs(*by - *ay);
        ++curves;
        EXPECT_EQ(label_name(truth(c, layer, *ax, *ay)), kind);
        EXPECT_EQ(label_name(truth(c, layer, *bx, *by)), kind);
      }
    }
    EXPECT_GT(curves, 0);
    EXPECT_EQ(lo, lo_want);
    EXPECT_EQ(hi, hi_want);
    EXPECT_EQ(length, hi_want - lo_want) << "the pieces do not overlap and leave no gap";
  }
  const Entry_check n = check_entries(c, name);
  EXPECT_GE(n.segment_points, 14u);
  EXPECT_EQ(n.unsampled_curves, 0u);
}

// tests/data/degenerate/segment_umbra.json: the umbra is the segment x = 0, |y| <= 3/2.
TEST(LowerDimensional, SegmentUmbra) {
  const auto c = compute("degenerate/segment_umbra.json");
  expect_vertical_segment(*c, "segment_umbra", "umbra", Rational(-3, 2), Rational(3, 2));
  // Beyond the ends, on the same line: not umbra (the comment: penumbra at (0, 8/5)).
  EXPECT_NE(c->vc->classify_light(0, Rational(0), Rational(8, 5)), Label::umbra);
  EXPECT_NE(c->vc->classify_light(0, Rational(0), Rational(-8, 5)), Label::umbra);
}

// tests/data/degenerate/gap_penumbra_full.json: the light is seen whole, touched on both sides,
// on the segment x = 0, |y| <= 7 (penumbra/full inside the penumbra).
TEST(LowerDimensional, GapPenumbraFull) {
  const auto c = compute("degenerate/gap_penumbra_full.json");
  expect_vertical_segment(*c, "gap_penumbra_full", "penumbra/full", Rational(-7), Rational(7));
  EXPECT_EQ(c->vc->classify_light(0, Rational(0), Rational(8)), Label::full);
  EXPECT_EQ(c->vc->classify_light(0, Rational(1, 1000), Rational(0)), Label::penumbra);
}

// tests/data/degenerate/gap_two_lights.json: the combined layer. Penumbra/full on x = 0 for
// y in [-7, 7] (L), [-270/19, -130/19] (L2) and [-270/19, 7] ("*"); a point umbra of L2 at
// (0, -200/9), not in "*".
TEST(LowerDimensional, GapTwoLights) {
  const auto c = compute("degenerate/gap_two_lights.json");
  expect_vertical_segment(*c, "gap_two_lights", "penumbra/full", Rational(-7), Rational(7), {"L"});
  expect_vertical_segment(*c, "gap_two_lights", "penumbra/full", Rational(-270, 19), Rational(-130, 19), {"L2"});
  expect_vertical_segment(*c, "gap_two_lights", "penumbra/full", Rational(-270, 19), Rational(7), {"*"});
  std::set<std::string> with_point;
  for (const auto& e : c->json["lower_dimensional"])
    if (e["geometry"]["type"] == "MultiPoint")
      for (const auto& p : e["exact"])
        if (rational_of(p["x"]) == Rational(0) && rational_of(p["y"]) == Rational(-200, 9)) {
          EXPECT_EQ(e["kind"], "umbra");
          with_point.insert(e["light"]);
        }
  EXPECT_EQ(with_point, (std::set<std::string>{"L2"}));
}

// The other degenerate scenes the shadows answer: whatever they list passes the independent check.
TEST(LowerDimensional, DegenerateScenesEntriesAgreeWithTheClassifier) {
  for (const char* name : {"single_occluder.json", "boxes.json", "degenerate/flat_light_over_boxes.json",
                           "degenerate/coplanar_light_face.json", "degenerate/grid_3x3.json", "degenerate/slit.json",
                           "degenerate/equal_heights.json"}) {
    SCOPED_TRACE(name);
    const auto c = compute(name);
    const Entry_check n = check_entries(*c, name);
    std::cout << name << ": " << n.points << " points, " << n.segment_points << " segment points checked, "
              << n.unsampled_curves << " curves not sampled\n";
  }
}

// Generic scenes: no lower-dimensional pass, no key (their result.json is unchanged).
TEST(LowerDimensional, GenericScenesHaveNoKey) {
  for (const char* name : {"four_triangles.json", "high_occluder_generic.json", "joint_umbra_generic.json",
                           "triangle_light_generic.json"}) {
    SCOPED_TRACE(name);
    const auto c = compute(name);
    EXPECT_TRUE(c->skeleton.candidates.empty());
    EXPECT_FALSE(c->json.contains("lower_dimensional"));
    for (const Shadow_layer& l : c->result.layers) EXPECT_TRUE(l.lower_dimensional.empty());
  }
}

namespace {

Poly_t poly(const Rational& c0, const Rational& c1 = 0, const Rational& c2 = 0) {
  Poly_t p;
  p.c = {c0, c1, c2};
  return p;
}

Trace direct_trace(const Poly_t& X, const Poly_t& Y, const Poly_t& W, const std::array<Rational, 6>& c, const Rational& t0,
                   const Rational& t1) {
  Trace tr;
  tr.X = X;
  tr.Y = Y;
  tr.W = W;
  tr.conic = c;  // primitive already
  tr.linear = c[0] == 0 && c[1] == 0 && c[2] == 0;
  tr.t0 = t0;
  tr.t1 = t1;
  return tr;
}

}  // namespace

// Plane_arrangement::lower_dimensional on hand-made curves in [-3, 3]^2: the circle
// x^2 + y^2 = 1 (t in [-20, 20] of ((1 - t^2), 2t) / (1 + t^2)), the ellipse x^2 + 4 y^2 = 4 (the
// same, x doubled), the lines y = 4/5 and x = 3y. The own label of a point is the set of curves
// through it (bits 1, 2, 4, 8, from exact conic values); every face gets 0 (not sign-constant:
// the conics are open near (-1, 0) and (-2, 0)), so every edge is listed, and its own label must
// be exactly its own curve's bit (its rational point lies on it, and on no other curve), which
// checks the conic case of the rational point inside an edge. The vertices are listed where
// several curves meet at a rational point (the crossings are built from algebraic parameters,
// so this checks that their rational coordinates are recognised): the circle and the ellipse touch at (0, +-1) (bits
// 1 + 2); y = 4/5 meets the circle at (+-3/5, 4/5) (1 + 4), the ellipse at (+-6/5, 4/5) (2 + 4),
// and x = 3y at (12/5, 4/5) (4 + 8); x = 3y meets the circle and the ellipse at x = +-3 / sqrt 10
// and x = +-6 / sqrt 13: four algebraic vertices, counted, not classified. The vertical tangents
// (+-1, 0), (+-2, 0) lie on one curve: same label as their edges, not listed.
TEST(LowerDimensional, ArrangementOwnLabels) {
  const std::array<Rational, 6> circle{1, 1, 0, 0, 0, -1}, ellipse{1, 4, 0, 0, 0, -4}, horizontal{0, 0, 0, 0, 5, -4},
      slanted{0, 0, 0, 1, -3, 0};
  const std::vector<Trace> traces{
      direct_trace(poly(1, 0, -1), poly(0, 2), poly(1, 0, 1), circle, -20, 20),
      direct_trace(poly(2, 0, -2), poly(0, 2), poly(1, 0, 1), ellipse, -20, 20),
      direct_trace(poly(0, 1), poly(Rational(4, 5)), poly(1), horizontal, -5, 5),
      direct_trace(poly(0, 3), poly(0, 1), poly(1), slanted, -5, 5),
  };
  const auto own = [&](const Rational& x, const Rational& y) {
    int bits = 0;
    for (int i = 0; i < 4; ++i)
      if (conic_value(traces[i].conic, x, y) == 0) bits |= 1 << i;
    return bits;
  };
  const Window w{Rational(-3), Rational(-3), Rational(3), Rational(3)};
  {
    Plane_arrangement arr(w);
    arr.insert_traces(traces);
    arr.label_faces([](const Rational&, const Rational&) { return 0; });
    const Lower_dimensional_parts p = arr.lower_dimensional(own, [](int l, int r) { return l == r ? l : -1; }, 0.01);
    EXPECT_EQ(p.edges.size(), arr.edge_count()) << "every edge lies on a curve: own label >= 1, faces 0";
    ASSERT_EQ(p.edge_labels.size(), p.edges.size());
    for (std::size_t i = 0; i < p.edges.size(); ++i) {
      const int tr = arr.curves().at(p.edges[i].curve).trace;
      ASSERT_GE(tr, 0);
      EXPECT_EQ(p.edge_labels[i], 1 << tr) << "edge " << i << ": its point lies on its own curve only";
    }
    std::map<std::pair<Rational, Rational>, int> got;
    for (std::size_t i = 0; i < p.points.size(); ++i) got[p.points[i]] = p.point_labels[i];
    const std::map<std::pair<Rational, Rational>, int> want{
        {{Rational(0), Rational(1)}, 3},           {{Rational(0), Rational(-1)}, 3},
        {{Rational(3, 5), Rational(4, 5)}, 5},     {{Rational(-3, 5), Rational(4, 5)}, 5},
        {{Rational(6, 5), Rational(4, 5)}, 6},     {{Rational(-6, 5), Rational(4, 5)}, 6},
        {{Rational(12, 5), Rational(4, 5)}, 12},
    };
    EXPECT_EQ(got, want);
    EXPECT_EQ(p.points.size(), want.size());
    EXPECT_EQ(p.algebraic_vertices_skipped, 4u);
  }
}
