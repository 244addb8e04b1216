#include "penumbra/generate.h"

#include "penumbra/error.h"
#include "penumbra/limits.h"
#include "penumbra/polytope.h"

#include <CGAL/enum.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace penumbra {

namespace {

using i64 = long long;
using u64 = std::uint64_t;

// ---- deterministic randomness (integer arithmetic only) --------------------------------------

u64 mix64(u64 z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// splitmix64: a tiny, well-mixed 64-bit generator, identical on every platform.
class Rng {
 public:
  explicit Rng(u64 seed) : state_(seed) {}
  u64 next() {
    state_ += 0x9E3779B97F4A7C15ULL;
    u64 z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, n), n >= 1, by rejection (no modulo bias).
  u64 below(u64 n) {
    const u64 threshold = (u64(0) - n) % n;  // 2^64 mod n
    for (;;) {
      const u64 x = next();
      if (x >= threshold) return x % n;
    }
  }
  // Uniform in [lo, hi].
  i64 between(i64 lo, i64 hi) { return lo + static_cast<i64>(below(static_cast<u64>(hi - lo) + 1)); }

 private:
  u64 state_;
};

// floor(sqrt(n)) exactly, n >= 0.
i64 isqrt(i64 n) {
  if (n < 2) return n;
  u64 x = static_cast<u64>(n);
  u64 r = x;
  u64 y = (r + 1) / 2;
  while (y < r) {  // Newton's iteration from above converges to floor(sqrt(x))
    r = y;
    y = (r + x / r) / 2;
  }
  return static_cast<i64>(r);
}

i64 floor_div(i64 a, i64 b) {  // b > 0
  i64 q = a / b;
  if ((a % b) != 0 && a < 0) --q;
  return q;
}

// ---- centres (in thousandths) ------------------------------------------------------------------

constexpr i64 kUnit = 1000;                   // centres are integers / 1000
constexpr i64 kMinSq = 4100000;               // (4 + 1/10) * 1000^2: reject squared distance <= this
constexpr i64 kCell = 3000;                   // grid cell > sqrt(kMinSq), so neighbours suffice
constexpr int kMaxCentreTries = 200000;       // per centre
constexpr int kMaxPointTries = 100000;        // per point

using Centre = std::array<i64, 3>;

// Centres placed so far, with a uniform grid to test disjointness in O(1) per candidate.
class Centre_set {
 public:
  bool fits(const Centre& c) const {
    const Centre cell = cell_of(c);
    for (i64 dx = -1; dx <= 1; ++dx)
      for (i64 dy = -1; dy <= 1; ++dy)
        for (i64 dz = -1; dz <= 1; ++dz) {
          auto it = grid_.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == grid_.end()) continue;
          for (int i : it->second) {
            const Centre& o = centres_[i];
            const i64 ex = c[0] - o[0], ey = c[1] - o[1], ez = c[2] - o[2];
            if (ex * ex + ey * ey + ez * ez <= kMinSq) return false;
          }
        }
    return true;
  }
  void add(const Centre& c) {
    grid_[cell_of(c)].push_back(static_cast<int>(centres_.size()));
    centres_.push_back(c);
  }
  const std::vector<Centre>& centres() const { return centres_; }

 private:
  static Centre cell_of(const Centre& c) {
    return {floor_div(c[0], kCell), floor_div(c[1], kCell), floor_div(c[2], kCell)};
  }
  std::vector<Centre> centres_;
  std::map<Centre, std::vector<int>> grid_;
};

[[noreturn]] void give_up(const Generator_options& opt, std::size_t placed, const std::string& region) {
  throw Error(Error_kind::not_supported,
              "generate_scene (" + family_name(opt.family) + ", k=" + std::to_string(opt.k) +
                  ", seed=" + std::to_string(opt.seed) + "): could not place sphere " + std::to_string(placed) +
                  " disjoint from the others in " + region + " after " + std::to_string(kMaxCentreTries) +
                  " tries (the region is too crowded)");
}

// One centre uniform in the box [x0,x1] x [y0,y1] x [z0,z1] (thousandths), optionally restricted
// to the disk x^2 + y^2 <= disk_r2, disjoint from the placed ones.
void place(Rng& rng, Centre_set& set, const Generator_options& opt, i64 x0, i64 x1, i64 y0, i64 y1, i64 z0,
           i64 z1, i64 disk_r2, const std::string& region) {
  for (int t = 0; t < kMaxCentreTries; ++t) {
    const Centre c{rng.between(x0, x1), rng.between(y0, y1), rng.between(z0, z1)};
    if (disk_r2 >= 0 && c[0] * c[0] + c[1] * c[1] > disk_r2) continue;
    if (!set.fits(c)) continue;
    set.add(c);
    return;
  }
  give_up(opt, set.centres().size(), region);
}

// Smallest integer s >= 1 with s^e >= v.
i64 smallest_root(i64 v, int e) {
  i64 s = 1;
  for (;;) {
    i64 pw = 1;
    for (int i = 0; i < e; ++i) pw *= s;
    if (pw >= v) return s;
    ++s;
  }
}

std::vector<Centre> cube_centres(Rng& rng, const Generator_options& opt) {
  const i64 s = smallest_root(42LL * opt.k, 3) * kUnit;
  Centre_set set;
  for (int i = 0; i < opt.k; ++i) place(rng, set, opt, 0, s, 0, s, 0, s, -1, "the cube");
  return set.centres();
}

std::vector<Centre> slice_centres(Rng& rng, const Generator_options& opt) {
  // s^2 >= 3.5 k  <=>  2 s^2 >= 7 k
  i64 s = 1;
  while (2 * s * s < 7LL * opt.k) ++s;
  s *= kUnit;
  Centre_set set;
  for (int j = 0; j < 3; ++j) {
    const int n = opt.k / 3 + (j < opt.k % 3 ? 1 : 0);
    const i64 z = 3 * kUnit * j;
    for (int i = 0; i < n; ++i)
      place(rng, set, opt, 0, s, 0, s, z, z, -1, "slice " + std::to_string(j));
  }
  return set.centres();
}

std::vector<Centre> cone_centres(Rng& rng, const Generator_options& opt) {
  const i64 n = opt.k - 1;
  // d0 = max(3, ceil(sqrt(n) / 2)) = max(3, smallest m with 4 m^2 >= n)
  i64 d0 = 0;
  while (4 * d0 * d0 < n) ++d0;
  d0 = std::max<i64>(3, d0);
  // Shares proportional to (j + 1)^2 = 1, 4, 9 (of 14), largest remainder, ties to lower j.
  const i64 w[3] = {1, 4, 9};
  i64 count[3], rem[3], given = 0;
  for (int j = 0; j < 3; ++j) {
    count[j] = n * w[j] / 14;
    rem[j] = n * w[j] % 14;
    given += count[j];
  }
  int order[3] = {0, 1, 2};
  std::stable_sort(order, order + 3, [&](int a, int b) { return rem[a] > rem[b]; });
  for (int i = 0; given < n; ++i, ++given) ++count[order[i]];
  Centre_set set;
  for (int j = 0; j < 3; ++j) {
    const i64 r = d0 * (j + 1) * kUnit;  // depth = disk radius (half-angle 45 degrees)
    for (i64 i = 0; i < count[j]; ++i)
      place(rng, set, opt, -r, r, -r, r, -r, -r, r * r, "cone slice " + std::to_string(j));
  }
  const Centre apex{0, 0, 0};
  if (!set.fits(apex)) give_up(opt, set.centres().size(), "the cone apex");
  set.add(apex);
  return set.centres();
}

// ---- points on the unit sphere -----------------------------------------------------------------

constexpr i64 kNorm = 1048573;  // prime, 2^20 - 3: points on the unit sphere are integers / kNorm

// A rational point exactly on the unit sphere, as (x, y, z) / d (d = kNorm).
using Unit_point = std::array<i64, 4>;

Unit_point random_unit_point(Rng& rng) {
  // A random integer quaternion q = a + b i + c j + d k of norm a^2 + b^2 + c^2 + d^2 = kNorm
  // (uniform among those: (a, b, c) uniform in the cube, kept when the rest is a square), and
  // the rotation of i by q: (a^2 + b^2 - c^2 - d^2, 2 (b c + a d), 2 (b d - a c)), of length
  // kNorm. Every point has the denominator kNorm.
  const i64 r = isqrt(kNorm);
  for (;;) {
    const i64 a = rng.between(-r, r), b = rng.between(-r, r), c = rng.between(-r, r);
    const i64 rest = kNorm - a * a - b * b - c * c;
    if (rest < 0) continue;
    i64 d = isqrt(rest);
    if (d * d != rest) continue;
    if (d != 0 && rng.below(2) == 0) d = -d;
    return Unit_point{a * a + b * b - c * c - d * d, 2 * (b * c + a * d), 2 * (b * d - a * c), kNorm};
  }
}

Rational ratio(i64 num, i64 den) { return Rational(static_cast<long long>(num)) / Rational(static_cast<long long>(den)); }

std::vector<Point_3> sphere_points(Rng& rng, const Generator_options& opt, const Centre& centre, int index) {
  const Rational cx = ratio(centre[0], kUnit), cy = ratio(centre[1], kUnit), cz = ratio(centre[2], kUnit);
  std::set<Unit_point> seen;
  std::vector<Point_3> pts;
  auto fail = [&]() {
    throw Error(Error_kind::not_supported,
                "generate_scene: could not draw " + std::to_string(opt.p) +
                    " distinct points in general position on sphere S" + std::to_string(index) + " after " +
                    std::to_string(kMaxPointTries) + " tries for one point");
  };
  while (static_cast<int>(pts.size()) < opt.p) {
    const bool last = static_cast<int>(pts.size()) == opt.p - 1;
    int t = 0;
    for (;; ++t) {
      if (t >= kMaxPointTries) fail();
      const Unit_point u = random_unit_point(rng);
      if (seen.count(u)) continue;  // duplicate point on this sphere
      const Point_3 q(cx + ratio(u[0], u[3]), cy + ratio(u[1], u[3]), cz + ratio(u[2], u[3]));
      if (last) {
        // Keep the object solid: the p points must not all lie in one plane (the first three
        // distinct points of a sphere are never collinear).
        bool coplanar = true;
        for (std::size_t i = 3; i < pts.size() && coplanar; ++i)
          coplanar = CGAL::orientation(pts[0], pts[1], pts[2], pts[i]) == CGAL::COPLANAR;
        if (coplanar && CGAL::orientation(pts[0], pts[1], pts[2], q) == CGAL::COPLANAR) continue;
      }
      seen.insert(u);
      pts.push_back(q);
      break;
    }
  }
  return pts;
}


// ---- boxes and city: axis-aligned boxes with integer coordinates -------------------------------

// A box [lo, hi] (integers, lo < hi on every axis).
struct Int_box {
  std::array<i64, 3> lo, hi;
};

// Whether the interiors of two boxes meet (touching boxes, sharing a face, an edge or a corner,
// do not).
bool interiors_meet(const Int_box& a, const Int_box& b) {
  for (int i = 0; i < 3; ++i)
    if (!(a.lo[i] < b.hi[i] && b.lo[i] < a.hi[i])) return false;
  return true;
}

Polytope box_polytope(const Int_box& b, bool flat) {
  std::vector<Point_3> pts;
  const i64 zs[2] = {b.lo[2], b.hi[2]};
  for (int iz = 0; iz < (flat ? 1 : 2); ++iz)
    for (i64 x : {b.lo[0], b.hi[0]})
      for (i64 y : {b.lo[1], b.hi[1]}) pts.emplace_back(Rational(x), Rational(y), Rational(zs[iz]));
  return make_polytope(pts);
}

Point_3 box_centre(const Int_box& b) {
  return Point_3(ratio(b.lo[0] + b.hi[0], 2), ratio(b.lo[1] + b.hi[1], 2), ratio(b.lo[2] + b.hi[2], 2));
}

constexpr int kMaxBoxTries = 100000;  // per box
constexpr i64 kBoxesHeight = 6;       // boxes of the boxes family lie in 0 <= z <= 6

struct Box_layout {
  std::vector<Int_box> boxes;  // the k non-light objects
  std::vector<Int_box> lights;
  std::vector<bool> light_flat;  // lights[i] is a flat rectangle (its lo[2] == hi[2])
};

i64 boxes_side(int k) {  // smallest n with n^2 >= 3 k
  i64 n = 1;
  while (n * n < 3LL * k) ++n;
  return n;
}

Box_layout boxes_layout(Rng& rng, const Generator_options& opt) {
  const i64 n = boxes_side(opt.k);
  Box_layout out;
  std::vector<Int_box>& boxes = out.boxes;
  for (int i = 0; i < opt.k; ++i) {
    bool placed = false;
    for (int t = 0; t < kMaxBoxTries && !placed; ++t) {
      const std::array<i64, 3> size{rng.between(1, 3), rng.between(1, 3), rng.between(1, 3)};
      // 0, 1: against a placed box; 2: on the floor; 3: floating. B0 stands on the floor, B1
      // is against B0: every scene has a resting box, and a touching pair when k >= 2.
      const u64 drawn = rng.below(4);
      const u64 mode = i == 0 ? 2 : i == 1 ? 0 : drawn;
      Int_box b;
      if (mode <= 1) {
        const Int_box& o = boxes[rng.below(boxes.size())];
        const int axis = static_cast<int>(rng.below(3));
        const bool above = rng.below(2) == 1;
        for (int a = 0; a < 3; ++a) {
          if (a == axis) b.lo[a] = above ? o.hi[a] : o.lo[a] - size[a];
          else b.lo[a] = rng.between(o.lo[a] - size[a], o.hi[a]);  // overlapping, or meeting at an end
        }
      } else {
        b.lo[0] = rng.between(0, std::max<i64>(0, n - size[0]));
        b.lo[1] = rng.between(0, std::max<i64>(0, n - size[1]));
        b.lo[2] = mode == 3 ? rng.between(1, kBoxesHeight - size[2]) : 0;
      }
      for (int a = 0; a < 3; ++a) b.hi[a] = b.lo[a] + size[a];
      if (b.lo[0] < 0 || b.lo[1] < 0 || b.lo[2] < 0 || b.hi[0] > n || b.hi[1] > n || b.hi[2] > kBoxesHeight) continue;
      bool free = true;
      for (const Int_box& o : boxes) free = free && !interiors_meet(b, o);
      if (!free) continue;
      boxes.push_back(b);
      placed = true;
    }
    if (!placed)
      throw Error(Error_kind::not_supported, "generate_scene (boxes, k=" + std::to_string(opt.k) + ", seed=" +
                                                 std::to_string(opt.seed) + "): could not place box " + std::to_string(i) +
                                                 " after " + std::to_string(kMaxBoxTries) + " tries");
  }
  // Lights above every box (strictly: they touch nothing): a row along x, pitch 4, sides 1 to 3.
  i64 top = 0;
  for (const Int_box& b : boxes) top = std::max(top, b.hi[2]);
  const i64 row = 4LL * opt.lights - 1;
  const i64 x_off = rng.between(0, std::max<i64>(0, n - row));
  for (int j = 0; j < opt.lights; ++j) {
    const bool flat = rng.below(2) == 0;
    const i64 w = rng.between(1, 3), d = rng.between(1, 3);
    Int_box l;
    l.lo = {x_off + 4LL * j, rng.between(0, std::max<i64>(0, n - d)), top + rng.between(1, 2)};
    l.hi = {l.lo[0] + w, l.lo[1] + d, l.lo[2] + (flat ? 0 : rng.between(1, 2))};
    out.lights.push_back(l);
    out.light_flat.push_back(flat);
  }
  return out;
}

Box_layout city_layout(Rng& rng, const Generator_options& opt) {
  i64 g = 1;  // blocks per side: smallest g with g^2 >= k (every block holds one or two buildings)
  while (g * g < opt.k) ++g;
  std::vector<i64> x0(g), w(g), y0(g), d(g);
  i64 x = 0, y = 0;
  for (i64 c = 0; c < g; ++c) {
    if (c > 0) x += rng.between(1, 2);  // a street
    x0[c] = x;
    w[c] = rng.between(2, 4);
    x += w[c];
  }
  for (i64 r = 0; r < g; ++r) {
    if (r > 0) y += rng.between(1, 2);
    y0[r] = y;
    d[r] = rng.between(2, 4);
    y += d[r];
  }
  Box_layout out;
  int placed = 0;
  for (i64 r = 0; r < g && placed < opt.k; ++r)
    for (i64 c = 0; c < g && placed < opt.k; ++c) {
      const Int_box block{{x0[c], y0[r], 0}, {x0[c] + w[c], y0[r] + d[r], 0}};
      const bool split = opt.k - placed >= 2 && rng.below(2) == 0;
      if (!split) {
        Int_box b = block;
        b.hi[2] = rng.between(1, 6);
        out.boxes.push_back(b);
        ++placed;
        continue;
      }
      // Two buildings sharing a wall: the block cut across its longer side (x on ties).
      const int axis = w[c] >= d[r] ? 0 : 1;
      const i64 cut = block.lo[axis] + rng.between(1, block.hi[axis] - block.lo[axis] - 1);
      Int_box a = block, b = block;
      a.hi[axis] = cut;
      b.lo[axis] = cut;
      a.hi[2] = rng.between(1, 6);
      b.hi[2] = rng.between(1, 6);
      out.boxes.push_back(a);
      out.boxes.push_back(b);
      placed += 2;
    }
  // The sky: one flat rectangle over the whole city, as high above the tallest building as the
  // city is wide.
  i64 top = 0, x1 = 0, y1 = 0;  // the buildings' bounding box (the last rows of the grid may be empty)
  for (const Int_box& b : out.boxes) top = std::max(top, b.hi[2]), x1 = std::max(x1, b.hi[0]), y1 = std::max(y1, b.hi[1]);
  const i64 z = top + std::max(x1, y1);
  out.lights.push_back(Int_box{{0, 0, z}, {x1, y1, z}});
  out.light_flat.push_back(true);
  return out;
}

bool box_family(Scene_family f) { return f == Scene_family::boxes || f == Scene_family::city; }

void check_options(const Generator_options& opt) {
  const std::string fam = family_name(opt.family);
  if (box_family(opt.family)) {  // p has no meaning here: ignored
    if (opt.k < 1)
      throw Error(Error_kind::bad_input, "generate_scene: k must be at least 1 (the number of " +
                                             std::string(opt.family == Scene_family::city ? "buildings" : "boxes") +
                                             "), got " + std::to_string(opt.k));
    if (opt.k > limits::max_generate_k)
      throw Error(Error_kind::bad_input, "generate_scene: k must be at most " + std::to_string(limits::max_generate_k) +
                                             ", got " + std::to_string(opt.k));
    if (opt.family == Scene_family::city && opt.lights != 1)
      throw Error(Error_kind::bad_input, "generate_scene: the city family has one light, the sky (lights must be 1), got " +
                                             std::to_string(opt.lights));
    if (opt.lights < 1 || opt.lights > opt.k)
      throw Error(Error_kind::bad_input, "generate_scene: lights must be between 1 and k=" + std::to_string(opt.k) +
                                             ", got " + std::to_string(opt.lights));
    return;
  }
  if (opt.k < 1)
    throw Error(Error_kind::bad_input, "generate_scene: k must be at least 1 (the number of spheres), got " +
                                       std::to_string(opt.k));
  if (opt.family == Scene_family::cone && opt.k < 2)
    throw Error(Error_kind::bad_input, "generate_scene: the cone family needs k >= 2 (an apex light and at least one "
                                       "sphere below it), got k=" + std::to_string(opt.k));
  if (opt.k > limits::max_generate_k)
    throw Error(Error_kind::bad_input, "generate_scene: k must be at most " + std::to_string(limits::max_generate_k) +
                                       " (the limit on spheres), got " + std::to_string(opt.k));
  if (opt.p < 4)
    throw Error(Error_kind::bad_input,
                "generate_scene: p must be at least 4 (points per sphere, for a solid hull), got " + std::to_string(opt.p));
  if (opt.p > limits::max_generate_p)
    throw Error(Error_kind::bad_input, "generate_scene: p must be at most " + std::to_string(limits::max_generate_p) +
                                       " (the limit on points per sphere), got " + std::to_string(opt.p));
  if (static_cast<long long>(opt.k) * opt.p > limits::max_generate_points)
    throw Error(Error_kind::bad_input,
                "generate_scene: k * p = " + std::to_string(static_cast<long long>(opt.k) * opt.p) +
                    " points is more than the limit of " + std::to_string(limits::max_generate_points) +
                    " points in one scene (k=" + std::to_string(opt.k) + ", p=" + std::to_string(opt.p) + ")");
  if (opt.lights < 1 || opt.lights > opt.k)
    throw Error(Error_kind::bad_input, "generate_scene: lights must be between 1 and k=" + std::to_string(opt.k) +
                                       ", got " + std::to_string(opt.lights));
}

}  // namespace

Scene_family parse_family(const std::string& name) {
  if (name == "cube") return Scene_family::cube;
  if (name == "slices") return Scene_family::slices;
  if (name == "cone") return Scene_family::cone;
  if (name == "boxes") return Scene_family::boxes;
  if (name == "city") return Scene_family::city;
  throw Error(Error_kind::bad_input, "unknown scene family '" + name + "' (expected one of: cube, slices, cone, boxes, city)");
}

std::string family_name(Scene_family family) {
  switch (family) {
    case Scene_family::cube: return "cube";
    case Scene_family::slices: return "slices";
    case Scene_family::cone: return "cone";
    case Scene_family::boxes: return "boxes";
    case Scene_family::city: return "city";
  }
  throw Error(Error_kind::internal, "family_name: invalid Scene_family value");
}

namespace {

// The boxes and city families (p ignored: it does not enter the stream either).
Generated_scene box_scene(Rng& rng, const Generator_options& opt) {
  const Box_layout lay = opt.family == Scene_family::city ? city_layout(rng, opt) : boxes_layout(rng, opt);
  Generated_scene out;
  Scene& scene = out.scene;
  scene.source = "generated: " + family_name(opt.family) + " k=" + std::to_string(opt.k) + " seed=" +
                 std::to_string(opt.seed) + (opt.lights != 1 ? " lights=" + std::to_string(opt.lights) : std::string());
  for (std::size_t i = 0; i < lay.boxes.size() + lay.lights.size(); ++i) {
    const bool light = i >= lay.boxes.size();
    const std::size_t j = light ? i - lay.boxes.size() : i;
    const Int_box& b = light ? lay.lights[j] : lay.boxes[j];
    Scene_object o;
    o.name = (light ? "L" : "B") + std::to_string(j);
    o.light = light;
    o.origin = "generated";
    o.shape = box_polytope(b, light && lay.light_flat[j]);
    scene.objects.push_back(std::move(o));
    out.centres.push_back(box_centre(b));
  }
  scene.contacts = validate_scene(scene);
  scene.resting = resting_objects(scene);
  return out;
}

}  // namespace

Generated_scene generate_scene_with_centres(const Generator_options& opt) {
  check_options(opt);
  const u64 fam = static_cast<u64>(opt.family) + 1;
  const int p = box_family(opt.family) ? 0 : opt.p;
  u64 state = mix64(opt.seed);
  state = mix64(state ^ (fam * 0xD1B54A32D192ED03ULL));
  state = mix64(state ^ ((static_cast<u64>(static_cast<std::uint32_t>(opt.k)) << 32) |
                         static_cast<std::uint32_t>(p)));
  Rng rng(state);
  if (box_family(opt.family)) return box_scene(rng, opt);

  std::vector<Centre> centres;
  switch (opt.family) {
    case Scene_family::cube: centres = cube_centres(rng, opt); break;
    case Scene_family::slices: centres = slice_centres(rng, opt); break;
    case Scene_family::cone: centres = cone_centres(rng, opt); break;
    default: throw Error(Error_kind::internal, "generate_scene: unexpected family");
  }
  // Translate so that the lowest centre has z = 2 (every sphere's lowest point at z >= 1).
  i64 zmin = centres[0][2];
  for (const Centre& c : centres) zmin = std::min(zmin, c[2]);
  for (Centre& c : centres) c[2] += 2 * kUnit - zmin;

  // Lights: highest centres, ties to the lower index; the cone's apex (last sphere) always.
  const int k = opt.k;
  std::vector<bool> light(k, false);
  std::vector<int> order;
  int remaining = opt.lights;
  if (opt.family == Scene_family::cone) {
    light[k - 1] = true;
    --remaining;
    for (int i = 0; i < k - 1; ++i) order.push_back(i);
  } else {
    for (int i = 0; i < k; ++i) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return centres[a][2] > centres[b][2]; });
  for (int i = 0; i < remaining; ++i) light[order[i]] = true;

  Generated_scene out;
  Scene& scene = out.scene;
  scene.source = "generated: " + family_name(opt.family) + " k=" + std::to_string(opt.k) +
                 " p=" + std::to_string(opt.p) + " seed=" + std::to_string(opt.seed) +
                 (opt.lights != 1 ? " lights=" + std::to_string(opt.lights) : std::string());
  scene.objects.reserve(k);
  out.centres.reserve(k);
  for (int i = 0; i < k; ++i) {
    Scene_object o;
    o.name = "S" + std::to_string(i);
    o.light = light[i];
    o.origin = "generated";
    o.shape = make_polytope(sphere_points(rng, opt, centres[i], i));
    scene.objects.push_back(std::move(o));
    out.centres.emplace_back(ratio(centres[i][0], kUnit), ratio(centres[i][1], kUnit),
                             ratio(centres[i][2], kUnit));
  }
  scene.contacts = validate_scene(scene);
  scene.resting = resting_objects(scene);
  return out;
}

Scene generate_scene(const Generator_options& opt) { return generate_scene_with_centres(opt).scene; }

}  // namespace penumbra
