// Tests of the discontinuity mesh (discontinuity.h, docs/discontinuity-mesh.md):
//   (a) faces against the descriptor computed directly at random exact points (light_view, no
//       arrangement), and the two sides of every kept edge against each other;
//   (b) the shadows' umbra/penumbra and penumbra/full boundaries lie on mesh edges;
//   (c) a scene whose mesh is derived by hand (tests/data/dmesh_triangle_over_triangle.json);
//   (d) the order tags against finite differences of the certified irradiance (irradiance.h);
//   (e) objects resting on the plane: the order-0 edges of footprints against the certified E at
//       exact points on both sides at shrinking distances, and a resting light refused;
//   (f) each face's closed-form expression (descriptor_irradiance: the cycles rebuilt from the
//       face's descriptor alone) against the certified E at random exact points of the face.
#include "penumbra/discontinuity.h"
#include "penumbra/irradiance.h"
#include "penumbra/shadows.h"
#include "penumbra/skeleton.h"
#include "penumbra/traces.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

using namespace penumbra;
using penumbra::testing::load;

namespace {

struct Meshed {
  Scene scene;
  Skeleton skeleton;
  std::unique_ptr<View_classifier> vc;
  Window window;
  double tolerance = 0;
  Discontinuity_mesh mesh;
};

std::unique_ptr<Meshed> mesh_of(const std::string& file, int light_rank = 0) {
  auto m = std::make_unique<Meshed>();
  m->scene = load(file);
  Skeleton_options so;
  so.scope = Skeleton_scope::full;
  m->skeleton = compute_skeleton(m->scene, so);
  m->vc = std::make_unique<View_classifier>(m->scene);
  m->window = default_window(*m->vc);
  const double w = CGAL::to_double(m->window.x1 - m->window.x0), h = CGAL::to_double(m->window.y1 - m->window.y0);
  m->tolerance = std::hypot(w, h) / 2000;
  m->mesh = discontinuity_mesh(m->scene, m->skeleton, *m->vc, light_rank, m->window, m->tolerance);
  return m;
}

Rational random_in(std::mt19937& rng, const Rational& lo, const Rational& hi) {
  std::uniform_int_distribution<int> d(1, 99990);
  return lo + (hi - lo) * Rational(d(rng), 99991);
}

// A point of the edge's polyline near its middle and the unit-ish normal there (doubles: the
// tests below only need points near the edge, checked exactly where it matters).
bool middle_and_normal(const Polyline_2& pl, std::array<double, 2>& mid, std::array<double, 2>& n) {
  if (pl.size() < 2) return false;
  const std::size_t i = (pl.size() - 1) / 2;
  const auto& a = pl[i];
  const auto& b = pl[i + 1];
  mid = {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2};
  const double dx = b[0] - a[0], dy = b[1] - a[1], l = std::hypot(dx, dy);
  if (!(l > 0)) return false;
  n = {-dy / l, dx / l};
  return true;
}

// The curve r x^2 + s y^2 + t xy + u x + v y + w scaled so its first non-zero coefficient is 1.
std::array<Rational, 6> normalised(std::array<Rational, 6> c) {
  for (const Rational& v : c)
    if (v != 0) {
      const Rational f = v;
      for (Rational& x : c) x /= f;
      break;
    }
  return c;
}

const char* kScenes[] = {"four_triangles.json", "triangle_light_generic.json", "high_occluder_generic.json",
                         "dmesh_triangle_over_triangle.json", "resting/cube_small_light.json",
                         "degenerate/on_floor_face.json"};

}  // namespace

// (a) Two points in one face have equal descriptors: every random point's descriptor, computed
// directly from light_view, equals that of the face the mesh locates it in (whose label came
// from another point, the face's sample); and the two sides of each kept edge differ.
TEST(Discontinuity, FacesHaveOneDescriptor) {
  for (const char* file : kScenes) {
    SCOPED_TRACE(file);
    auto m = mesh_of(file);
    const Discontinuity_mesh& mesh = m->mesh;
    ASSERT_FALSE(mesh.edges.empty());
    ASSERT_GT(mesh.descriptors.size(), 3u);
    std::mt19937 rng(7);
    std::vector<std::pair<Rational, Rational>> pts;
    for (int i = 0; i < 300; ++i)
      pts.emplace_back(random_in(rng, m->window.x0, m->window.x1), random_in(rng, m->window.y0, m->window.y1));
    const std::vector<int> labels = mesh.map->labels_at(pts);
    int checked = 0;
    std::set<int> seen;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (labels[i] < 0) continue;
      ++checked;
      seen.insert(labels[i]);
      EXPECT_EQ(visible_descriptor(*m->vc, 0, pts[i].first, pts[i].second), mesh.descriptors.at(labels[i]))
          << "at " << pts[i].first << " " << pts[i].second;
    }
    EXPECT_GT(checked, 290);
    EXPECT_GT(seen.size(), 3u);
    // Every face's own sample: its descriptor is the face's.
    for (const Discontinuity_face& f : mesh.faces)
      EXPECT_EQ(visible_descriptor(*m->vc, 0, f.x, f.y), mesh.descriptors.at(f.descriptor));
    // The two sides of each kept edge.
    const double eps = m->tolerance / 20;
    int sides = 0;
    for (const Discontinuity_edge& e : mesh.edges) {
      std::array<double, 2> mid, n;
      if (!middle_and_normal(e.polyline, mid, n)) continue;
      const std::pair<Rational, Rational> p{Rational(mid[0] + eps * n[0]), Rational(mid[1] + eps * n[1])};
      const std::pair<Rational, Rational> q{Rational(mid[0] - eps * n[0]), Rational(mid[1] - eps * n[1])};
      const std::vector<int> l = mesh.map->labels_at({p, q});
      const std::set<int> both{e.label_left, e.label_right};
      if (l[0] < 0 || l[1] < 0 || l[0] == l[1] || std::set<int>{l[0], l[1]} != both) continue;  // near a vertex
      ++sides;
      EXPECT_NE(visible_descriptor(*m->vc, 0, p.first, p.second), visible_descriptor(*m->vc, 0, q.first, q.second));
    }
    EXPECT_GT(sides, static_cast<int>(mesh.edges.size()) / 2);
  }
}

// (b) The boundaries of `shadows` are in the mesh: each boundary curve's supporting curve is a mesh
// edge's, and points just on both sides of it where the classifier's labels differ lie in different
// mesh faces.
TEST(Discontinuity, ShadowBoundariesAreInTheMesh) {
  for (const char* file : kScenes) {
    SCOPED_TRACE(file);
    auto m = mesh_of(file);
    Shadow_options o;
    o.window = m->window;
    o.verify_grid = 0;
    o.light_rank = 0;
    const Shadow_result r = compute_shadows(m->scene, m->skeleton, *m->vc, o);
    std::set<std::array<Rational, 6>> mesh_curves;
    for (const Discontinuity_edge& e : m->mesh.edges) mesh_curves.insert(normalised(e.coefficients));
    int boundary = 0, sided = 0;
    const double eps = m->tolerance / 20;
    for (const auto* cs : {&r.layers[0].umbra_penumbra, &r.layers[0].penumbra_full})
      for (const Shadow_boundary_curve& c : *cs) {
        ++boundary;
        EXPECT_TRUE(mesh_curves.count(normalised(c.coefficients))) << "a boundary curve is not a mesh curve";
        std::array<double, 2> mid, n;
        if (!middle_and_normal(c.polyline, mid, n)) continue;
        const Rational px(mid[0] + eps * n[0]), py(mid[1] + eps * n[1]);
        const Rational qx(mid[0] - eps * n[0]), qy(mid[1] - eps * n[1]);
        if (m->vc->classify_light(0, px, py) == m->vc->classify_light(0, qx, qy)) continue;
        ++sided;
        const std::vector<int> l = m->mesh.map->labels_at({{px, py}, {qx, qy}});
        EXPECT_NE(l[0], l[1]);
      }
    EXPECT_GT(boundary, 0);
    EXPECT_GT(sided, boundary / 2);
  }
}

// (c) The scene's comment derives its mesh: the 18 segments between the 9 points 2p - a (p a vertex
// of the occluder at z = 4, a of the light at z = 8): [2p - a, 2r - a] for each light vertex a and
// occluder edge p r, [2p - a, 2p - b] for each occluder vertex p and light edge a b.
TEST(Discontinuity, HandTriangleOverTriangle) {
  auto m = mesh_of("dmesh_triangle_over_triangle.json");
  using Pt = std::array<Rational, 2>;
  const std::vector<Pt> L = {{0, 0}, {4, 1}, {1, 3}};
  const std::vector<Pt> O = {{1, 1}, {3, 2}, {1, Rational(5, 2)}};
  const auto shadow = [](const Pt& p, const Pt& a) { return Pt{2 * p[0] - a[0], 2 * p[1] - a[1]}; };
  std::vector<std::pair<Pt, Pt>> segments;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      segments.push_back({shadow(O[j], L[i]), shadow(O[(j + 1) % 3], L[i])});  // light vertex, occluder edge
      segments.push_back({shadow(O[i], L[j]), shadow(O[i], L[(j + 1) % 3])});  // occluder vertex, light edge
    }
  std::set<std::array<Rational, 6>> hand_lines;
  for (const auto& [a, b] : segments)
    hand_lines.insert(normalised({0, 0, 0, b[1] - a[1], a[0] - b[0], b[0] * a[1] - a[0] * b[1]}));
  ASSERT_EQ(hand_lines.size(), 18u);
  std::set<std::array<Rational, 6>> mesh_lines;
  for (const Discontinuity_edge& e : m->mesh.edges) {
    EXPECT_FALSE(e.conic);
    EXPECT_EQ(e.order, 2);
    mesh_lines.insert(normalised(e.coefficients));
  }
  EXPECT_EQ(mesh_lines, hand_lines);
  // Every hand segment is covered by mesh edges: its points at 1/4, 1/3, 1/2, 2/3, 3/4 lie on an
  // edge or a vertex (exact point location answers -2 there).
  for (const auto& [a, b] : segments)
    for (const Rational& t : {Rational(1, 4), Rational(1, 3), Rational(1, 2), Rational(2, 3), Rational(3, 4)}) {
      const Rational x = a[0] + t * (b[0] - a[0]), y = a[1] + t * (b[1] - a[1]);
      EXPECT_EQ(m->mesh.map->labels_at({{x, y}})[0], -2) << "at " << x << " " << y;
    }
  // And nothing else: every mesh edge's end points lie within its hand segment's extent (doubles,
  // at the tolerance of the exact end points' approximations).
  for (const Discontinuity_edge& e : m->mesh.edges) {
    bool inside = false;
    for (const auto& [a, b] : segments) {
      if (normalised({0, 0, 0, b[1] - a[1], a[0] - b[0], b[0] * a[1] - a[0] * b[1]}) != normalised(e.coefficients)) continue;
      const double x0 = std::min(CGAL::to_double(a[0]), CGAL::to_double(b[0])) - 1e-9,
                   x1 = std::max(CGAL::to_double(a[0]), CGAL::to_double(b[0])) + 1e-9,
                   y0 = std::min(CGAL::to_double(a[1]), CGAL::to_double(b[1])) - 1e-9,
                   y1 = std::max(CGAL::to_double(a[1]), CGAL::to_double(b[1])) + 1e-9;
      const auto in = [&](const Exact_coordinate& x, const Exact_coordinate& y) {
        return x0 <= x.approx && x.approx <= x1 && y0 <= y.approx && y.approx <= y1;
      };
      inside = inside || (in(e.source[0], e.source[1]) && in(e.target[0], e.target[1]));
    }
    EXPECT_TRUE(inside) << "a mesh edge off the hand segments";
  }
}

namespace {

// Finite differences of the certified E along the line p + s n at s = k h (k = -2 .. 2), with
// bounds of their errors from the enclosures' widths.
struct Differences {
  double jump0, jump1, jump2;  // E(+h) - E(-h); right minus left first and second differences
  double noise0, noise1, noise2;
};
Differences differences(const View_classifier& vc, const Rational& px, const Rational& py, const Rational& nx,
                        const Rational& ny, const Rational& h) {
  double e[5], width = 0;
  for (int k = -2; k <= 2; ++k) {
    const Irradiance_interval b = light_irradiance(vc, 0, px + k * h * nx, py + k * h * ny).bound;
    e[k + 2] = b.value();
    width = std::max(width, b.hi - b.lo);
  }
  const double hd = CGAL::to_double(h);
  Differences d;
  d.jump0 = e[3] - e[1];
  d.jump1 = ((e[3] - e[2]) - (e[2] - e[1])) / hd;
  d.jump2 = ((e[4] - 2 * e[3] + e[2]) - (e[2] - 2 * e[1] + e[0])) / (hd * hd);
  d.noise0 = 2 * width;
  d.noise1 = 4 * width / hd;
  d.noise2 = 8 * width / (hd * hd);
  return d;
}

}  // namespace

// (d) Order 2 across the tagged edges: E and its first derivative continuous (their jumps across
// the edge shrink like h), the second derivative not (the jump of the one-sided second differences
// tends to a non-zero limit); in a face interior, the control, that jump shrinks like h too.
TEST(Discontinuity, OrderTagsAgainstFiniteDifferences) {
  for (const char* file : {"dmesh_triangle_over_triangle.json", "four_triangles.json"}) {
    SCOPED_TRACE(file);
    auto m = mesh_of(file);
    const double diag = m->tolerance * 2000;
    int tested = 0;
    for (const Discontinuity_edge& e : m->mesh.edges) {
      if (e.conic || tested >= 6) continue;
      ASSERT_EQ(e.order, 2);
      // A rational point of the edge's line: the polyline's middle projected onto it exactly.
      std::array<double, 2> mid, nd;
      if (!middle_and_normal(e.polyline, mid, nd)) continue;
      const Rational u = e.coefficients[3], v = e.coefficients[4], w = e.coefficients[5];
      const Rational mx(mid[0]), my(mid[1]);
      const Rational f = (u * mx + v * my + w) / (u * u + v * v);
      const Rational px = mx - f * u, py = my - f * v;
      // The unit-ish normal (u, v) / max(|u|, |v|), exact.
      const Rational s = CGAL::max(CGAL::abs(u), CGAL::abs(v));
      const Rational nx = u / s, ny = v / s;
      const Rational h0 = Rational(simplest_rational(Rational(diag / 2000), Rational(diag / 1000)));
      // The five points of the smallest and the largest step lie in the edge's two faces.
      bool clean = true;
      for (const Rational& h : {h0, h0 / 4}) {
        std::vector<std::pair<Rational, Rational>> q;
        for (int k : {-2, -1, 1, 2}) q.emplace_back(px + k * h * nx, py + k * h * ny);
        const std::vector<int> l = m->mesh.map->labels_at(q);
        clean = clean && l[0] >= 0 && l[0] == l[1] && l[2] >= 0 && l[2] == l[3] && l[1] != l[2];
      }
      if (!clean) continue;
      ++tested;
      const Differences a = differences(*m->vc, px, py, nx, ny, h0), b = differences(*m->vc, px, py, nx, ny, h0 / 4);
      SCOPED_TRACE("edge at " + std::to_string(mid[0]) + " " + std::to_string(mid[1]));
      // Continuous value and slope: both jumps shrink about 4 times when h does.
      EXPECT_LT(std::abs(b.jump0), 0.4 * std::abs(a.jump0) + a.noise0 + b.noise0);
      EXPECT_LT(std::abs(b.jump1), 0.4 * std::abs(a.jump1) + a.noise1 + b.noise1);
      // A jump of the second derivative: about the same at both steps, and clearly non-zero.
      EXPECT_GT(std::abs(a.jump2), 10 * (a.noise2 + b.noise2));
      EXPECT_LT(std::abs(b.jump2 - a.jump2), 0.35 * std::abs(a.jump2) + a.noise2 + b.noise2);
    }
    EXPECT_GE(tested, 3);
    // Control (a test that can fail): inside a face the jump of the second differences vanishes
    // (like h), at random points whose stencil lies in one face of partial visibility.
    int controls = 0;
    std::mt19937 rng(11);
    const Rational h0 = simplest_rational(Rational(diag / 2000), Rational(diag / 1000)), nx(3, 5), ny(4, 5);
    for (int trial = 0; trial < 400 && controls < 3; ++trial) {
      const Rational x = random_in(rng, m->window.x0, m->window.x1), y = random_in(rng, m->window.y0, m->window.y1);
      std::vector<std::pair<Rational, Rational>> q;
      for (int k : {-2, -1, 0, 1, 2}) q.emplace_back(x + k * h0 * nx, y + k * h0 * ny);
      const std::vector<int> l = m->mesh.map->labels_at(q);
      if (l[2] < 0 || std::any_of(l.begin(), l.end(), [&](int v) { return v != l[2]; })) continue;
      const std::string& d = m->mesh.descriptors[l[2]];
      if (d == "none" || d == "all") continue;
      ++controls;
      const Differences a = differences(*m->vc, x, y, nx, ny, h0), b = differences(*m->vc, x, y, nx, ny, h0 / 4);
      EXPECT_LT(std::abs(b.jump2), 0.5 * std::abs(a.jump2) + a.noise2 + b.noise2);
    }
    EXPECT_GE(controls, 1);
  }
}

// The CLI hook: `shadows --discontinuity-mesh` writes the mesh the library computes (same edges,
// orders, faces and descriptors), `--svg` draws it; without the option there is no such key.
TEST(Discontinuity, CliWritesTheMesh) {
  auto m = mesh_of("dmesh_triangle_over_triangle.json");
  const std::string dir = penumbra::testing::temp_dir();
  const std::string scene = penumbra::testing::data("dmesh_triangle_over_triangle.json");
  const penumbra::testing::Run r =
      penumbra::testing::run_cli("shadows " + scene + " --discontinuity-mesh -o " + dir + "/r.json --svg " + dir + "/r.svg");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir + "/r.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains("discontinuity_mesh"));
  ASSERT_EQ(j["discontinuity_mesh"].size(), 1u);
  const nlohmann::json& dm = j["discontinuity_mesh"][0];
  EXPECT_EQ(dm["light"], "L");
  ASSERT_EQ(dm["edges"].size(), m->mesh.edges.size());
  for (std::size_t i = 0; i < m->mesh.edges.size(); ++i) {
    EXPECT_EQ(dm["edges"][i]["order"], m->mesh.edges[i].order);
    EXPECT_EQ(dm["edges"][i]["features"].size(), 2u);
    EXPECT_EQ(dm["edges"][i]["conic"][3], to_string(m->mesh.edges[i].coefficients[3]));
  }
  ASSERT_EQ(dm["faces"].size(), m->mesh.faces.size());
  EXPECT_EQ(dm["descriptors"].size(), m->mesh.descriptors.size());
  // Every written face sample, read back exactly, has the written descriptor.
  for (const nlohmann::json& f : dm["faces"]) {
    const Rational x = parse_rational(f["sample"][0].get<std::string>()), y = parse_rational(f["sample"][1].get<std::string>());
    EXPECT_EQ(visible_descriptor(*m->vc, 0, x, y), dm["descriptors"][f["descriptor"].get<int>()].get<std::string>());
  }
  std::ifstream svg(dir + "/r.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("discontinuity mesh, order 2"), std::string::npos);
  const penumbra::testing::Run plain = penumbra::testing::run_cli("shadows " + scene + " -o " + dir + "/p.json");
  ASSERT_EQ(plain.status, 0) << plain.err;
  std::ifstream pin(dir + "/p.json");
  EXPECT_FALSE(nlohmann::json::parse(pin).contains("discontinuity_mesh"));
}

namespace {

double e_at(const View_classifier& vc, const Rational& x, const Rational& y, double* hi = nullptr) {
  const Irradiance_interval b = light_irradiance(vc, 0, x, y).bound;
  if (hi) *hi = b.hi;
  return b.value();
}

// Whether (x, y) lies on an edge of the mesh of the given order (exact point location says -2 on
// an edge; the edge is then found among the kept segments through the point, exactly).
bool on_edge_of_order(const Discontinuity_mesh& mesh, const Rational& x, const Rational& y, int order) {
  if (mesh.map->labels_at({{x, y}})[0] != -2) return false;
  for (const Discontinuity_edge& e : mesh.edges) {
    if (e.conic || e.order != order || conic_value(e.coefficients, x, y) != 0) continue;
    const double lo0 = std::min(e.source[0].approx, e.target[0].approx) - 1e-9,
                 hi0 = std::max(e.source[0].approx, e.target[0].approx) + 1e-9,
                 lo1 = std::min(e.source[1].approx, e.target[1].approx) - 1e-9,
                 hi1 = std::max(e.source[1].approx, e.target[1].approx) + 1e-9;
    const double px = CGAL::to_double(x), py = CGAL::to_double(y);
    if (lo0 <= px && px <= hi0 && lo1 <= py && py <= hi1) return true;
  }
  return false;
}

}  // namespace

// (e) resting/cube_small_light.json (its comment derives the regions): the footprint [0, 1]^2 is
// umbra, the face x = 1 looks at the light, so just outside it q sees the whole light while just
// inside nothing: x = 1 is an order-0 edge, and E jumps there: the certified E at (1 - h, 1/2) is
// exactly 0 and at (1 + h, 1/2) it tends, as h shrinks, to the irradiance of the whole light at
// (1, 1/2) computed independently (Lambert's formula over the light's four vertices from there).
// Across the footprint edges y = 0 and y = 1 (the face y = 0 contains the light's edge y = 0: a
// strip of the light of width ~ h is seen at distance h) E tends to 0 like h: order 1 (E(1/2, -h)
// shrinks 100 times when h does, not 10^4 times as a jump of E'' only would give).
TEST(Discontinuity, FootprintJumpIsOrderZero) {
  auto m = mesh_of("resting/cube_small_light.json");
  const Discontinuity_mesh& mesh = m->mesh;
  for (int k = 1; k < 8; ++k) {
    EXPECT_TRUE(on_edge_of_order(mesh, Rational(1), Rational(k, 8), 0)) << "at (1, " << k << "/8)";
    EXPECT_TRUE(on_edge_of_order(mesh, Rational(k, 8), Rational(0), 1)) << "at (" << k << "/8, 0)";
    EXPECT_TRUE(on_edge_of_order(mesh, Rational(k, 8), Rational(1), 1)) << "at (" << k << "/8, 1)";
  }
  // Every order-0 edge lies on x = 1 (the only footprint edge facing the light).
  int zeros = 0;
  for (const Discontinuity_edge& e : mesh.edges)
    if (e.order == 0) {
      ++zeros;
      EXPECT_EQ(normalised(e.coefficients), normalised({0, 0, 0, 1, 0, -1}));
    }
  EXPECT_GE(zeros, 1);
  // The limit from outside: the whole light [5,6] x [0,1] x {10} from (1, 1/2), 1/2 sum over its
  // edges (counter-clockwise as seen from below); the reference for E(1 + h, 1/2).
  const std::vector<Vector_3> dirs = {{4, Rational(-1, 2), 10}, {4, Rational(1, 2), 10}, {5, Rational(1, 2), 10},
                                      {5, Rational(-1, 2), 10}};
  Irradiance_interval lim = lambert_directions(Vector_3(0, 0, 1), dirs);
  if (lim.value() < 0) lim = {-lim.hi, -lim.lo};
  ASSERT_GT(lim.lo, 0);
  double previous = 1e300;
  for (const Rational h : {Rational(1, 10), Rational(1, 100), Rational(1, 1000), Rational(1, 10000)}) {
    double hi = 1;
    e_at(*m->vc, 1 - h, Rational(1, 2), &hi);
    EXPECT_EQ(hi, 0) << "inside the footprint E is exactly 0";
    const double out = e_at(*m->vc, 1 + h, Rational(1, 2));
    const double gap = std::abs(out - lim.value());
    EXPECT_GT(out, 0.9 * lim.lo);
    EXPECT_LT(gap, 0.2 * previous + 1e-12) << "E(1 + h) tends to the whole light's E";
    previous = gap;
  }
  // Across y = 0, E(1/2, -h) tends to 0 like h (order 1).
  const double a = e_at(*m->vc, Rational(1, 2), Rational(-1, 1000)), b = e_at(*m->vc, Rational(1, 2), Rational(-1, 100000));
  EXPECT_GT(a, 0);
  EXPECT_GT(b, 0.005 * a);
  EXPECT_LT(b, 0.02 * a);
}

// (e) degenerate/on_floor_face.json: the crate [-1,1]^2 x [0,2] under the light [-1,1]^2 x [10,11]:
// every side of the crate is coplanar with a side of the light, so just outside a footprint edge q
// sees a strip of the light of width ~ h and E tends to 0 like h there: the footprint edges are
// kept (descriptor "none" inside, a partial view outside), of order 1, and none is of order 0.
TEST(Discontinuity, FootprintWithoutJump) {
  auto m = mesh_of("degenerate/on_floor_face.json");
  const Discontinuity_mesh& mesh = m->mesh;
  for (const Discontinuity_edge& e : mesh.edges) EXPECT_NE(e.order, 0);
  for (int k = -3; k <= 3; ++k) {
    const Rational t(k, 4);
    for (const auto& [x, y] : std::vector<std::pair<Rational, Rational>>{{1, t}, {-1, t}, {t, 1}, {t, -1}})
      EXPECT_TRUE(on_edge_of_order(mesh, x, y, 1)) << "footprint edge at " << x << " " << y;
  }
  double hi = 1;
  e_at(*m->vc, Rational(999, 1000), Rational(1, 3), &hi);
  EXPECT_EQ(hi, 0);
  const double a = e_at(*m->vc, Rational(1001, 1000), Rational(1, 3)),
               b = e_at(*m->vc, Rational(100001, 100000), Rational(1, 3));
  EXPECT_GT(a, 0);
  EXPECT_GT(b, 0.005 * a);
  EXPECT_LT(b, 0.02 * a);
}

// (e) A light resting on the plane is refused with a clear message (resting/floor_lamp.json).
TEST(Discontinuity, RestingLightRefused) {
  const Scene scene = load("resting/floor_lamp.json");
  Skeleton_options so;
  so.scope = Skeleton_scope::full;
  const Skeleton sk = compute_skeleton(scene, so);
  const View_classifier vc(scene);
  const Window w = default_window(vc);
  try {
    discontinuity_mesh(scene, sk, vc, 0, w, 0.01);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error_kind::not_supported);
    EXPECT_NE(std::string(e.what()).find("'lamp' rests on the receiving plane"), std::string::npos) << e.what();
  }
}

// (f) The expression of each face: E rebuilt from the face's descriptor alone (its named edges'
// images at the point, chained into cycles, Lambert's formula) equals the certified E computed by
// light_irradiance (light_view and a polygon-set difference) at random exact points of the face:
// their enclosures (each of relative width 1e-9) overlap. A wrong descriptor, a wrong orientation
// or a descriptor constant over a region where V's combinatorics change would fail it.
TEST(Discontinuity, FaceExpressionsAgainstPointEvaluation) {
  for (const char* file : kScenes) {
    SCOPED_TRACE(file);
    auto m = mesh_of(file);
    const Discontinuity_mesh& mesh = m->mesh;
    const int light_object = m->vc->lights().at(0);
    std::mt19937 rng(5);
    std::vector<std::pair<Rational, Rational>> pts;
    for (int i = 0; i < 600; ++i)
      pts.emplace_back(random_in(rng, m->window.x0, m->window.x1), random_in(rng, m->window.y0, m->window.y1));
    const std::vector<int> labels = mesh.map->labels_at(pts);
    std::map<int, int> per_face;
    int partial = 0, all = 0, none = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const int id = labels[i];
      if (id < 0 || per_face[id]++ >= 3) continue;
      const std::string& d = mesh.descriptors.at(id);
      const auto& [x, y] = pts[i];
      const Irradiance_interval f = descriptor_irradiance(m->scene, light_object, d, x, y);
      const Irradiance_interval c = light_irradiance(*m->vc, 0, x, y).bound;
      (d == "none" ? none : d == "all" ? all : partial)++;
      if (d == "none") {
        EXPECT_EQ(c.hi, 0) << "at " << x << " " << y;
        continue;
      }
      EXPECT_GT(f.lo, 0) << d;
      const double slack = 1e-12 * std::max(1.0, std::abs(c.hi));
      EXPECT_LE(f.lo, c.hi + slack) << d << " at " << x << " " << y << ": " << f.value() << " vs " << c.value();
      EXPECT_LE(c.lo, f.hi + slack) << d << " at " << x << " " << y << ": " << f.value() << " vs " << c.value();
    }
    EXPECT_GT(partial, 5);
    EXPECT_GT(all, 0);
    // The face samples too (one rational point strictly inside each face).
    for (const Discontinuity_face& face : mesh.faces) {
      const std::string& d = mesh.descriptors.at(face.descriptor);
      if (d == "none" || d == "edge-on") continue;
      const Irradiance_interval f = descriptor_irradiance(m->scene, light_object, d, face.x, face.y);
      const Irradiance_interval c = light_irradiance(*m->vc, 0, face.x, face.y).bound;
      EXPECT_TRUE(f.lo <= c.hi * (1 + 1e-12) && c.lo <= f.hi * (1 + 1e-12)) << d << ": " << f.value() << " vs " << c.value();
    }
  }
}

// (g) Through the CLI, the refusal of (e) is exit 2 with the message, and no output file at all:
// neither result.json (the shadows themselves would succeed) nor the pictures.
TEST(Discontinuity, CliRefusalWritesNoFile) {
  const std::string dir = penumbra::testing::temp_dir();
  const auto r = penumbra::testing::run_cli("shadows " + penumbra::testing::data("resting/floor_lamp.json") +
                                            " --discontinuity-mesh -o " + dir + "/r.json --svg " + dir + "/r.svg --png " +
                                            dir + "/r.png");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("'lamp' rests on the receiving plane"), std::string::npos) << r.err;
  for (const char* f : {"/r.json", "/r.svg", "/r.png"}) EXPECT_FALSE(std::filesystem::exists(dir + f)) << f;
  const auto ok = penumbra::testing::run_cli("shadows " + penumbra::testing::data("resting/floor_lamp.json") + " -o " + dir +
                                             "/r.json");
  EXPECT_EQ(ok.status, 0) << ok.err;  // the same scene without the mesh: the refusal is the mesh's
}
