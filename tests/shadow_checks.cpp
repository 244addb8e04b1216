// Shared checks of exact shadows against the exact classifier (shadow_checks.h); used by
// shadows_test and real_families_test.
#include "shadow_checks.h"

#include <gtest/gtest.h>

#include <cmath>

namespace penumbra::testing {


// By default with the skeleton `penumbra shadows` computes: only the arcs step 2 can use.
std::unique_ptr<Computed> compute(const Scene& s, Skeleton_scope scope, int verify_grid) {
  auto c = std::make_unique<Computed>();
  Skeleton_options so;
  so.scope = scope;
  c->skeleton = compute_skeleton(s, so);
  c->vc = std::make_unique<View_classifier>(s);
  Shadow_options o;
  o.verify_grid = verify_grid;     // 0 by default: the tests below do their own, independent checking
  o.keep_arrangement_curves = true;  // and the side marks, checked against the classifier
  c->result = compute_shadows(s, c->skeleton, *c->vc, o);
  c->json = nlohmann::json::parse(shadows_to_json(c->result));
  return c;
}

// Rational point in the window with a random 2^20 grid position plus a prime-denominator offset.
std::pair<Rational, Rational> random_point(const Window& w, std::mt19937& rng) {
  std::uniform_int_distribution<int> u(0, (1 << 20) - 1);
  const Rational fx = (Rational(u(rng)) + Rational(1, 7919)) / (1 << 20), fy = (Rational(u(rng)) + Rational(1, 7907)) / (1 << 20);
  return {w.x0 + fx * (w.x1 - w.x0), w.y0 + fy * (w.y1 - w.y0)};
}

Label truth(const Computed& c, const std::string& layer, const Rational& x, const Rational& y) {
  const Scene& s = c.vc->scene();
  const auto lights = s.light_indices();
  if (layer == "*") return lights.size() == 1 ? c.vc->classify_light(0, x, y) : c.vc->classify(x, y).combined;
  for (std::size_t i = 0; i < lights.size(); ++i)
    if (s.objects[lights[i]].name == layer) return c.vc->classify_light(static_cast<int>(i), x, y);
  ADD_FAILURE() << "no light " << layer;
  return Label::full;
}

// 1. The exact maps: labels_at equals the classifier at random points (every point not on an edge).
void check_exact_maps(const Computed& c, int n, std::mt19937& rng, const std::string& what) {
  const Window& w = c.result.window;
  ASSERT_EQ(c.result.maps.size(), c.result.layers.size());
  for (std::size_t L = 0; L < c.result.layers.size(); ++L) {
    std::vector<std::pair<Rational, Rational>> pts;
    for (int i = 0; i < n; ++i) pts.push_back(random_point(w, rng));
    const auto got = c.result.maps[L].labels_at(pts);
    int compared = 0;
    for (int i = 0; i < n; ++i) {
      const Label want = truth(c, c.result.layers[L].light, pts[i].first, pts[i].second);
      if (got[i] == -2 || want == Label::penumbra_full) continue;  // exactly on a boundary
      ASSERT_EQ(got[i], static_cast<int>(want)) << what << ", layer " << c.result.layers[L].light << ", point ("
                                                 << CGAL::to_double(pts[i].first) << ", " << CGAL::to_double(pts[i].second) << ")";
      ++compared;
    }
    EXPECT_GT(compared, n * 9 / 10) << what;
  }
}


double segment_distance(const P2d& p, const P2d& a, const P2d& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0;
  t = std::max(0.0, std::min(1.0, t));
  return std::hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
}

bool in_ring(const P2d& p, const nlohmann::json& ring) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const double xi = ring[i][0], yi = ring[i][1], xj = ring[j][0], yj = ring[j][1];
    if ((yi > p[1]) != (yj > p[1]) && p[0] < (xj - xi) * (p[1] - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

double ring_area(const nlohmann::json& ring) {
  double a = 0;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
    a += double(ring[j][0]) * double(ring[i][1]) - double(ring[i][0]) * double(ring[j][1]);
  return a / 2;
}

// 2. result.json read back: labels of points away from every boundary, from the GeoJSON
// polygons; the regions of each layer tile the window; ring orientations.
void check_json_regions(const Computed& c, int n, std::mt19937& rng, const std::string& what) {
  const nlohmann::json& j = c.json;
  const double tol = j["tolerance"];
  const double W = double(j["window"][2]) - double(j["window"][0]), H = double(j["window"][3]) - double(j["window"][1]);
  for (const Shadow_layer& layer : c.result.layers) {
    std::vector<std::vector<P2d>> curves;
    for (const auto& b : j["boundaries"]) {
      if (b["light"] != layer.light) continue;
      for (const auto& cv : b["curves"]) {
        std::vector<P2d> pl;
        for (const auto& p : cv["polyline"]) pl.push_back({p[0], p[1]});
        curves.push_back(pl);
      }
    }
    double area = 0;
    std::vector<std::pair<Label, const nlohmann::json*>> regions;
    for (const auto& r : j["regions"]) {
      if (r["light"] != layer.light) continue;
      ASSERT_EQ(r["geometry"]["type"], "MultiPolygon");
      const std::string kind = r["kind"];
      const Label l = kind == "umbra" ? Label::umbra : kind == "penumbra" ? Label::penumbra : Label::full;
      ASSERT_TRUE(kind == "umbra" || kind == "penumbra" || kind == "full") << kind;
      regions.emplace_back(l, &r["geometry"]["coordinates"]);
      for (const auto& poly : r["geometry"]["coordinates"]) {
        ASSERT_GE(poly.size(), 1u);
        for (std::size_t k = 0; k < poly.size(); ++k) {
          const double a = ring_area(poly[k]);
          if (k == 0) EXPECT_GT(a, 0) << what << ": outer rings are counter-clockwise";
          else EXPECT_LT(a, 0) << what << ": holes are clockwise";
          area += a;
          EXPECT_EQ(poly[k].front(), poly[k].back()) << "GeoJSON rings are closed";
        }
      }
    }
    EXPECT_NEAR(area, W * H, 1e-7 * W * H) << what << ": the regions of layer " << layer.light << " tile the window";
    int compared = 0;
    for (int i = 0; i < n; ++i) {
      const auto [x, y] = random_point(c.result.window, rng);
      const P2d p{CGAL::to_double(x), CGAL::to_double(y)};
      bool near = false;
      for (const auto& pl : curves) {
        for (std::size_t k = 0; k + 1 < pl.size() && !near; ++k) near = segment_distance(p, pl[k], pl[k + 1]) < 3 * tol;
        if (near) break;
      }
      if (near) continue;
      int hits = 0;
      Label got = Label::full;
      for (const auto& [l, coords] : regions)
        for (const auto& poly : *coords) {
          bool in = false;
          for (const auto& ring : poly) in = in != in_ring(p, ring);
          if (in) {
            ++hits;
            got = l;
          }
        }
      ASSERT_EQ(hits, 1) << what << ": point (" << p[0] << ", " << p[1] << ") in " << hits << " regions of layer " << layer.light;
      const Label want = truth(c, layer.light, x, y);
      ASSERT_EQ(got, want) << what << ": layer " << layer.light << " at (" << p[0] << ", " << p[1] << ")";
      ++compared;
    }
    EXPECT_GT(compared, n / 2) << what;
  }
}

}  // namespace penumbra::testing
