#include "test_support.h"

#include "penumbra/io.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace penumbra::testing {

Generator_options generator_options(Scene_family family, int k, int p, std::uint64_t seed, int lights) {
  Generator_options o;
  o.family = family;
  o.k = k;
  o.p = p;
  o.seed = seed;
  o.lights = lights;
  return o;
}

std::string data(const std::string& name) { return std::string(PENUMBRA_TEST_DATA) + "/" + name; }

Scene load(const std::string& name) { return read_scene(data(name)); }

std::vector<std::pair<Vector_3, Rational>> inequalities(const Polytope& P) {
  std::vector<std::pair<Vector_3, Rational>> h;
  for (const Face& f : P.faces) h.push_back({f.plane.orthogonal_vector(), f.plane.d()});
  if (P.flat) {
    // Side walls: through each side, containing the normal, interior inside.
    const Vector_3 n = P.faces[0].plane.orthogonal_vector();
    const auto& cyc = P.faces[0].vertices;
    for (std::size_t i = 0; i < cyc.size(); ++i) {
      const Point_3& a = P.vertices[cyc[i]];
      const Point_3& b = P.vertices[cyc[(i + 1) % cyc.size()]];
      Vector_3 w = CGAL::cross_product(b - a, n);  // outward for a counter-clockwise ring
      h.push_back({w, -(w * (a - CGAL::ORIGIN))});
    }
  }
  return h;
}

bool closed_segment_meets(const Polytope& P, const Point_3& a, const Point_3& b) {
  Rational lo = 0, hi = 1;
  for (const auto& [n, c] : inequalities(P)) {
    const Rational f0 = n * (a - CGAL::ORIGIN) + c, f1 = n * (b - CGAL::ORIGIN) + c;
    if (f0 == f1) {
      if (f0 > 0) return false;
      continue;
    }
    const Rational t = -f0 / (f1 - f0);
    if (f1 > f0) hi = std::min(hi, t);
    else lo = std::max(lo, t);
  }
  return lo <= hi;
}

namespace {

// Whether some t in the open interval (lo, hi) has f0 + t s < 0 for every (f0, s) in `fs`.
bool open_system(Rational lo, Rational hi, const std::vector<std::pair<Rational, Rational>>& fs) {
  for (const auto& [f0, s] : fs) {
    if (s == 0) {
      if (f0 >= 0) return false;
      continue;
    }
    const Rational t = -f0 / s;
    if (s > 0) hi = std::min(hi, t);
    else lo = std::max(lo, t);
  }
  return lo < hi;
}

// The value at a and the slope along b - a of n.x + c.
std::pair<Rational, Rational> along(const Vector_3& n, const Rational& c, const Point_3& a, const Point_3& b) {
  const Rational f0 = n * (a - CGAL::ORIGIN) + c;
  return {f0, n * (b - CGAL::ORIGIN) + c - f0};
}

}  // namespace

bool segment_blocked(const Polytope& P, const Point_3& a, const Point_3& b) {
  std::vector<std::pair<Rational, Rational>> fs;
  if (!P.flat) {
    for (const Face& f : P.faces) fs.push_back(along(f.plane.orthogonal_vector(), f.plane.d(), a, b));
    return open_system(0, 1, fs);
  }
  // Flat: the plane g = 0 and the side walls < 0 (inequalities(): faces first, then walls).
  const auto h = inequalities(P);
  for (std::size_t i = 2; i < h.size(); ++i) fs.push_back(along(h[i].first, h[i].second, a, b));
  const auto [g0, gs] = along(h[0].first, h[0].second, a, b);
  if (gs == 0) return g0 == 0 && open_system(0, 1, fs);  // in the plane, or parallel to it
  const Rational t = -g0 / gs;  // the crossing
  if (!(0 < t && t < 1)) return false;
  for (const auto& [f0, s] : fs)
    if (!(f0 + t * s < 0)) return false;
  return true;
}

namespace {

// Whether the segment [q, l) (without its endpoint l on the light) meets the closed object.
bool segment_hits(const Point_3& q, const Point_3& l, const std::vector<std::pair<Vector_3, Rational>>& h) {
  // Points q + t (l - q): intersect the t-ranges of all inequalities f0 + t (f1 - f0) <= 0.
  Rational lo = 0;
  bool has_hi = false;
  Rational hi;
  for (const auto& [n, d] : h) {
    const Rational f0 = n * (q - CGAL::ORIGIN) + d;
    const Rational slope = n * (l - CGAL::ORIGIN) + d - f0;
    if (slope == 0) {
      if (f0 > 0) return false;
      continue;
    }
    const Rational t = -f0 / slope;
    if (slope > 0) {
      if (!has_hi || t < hi) hi = t;
      has_hi = true;
    } else if (t > lo) {
      lo = t;
    }
  }
  if (has_hi && hi < 1) return lo <= hi;
  return lo < 1;
}

}  // namespace

bool in_some_object(const Scene& scene, const Rational& x, const Rational& y) {
  const Point_3 q(x, y, 0);
  for (const Scene_object& o : scene.objects) {
    bool in = true;
    for (const auto& [n, c] : inequalities(o.shape))
      if (n * (q - CGAL::ORIGIN) + c > 0) {
        in = false;
        break;
      }
    if (in) return true;
  }
  return false;
}

Brute_result brute_force(const Scene& scene, int light_object, const Rational& x, const Rational& y, int samples,
                         std::mt19937& rng) {
  const Point_3 q(x, y, 0);
  if (in_some_object(scene, x, y)) {  // the footprint rule
    Brute_result r;
    r.footprint = true;
    return r;
  }
  const Polytope& L = scene.objects[light_object].shape;
  std::vector<std::vector<std::pair<Vector_3, Rational>>> others;
  std::vector<const Polytope*> shapes;
  for (int o = 0; o < static_cast<int>(scene.objects.size()); ++o)
    if (o != light_object) {
      others.push_back(inequalities(scene.objects[o].shape));
      shapes.push_back(&scene.objects[o].shape);
    }
  // Faces of L that face q (for a flat light: its polygon).
  std::vector<const Face*> faces;
  for (const Face& f : L.faces)
    if (L.flat ? &f == &L.faces[0] : f.plane.oriented_side(q) == CGAL::ON_POSITIVE_SIDE) faces.push_back(&f);
  Brute_result r;
  if (faces.empty()) return r;
  std::uniform_int_distribution<int> w(0, 8);
  for (int s = 0; s < samples; ++s) {
    const Face& f = *faces[s % faces.size()];
    // A random convex combination of the face's vertices (sometimes a vertex or an edge point).
    std::vector<int> wt(f.vertices.size());
    int sum = 0;
    for (auto& v : wt) sum += (v = w(rng));
    if (s < static_cast<int>(f.vertices.size()) * static_cast<int>(faces.size())) {
      std::fill(wt.begin(), wt.end(), 0);
      wt[(s / faces.size()) % wt.size()] = 1;
      sum = 1;
    }
    if (sum == 0) { wt[0] = 1; sum = 1; }
    Rational px = 0, py = 0, pz = 0;
    for (std::size_t i = 0; i < wt.size(); ++i) {
      const Point_3& v = L.vertices[f.vertices[i]];
      px += wt[i] * v.x();
      py += wt[i] * v.y();
      pz += wt[i] * v.z();
    }
    const Point_3 l(px / sum, py / sum, pz / sum);
    bool hit = false, blocked = false;
    for (std::size_t o = 0; o < others.size() && !blocked; ++o)
      if (segment_hits(q, l, others[o])) {
        hit = true;
        blocked = segment_blocked(*shapes[o], q, l);
      }
    ++r.samples;
    if (hit) ++r.meets;
    if (blocked) ++r.blocked;
  }
  return r;
}

bool consistent(Label l, const Brute_result& b) {
  if (b.footprint) return l == Label::umbra;
  if (b.meets > 0 && l == Label::full) return false;
  if (b.blocked > 0 && l == Label::penumbra_full) return false;
  if (b.meets < b.samples && l == Label::umbra) return false;
  return true;
}

Run run_cli(const std::string& args, const std::string& stdin_text) {
  const std::string dir = temp_dir();
  const std::string in = dir + "/stdin", out = dir + "/stdout", err = dir + "/stderr";
  { std::ofstream(in) << stdin_text; }
  const std::string cmd = std::string(PENUMBRA_BINARY) + " " + args + " <" + in + " >" + out + " 2>" + err;
  const int st = std::system(cmd.c_str());
  Run r;
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string temp_dir() {
  char tmpl[] = "/tmp/penumbra-test-XXXXXX";
  const char* d = mkdtemp(tmpl);
  if (!d) throw std::runtime_error("mkdtemp failed");
  return d;
}

std::vector<std::pair<Rational, Rational>> random_points(const Window& w, int n, std::mt19937& rng) {
  std::uniform_int_distribution<int> u(0, 1000000);
  std::vector<std::pair<Rational, Rational>> pts;
  for (int k = 0; k < n; ++k)
    pts.emplace_back(w.x0 + (w.x1 - w.x0) * Rational(2 * u(rng) + 1, 2000002),
                     w.y0 + (w.y1 - w.y0) * Rational(2 * u(rng) + 1, 2000002));
  return pts;
}

}  // namespace penumbra::testing
