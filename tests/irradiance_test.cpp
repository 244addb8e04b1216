// The certified irradiance (irradiance.h): hand-derived closed forms, E = 0 in the umbra and the
// unoccluded value in full light, the polygon-set path against the convex-piece path, an
// independent numerical quadrature over the light's faces with exact visibility tests, the
// certificate against high-precision values, and thread-safety.
#include "penumbra/generate.h"
#include "penumbra/io.h"
#include "penumbra/irradiance.h"
#include "penumbra/raster.h"
#include "penumbra/shadows.h"
#include "penumbra/view.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <thread>

using namespace penumbra;
using penumbra::testing::closed_segment_meets;
using penumbra::testing::load;

namespace {

Rational R(const char* s) { return parse_rational(s); }

bool contains(const Irradiance_interval& b, double v) { return b.lo <= v && v <= b.hi; }

// The certificate's own promise: a narrow enclosure.
void expect_certified(const Irradiance_interval& b) {
  EXPECT_LE(b.lo, b.hi);
  if (b.hi > 0) {
    EXPECT_GT(b.lo, 0);
    EXPECT_LE(b.hi - b.lo, 1.0000001e-9 * b.lo) << b.lo << " " << b.hi;
  } else {
    EXPECT_EQ(b.lo, 0);
  }
}

bool overlap(const Irradiance_interval& a, const Irradiance_interval& b) { return a.lo <= b.hi && b.lo <= a.hi; }

double square_closed_form(double a, double h) {
  const double c = a / std::sqrt(a * a + h * h);
  return 4 * c * std::atan(c);
}

Light_irradiance at(const View_classifier& vc, const char* x, const char* y, int light_rank = 0, bool exact = false) {
  return light_irradiance(vc, light_rank, R(x), R(y), exact ? View_classifier::Tier::exact : View_classifier::Tier::double_interval);
}

// The visible part as a polygon set, then Lambert on it: the second path.
Irradiance_interval by_polygon_set(const View_classifier& vc, int light_rank, const Rational& x, const Rational& y,
                                   double rel = kIrradianceRelativeWidth) {
  return lambert(vc.scene().plane, visible_part(vc, light_rank, x, y), rel);
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

// E from a triangle parallel to the plane at height h, q at the origin (world = canonical frame),
// independently of Lambert: the inner integral of h^2 / (x^2 + y^2 + h^2)^2 over y in closed form,
// h^2 [y / (2A(A + y^2)) + atan(y / sqrt(A)) / (2 A^(3/2))], A = x^2 + h^2, then Gauss-Legendre in x
// on each piece between the vertices' abscissae.
double parallel_triangle_quadrature(std::array<double, 2> p[3], double h) {
  std::sort(p, p + 3, [](const auto& a, const auto& b) { return a[0] < b[0]; });
  auto F = [&](double x, double y) {
    const double A = x * x + h * h;
    return h * h * (y / (2 * A * (A + y * y)) + std::atan(y / std::sqrt(A)) / (2 * A * std::sqrt(A)));
  };
  auto yat = [&](const std::array<double, 2>& a, const std::array<double, 2>& b, double x) {
    return a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]);
  };
  std::vector<double> gx, gw;
  gauss_legendre(30, gx, gw);
  double total = 0;
  for (int piece = 0; piece < 2; ++piece) {
    const double x0 = p[piece][0], x1 = p[piece + 1][0];
    if (x1 <= x0) continue;
    for (int i = 0; i < 30; ++i) {
      const double x = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * gx[i];
      double ya = yat(p[0], p[2], x), yb = piece == 0 ? yat(p[0], p[1], x) : yat(p[1], p[2], x);
      if (ya > yb) std::swap(ya, yb);
      total += 0.5 * (x1 - x0) * gw[i] * (F(x, yb) - F(x, ya));
    }
  }
  return total;
}

Scene with_only(const Scene& s, int object) {
  Scene t = s;
  t.objects = {s.objects[object]};
  t.objects[0].light = true;
  return t;
}

}  // namespace

TEST(Irradiance, SquareLightClosedForm) {
  // Check of the closed form itself against a midpoint sum (docs/irradiance.md derives it).
  {
    const double a = 0.7, h = 1.3;
    const int N = 1000;
    double s = 0;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        const double x = -a + (i + 0.5) * 2 * a / N, y = -a + (j + 0.5) * 2 * a / N;
        s += h * h / std::pow(x * x + y * y + h * h, 2);
      }
    s *= (2 * a / N) * (2 * a / N);
    EXPECT_NEAR(s, square_closed_form(a, h), 1e-6);
  }
  const Scene s = load("irradiance/square_light.json");
  const View_classifier vc(s);
  const double expected = square_closed_form(1, 2);
  for (bool exact : {false, true}) {
    const Light_irradiance li = at(vc, "0", "0", 0, exact);
    EXPECT_EQ(li.label, Label::full);
    expect_certified(li.bound);
    EXPECT_NEAR(li.bound.value(), expected, 1e-14);
    EXPECT_TRUE(contains(li.bound, expected) || std::abs(li.bound.value() - expected) < 4e-16) << li.bound.lo;
  }
  const Irradiance e = irradiance(vc, R("0"), R("0"));
  ASSERT_EQ(e.per_light.size(), 1u);
  EXPECT_NEAR(e.value, expected, 1e-14);
  EXPECT_LE(e.error_bound, 1e-9 * e.value);
  EXPECT_GE(e.error_bound, 0);
  EXPECT_NEAR(by_polygon_set(vc, 0, R("0"), R("0")).value(), expected, 1e-14);
  // A very large square tends to the unobstructed hemisphere's pi.
  EXPECT_NEAR(square_closed_form(1e6, 1), M_PI, 1e-5);
}

TEST(Irradiance, LightHalfCoveredByAStraightEdgeGivesHalf) {
  const Scene half = load("irradiance/half_covered.json");
  const Scene full = load("irradiance/square_light.json");
  const View_classifier vh(half), vf(full);
  EXPECT_NEAR(at(vh, "0", "0").bound.value(), 0.5 * square_closed_form(1, 2), 1e-14);
  for (const char* y : {"0", "1/2", "-3/4", "1"}) {
    const Light_irradiance h = at(vh, "0", y), f = at(vf, "0", y);
    EXPECT_EQ(h.label, Label::penumbra) << y;
    expect_certified(h.bound);
    EXPECT_NEAR(h.bound.value(), 0.5 * f.bound.value(), 1e-13 * f.bound.value()) << y;
    const Irradiance_interval ps = by_polygon_set(vh, 0, R("0"), R(y));
    EXPECT_TRUE(overlap(ps, h.bound)) << y;
    // The visible part is one rectangle: the image's half s >= 0.
    const auto vp = visible_part(vh, 0, R("0"), R(y));
    ASSERT_EQ(vp.size(), 1u);
    EXPECT_EQ(vp[0].number_of_holes(), 0u);
    EXPECT_EQ(vp[0].outer_boundary().area(), Rational(1, 2));  // image of [0,1] x [-1,1] at height 2: 1/2 x 1
  }
  // Deep in the umbra of the occluder (far left): E = 0 exactly.
  const Light_irradiance u = at(vh, "-2", "0");
  EXPECT_EQ(u.label, Label::umbra);
  EXPECT_EQ(u.bound.lo, 0);
  EXPECT_EQ(u.bound.hi, 0);
  EXPECT_TRUE(visible_part(vh, 0, R("-2"), R("0")).empty());
}

TEST(Irradiance, TriangleLight) {
  const Scene s = load("irradiance/triangle_light.json");
  const View_classifier vc(s);
  const double c = 1 / std::sqrt(5.0);
  const Light_irradiance li = at(vc, "0", "0");
  expect_certified(li.bound);
  EXPECT_NEAR(li.bound.value(), 0.5 * c * std::atan(c), 1e-15);
  EXPECT_NEAR(li.bound.value(), square_closed_form(1, 2) / 8, 1e-15);
  // Elsewhere: against the independent quadrature of the closed-form inner integral.
  for (const auto& [x, y] : std::vector<std::pair<const char*, const char*>>{
           {"0.3", "0.1"}, {"-1.5", "2"}, {"3", "-1/3"}, {"0.9", "0.95"}, {"10", "0"}}) {
    const double qx = to_double(R(x)), qy = to_double(R(y));
    std::array<double, 2> p[3] = {{0 - qx, 0 - qy}, {1 - qx, 0 - qy}, {1 - qx, 1 - qy}};
    const double ref = parallel_triangle_quadrature(p, 2);
    const Light_irradiance e = at(vc, x, y);
    expect_certified(e.bound);
    EXPECT_NEAR(e.bound.value(), ref, 1e-12 * ref) << x << " " << y;
  }
}

TEST(Irradiance, SolidBoxLightSilhouetteEqualsItsVisibleFaces) {
  // box_light.json: a non-orthonormal plane frame (u = (2,0,0), v = (1,1,0), |u x v| = 2).
  const Scene s = load("irradiance/box_light.json");
  const View_classifier vc(s);
  // World box [1,2] x [1/2,3/2] x [1,2].
  const Rational lo[3] = {1, Rational(1, 2), 1}, hi[3] = {2, Rational(3, 2), 2};
  for (const auto& [x, y, nfaces] : std::vector<std::tuple<const char*, const char*, int>>{
           {"0", "0", 3}, {"5/4", "-1", 2}, {"-1/2", "1/4", 3}, {"3", "1/2", 2}}) {
    const Point_3 q = s.plane.to_world(Point_3(R(x), R(y), 0));
    ASSERT_EQ(q.z(), 0);
    double faces_sum = 0;
    int visible = 0;
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        const Rational c = side ? hi[axis] : lo[axis];
        // q strictly on the outer side of this face's plane
        if (!(side ? q[axis] > c : q[axis] < c)) continue;
        ++visible;
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        std::vector<Vector_3> dirs;
        for (int k = 0; k < 4; ++k) {
          Rational p[3];
          p[axis] = c;
          p[a1] = (k == 1 || k == 2) ? hi[a1] : lo[a1];
          p[a2] = (k >= 2) ? hi[a2] : lo[a2];
          dirs.push_back(Point_3(p[0], p[1], p[2]) - q);
        }
        const Irradiance_interval f = lambert_directions(Vector_3(0, 0, 1), dirs);
        faces_sum += std::abs(f.value());
      }
    EXPECT_EQ(visible, nfaces) << x << " " << y;
    const Light_irradiance e = at(vc, x, y);
    EXPECT_EQ(e.label, Label::full);
    expect_certified(e.bound);
    EXPECT_NEAR(e.bound.value(), faces_sum, 1e-13 * faces_sum) << x << " " << y;
    EXPECT_NEAR(by_polygon_set(vc, 0, R(x), R(y)).value(), faces_sum, 1e-13 * faces_sum);
  }
}

TEST(Irradiance, ZeroInUmbraUnoccludedInFullLight) {
  std::mt19937 rng(7);
  int umbra = 0, full = 0, pen = 0;
  for (int seed : {2, 5}) {
    const Scene s = generate_scene(penumbra::testing::generator_options(Scene_family::cube, 10, 10, seed, 2));
    const View_classifier vc(s);
    std::vector<std::unique_ptr<View_classifier>> alone;
    std::vector<Scene> alone_scenes;
    alone_scenes.reserve(vc.lights().size());
    for (int l : vc.lights()) alone_scenes.push_back(with_only(s, l));
    for (const Scene& a : alone_scenes) alone.push_back(std::make_unique<View_classifier>(a));
    const Window w{-2, -2, 10, 10};
    for (const auto& [x, y] : penumbra::testing::random_points(w, 150, rng)) {
      const Classification c = vc.classify(x, y);
      const Irradiance e = irradiance(vc, x, y);
      for (int l = 0; l < static_cast<int>(vc.lights().size()); ++l) {
        const Light_irradiance& li = e.lights[l];
        EXPECT_EQ(li.label, c.per_light[l]);
        expect_certified(li.bound);
        const Irradiance_interval free = light_irradiance(*alone[l], 0, x, y).bound;
        if (li.label == Label::umbra) {
          ++umbra;
          EXPECT_EQ(li.bound.lo, 0);
          EXPECT_EQ(li.bound.hi, 0);
        } else if (li.label == Label::full || li.label == Label::penumbra_full) {
          ++full;
          EXPECT_TRUE(overlap(li.bound, free)) << li.bound.lo << " " << free.lo;
        } else {
          ++pen;
          EXPECT_GT(li.bound.lo, 0);
          EXPECT_LE(li.bound.lo, free.hi);  // something is hidden (perhaps a sliver below the bounds' width)
        }
      }
      EXPECT_LE(e.bound.lo, e.value);
      EXPECT_LE(e.value, e.bound.hi);
      EXPECT_LE(e.error_bound, 1e-9 * e.value);
    }
  }
  EXPECT_GT(umbra, 5);
  EXPECT_GT(full, 5);
  EXPECT_GT(pen, 5);
}

TEST(Irradiance, PolygonSetAgreesWithConvexPiecesAndCertificateHoldsAtHighPrecision) {
  std::mt19937 rng(11);
  int checked = 0, fine_checked = 0;
  for (int seed : {1, 3}) {
    const Scene s = generate_scene(penumbra::testing::generator_options(Scene_family::cube, 12, 12, seed, 2));
    const View_classifier vc(s);
    for (const auto& [x, y] : penumbra::testing::random_points(Window{-2, -2, 10, 10}, 150, rng)) {
      for (int l = 0; l < static_cast<int>(vc.lights().size()); ++l) {
        if (vc.classify_light(l, x, y) != Label::penumbra) continue;
        const Light_irradiance fast = light_irradiance(vc, l, x, y);
        const Light_irradiance fine = light_irradiance(vc, l, x, y, View_classifier::Tier::mpfi);
        const Light_irradiance exact = light_irradiance(vc, l, x, y, View_classifier::Tier::exact);
        expect_certified(fast.bound);
        expect_certified(fine.bound);
        expect_certified(exact.bound);
        EXPECT_TRUE(exact.exact_geometry);
        // The three tiers of the geometry: the same pieces, each exact vertex in its enclosures.
        const auto pd = vc.visible_pieces(l, x, y);
        const auto pm = vc.visible_pieces(l, x, y, View_classifier::Tier::mpfi);
        const auto pe = vc.visible_pieces(l, x, y, View_classifier::Tier::exact);
        ASSERT_TRUE(pe.exact);
        if (pm.fine) {
          ASSERT_EQ(pm.fine_boxes.size(), pe.pieces.size());
          for (std::size_t k = 0; k < pe.pieces.size(); ++k) {
            ASSERT_EQ(pm.fine_boxes[k].size(), pe.pieces[k].size());
            for (std::size_t v = 0; v < pe.pieces[k].size(); ++v) {
              const auto& b = pm.fine_boxes[k][v];
              const auto& p = pe.pieces[k][v];
              EXPECT_TRUE(b[0] <= p[0] && p[0] <= b[1] && b[2] <= p[1] && p[1] <= b[3]);
            }
          }
          ++fine_checked;
        }
        if (!pd.boxes.empty()) {
          ASSERT_EQ(pd.boxes.size(), pe.pieces.size());
          for (std::size_t k = 0; k < pe.pieces.size(); ++k) {
            ASSERT_EQ(pd.boxes[k].size(), pe.pieces[k].size());
            for (std::size_t v = 0; v < pe.pieces[k].size(); ++v) {
              const auto& b = pd.boxes[k][v];
              const auto& p = pe.pieces[k][v];
              EXPECT_TRUE(b[0].inf() <= to_double(p[0]) && to_double(p[0]) <= b[0].sup());
              EXPECT_TRUE(b[1].inf() <= to_double(p[1]) && to_double(p[1]) <= b[1].sup());
            }
          }
        }
        // A reference far narrower than the certificate (error about 1e-16 after rounding).
        const Irradiance_interval ref = by_polygon_set(vc, l, x, y, 1e-25);
        EXPECT_LE(ref.hi - ref.lo, 1e-15 * ref.hi);
        EXPECT_TRUE(contains(fast.bound, ref.value())) << fast.bound.lo << " " << ref.value() << " " << fast.bound.hi;
        EXPECT_TRUE(contains(exact.bound, ref.value()));
        EXPECT_TRUE(contains(fine.bound, ref.value()));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 10);
  EXPECT_GT(fine_checked, 10);
}

namespace {

// Independent numerical quadrature of E over the faces of the light that face q (the polygon of a
// flat light), with an exact segment test for the visibility of every sample: each face is fanned
// into triangles, each cut into m^2 small triangles; a small triangle counts with its centroid's
// visibility, and when its corners and centroid disagree its whole weight goes into `uncertain`.
struct Quadrature {
  double value = 0, uncertain = 0;
};

Quadrature quadrature(const Scene& s, int light_object, const Rational& x, const Rational& y, int m) {
  const Point_3 qc(x, y, 0);
  const Point_3 qw = s.plane.to_world(qc);
  const Vector_3 nw = CGAL::cross_product(s.plane.u, s.plane.v);
  const double nlen = std::sqrt(to_double(nw.squared_length()));
  const double N[3] = {to_double(nw.x()) / nlen, to_double(nw.y()) / nlen, to_double(nw.z()) / nlen};
  const Polytope& L = s.objects[light_object].shape;
  std::vector<int> others;
  for (int o = 0; o < static_cast<int>(s.objects.size()); ++o)
    if (o != light_object) others.push_back(o);
  auto visible = [&](const Point_3& p) {
    double lo[3], hi[3];
    for (int i = 0; i < 3; ++i) {
      const double a = to_double(qc[i]), b = to_double(p[i]);
      lo[i] = std::min(a, b) - 1e-9;
      hi[i] = std::max(a, b) + 1e-9;
    }
    for (int o : others) {
      const Polytope& P = s.objects[o].shape;
      bool apart = false;
      for (int i = 0; i < 3; ++i)
        if (hi[i] < P.box_lo[i] || lo[i] > P.box_hi[i]) apart = true;
      if (!apart && closed_segment_meets(P, qc, p)) return false;
    }
    return true;
  };
  Quadrature out;
  for (const Face& f : L.faces) {
    if (L.flat ? &f != &L.faces[0] : f.plane.oriented_side(qc) != CGAL::ON_POSITIVE_SIDE) continue;
    for (std::size_t k = 1; k + 1 < f.vertices.size(); ++k) {
      const Point_3 &A = L.vertices[f.vertices[0]], &B = L.vertices[f.vertices[k]], &C = L.vertices[f.vertices[k + 1]];
      // World area of the small triangles and the world normal of the face.
      const Point_3 Aw = s.plane.to_world(A), Bw = s.plane.to_world(B), Cw = s.plane.to_world(C);
      const Vector_3 cr = CGAL::cross_product(Bw - Aw, Cw - Aw);
      const double crl = std::sqrt(to_double(cr.squared_length()));
      const double dA = 0.5 * crl / (m * m);
      const double M[3] = {to_double(cr.x()) / crl, to_double(cr.y()) / crl, to_double(cr.z()) / crl};
      auto point = [&](const Rational& a, const Rational& b) {  // A + a (B - A) + b (C - A), a, b in grid units
        return A + (B - A) * (a / m) + (C - A) * (b / m);
      };
      std::map<std::pair<int, int>, bool> node;
      auto node_visible = [&](int i, int j) {
        auto it = node.find({i, j});
        if (it != node.end()) return it->second;
        return node[{i, j}] = visible(point(i, j));
      };
      auto cell = [&](int ci, int cj, bool up) {
        const Rational third(1, 3), two_thirds(2, 3);
        const Point_3 g = up ? point(ci + third, cj + third) : point(ci + two_thirds, cj + two_thirds);
        const Point_3 gw = s.plane.to_world(g);
        const double d[3] = {to_double(gw.x() - qw.x()), to_double(gw.y() - qw.y()), to_double(gw.z() - qw.z())};
        const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const double r = std::sqrt(r2);
        const double cq = (N[0] * d[0] + N[1] * d[1] + N[2] * d[2]) / r;
        const double cl = std::abs(M[0] * d[0] + M[1] * d[1] + M[2] * d[2]) / r;
        const double wgt = cq * cl / r2 * dA;
        const bool vg = visible(g);
        const bool c0 = up ? node_visible(ci, cj) : node_visible(ci + 1, cj);
        const bool c1 = up ? node_visible(ci + 1, cj) : node_visible(ci, cj + 1);
        const bool c2 = up ? node_visible(ci, cj + 1) : node_visible(ci + 1, cj + 1);
        if (vg) out.value += wgt;
        if (vg != c0 || vg != c1 || vg != c2) out.uncertain += wgt;
      };
      for (int i = 0; i < m; ++i)
        for (int j = 0; i + j < m; ++j) {
          cell(i, j, true);
          if (i + j + 1 < m) cell(i, j, false);
        }
    }
  }
  return out;
}

}  // namespace

TEST(Irradiance, AgreesWithAnIndependentQuadratureOfTheVisiblePart) {
  std::mt19937 rng(5);
  int compared = 0, partial = 0;
  const int m = 24;
  for (int seed : {1, 2, 4}) {
    const Scene s = generate_scene(penumbra::testing::generator_options(Scene_family::cube, 6, 8, seed, 1));
    const View_classifier vc(s);
    const int light_object = vc.lights()[0];
    int here = 0;
    for (const auto& [x, y] : penumbra::testing::random_points(Window{-2, -2, 9, 9}, 400, rng)) {
      const Label lab = vc.classify_light(0, x, y);
      if (lab == Label::umbra) continue;
      if (lab != Label::penumbra && here % 4 != 0) continue;  // mostly penumbra points
      if (++here > 6) break;
      const Light_irradiance e = light_irradiance(vc, 0, x, y);
      const Quadrature qd = quadrature(s, light_object, x, y, m);
      // The smooth part's error of the centroid rule: measured below 2e-4 relative on full-light
      // points of these scenes; the cut cells' total weight bounds the visibility error.
      const double tol = qd.uncertain + 2e-3 * qd.value + 1e-12;
      EXPECT_NEAR(e.bound.value(), qd.value, tol)
          << "seed " << seed << " at " << to_double(x) << " " << to_double(y) << " " << label_name(lab);
      if (lab == Label::full) EXPECT_NEAR(e.bound.value(), qd.value, 2e-3 * qd.value);
      ++compared;
      if (lab == Label::penumbra) ++partial;
    }
  }
  EXPECT_GE(compared, 9);
  EXPECT_GE(partial, 6);
}

TEST(Irradiance, ThreadSafeSameValuesFromTwoThreads) {
  const Scene s = generate_scene(penumbra::testing::generator_options(Scene_family::cube, 12, 12, 3, 2));
  const View_classifier vc(s);
  std::mt19937 rng(3);
  const auto pts = penumbra::testing::random_points(Window{-2, -2, 10, 10}, 120, rng);
  std::vector<Irradiance> serial;
  for (const auto& [x, y] : pts) serial.push_back(irradiance(vc, x, y));
  std::vector<Irradiance> a(pts.size()), b(pts.size());
  std::thread ta([&] {
    for (std::size_t i = 0; i < pts.size(); ++i) a[i] = irradiance(vc, pts[i].first, pts[i].second);
    release_thread_caches();
  });
  std::thread tb([&] {
    for (std::size_t i = pts.size(); i-- > 0;) b[i] = irradiance(vc, pts[i].first, pts[i].second);
    release_thread_caches();
  });
  ta.join();
  tb.join();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(a[i].bound.lo, serial[i].bound.lo);
    EXPECT_EQ(a[i].bound.hi, serial[i].bound.hi);
    EXPECT_EQ(b[i].bound.lo, serial[i].bound.lo);
    EXPECT_EQ(b[i].bound.hi, serial[i].bound.hi);
  }
}

