#include "penumbra/skeleton.h"

#include "json_tree.h"
#include "reach.h"
#include "skeleton_geometry.h"

#include <CGAL/FPU.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <thread>
#include <unordered_map>
#include <cstdint>
#include <tuple>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

namespace penumbra {

using detail::Contact_point;
using detail::Object_geometry;
using detail::Root;
using detail::V3;

const char* node_kind_name(Node_kind k) {
  switch (k) {
    case Node_kind::vv: return "vv";
    case Node_kind::vee: return "vee";
    case Node_kind::eeee: return "eeee";
  }
  return "?";
}

const char* arc_kind_name(Arc_kind k) { return k == Arc_kind::ev ? "ev" : "eee"; }

double Quadratic_number::approx() const {
  return to_double(a) + to_double(b) * std::sqrt(to_double(d));
}

Skeleton_stats Skeleton::stats() const {
  Skeleton_stats s;
  for (const auto& n : nodes) {
    if (n.kind == Node_kind::vv) ++s.vv;
    else if (n.kind == Node_kind::vee) ++s.vee;
    else ++s.eeee;
  }
  for (const auto& a : arcs) {
    if (a.kind == Arc_kind::ev) ++s.ev;
    else ++s.eee;
    if (a.up < 0) {
      ++s.no_trace;
    } else if (a.germ_known) {
      ++s.germ[static_cast<int>(a.germ[a.up])];
      ++s.type[germ_type(a.germ[a.up])];
    }
    if (a.relevant_a) ++s.relevant_a;
    if (a.relevant_b) ++s.relevant_b;
  }
  return s;
}

namespace detail {

std::vector<Object_geometry> object_geometry(const Scene& scene) {
  std::vector<Object_geometry> out(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Polytope& P = scene.objects[o].shape;
    Object_geometry& g = out[o];
    for (const Point_3& v : P.vertices) g.vertices.push_back(v3(v));
    g.vertex_faces.resize(P.vertices.size());
    for (int f = 0; f < static_cast<int>(P.faces.size()); ++f) {
      const Plane_3& pl = P.faces[f].plane;
      g.face_normals.push_back({pl.a(), pl.b(), pl.c()});
      g.halfspaces.push_back({{pl.a(), pl.b(), pl.c()}, pl.d()});
      for (int v : P.faces[f].vertices) g.vertex_faces[v].push_back(f);
    }
    if (P.flat) {
      const V3<Rational> n = g.face_normals[0];
      const auto& cyc = P.faces[0].vertices;
      for (std::size_t i = 0; i < cyc.size(); ++i) {
        const V3<Rational>& a = g.vertices[cyc[i]];
        const V3<Rational>& b = g.vertices[cyc[(i + 1) % cyc.size()]];
        const V3<Rational> w = cross(sub(b, a), n);  // outward for a counter-clockwise ring
        g.halfspaces.push_back({w, -dot(w, a)});
      }
    }
    for (const Edge& e : P.edges) g.edges.push_back({g.vertices[e.v0], sub(g.vertices[e.v1], g.vertices[e.v0])});
    auto iv = [](const V3<Rational>& a) { return V3<Interval>{to_interval(a[0]), to_interval(a[1]), to_interval(a[2])}; };
    for (const auto& v : g.vertices) g.ivertices.push_back(iv(v));
    for (const auto& e : g.edges) g.iedges.push_back({iv(e.first), iv(e.second)});
    for (const auto& n : g.face_normals) g.inormals.push_back(iv(n));
    for (const auto& [n, c] : g.halfspaces) g.ihalfspaces.push_back({iv(n), to_interval(c)});
  }
  return out;
}

}  // namespace detail

namespace {

std::string feature_text(const Scene& s, const Feature& f) {
  const Polytope& P = s.objects[f.object].shape;
  std::ostringstream os;
  os << s.objects[f.object].name << ".";
  if (f.is_vertex) {
    os << "v" << f.index;
  } else {
    const Edge& e = P.edges[f.index];
    os << "e" << std::min(e.v0, e.v1) << "-" << std::max(e.v0, e.v1);
  }
  return os.str();
}

template <class FT>
std::array<double, 3> approx(const V3<FT>& a) {
  return {CGAL::to_double(a[0]), CGAL::to_double(a[1]), CGAL::to_double(a[2])};
}

// Conservative bounding sphere of an object, in intervals (for culling only).
struct Sphere {
  V3<Interval> c;
  Interval r2;  // upper bound of the squared radius
};

std::vector<Sphere> bounding_spheres(const std::vector<Object_geometry>& g) {
  CGAL::Protect_FPU_rounding<true> guard;
  std::vector<Sphere> out;
  for (const Object_geometry& o : g) {
    Sphere s;
    s.c = {Interval(0), Interval(0), Interval(0)};
    for (const auto& v : o.ivertices) s.c = detail::add(s.c, v);
    const double n = static_cast<double>(o.ivertices.size());
    s.c = {s.c[0] / n, s.c[1] / n, s.c[2] / n};
    double r2 = 0;
    for (const auto& v : o.ivertices) {
      const V3<Interval> d = detail::sub(v, s.c);
      r2 = std::max(r2, detail::dot(d, d).sup());
    }
    s.r2 = Interval(r2);
    out.push_back(s);
  }
  return out;
}

inline V3<Interval> to_iv(const V3<Rational>& a) { return {to_interval(a[0]), to_interval(a[1]), to_interval(a[2])}; }
inline const V3<Interval>& to_iv(const V3<Interval>& a) { return a; }
inline V3<Interval> to_iv(const V3<Root>& a) {
  return {Interval(a[0].to_interval()), Interval(a[1].to_interval()), Interval(a[2].to_interval())};
}

// Skeleton_scope::shadows: what the builders need to leave out what step 2 cannot use.
struct Shadow_scope {
  std::vector<char> light;                      // per object
  std::vector<detail::Light_box> boxes;         // per light
  std::vector<std::vector<detail::Interval_box>> edge_boxes;  // per object, per edge
  std::vector<detail::Interval_box> light_iboxes;  // `boxes` as intervals
  std::vector<char> objects_may_reach;          // [far * k + near]: boxes_may_reach for some light

  // only_light: a position in Scene::light_indices() (the other lights are then occluders like
  // any object), or -1 for every light.
  Shadow_scope(const Scene& scene, int only_light) {
    const int k = static_cast<int>(scene.objects.size());
    const std::vector<int> lights = scene.light_indices();
    std::vector<detail::Box3> object_box;
    for (int i = 0; i < k; ++i) {
      const Scene_object& o = scene.objects[i];
      light.push_back(o.light && (only_light < 0 || lights.at(only_light) == i) ? 1 : 0);
      object_box.push_back(detail::bounding_box(o.shape.vertices));
      edge_boxes.emplace_back();
      for (const Edge& e : o.shape.edges)
        edge_boxes.back().push_back(detail::to_interval_box(detail::bounding_box({o.shape.vertices[e.v0], o.shape.vertices[e.v1]})));
    }
    boxes = detail::light_boxes(scene);
    if (only_light >= 0) boxes = {boxes.at(only_light)};
    for (const auto& b : boxes) {
      light_iboxes.push_back(detail::to_interval_box(b));
    }
    objects_may_reach.assign(static_cast<std::size_t>(k) * k, 0);
    for (int f = 0; f < k; ++f)
      for (int n = 0; n < k; ++n)
        for (const auto& b : boxes)
          if (f != n && detail::boxes_may_reach(object_box[f], object_box[n], b)) objects_may_reach[f * k + n] = 1;
  }
};

struct Builder {
  const Scene& scene;
  const std::vector<Object_geometry>& g;
  const std::vector<Sphere>& spheres;
  bool product = false;  // the product algorithm: culling, and eeee nodes found on demand
  const Shadow_scope* shadows = nullptr;  // set: compute only what the shadow steps can use
  std::set<std::array<int, 6>> declined;  // shadows scope: triples (sorted) left unwalked
  Skeleton out;

  // Shadows scope: whether the family of lines tangent to these three edges can carry an arc
  // that step 2 uses. Arcs with a light feature always can; an arc of three occluders only as a
  // type 3 window, and then only if a half-line past its farthest contact may reach a light.
  bool triple_wanted(int A, int e1, int B, int e2, int C, int e3) const {
    if (!shadows || shadows->light[A] || shadows->light[B] || shadows->light[C]) return true;
    const std::pair<int, int> f[3] = {{A, e1}, {B, e2}, {C, e3}};
    for (int far = 0; far < 3; ++far)
      for (int near = 0; near < 3; ++near)
        if (far != near && pair_may_reach(f[far], f[near])) return true;
    return false;
  }
  // Whether a half-line from a point of edge `far` away from a point of edge `near` may reach a
  // light's box (cached per builder: the same pairs come back for many triples).
  mutable std::unordered_map<std::uint64_t, bool> reach_cache;
  bool pair_may_reach(std::pair<int, int> far, std::pair<int, int> near) const {
    if (!shadows->objects_may_reach[far.first * scene.objects.size() + near.first]) return false;
    // The key packs four indices of 16 bits; larger ones (never in practice) are not cached.
    const bool cacheable = far.first < 65536 && far.second < 65536 && near.first < 65536 && near.second < 65536;
    const std::uint64_t key = (std::uint64_t(far.first) << 48) | (std::uint64_t(far.second) << 32) |
                              (std::uint64_t(near.first) << 16) | std::uint64_t(near.second);
    if (cacheable) {
      const auto it = reach_cache.find(key);
      if (it != reach_cache.end()) return it->second;
    }
    const auto& [f0, df] = g[far.first].iedges[far.second];
    const auto& [n0, dn] = g[near.first].iedges[near.second];
    const detail::Interval_box& fb = shadows->edge_boxes[far.first][far.second];
    const detail::Interval_box& nb = shadows->edge_boxes[near.first][near.second];
    bool may = false;
    for (std::size_t l = 0; l < shadows->boxes.size() && !may; ++l)
      may = detail::boxes_may_reach(fb, nb, shadows->light_iboxes[l]) &&
            detail::half_lines_may_reach(f0, df, n0, dn, shadows->light_iboxes[l].lo, shadows->light_iboxes[l].hi);
    if (cacheable) reach_cache.emplace(key, may);
    return may;
  }
  // Shadows scope, vee node (vertex v of A, edges e1 of B, e2 of C): needed by an ev arc with a
  // light or as the end of a wanted eee family (an edge of A at v with e1 and e2).
  bool vee_wanted(int A, int v, int B, int e1, int C, int e2) const {
    if (!shadows || shadows->light[A] || shadows->light[B] || shadows->light[C]) return true;
    const Polytope& P = scene.objects[A].shape;
    for (int e = 0; e < static_cast<int>(P.edges.size()); ++e)
      if ((P.edges[e].v0 == v || P.edges[e].v1 == v) && triple_wanted(A, e, B, e1, C, e2)) return true;
    return false;
  }
  bool pair_wanted(int A, int B) const { return !shadows || shadows->light[A] || shadows->light[B]; }
  // Shadows scope, objects only: whether some family on these three objects may be wanted (the
  // bounding-box version of triple_wanted, exact).
  bool objects_wanted(int A, int B, int C) const {
    if (!shadows || shadows->light[A] || shadows->light[B] || shadows->light[C]) return true;
    const std::size_t k = scene.objects.size();
    const int o[3] = {A, B, C};
    for (int far = 0; far < 3; ++far)
      for (int near = 0; near < 3; ++near)
        if (far != near && shadows->objects_may_reach[o[far] * k + o[near]]) return true;
    return false;
  }

  Builder(const Scene& s, const std::vector<Object_geometry>& geo, const std::vector<Sphere>& sph)
      : scene(s), g(geo), spheres(sph) {}

  template <class NT>
  const V3<NT>& vert(int o, int v) const {
    if constexpr (std::is_same<NT, Interval>::value) return g[o].ivertices[v];
    else return g[o].vertices[v];
  }
  template <class NT>
  const std::pair<V3<NT>, V3<NT>>& edge_of(int o, int e) const {
    if constexpr (std::is_same<NT, Interval>::value) return g[o].iedges[e];
    else return g[o].edges[e];
  }
  template <class NT>
  static NT as(const Rational& x) {
    if constexpr (std::is_same<NT, Interval>::value) return to_interval(x);
    else return x;
  }

  // Runs f(Interval) with rounding towards +infinity; if some comparison was uncertain, f(Rational).
  template <class F>
  static auto filtered(F&& f) {
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      return f(Interval());
    } catch (const CGAL::Uncertain_conversion_exception&) {
    }
    return f(Rational());
  }

  // Whether the plane n.(x - p) = 0 may meet object o's bounding sphere.
  bool sphere_meets_plane_maybe(int o, const V3<Rational>& n, const V3<Rational>& p) const {
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      const V3<Interval> in = to_iv(n);
      const Interval h = detail::dot(in, detail::sub(spheres[o].c, to_iv(p)));
      return !(h * h > spheres[o].r2 * detail::dot(in, in));
    } catch (const CGAL::Uncertain_conversion_exception&) {
      return true;
    }
  }

  // Whether the contacts lie on one free segment: the closed segment spanning them meets no object
  // but theirs (the contacts' own objects are tangent, so they meet the line only at the contact).
  // Bounding spheres cull the objects certainly away from the segment.
  template <class FT>
  bool free_span(const std::vector<Contact_point<FT>>& c, const V3<FT>& d, std::vector<int>* order = nullptr) const {
    std::vector<FT> lam;
    for (const auto& x : c) lam.push_back(detail::dot(detail::sub(x.p, c[0].p), d));
    std::vector<int> idx(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) idx[i] = static_cast<int>(i);
    std::sort(idx.begin(), idx.end(), [&](int i, int j) { return lam[i] < lam[j]; });
    if (order) *order = idx;
    const V3<FT>& a = c[idx.front()].p;
    const V3<FT>& b = c[idx.back()].p;
    const std::vector<char> near = spheres_meeting_segment_maybe(a, b);
    for (int o = 0; o < static_cast<int>(g.size()); ++o) {
      bool mine = false;
      for (const auto& x : c) mine = mine || x.object == o;
      if (mine || !near[o]) continue;
      if (detail::segment_meets(g, o, a, b)) return false;
    }
    return true;
  }

  // For every object, whether the closed segment [a, b] may meet its bounding sphere (0 is
  // certain), under one rounding-mode switch.
  template <class FT>
  std::vector<char> spheres_meeting_segment_maybe(const V3<FT>& a, const V3<FT>& b) const {
    std::vector<char> out(g.size(), 1);
    CGAL::Protect_FPU_rounding<true> guard;
    const V3<Interval> ia = to_iv(a), ib = to_iv(b);
    const V3<Interval> u = detail::sub(ib, ia);
    const Interval uu = detail::dot(u, u);
    for (int o = 0; o < static_cast<int>(g.size()); ++o) {
      try {
        const V3<Interval> ca = detail::sub(spheres[o].c, ia);
        const V3<Interval> x = detail::cross(ca, u);
        if (detail::dot(x, x) > spheres[o].r2 * uu) out[o] = 0;  // the whole line misses
        else {
          const Interval t = detail::dot(ca, u);
          const Interval t2 = detail::dot(detail::sub(spheres[o].c, ib), u);
          if ((t < Interval(0) && t * t > spheres[o].r2 * uu) || (t2 > Interval(0) && t2 * t2 > spheres[o].r2 * uu))
            out[o] = 0;  // before a, or beyond b
        }
      } catch (const CGAL::Uncertain_conversion_exception&) {
        out[o] = 1;
      }
    }
    return out;
  }

  void degenerate(const std::string& kind, const std::vector<Feature>& fs, const std::string& what) {
    std::string t;
    for (const auto& f : fs) t += (t.empty() ? "" : ", ") + feature_text(scene, f);
    out.degeneracies.push_back({kind, what + " (" + t + ")"});
  }

  template <class FT>
  void add_node(Node_kind kind, std::vector<Feature> fs, const std::vector<Contact_point<FT>>& c,
                const std::vector<int>& order, const V3<FT>& p, const V3<FT>& d, int root) {
    Skeleton_node n;
    n.kind = kind;
    for (int i : order) n.order.push_back({c[i].object, c[i].vertex, c[i].index});
    std::sort(fs.begin(), fs.end());
    n.features = fs;
    n.root = root;
    n.approx_point = approx(p);
    n.approx_direction = approx(d);
    set_line(n, p, d);
    out.nodes.push_back(std::move(n));
  }
  void set_line(Skeleton_node& n, const V3<Rational>& p, const V3<Rational>& d) {
    n.line.point = Point_3(p[0], p[1], p[2]);
    n.line.direction = Vector_3(d[0], d[1], d[2]);
  }
  void set_line(Skeleton_node& n, const V3<Root>& p, const V3<Root>& d) {
    for (int i = 0; i < 3; ++i) {
      n.point_a[i] = p[i].a0();
      n.point_b[i] = p[i].is_extended() ? p[i].a1() : Rational(0);
      n.dir_a[i] = d[i].a0();
      n.dir_b[i] = d[i].is_extended() ? d[i].a1() : Rational(0);
      if (p[i].is_extended()) n.disc = p[i].root();
      if (d[i].is_extended()) n.disc = d[i].root();
    }
  }

  // ---- interval filters: false only when the candidate certainly fails ----------------------
  using I3 = V3<Interval>;
  // Whether a line through p with direction d can meet the edge segment (a, u).
  static bool imeet_maybe(const I3& p, const I3& d, const I3& a, const I3& u) {
    const auto s = detail::meet_parameter(p, d, a, u);
    if (!s) return true;
    return !(*s < Interval(0) || *s > Interval(1));
  }

  bool vee_maybe(int A, int v, int B, int e1, int C, int e2) const {
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      const I3& pv = g[A].ivertices[v];
      const auto& [a1, u1] = g[B].iedges[e1];
      const auto& [a2, u2] = g[C].iedges[e2];
      const I3 d = detail::cross(detail::cross(u1, detail::sub(a1, pv)), detail::cross(u2, detail::sub(a2, pv)));
      const auto s1 = detail::meet_parameter(pv, d, a1, u1);
      if (!s1 || *s1 < Interval(0) || *s1 > Interval(1)) return false;
      const auto s2 = detail::meet_parameter(pv, d, a2, u2);
      if (!s2 || *s2 < Interval(0) || *s2 > Interval(1)) return false;
      // Tangency at the edges: (N1.d)(N2.d) > 0 certainly means the line crosses.
      if (detail::edge_tangency(scene, g, B, e1, d) > 0 || detail::edge_tangency(scene, g, C, e2, d) > 0) return false;
      if (detail::vertex_tangency(g, A, v, d) > 0) return false;
      const I3 c1 = detail::add(a1, detail::scale(u1, *s1)), c2 = detail::add(a2, detail::scale(u2, *s2));
      return free_span(std::vector<Contact_point<Interval>>{{A, true, v, pv}, {B, false, e1, c1}, {C, false, e2, c2}}, d);
    } catch (const CGAL::Uncertain_conversion_exception&) {
      return true;
    }
  }

  // Whether some t in [0, 1] can give both Moebius contacts in [0, 1] (by subdivision), and, with
  // a quadratic q, whether q can vanish there too.
  static bool moebius_maybe(const Interval n[2], const Interval d[2], const Interval& T) {
    const Interval den = d[0] + d[1] * T;
    if (den.inf() <= 0 && den.sup() >= 0) return true;
    const Interval f = (n[0] + n[1] * T) / den;
    return !(f.sup() < 0 || f.inf() > 1);
  }

  // Bit i set: the parameters t in [i/8, (i+1)/8] may give both Moebius contacts in [0, 1]
  // (all bits when the intervals cannot tell).
  static constexpr int kParts = 8;
  static unsigned moebius_parts(const I3 a[3], const I3 u[3]) {
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      auto lin = [&](const I3& uu, const I3& ax, const I3& w, Interval c[2]) {
        c[0] = detail::det3(uu, detail::sub(ax, a[0]), w);
        c[1] = -detail::det3(uu, u[0], w);
      };
      Interval rn[2], rd[2], sn[2], sd[2];
      lin(u[1], a[1], detail::sub(a[1], a[2]), rn);
      lin(u[1], a[1], u[2], rd);
      lin(u[2], a[2], detail::sub(a[2], a[1]), sn);
      lin(u[2], a[2], u[1], sd);
      unsigned bits = 0;
      for (int i = 0; i < kParts; ++i) {
        const Interval T(static_cast<double>(i) / kParts, static_cast<double>(i + 1) / kParts);
        if (moebius_maybe(sn, sd, T) && moebius_maybe(rn, rd, T)) bits |= 1u << i;
      }
      return bits;
    } catch (const CGAL::Uncertain_conversion_exception&) {
      return (1u << kParts) - 1;
    }
  }

  // Whether q(t) = quad[0] t^2 + quad[1] t + quad[2] may vanish on one of the parts of [0, 1]
  // in `parts` (rounding mode: upwards, set by the caller).
  static bool quadratic_maybe_on(unsigned parts, const Interval quad[3]) {
    for (int i = 0; i < kParts; ++i) {
      if (!(parts >> i & 1u)) continue;
      const Interval T(static_cast<double>(i) / kParts, static_cast<double>(i + 1) / kParts);
      const Interval q = (quad[0] * T + quad[1]) * T + quad[2];
      if (!(q.inf() > 0 || q.sup() < 0)) return true;
    }
    return false;
  }

  bool family_maybe(const I3 a[3], const I3 u[3], const Interval* quad /* 3 coefficients or null */) {
    const unsigned parts = moebius_parts(a, u);
    if (!quad || !parts) return parts != 0;
    CGAL::Protect_FPU_rounding<true> guard;
    return quadratic_maybe_on(parts, quad);
  }

  bool triple_maybe(int A, int e1, int B, int e2, int C, int e3) {
    const I3 a[3] = {g[A].iedges[e1].first, g[B].iedges[e2].first, g[C].iedges[e3].first};
    const I3 u[3] = {g[A].iedges[e1].second, g[B].iedges[e2].second, g[C].iedges[e3].second};
    return family_maybe(a, u, nullptr);
  }

  // Whether four edges can have a common transversal meeting them within [0, 1] on the first.
  bool quadruple_maybe(const std::array<std::pair<int, int>, 4>& E) {
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      I3 a[4], u[4];
      for (int i = 0; i < 4; ++i) {
        a[i] = g[E[i].first].iedges[E[i].second].first;
        u[i] = g[E[i].first].iedges[E[i].second].second;
      }
      Meet_products<Interval> m;
      m.set(a, u);
      const auto L = m.lins(a[3], u[3]);
      const Interval q[3] = {L.qa, L.qb, L.qc};
      return family_maybe(a, u, q);
    } catch (const CGAL::Uncertain_conversion_exception&) {
      return true;
    }
  }

  // ---- vv ----------------------------------------------------------------------------------
  void vv_nodes() {
    const int k = static_cast<int>(scene.objects.size());
    for (int A = 0; A < k; ++A)
      for (int B = A + 1; B < k; ++B)
        for (int a = 0; a < static_cast<int>(g[A].vertices.size()); ++a)
          for (int b = 0; b < static_cast<int>(g[B].vertices.size()); ++b) vv_pair(A, a, B, b);
  }

  // 0 not a node, 1 a node, 2 degenerate.
  template <class NT>
  int vv_status(int A, int a, int B, int b, std::vector<int>& order) const {
    const V3<NT>& pa = vert<NT>(A, a);
    const V3<NT>& pb = vert<NT>(B, b);
    const V3<NT> d = detail::sub(pb, pa);
    const int ta = detail::vertex_tangency(g, A, a, d);
    if (ta > 0) return 0;
    const int tb = detail::vertex_tangency(g, B, b, d);
    if (tb > 0) return 0;
    if (!free_span(std::vector<Contact_point<NT>>{{A, true, a, pa}, {B, true, b, pb}}, d, &order)) return 0;
    return ta == 0 || tb == 0 ? 2 : 1;
  }

  void vv_pair(int A, int a, int B, int b) {
    std::vector<int> order;
    const int st = filtered([&](auto nt) { return vv_status<decltype(nt)>(A, a, B, b, order); });
    if (st == 0) return;
    const std::vector<Feature> fs{{A, true, a}, {B, true, b}};
    if (st == 2) {
      degenerate("vv-in-face-plane", fs, "a free line through two vertices lies in a face plane");
      return;
    }
    const V3<Rational>& pa = g[A].vertices[a];
    const V3<Rational>& pb = g[B].vertices[b];
    add_node(Node_kind::vv, fs, std::vector<Contact_point<Rational>>{{A, true, a, pa}, {B, true, b, pb}}, order, pa,
             detail::sub(pb, pa), 0);
  }

  // ---- vee ---------------------------------------------------------------------------------
  void vee_nodes() {
    const int k = static_cast<int>(scene.objects.size());
    for (int A = 0; A < k; ++A)
      for (int v = 0; v < static_cast<int>(g[A].vertices.size()); ++v)
        for (int B = 0; B < k; ++B) {
          if (B == A) continue;
          for (int C = B + 1; C < k; ++C) {
            if (C == A) continue;
            for (int e1 = 0; e1 < static_cast<int>(g[B].edges.size()); ++e1)
              for (int e2 = 0; e2 < static_cast<int>(g[C].edges.size()); ++e2)
                if (vee_maybe(A, v, B, e1, C, e2)) vee_candidate(A, v, B, e1, C, e2);
          }
        }
  }

  // What a vee candidate is: 0 not a node, 1 a node, 2..4 degenerate (coplanar, through an edge's
  // endpoint, in a face plane). Templated to run first in interval arithmetic.
  enum Vee_status { vee_none = 0, vee_node, vee_coplanar, vee_at_end, vee_in_face };
  template <class NT>
  int vee_status(int A, int v, int B, int e1, int C, int e2, std::vector<int>& order) const {
    const V3<NT>& pv = vert<NT>(A, v);
    const auto& [a1, u1] = edge_of<NT>(B, e1);
    const auto& [a2, u2] = edge_of<NT>(C, e2);
    const V3<NT> n1 = detail::cross(u1, detail::sub(a1, pv));
    const V3<NT> n2 = detail::cross(u2, detail::sub(a2, pv));
    const V3<NT> d = detail::cross(n1, n2);
    if (detail::is_zero(d)) return !detail::is_zero(n1) && !detail::is_zero(n2) ? vee_coplanar : vee_none;
    const auto s1 = detail::meet_parameter(pv, d, a1, u1);
    const auto s2 = detail::meet_parameter(pv, d, a2, u2);
    if (!s1 || !s2) return vee_none;  // parallel to an edge: the line meets it at infinity
    if (*s1 < 0 || *s1 > 1 || *s2 < 0 || *s2 > 1) return vee_none;
    const int tv = detail::vertex_tangency(g, A, v, d);
    if (tv > 0) return vee_none;
    const bool at_end = *s1 == 0 || *s1 == 1 || *s2 == 0 || *s2 == 1;
    const int t1 = at_end ? -1 : detail::edge_tangency(scene, g, B, e1, d);
    const int t2 = at_end ? -1 : detail::edge_tangency(scene, g, C, e2, d);
    if (t1 > 0 || t2 > 0) return vee_none;
    const V3<NT> c1 = detail::add(a1, detail::scale(u1, *s1));
    const V3<NT> c2 = detail::add(a2, detail::scale(u2, *s2));
    if (!free_span(std::vector<Contact_point<NT>>{{A, true, v, pv}, {B, false, e1, c1}, {C, false, e2, c2}}, d, &order))
      return vee_none;
    if (at_end) return vee_at_end;
    if (tv == 0 || t1 == 0 || t2 == 0) return vee_in_face;
    return vee_node;
  }

  void vee_candidate(int A, int v, int B, int e1, int C, int e2) {
    std::vector<int> order;
    const int st = filtered([&](auto nt) { return vee_status<decltype(nt)>(A, v, B, e1, C, e2, order); });
    if (st == vee_none) return;
    const std::vector<Feature> fs{{A, true, v}, {B, false, e1}, {C, false, e2}};
    if (st == vee_coplanar) {
      degenerate("vee-coplanar", fs, "the vertex and both edge lines are coplanar");
      return;
    }
    if (st == vee_at_end) {
      degenerate("vee-through-second-vertex", fs, "a free line through a vertex and two edges passes through an edge's endpoint");
      return;
    }
    if (st == vee_in_face) {
      degenerate("vee-in-face-plane", fs, "a free line through a vertex and two edges lies in a face plane");
      return;
    }
    // A node: its exact line and contacts.
    const V3<Rational>& pv = g[A].vertices[v];
    const auto& [a1, u1] = g[B].edges[e1];
    const auto& [a2, u2] = g[C].edges[e2];
    const V3<Rational> d = detail::cross(detail::cross(u1, detail::sub(a1, pv)), detail::cross(u2, detail::sub(a2, pv)));
    const Rational s1 = *detail::meet_parameter(pv, d, a1, u1);
    const Rational s2 = *detail::meet_parameter(pv, d, a2, u2);
    const V3<Rational> c1 = detail::add(a1, detail::scale(u1, s1));
    const V3<Rational> c2 = detail::add(a2, detail::scale(u2, s2));
    add_node(Node_kind::vee, fs, std::vector<Contact_point<Rational>>{{A, true, v, pv}, {B, false, e1, c1}, {C, false, e2, c2}},
             order, pv, d, 0);
  }

  // ---- eeee --------------------------------------------------------------------------------
  struct Edge_ref {
    int object, edge;
  };

  void eeee_nodes() {
    std::vector<Edge_ref> edges;
    for (int o = 0; o < static_cast<int>(scene.objects.size()); ++o)
      for (int e = 0; e < static_cast<int>(g[o].edges.size()); ++e) edges.push_back({o, e});
    const int n = static_cast<int>(edges.size());
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        if (edges[j].object == edges[i].object) continue;
        for (int k = j + 1; k < n; ++k) {
          if (edges[k].object == edges[i].object || edges[k].object == edges[j].object) continue;
          // Lines through four edges are transversals of the first three: skip the quadruples
          // whose first three edges have no transversal meeting all three segments.
          if (!triple_maybe(edges[i].object, edges[i].edge, edges[j].object, edges[j].edge, edges[k].object,
                            edges[k].edge) ||
              !triple_admissible(make_family(edges[i].object, edges[i].edge, edges[j].object, edges[j].edge,
                                             edges[k].object, edges[k].edge)))
            continue;
          for (int l = k + 1; l < n; ++l) {
            const int ol = edges[l].object;
            if (ol == edges[i].object || ol == edges[j].object || ol == edges[k].object) continue;
            if (quadruple_maybe({{{edges[i].object, edges[i].edge}, {edges[j].object, edges[j].edge},
                                  {edges[k].object, edges[k].edge}, {edges[l].object, edges[l].edge}}}))
              eeee_candidate({edges[i], edges[j], edges[k], edges[l]});
          }
        }
      }
  }

  // Lines meeting four edge lines: parametrised by t on the first, q(t) = A t^2 + B t + C = 0.
  void eeee_candidate(const std::array<Edge_ref, 4>& E) {
    const auto& [aa, ua] = g[E[0].object].edges[E[0].edge];
    const auto& [ab, ub] = g[E[1].object].edges[E[1].edge];
    const auto& [ac, uc] = g[E[2].object].edges[E[2].edge];
    const auto& [ad, ud] = g[E[3].object].edges[E[3].edge];
    // det[u, a_x - P(t), w] = det[u, a_x - aa, w] - t det[u, ua, w]
    auto lin = [&](const V3<Rational>& u, const V3<Rational>& ax, const V3<Rational>& w) {
      return std::make_pair(detail::det3(u, detail::sub(ax, aa), w), -detail::det3(u, ua, w));
    };
    const auto num = lin(ub, ab, detail::sub(ab, ad));  // sigma numerator
    const auto den = lin(ub, ab, ud);                   // sigma denominator
    const auto f = lin(uc, ac, detail::sub(ad, ac));
    const auto h = lin(uc, ac, ud);
    // q = f * den + num * h
    const Rational qa = f.second * den.second + num.second * h.second;
    const Rational qb = f.first * den.second + f.second * den.first + num.first * h.second + num.second * h.first;
    const Rational qc = f.first * den.first + num.first * h.first;
    const std::vector<Feature> fs{{E[0].object, false, E[0].edge}, {E[1].object, false, E[1].edge},
                                  {E[2].object, false, E[2].edge}, {E[3].object, false, E[3].edge}};
    if (qa == 0) {
      if (qb == 0) {
        if (qc == 0) degenerate("eeee-infinitely-many", fs, "infinitely many lines meet the four edge lines");
        return;
      }
      const Rational t = -qc / qb;
      eeee_line<Rational>(E, fs, t, 0);
      return;
    }
    const Rational disc = qb * qb - 4 * qa * qc;
    if (disc < 0) return;
    if (disc == 0) {
      const Rational t = -qb / (2 * qa);
      if (t < 0 || t > 1) return;
      degenerate("eeee-double", fs, "the two lines through four edges coincide");
      return;
    }
    const Rational a0 = -qb / (2 * qa), a1 = 1 / (2 * qa);
    const Root lo(a0, CGAL::abs(a1) * -1, disc), hi(a0, CGAL::abs(a1), disc);
    eeee_line<Root>(E, fs, lo, 0);
    eeee_line<Root>(E, fs, hi, 1);
  }

  // Interval version of the checks below, at an enclosure of t: false when the line certainly is
  // not a node.
  bool eeee_line_maybe(const std::array<Edge_ref, 4>& E, const Interval& t) const {
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      if (t.sup() < 0 || t.inf() > 1) return false;
      const auto& [aa, ua] = g[E[0].object].iedges[E[0].edge];
      const auto& [ab, ub] = g[E[1].object].iedges[E[1].edge];
      const auto& [ad, ud] = g[E[3].object].iedges[E[3].edge];
      const V3<Interval> P = detail::add(aa, detail::scale(ua, t));
      const V3<Interval> nb = detail::cross(ub, detail::sub(ab, P));
      const Interval dn = detail::dot(nb, ud);
      if (dn.inf() <= 0 && dn.sup() >= 0) return true;
      const Interval sigma = detail::dot(nb, detail::sub(P, ad)) / dn;
      const V3<Interval> d = detail::sub(detail::add(ad, detail::scale(ud, sigma)), P);
      std::vector<Contact_point<Interval>> c;
      for (int i = 0; i < 4; ++i) {
        const auto& [a, u] = g[E[i].object].iedges[E[i].edge];
        const auto s = detail::meet_parameter(P, d, a, u);
        if (!s) return true;
        if (*s < Interval(0) || *s > Interval(1)) return false;
        if (detail::edge_tangency(scene, g, E[i].object, E[i].edge, d) > 0) return false;
        c.push_back({E[i].object, false, E[i].edge, detail::add(a, detail::scale(u, *s))});
      }
      return free_span(c, d);
    } catch (const CGAL::Uncertain_conversion_exception&) {
      return true;
    }
  }

  template <class FT>
  void eeee_line(const std::array<Edge_ref, 4>& E, const std::vector<Feature>& fs, const FT& t, int root) {
    if (t < 0 || t > 1) return;
    if (!eeee_line_maybe(E, Interval(CGAL::to_interval(t)))) return;
    const V3<FT> aa = detail::lift<FT>(g[E[0].object].edges[E[0].edge].first);
    const V3<FT> ua = detail::lift<FT>(g[E[0].object].edges[E[0].edge].second);
    const V3<FT> P = detail::add(aa, detail::scale(ua, t));
    // The point on the fourth line in the plane through P and the second line.
    const V3<FT> ab = detail::lift<FT>(g[E[1].object].edges[E[1].edge].first);
    const V3<FT> ub = detail::lift<FT>(g[E[1].object].edges[E[1].edge].second);
    const V3<FT> ad = detail::lift<FT>(g[E[3].object].edges[E[3].edge].first);
    const V3<FT> ud = detail::lift<FT>(g[E[3].object].edges[E[3].edge].second);
    const V3<FT> nb = detail::cross(ub, detail::sub(ab, P));
    const FT dn = detail::dot(nb, ud);
    if (CGAL::is_zero(dn)) return;  // meets the fourth line at infinity
    const FT sigma = detail::dot(nb, detail::sub(P, ad)) / dn;
    const V3<FT> X = detail::add(ad, detail::scale(ud, sigma));
    const V3<FT> d = detail::sub(X, P);
    if (detail::is_zero(d)) {
      degenerate("eeee-intersecting-edges", fs, "two edge lines intersect");
      return;
    }
    std::vector<Contact_point<FT>> c;
    std::vector<int> tang;
    bool at_end = false;
    for (int i = 0; i < 4; ++i) {
      const V3<FT> a = detail::lift<FT>(g[E[i].object].edges[E[i].edge].first);
      const V3<FT> u = detail::lift<FT>(g[E[i].object].edges[E[i].edge].second);
      const auto s = detail::meet_parameter(P, d, a, u);
      if (!s || *s < 0 || *s > 1) return;
      if (CGAL::is_zero(*s) || *s == 1) at_end = true;
      const int tg = detail::edge_tangency(scene, g, E[i].object, E[i].edge, d);
      if (tg > 0) return;
      tang.push_back(tg);
      c.push_back({E[i].object, false, E[i].edge, detail::add(a, detail::scale(u, *s))});
    }
    std::vector<int> order;
    if (!free_span(c, d, &order)) return;
    if (at_end) {
      degenerate("eeee-through-vertex", fs, "a free line through four edges passes through an edge's endpoint");
      return;
    }
    for (int tg : tang)
      if (tg == 0) {
        degenerate("eeee-in-face-plane", fs, "a free line through four edges lies in a face plane");
        return;
      }
    record_eeee_params(fs, E, c);
    add_node(Node_kind::eeee, fs, c, order, P, d, root);
  }

  std::vector<std::pair<std::vector<Feature>, std::vector<Root>>> pending_params;
  template <class FT>
  void record_eeee_params(const std::vector<Feature>& fs, const std::array<Edge_ref, 4>& E, const std::vector<Contact_point<FT>>& c) {
    // Contact parameter on each edge, in the order of the sorted features.
    std::vector<Feature> sorted = fs;
    std::sort(sorted.begin(), sorted.end());
    std::vector<Root> params(4);
    for (int i = 0; i < 4; ++i) {
      const V3<Rational>& a = g[E[i].object].edges[E[i].edge].first;
      const V3<Rational>& u = g[E[i].object].edges[E[i].edge].second;
      // c[i].p = a + s u: read s from the largest coordinate of u.
      int k = 0;
      for (int j = 1; j < 3; ++j)
        if (CGAL::abs(u[j]) > CGAL::abs(u[k])) k = j;
      const FT s = (c[i].p[k] - FT(a[k])) / FT(u[k]);
      const int slot = static_cast<int>(std::find(sorted.begin(), sorted.end(), Feature{E[i].object, false, E[i].edge}) - sorted.begin());
      params[slot] = Root(s);
    }
    eeee_params[static_cast<int>(out.nodes.size())] = params;
  }

  // ---- node lookup -------------------------------------------------------------------------
  std::map<std::string, int> own_index;
  const std::map<std::string, int>* shared_index = nullptr;  // read-only index of another builder
  const std::map<std::string, int>& node_index() const { return shared_index ? *shared_index : own_index; }
  void index_nodes() {
    own_index.clear();
    for (int i = 0; i < static_cast<int>(out.nodes.size()); ++i) own_index[node_descriptor(scene, out.nodes[i])] = i;
  }
  int find_node(Node_kind kind, std::vector<Feature> fs, int root = 0) const {
    Skeleton_node n;
    n.kind = kind;
    std::sort(fs.begin(), fs.end());
    n.features = fs;
    n.root = root;
    auto it = node_index().find(node_descriptor(scene, n));
    return it == node_index().end() ? -1 : it->second;
  }

  // eeee nodes found while walking (product algorithm), shared by the walking threads. Node ids
  // are base + position; canonical() renumbers everything at the end.
  struct Eeee_registry {
    std::mutex m;
    int base = 0;
    std::map<std::vector<Feature>, std::vector<int>> by_quadruple;
    std::vector<Skeleton_node> nodes;
    std::vector<std::vector<Root>> params;  // contact parameter per sorted feature
    std::vector<Degeneracy> degeneracies;
  };
  Eeee_registry* registry = nullptr;

  // ---- ev arcs -----------------------------------------------------------------------------
  // Side of every vertex of object o relative to the plane n.(x - p) = 0: +1 / -1 if all on one
  // closed side with some strictly, 0 if some vertex other than those on `allowed` lies on it, 2 if
  // the plane cuts the object.
  int plane_side(int o, const V3<Rational>& n, const V3<Rational>& p, int on_count_allowed, int skip0 = -1,
                 int skip1 = -1) {
    // Interval pass, leaving out the vertices known to lie on the plane (skip0, skip1): a certain
    // cut, or certain signs everywhere else, are decided without rationals.
    {
      CGAL::Protect_FPU_rounding<true> guard;
      const V3<Interval> in = to_iv(n), ip = to_iv(p);
      bool ipos = false, ineg = false, all_certain = true;
      for (int w = 0; w < static_cast<int>(g[o].ivertices.size()); ++w) {
        if (w == skip0 || w == skip1) continue;
        const Interval h = detail::dot(in, detail::sub(g[o].ivertices[w], ip));
        if (h.inf() > 0) ipos = true;
        else if (h.sup() < 0) ineg = true;
        else all_certain = false;
        if (ipos && ineg) return 2;
      }
      const int known_on = (skip0 >= 0) + (skip1 >= 0);
      if (all_certain && known_on == on_count_allowed && (ipos || ineg)) return ipos ? 1 : -1;
    }
    bool pos = false, neg = false;
    int on = 0;
    for (const auto& v : g[o].vertices) {
      const int s = detail::sgn(detail::dot(n, detail::sub(v, p)));
      if (s > 0) pos = true;
      else if (s < 0) neg = true;
      else ++on;
    }
    if (pos && neg) return 2;
    if (on > on_count_allowed) return 0;
    return pos ? 1 : -1;
  }

  void ev_arcs() {
    const int k = static_cast<int>(scene.objects.size());
    for (int A = 0; A < k; ++A)
      for (int v = 0; v < static_cast<int>(g[A].vertices.size()); ++v)
        for (int B = 0; B < k; ++B) {
          if (B == A) continue;
          for (int e = 0; e < static_cast<int>(g[B].edges.size()); ++e) ev_family(A, v, B, e);
        }
  }

  // Whether the fan line through v and the point where edge (a, u) crosses plane(v, e) may meet
  // edge (e0, eu) strictly inside (interval filter).
  static bool event_maybe(const V3<Interval>& n, const V3<Interval>& pv, const std::pair<V3<Interval>, V3<Interval>>& edge,
                          const V3<Interval>& e0, const V3<Interval>& eu) {
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      const Interval nu = detail::dot(n, edge.second);
      if (CGAL::is_zero(nu)) return true;
      const Interval sC = detail::dot(n, detail::sub(pv, edge.first)) / nu;
      if (sC < Interval(0) || sC > Interval(1)) return false;
      const V3<Interval> X = detail::add(edge.first, detail::scale(edge.second, sC));
      const auto tau = detail::meet_parameter(pv, detail::sub(X, pv), e0, eu);
      if (!tau) return true;
      return !(*tau < Interval(0) || *tau > Interval(1));
    } catch (const CGAL::Uncertain_conversion_exception&) {
      return true;
    }
  }

  void ev_family(int A, int v, int B, int e) {
    const V3<Rational>& pv = g[A].vertices[v];
    const auto& [e0, u] = g[B].edges[e];
    const V3<Rational> n = detail::cross(u, detail::sub(e0, pv));
    const std::vector<Feature> fs{{A, true, v}, {B, false, e}};
    if (detail::is_zero(n)) return;  // v on the edge's line: a collinear triple, reported by the scene check
    const Edge& EB = scene.objects[B].shape.edges[e];
    const int sa = plane_side(A, n, pv, 1, v);
    const int sb = plane_side(B, n, pv, 2, EB.v0, EB.v1);
    if (sa == 2 || sb == 2) return;  // plane(v, e) does not support both
    if (sa == 0 || sb == 0) {
      degenerate("ev-plane-through-vertex", fs, "plane(v, e) contains another vertex of its objects");
      return;
    }
    // Events: the lines of the fan that meet an edge of a third object.
    struct Event {
      Rational tau;
      Feature edge;
    };
    V3<Interval> in, ip, ie0, iu;
    {
      CGAL::Protect_FPU_rounding<true> guard;
      in = to_iv(n);
      ip = g[A].ivertices[v];
      ie0 = g[B].iedges[e].first;
      iu = g[B].iedges[e].second;
    }
    std::vector<Event> events;
    for (int C = 0; C < static_cast<int>(scene.objects.size()); ++C) {
      if (C == A || C == B || !sphere_meets_plane_maybe(C, n, pv)) continue;
      std::vector<int> side_of(g[C].vertices.size(), 2);  // certain side of each vertex, 2 = unknown
      {
        CGAL::Protect_FPU_rounding<true> guard;
        for (std::size_t w = 0; w < side_of.size(); ++w) {
          const Interval h = detail::dot(in, detail::sub(g[C].ivertices[w], ip));
          if (h.inf() > 0) side_of[w] = 1;
          else if (h.sup() < 0) side_of[w] = -1;
        }
      }
      for (int f = 0; f < static_cast<int>(g[C].edges.size()); ++f) {
        const Edge& EC = scene.objects[C].shape.edges[f];
        if (side_of[EC.v0] != 2 && side_of[EC.v0] == side_of[EC.v1]) continue;  // does not cross the plane
        if (!event_maybe(in, ip, g[C].iedges[f], ie0, iu)) continue;
        const auto& [aC, uC] = g[C].edges[f];
        const Rational nu = detail::dot(n, uC);
        if (nu == 0) continue;  // parallel to the plane
        const Rational s = detail::dot(n, detail::sub(pv, aC)) / nu;
        if (s < 0 || s > 1) continue;
        const V3<Rational> X = detail::add(aC, detail::scale(uC, s));
        const auto tau = detail::meet_parameter(pv, detail::sub(X, pv), e0, u);
        if (!tau || *tau <= 0 || *tau >= 1) continue;
        events.push_back({*tau, {C, false, f}});
      }
    }
    std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.tau < b.tau; });
    std::vector<Rational> cuts{Rational(0)};
    for (const Event& ev : events) cuts.push_back(ev.tau);
    cuts.push_back(Rational(1));
    const Edge& E = scene.objects[B].shape.edges[e];
    // End node at each cut: vv at tau = 0 / 1, vee at an event; -1 when no node is there.
    auto node_at = [&](std::size_t i) -> int {
      if (i == 0) return find_node(Node_kind::vv, {{A, true, v}, {B, true, E.v0}});
      if (i + 1 == cuts.size()) return find_node(Node_kind::vv, {{A, true, v}, {B, true, E.v1}});
      return find_node(Node_kind::vee, {{A, true, v}, {B, false, e}, events[i - 1].edge});
    };
    int open_start = -1;  // index of the cut where the current arc starts
    Skeleton_arc current;
    auto close_arc = [&](std::size_t end_cut) {
      current.ends = {node_at(static_cast<std::size_t>(open_start)), node_at(end_cut)};
      current.tau = {cuts[static_cast<std::size_t>(open_start)], cuts[end_cut]};
      if (current.ends[0] < 0 || current.ends[1] < 0)
        degenerate("ev-arc-without-end-node", fs, "an ev arc ends where no node was found");
      out.arcs.push_back(current);
      open_start = -1;
    };
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (cuts[i] == cuts[i + 1]) continue;
      const Rational tau = simple_between(cuts[i], cuts[i + 1]);
      const V3<Rational> q = detail::add(e0, detail::scale(u, tau));
      const V3<Rational> d = detail::sub(q, pv);
      const bool valid = filtered([&](auto nt) {
        using NT = decltype(nt);
        const V3<NT>& p = vert<NT>(A, v);
        const auto& [f0, fu] = edge_of<NT>(B, e);
        const V3<NT> qq = detail::add(f0, detail::scale(fu, as<NT>(tau)));
        const V3<NT> dd = detail::sub(qq, p);
        return detail::vertex_tangency(g, A, v, dd) < 0 && detail::edge_tangency(scene, g, B, e, dd) < 0 &&
               free_span(std::vector<Contact_point<NT>>{{A, true, v, p}, {B, false, e, qq}}, dd);
      });
      if (valid) {
        if (open_start >= 0 && node_at(i) >= 0) close_arc(i);  // a node splits the family
        if (open_start < 0) {
          open_start = static_cast<int>(i);
          current = Skeleton_arc();
          current.kind = Arc_kind::ev;
          current.features = fs;
          current.sample.point = Point_3(pv[0], pv[1], pv[2]);
          current.sample.direction = Vector_3(d[0], d[1], d[2]);
          current.sample_order = {{A, true, v}, {B, false, e}};
        }
      } else if (open_start >= 0) {
        close_arc(i);
      }
    }
    if (open_start >= 0) close_arc(cuts.size() - 1);
  }

  // ---- eee arcs ----------------------------------------------------------------------------
  // The family of transversals of three edge lines, parametrised by t on the first: the line
  // through P(t) = a1 + t u1 and its contacts a2 + s(t) u2, a3 + r(t) u3, with s and r Moebius.
  // For the meets of a family with a fourth edge (ad, ud): the four linear forms in t
  // det[u_i, a_i - P(t), w] = det[u_i, a_i - a_0, w] - t det[u_i, u_0, w] with w in
  // {a1 - ad, ud, ad - a2, ud}, from products that depend on the family only:
  // det[u, v, w] = (u x v) . w.
  template <class NT>
  struct Meet_products {
    V3<NT> k1, k1u, k2, k2u;  // u1 x (a1 - a0), u1 x u0, u2 x (a2 - a0), u2 x u0
    NT k1a1, k1ua1, k2a2, k2ua2;
    void set(const V3<NT> a[3], const V3<NT> u[3]) {
      k1 = detail::cross(u[1], detail::sub(a[1], a[0]));
      k1u = detail::cross(u[1], u[0]);
      k2 = detail::cross(u[2], detail::sub(a[2], a[0]));
      k2u = detail::cross(u[2], u[0]);
      k1a1 = detail::dot(k1, a[1]);
      k1ua1 = detail::dot(k1u, a[1]);
      k2a2 = detail::dot(k2, a[2]);
      k2ua2 = detail::dot(k2u, a[2]);
    }
    // q(t) = qa t^2 + qb t + qc, whose roots are the meets, and sigma(t) = num(t) / den(t), the
    // parameter on the fourth edge (pairs: constant, coefficient of t).
    struct Lins {
      std::pair<NT, NT> num, den;
      NT qa, qb, qc;
    };
    Lins lins(const V3<NT>& ad, const V3<NT>& ud) const {
      Lins L;
      L.num = {k1a1 - detail::dot(k1, ad), detail::dot(k1u, ad) - k1ua1};
      L.den = {detail::dot(k1, ud), -detail::dot(k1u, ud)};
      const std::pair<NT, NT> f{detail::dot(k2, ad) - k2a2, k2ua2 - detail::dot(k2u, ad)};
      const std::pair<NT, NT> h{detail::dot(k2, ud), -detail::dot(k2u, ud)};
      L.qa = f.second * L.den.second + L.num.second * h.second;
      L.qb = f.first * L.den.second + f.second * L.den.first + L.num.first * h.second + L.num.second * h.first;
      L.qc = f.first * L.den.first + L.num.first * h.first;
      return L;
    }
  };

  struct Family {
    int obj[3], edge[3];
    V3<Rational> a[3], u[3];
    // s(t) = (sn0 + sn1 t) / (sd0 + sd1 t), r(t) likewise
    Rational sn0, sn1, sd0, sd1, rn0, rn1, rd0, rd1;
    Meet_products<Rational> meet;
    Meet_products<Interval> imeet;
    V3<Interval> ia[3], iu[3];
    unsigned moebius_parts = 0;  // see moebius_parts()
  };

  Family make_family(int A, int e1, int B, int e2, int C, int e3) {
    Family F;
    F.obj[0] = A; F.obj[1] = B; F.obj[2] = C;
    F.edge[0] = e1; F.edge[1] = e2; F.edge[2] = e3;
    for (int i = 0; i < 3; ++i) {
      F.a[i] = g[F.obj[i]].edges[F.edge[i]].first;
      F.u[i] = g[F.obj[i]].edges[F.edge[i]].second;
    }
    const V3<Rational>& a1 = F.a[0];
    const V3<Rational>& u1 = F.u[0];
    // det[u, a_x - P(t), w] = det[u, a_x - a1, w] - t det[u, u1, w]
    auto lin = [&](const V3<Rational>& u, const V3<Rational>& ax, const V3<Rational>& w, Rational& c0, Rational& c1) {
      c0 = detail::det3(u, detail::sub(ax, a1), w);
      c1 = -detail::det3(u, u1, w);
    };
    // r: contact on line 3 in the plane through P and line 2.
    lin(F.u[1], F.a[1], detail::sub(F.a[1], F.a[2]), F.rn0, F.rn1);
    lin(F.u[1], F.a[1], F.u[2], F.rd0, F.rd1);
    // s: contact on line 2 in the plane through P and line 3.
    lin(F.u[2], F.a[2], detail::sub(F.a[2], F.a[1]), F.sn0, F.sn1);
    lin(F.u[2], F.a[2], F.u[1], F.sd0, F.sd1);
    F.meet.set(F.a, F.u);
    for (int i = 0; i < 3; ++i) {
      F.ia[i] = g[F.obj[i]].iedges[F.edge[i]].first;
      F.iu[i] = g[F.obj[i]].iedges[F.edge[i]].second;
    }
    {
      CGAL::Protect_FPU_rounding<true> guard;
      F.imeet.set(F.ia, F.iu);
    }
    F.moebius_parts = moebius_parts(F.ia, F.iu);
    return F;
  }

  // The line of the family at t (rational), or nothing at a pole.
  bool family_line(const Family& F, const Rational& t, V3<Rational>& P, V3<Rational>& d, Rational& s, Rational& r) {
    const Rational sd = F.sd0 + F.sd1 * t, rd = F.rd0 + F.rd1 * t;
    if (sd == 0 || rd == 0) return false;
    s = (F.sn0 + F.sn1 * t) / sd;
    r = (F.rn0 + F.rn1 * t) / rd;
    P = detail::add(F.a[0], detail::scale(F.u[0], t));
    d = detail::sub(detail::add(F.a[2], detail::scale(F.u[2], r)), P);
    return !detail::is_zero(d);
  }

  // The same test on intervals (certain answers only; the caller falls back to family_valid).
  bool family_valid_interval(const Family& F, const Rational& t, std::vector<int>* order) const {
    const Interval it = to_interval(t);
    CGAL::Protect_FPU_rounding<true> guard;
    auto mob = [&](const Rational& n0, const Rational& n1, const Rational& d0, const Rational& d1) {
      return (to_interval(n0) + to_interval(n1) * it) / (to_interval(d0) + to_interval(d1) * it);
    };
    const Interval si = mob(F.sn0, F.sn1, F.sd0, F.sd1), ri = mob(F.rn0, F.rn1, F.rd0, F.rd1);
    if (si <= Interval(0) || si >= Interval(1) || ri <= Interval(0) || ri >= Interval(1)) return false;
    const auto& e1 = g[F.obj[0]].iedges[F.edge[0]];
    const auto& e2 = g[F.obj[1]].iedges[F.edge[1]];
    const auto& e3 = g[F.obj[2]].iedges[F.edge[2]];
    const V3<Interval> P = detail::add(e1.first, detail::scale(e1.second, it));
    const V3<Interval> Q2 = detail::add(e2.first, detail::scale(e2.second, si));
    const V3<Interval> Q3 = detail::add(e3.first, detail::scale(e3.second, ri));
    const V3<Interval> d = detail::sub(Q3, P);
    for (int i = 0; i < 3; ++i)
      if (detail::edge_tangency(scene, g, F.obj[i], F.edge[i], d) >= 0) return false;
    return free_span(std::vector<Contact_point<Interval>>{{F.obj[0], false, F.edge[0], P}, {F.obj[1], false, F.edge[1], Q2},
                                                         {F.obj[2], false, F.edge[2], Q3}},
                     d, order);
  }

  bool family_valid(const Family& F, const Rational& t, V3<Rational>* P_out = nullptr, V3<Rational>* d_out = nullptr,
                    std::vector<int>* order = nullptr) {
    if (t <= 0 || t >= 1) return false;
    if (!P_out && !d_out) {
      try {
        return family_valid_interval(F, t, order);
      } catch (const CGAL::Uncertain_conversion_exception&) {
      }
    }
    V3<Rational> P, d;
    Rational s, r;
    if (!family_line(F, t, P, d, s, r)) return false;
    if (s <= 0 || s >= 1 || r <= 0 || r >= 1) return false;
    for (int i = 0; i < 3; ++i)
      if (detail::edge_tangency(scene, g, F.obj[i], F.edge[i], d) >= 0) return false;
    const std::vector<Contact_point<Rational>> c{{F.obj[0], false, F.edge[0], P},
                                                 {F.obj[1], false, F.edge[1], detail::add(F.a[1], detail::scale(F.u[1], s))},
                                                 {F.obj[2], false, F.edge[2], detail::add(F.a[2], detail::scale(F.u[2], r))}};
    if (!free_span(c, d, order)) return false;
    if (P_out) *P_out = P;
    if (d_out) *d_out = d;
    return true;
  }

  // Rational critical parameters of the Moebius contacts: where s or r is 0, 1 or infinite.
  void moebius_cuts(const Rational& n0, const Rational& n1, const Rational& d0, const Rational& d1,
                    std::vector<Rational>& cuts) {
    if (n1 != 0) cuts.push_back(-n0 / n1);                         // value 0
    if (n1 - d1 != 0) cuts.push_back((d0 - n0) / (n1 - d1));       // value 1
    if (d1 != 0) cuts.push_back(-d0 / d1);                         // pole
  }

  enum class Cut_kind { end_vertex, pole, joint, meet };
  struct Cut {
    Root t;
    Cut_kind kind;
    int which = -1;      // end_vertex: edge slot 0..2 and vertex (0: v0, 1: v1) in `vertex`; joint: slot
    int vertex = -1;
    int face = -1;       // joint: face index of the slot's object
    Feature other;       // meet: the edge met
    int root = 0;        // meet: the root index as a node
  };

  static Root to_root(const Rational& x) { return Root(x); }

  // Rational strictly between lo < hi.
  // The rational with the smallest denominator in the closed interval [a, b] (a <= b): small
  // sample lines keep every later exact computation cheap.
  static Rational simplest_in(const Rational& a, const Rational& b) {
    if (a <= 0 && b >= 0) return Rational(0);
    if (b < 0) return -simplest_in(-b, -a);
    // 0 < a <= b
    CGAL::Gmpz fl;
    mpz_fdiv_q(fl.mpz(), a.numerator().mpz(), a.denominator().mpz());
    if (Rational(fl) == a) return a;
    const Rational up = Rational(fl) + 1;
    if (up <= b) return up;
    // a and b share the integer part fl: recurse on the reciprocals of the fractional parts.
    return Rational(fl) + 1 / simplest_in(1 / (b - Rational(fl)), 1 / (a - Rational(fl)));
  }

  static Rational simple_between(const Rational& lo, const Rational& hi) {
    // A closed sub-interval well inside (lo, hi), then its simplest rational.
    const Rational w = (hi - lo) / 4;
    return simplest_in(lo + w, hi - w);
  }

  static Rational between(const Root& lo, const Root& hi) {
    const auto il = lo.to_interval(), ih = hi.to_interval();
    Rational L = Rational(il.first) - 1, U = Rational(ih.second) + 1;
    if (il.second < ih.first) {
      const Rational m = simple_between(Rational(il.second), Rational(ih.first));
      if (lo < Root(m) && Root(m) < hi) return m;
    }
    // Bisection with exact comparisons.
    for (int it = 0; it < 4000; ++it) {
      const Rational m = (L + U) / 2;
      const Root rm(m);
      if (!(lo < rm)) L = m;
      else if (!(rm < hi)) U = m;
      else return m;
    }
    throw std::logic_error("between: no rational found");
  }

  // The family's lines over the kParts parts of t in [0, 1], as interval points P(T) on the first edge
  // and directions D(T) = rd(T) (a3 - P(T)) + rn(T) u3, with D.D: the same for every object.
  struct Family_sweep {
    bool known = false;  // false: the intervals could not be formed (every object "may" meet)
    std::array<V3<Interval>, kParts> P, D;
    std::array<Interval, kParts> DD;
  };
  static Family_sweep family_sweep(const Family& F) {
    Family_sweep w;
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      const V3<Interval> a1 = to_iv(F.a[0]), u1 = to_iv(F.u[0]), a3 = to_iv(F.a[2]), u3 = to_iv(F.u[2]);
      const Interval rn0 = to_interval(F.rn0), rn1 = to_interval(F.rn1), rd0 = to_interval(F.rd0), rd1 = to_interval(F.rd1);
      for (int i = 0; i < kParts; ++i) {
        const Interval T(static_cast<double>(i) / kParts, static_cast<double>(i + 1) / kParts);
        w.P[i] = detail::add(a1, detail::scale(u1, T));
        w.D[i] = detail::add(detail::scale(detail::sub(a3, w.P[i]), rd0 + rd1 * T), detail::scale(u3, rn0 + rn1 * T));
        w.DD[i] = detail::dot(w.D[i], w.D[i]);
        if (w.DD[i].inf() <= 0) return w;
      }
      w.known = true;
    } catch (const CGAL::Uncertain_conversion_exception&) {
    }
    return w;
  }

  // Whether some line of the family (t in [0, 1]) may pass through object X's bounding sphere.
  bool sphere_meets_family_maybe(int X, const Family_sweep& w) const {
    if (!w.known) return true;
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      for (int i = 0; i < kParts; ++i) {
        const V3<Interval> x = detail::cross(detail::sub(spheres[X].c, w.P[i]), w.D[i]);
        if (!(detail::dot(x, x) > spheres[X].r2 * w.DD[i])) return true;
      }
      return false;
    } catch (const CGAL::Uncertain_conversion_exception&) {
      return true;
    }
  }

  struct Piece {
    std::array<std::array<int, 2>, 2> joint_next{{{{-1, -1}}, {{-1, -1}}}};  // (slot, other edge) per side
    Family F;
    Rational sample_t;
    std::array<int, 2> node{{-1, -1}};        // end nodes
    std::array<std::string, 2> joint;         // or joint keys
    std::vector<int> order;                   // contact order at the sample
    std::array<Root, 2> t;                    // parameter range on the first edge
  };
  std::vector<Piece> pieces;

  std::string joint_key(const Family& F, int slot, int face, int other_edge) {
    std::vector<std::string> parts;
    const int X = F.obj[slot];
    const int e = F.edge[slot];
    std::string key = "joint " + scene.objects[X].name + ".f" + std::to_string(face) + ":" +
                      std::to_string(std::min(e, other_edge)) + "," + std::to_string(std::max(e, other_edge));
    for (int i = 0; i < 3; ++i)
      if (i != slot) parts.push_back(feature_text(scene, {F.obj[i], false, F.edge[i]}));
    std::sort(parts.begin(), parts.end());
    return key + " " + parts[0] + " " + parts[1];
  }

  // The family's line at an irrational parameter (in Q(sqrt D)).
  bool family_line_root(const Family& F, const Root& t, V3<Root>& P, V3<Root>& d) {
    const Root rd = Root(F.rd0) + Root(F.rd1) * t;
    if (CGAL::is_zero(rd)) return false;
    const Root r = (Root(F.rn0) + Root(F.rn1) * t) / rd;
    P = detail::add(detail::lift<Root>(F.a[0]), detail::scale(detail::lift<Root>(F.u[0]), t));
    d = detail::sub(detail::add(detail::lift<Root>(F.a[2]), detail::scale(detail::lift<Root>(F.u[2]), r)), P);
    return !detail::is_zero(d);
  }

  // Whether some line of the family meets the three edge segments (closed): a cheap exact test.
  bool triple_admissible(const Family& F) {
    std::vector<Rational> rc{Rational(0), Rational(1)};
    moebius_cuts(F.sn0, F.sn1, F.sd0, F.sd1, rc);
    moebius_cuts(F.rn0, F.rn1, F.rd0, F.rd1, rc);
    std::sort(rc.begin(), rc.end());
    rc.erase(std::unique(rc.begin(), rc.end()), rc.end());
    for (std::size_t i = 0; i < rc.size(); ++i) {
      if (rc[i] < 0 || rc[i] > 1) continue;
      // The cut itself and the middle of the next interval.
      std::vector<Rational> probes{rc[i]};
      if (i + 1 < rc.size() && rc[i + 1] <= 1) probes.push_back((rc[i] + rc[i + 1]) / 2);
      for (const Rational& m : probes) {
        V3<Rational> P, d;
        Rational s, r;
        if (family_line(F, m, P, d, s, r) && s >= 0 && s <= 1 && r >= 0 && r <= 1) return true;
      }
    }
    return false;
  }

  void eee_triple(int A, int e1, int B, int e2, int C, int e3) {
    // 1. Quick admissibility tests (all contacts inside their edges somewhere).
    if (!triple_maybe(A, e1, B, e2, C, e3)) return;
    if (!triple_wanted(A, e1, B, e2, C, e3)) {
      decline(A, e1, B, e2, C, e3);
      return;
    }
    const Family F = make_family(A, e1, B, e2, C, e3);
    if (!triple_admissible(F)) return;
    const std::vector<Feature> fs{{A, false, e1}, {B, false, e2}, {C, false, e3}};
    // 2. All cuts in [0, 1].
    std::vector<Cut> cuts;
    auto add_rational = [&](const Rational& t, Cut c) {
      if (t < 0 || t > 1) return;
      c.t = to_root(t);
      cuts.push_back(c);
    };
    {
      Cut c;
      c.kind = Cut_kind::end_vertex;
      c.which = 0;
      c.vertex = 0;
      add_rational(Rational(0), c);
      c.vertex = 1;
      add_rational(Rational(1), c);
      // s = 0, 1 and r = 0, 1: the contact reaches the edge's end vertex.
      const Rational* mobs[2][4] = {{&F.sn0, &F.sn1, &F.sd0, &F.sd1}, {&F.rn0, &F.rn1, &F.rd0, &F.rd1}};
      for (int slot = 1; slot <= 2; ++slot) {
        const Rational &n0 = *mobs[slot - 1][0], &n1 = *mobs[slot - 1][1], &d0 = *mobs[slot - 1][2], &d1 = *mobs[slot - 1][3];
        c.which = slot;
        if (n1 != 0) {
          c.vertex = 0;
          add_rational(-n0 / n1, c);
        }
        if (n1 - d1 != 0) {
          c.vertex = 1;
          add_rational((d0 - n0) / (n1 - d1), c);
        }
        if (d1 != 0) {
          Cut p;
          p.kind = Cut_kind::pole;
          add_rational(-d0 / d1, p);
        }
      }
    }
    // Tangency zeros: N . D~(t) = 0, D~(t) = rd(t) (a3 - P(t)) + rn(t) u3, quadratic in t.
    {
      // D~(t) = K0 + K1 t + K2 t^2 (exactly: computed when a face needs it)
      V3<Rational> K0, K1, K2;
      bool have_K = false;
      const auto exact_K = [&] {
        const V3<Rational> w = detail::sub(F.a[2], F.a[0]);
        for (int i = 0; i < 3; ++i) {
          K0[i] = F.rd0 * w[i] + F.rn0 * F.u[2][i];
          K1[i] = F.rd1 * w[i] - F.rd0 * F.u[0][i] + F.rn1 * F.u[2][i];
          K2[i] = -F.rd1 * F.u[0][i];
        }
        have_K = true;
      };
      // The same in intervals: a face whose quadratic certainly has no zero where the Moebius
      // contacts may lie in their edges needs no exact roots (a cut where the family is not
      // admissible bounds no valid stretch).
      V3<Interval> iK0, iK1, iK2;
      bool filter = true;
      try {
        CGAL::Protect_FPU_rounding<true> guard;
        const V3<Interval> iw = detail::sub(F.ia[2], F.ia[0]);
        const Interval rd0 = to_interval(F.rd0), rd1 = to_interval(F.rd1), rn0 = to_interval(F.rn0), rn1 = to_interval(F.rn1);
        for (int i = 0; i < 3; ++i) {
          iK0[i] = rd0 * iw[i] + rn0 * F.iu[2][i];
          iK1[i] = rd1 * iw[i] - rd0 * F.iu[0][i] + rn1 * F.iu[2][i];
          iK2[i] = -rd1 * F.iu[0][i];
        }
      } catch (const CGAL::Uncertain_conversion_exception&) {
        filter = false;
      }
      for (int slot = 0; slot < 3; ++slot) {
        const Edge& E = scene.objects[F.obj[slot]].shape.edges[F.edge[slot]];
        for (int face : {E.face_left, E.face_right}) {
          if (filter) {
            CGAL::Protect_FPU_rounding<true> guard;
            const V3<Interval>& iN = g[F.obj[slot]].inormals[face];
            const Interval quad[3] = {detail::dot(iK2, iN), detail::dot(iK1, iN), detail::dot(iK0, iN)};
            if (!quadratic_maybe_on(F.moebius_parts, quad)) continue;
          }
          if (!have_K) exact_K();
          const V3<Rational>& N = g[F.obj[slot]].face_normals[face];
          const Rational qa = detail::dot(K2, N), qb = detail::dot(K1, N), qc = detail::dot(K0, N);
          Cut c;
          c.kind = Cut_kind::joint;
          c.which = slot;
          c.face = face;
          add_quadratic_roots(qa, qb, qc, c, cuts, fs);
        }
      }
    }
    // Shadows scope: a family of three occluders is used only through type 3 (window) arcs.
    if (shadows && !shadows->light[A] && !shadows->light[B] && !shadows->light[C] && !may_be_window(F, cuts, fs)) {
      decline(A, e1, B, e2, C, e3);
      return;
    }
    // Meets with every other edge: q(t) = 0 as for eeee nodes.
    const Family_sweep sweep = family_sweep(F);
    for (int X = 0; X < static_cast<int>(scene.objects.size()); ++X) {
      if (X == A || X == B || X == C || !sphere_meets_family_maybe(X, sweep)) continue;
      for (int ex = 0; ex < static_cast<int>(g[X].edges.size()); ++ex)
        if (meet_maybe(F, X, ex)) meet_cuts(F, X, ex, cuts, fs);
    }
    // Irrational cuts certainly outside every admissible stretch of t (where both Moebius contacts
    // lie in their edges) cannot bound a valid interval: drop them before the exact sort.
    {
      std::vector<std::pair<double, double>> adm;
      std::vector<Rational> rc{Rational(0), Rational(1)};
      moebius_cuts(F.sn0, F.sn1, F.sd0, F.sd1, rc);
      moebius_cuts(F.rn0, F.rn1, F.rd0, F.rd1, rc);
      std::sort(rc.begin(), rc.end());
      rc.erase(std::unique(rc.begin(), rc.end()), rc.end());
      for (std::size_t i = 0; i + 1 < rc.size(); ++i) {
        if (rc[i] < 0 || rc[i + 1] > 1) continue;
        V3<Rational> P, d;
        Rational s, r;
        const Rational m = (rc[i] + rc[i + 1]) / 2;
        if (family_line(F, m, P, d, s, r) && s >= 0 && s <= 1 && r >= 0 && r <= 1)
          adm.push_back({to_interval(rc[i]).inf(), to_interval(rc[i + 1]).sup()});
      }
      cuts.erase(std::remove_if(cuts.begin(), cuts.end(),
                                [&](const Cut& c) {
                                  if (c.kind != Cut_kind::joint && c.kind != Cut_kind::meet) return false;
                                  const auto iv = c.t.to_interval();
                                  for (const auto& [lo, hi] : adm)
                                    if (!(iv.second < lo || iv.first > hi)) return false;
                                  return true;
                                }),
                 cuts.end());
    }
    std::sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.t < b.t; });
    // 3. Walk the intervals between distinct cuts.
    std::vector<std::vector<Cut>> groups;  // cuts at the same parameter
    for (const Cut& c : cuts) {
      if (!groups.empty() && groups.back()[0].t == c.t) groups.back().push_back(c);
      else groups.push_back({c});
    }
    int open = -1;  // index of the group where the current piece starts
    Piece cur;
    auto end_of = [&](int gi, int side) {
      // Classify what bounds a piece at group gi.
      const auto& grp = groups[gi];
      std::vector<const Cut*> real;
      for (const Cut& c : grp)
        if (c.kind != Cut_kind::pole) real.push_back(&c);
      if (real.size() != 1) {
        degenerate("eee-simultaneous-events", fs, "several events at one line of a tritangent family");
        return;
      }
      const Cut& c = *real[0];
      if (c.kind == Cut_kind::end_vertex) {
        const Edge& E = scene.objects[F.obj[c.which]].shape.edges[F.edge[c.which]];
        std::vector<Feature> nf{{F.obj[c.which], true, c.vertex == 0 ? E.v0 : E.v1}};
        for (int i = 0; i < 3; ++i)
          if (i != c.which) nf.push_back({F.obj[i], false, F.edge[i]});
        cur.node[side] = find_node(Node_kind::vee, nf);
        if (cur.node[side] < 0) degenerate("eee-arc-without-end-node", fs, "an eee arc ends at a vertex where no vee node was found");
      } else if (c.kind == Cut_kind::meet) {
        cur.node[side] = find_eeee(F, c);
        if (cur.node[side] < 0) degenerate("eee-arc-without-end-node", fs, "an eee arc ends at a fourth edge where no eeee node was found");
      } else {
        const int other = joint_other_edge(F, c);
        if (other < 0) {
          degenerate("eee-joint-through-vertex", fs, "a tritangent line in a face plane leaves the face through a vertex");
          return;
        }
        cur.joint[side] = joint_key(F, c.which, c.face, other);
        cur.joint_next[side] = {c.which, other};
      }
    };
    for (int gi = 0; gi + 1 < static_cast<int>(groups.size()); ++gi) {
      const Rational t = between(groups[gi][0].t, groups[gi + 1][0].t);
      std::vector<int> order;
      const bool valid = family_valid(F, t, nullptr, nullptr, &order);
      if (valid) {
        if (open >= 0) {
          // A cut between two valid intervals: a node splits the family, anything else is spurious.
          int node = -1;
          for (const Cut& c : groups[gi])
            if (c.kind == Cut_kind::meet) node = std::max(node, find_eeee(F, c));
          if (node >= 0) {
            cur.node[1] = node;
            cur.t[1] = groups[gi][0].t;
            pieces.push_back(cur);
            open = -1;
          }
        }
        if (open < 0) {
          open = gi;
          cur = Piece();
          cur.F = F;
          cur.sample_t = t;
          cur.order = order;
          cur.t[0] = groups[gi][0].t;
          end_of(gi, 0);
        }
      } else if (open >= 0) {
        end_of(gi, 1);
        cur.t[1] = groups[gi][0].t;
        pieces.push_back(cur);
        open = -1;
      }
    }
    if (open >= 0) {
      end_of(static_cast<int>(groups.size()) - 1, 1);
      cur.t[1] = groups.back()[0].t;
      pieces.push_back(cur);
    }
  }

  void decline(int A, int e1, int B, int e2, int C, int e3) {
    std::array<std::pair<int, int>, 3> t{{{A, e1}, {B, e2}, {C, e3}}};
    std::sort(t.begin(), t.end());
    declined.insert({t[0].first, t[0].second, t[1].first, t[1].second, t[2].first, t[2].second});
  }

  // Whether the family may have a stretch of valid lines with a W germ. `cuts` holds the zeros of
  // the contact conditions (end vertices, poles) and of the tangency conditions (joints): between
  // two consecutive ones, "all contacts inside their edges and tangent" holds everywhere or
  // nowhere, and where it holds the germ is constant (D_XY cannot vanish for skew edge lines), so
  // one rational line per stretch decides, exactly. A germ the predicates reject counts as "may".
  bool may_be_window(const Family& F, std::vector<Cut> cuts, const std::vector<Feature>& fs) {
    std::sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.t < b.t; });
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (!(cuts[i].t < cuts[i + 1].t)) continue;
      const Rational t = between(cuts[i].t, cuts[i + 1].t);
      if (t <= 0 || t >= 1) continue;
      V3<Rational> P, d;
      Rational s, r;
      if (!family_line(F, t, P, d, s, r)) return true;
      if (s <= 0 || s >= 1 || r <= 0 || r >= 1) continue;
      bool tangent = true;
      for (int j = 0; j < 3; ++j) tangent = tangent && detail::edge_tangency(scene, g, F.obj[j], F.edge[j], d) < 0;
      if (!tangent) continue;
      try {
        const Oriented_line ray{Point_3(P[0], P[1], P[2]), Vector_3(d[0], d[1], d[2])};
        if (eee_germ(scene, ray, fs[0], fs[1], fs[2]) == Germ::eee_W) return true;
      } catch (const std::invalid_argument&) {
        return true;
      }
    }
    return false;
  }

  void add_quadratic_roots(const Rational& qa, const Rational& qb, const Rational& qc, const Cut& proto,
                           std::vector<Cut>& cuts, const std::vector<Feature>& fs) {
    auto push = [&](const Root& t, int root) {
      if (t < Root(0) || Root(1) < t) return;
      Cut c = proto;
      c.t = t;
      c.root = root;
      cuts.push_back(c);
    };
    if (qa == 0) {
      if (qb == 0) {
        if (qc == 0 && proto.kind == Cut_kind::joint)
          degenerate("eee-family-in-face-plane", fs, "a whole tritangent family lies in a face plane");
        return;
      }
      push(Root(-qc / qb), 0);
      return;
    }
    const Rational disc = qb * qb - 4 * qa * qc;
    if (disc < 0) return;
    const Rational a0 = -qb / (2 * qa), a1 = CGAL::abs(1 / (2 * qa));
    if (disc == 0) {
      push(Root(a0), 0);
      return;
    }
    push(Root(a0, -a1, disc), 0);
    push(Root(a0, a1, disc), 1);
  }

  // Interval version of meet_cuts' question: can a root t in [0, 1] of q have sigma(t) in [0, 1]?
  // Whether the family may meet edge ex of X at a t in [0, 1] with the meet inside the edge
  // (interval filter; false is certain): first as quadruple_maybe does (subdivision of [0, 1]
  // with the Moebius contacts and q), then on q's roots.
  bool meet_maybe(const Family& F, int X, int ex) {
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      const auto& [ad, ud] = g[X].iedges[ex];
      const auto L = F.imeet.lins(ad, ud);
      const Interval quad[3] = {L.qa, L.qb, L.qc};
      if (!quadratic_maybe_on(F.moebius_parts, quad)) return false;
      const Interval& qa = L.qa;
      const Interval& qb = L.qb;
      const Interval& qc = L.qc;
      const auto& num = L.num;
      const auto& den = L.den;
      if (qa.inf() <= 0 && qa.sup() >= 0) return true;
      const Interval disc = qb * qb - 4 * qa * qc;
      if (disc.sup() < 0) return false;
      if (disc.inf() < 0) return true;
      const Interval sq = CGAL::sqrt(disc);
      for (const Interval& t : {(-qb - sq) / (2 * qa), (-qb + sq) / (2 * qa)}) {
        if (t.sup() < 0 || t.inf() > 1) continue;
        const Interval dn = den.first + den.second * t;
        if (dn.inf() <= 0 && dn.sup() >= 0) return true;
        const Interval sigma = (num.first + num.second * t) / dn;
        if (sigma.sup() < 0 || sigma.inf() > 1) continue;
        return true;
      }
      return false;
    } catch (const CGAL::Uncertain_conversion_exception&) {
      return true;
    }
  }

  // The meets of the family with edge ex of X (call after meet_maybe).
  void meet_cuts(const Family& F, int X, int ex, std::vector<Cut>& cuts, const std::vector<Feature>& fs) {
    const auto& [ad, ud] = g[X].edges[ex];
    const auto L = F.meet.lins(ad, ud);
    const auto& num = L.num;
    const auto& den = L.den;
    const Rational& qa = L.qa;
    const Rational& qb = L.qb;
    const Rational& qc = L.qc;
    std::vector<Cut> found;
    Cut proto;
    proto.kind = Cut_kind::meet;
    proto.other = {X, false, ex};
    add_quadratic_roots(qa, qb, qc, proto, found, fs);
    for (Cut& c : found) {
      // Keep only meets inside the edge segment: sigma(t) = num(t) / den(t) in [0, 1].
      const Root dn = Root(den.first) + Root(den.second) * c.t;
      if (CGAL::is_zero(dn)) continue;
      const Root sigma = (Root(num.first) + Root(num.second) * c.t) / dn;
      if (sigma < Root(0) || Root(1) < sigma) continue;
      c.root = -1;  // resolved against the node set on demand
      cuts.push_back(c);
    }
  }

  // The eeee node at a meet cut, if it exists: same four edges, same line (same parameter on the
  // fourth edge).
  std::map<int, std::vector<Root>> eeee_params;  // node index -> contact parameter per sorted feature
  std::vector<int> new_eeee;  // product: eeee nodes found on demand, to explore from
  int find_eeee(const Family& F, const Cut& c) {
    std::vector<Feature> fs{{F.obj[0], false, F.edge[0]}, {F.obj[1], false, F.edge[1]}, {F.obj[2], false, F.edge[2]}, c.other};
    if (registry) {
      std::vector<Feature> key = fs;
      std::sort(key.begin(), key.end());
      const Feature first{F.obj[0], false, F.edge[0]};
      const int slot = static_cast<int>(std::find(key.begin(), key.end(), first) - key.begin());
      std::vector<std::pair<int, Root>> cands;
      {
        std::unique_lock<std::mutex> lock(registry->m);
        auto it = registry->by_quadruple.find(key);
        if (it == registry->by_quadruple.end()) {
          lock.unlock();
          // Compute the lines through these four edges on a private builder, then publish them.
          Builder local(scene, g, spheres);
          std::array<Edge_ref, 4> E;
          for (int i = 0; i < 4; ++i) E[i] = {key[i].object, key[i].index};
          local.eeee_candidate(E);
          lock.lock();
          it = registry->by_quadruple.find(key);
          if (it == registry->by_quadruple.end()) {
            std::vector<int> ids;
            for (std::size_t n = 0; n < local.out.nodes.size(); ++n) {
              ids.push_back(registry->base + static_cast<int>(registry->nodes.size()));
              registry->nodes.push_back(local.out.nodes[n]);
              registry->params.push_back(local.eeee_params.at(static_cast<int>(n)));
              new_eeee.push_back(ids.back());
            }
            for (auto& d : local.out.degeneracies) registry->degeneracies.push_back(d);
            it = registry->by_quadruple.emplace(key, ids).first;
          }
        }
        for (int id : it->second) cands.push_back({id, registry->params[id - registry->base][slot]});
      }
      for (const auto& [id, param] : cands)
        if (param == c.t) return id;
      return -1;
    }
    for (int root = 0; root < 2; ++root) {
      const int n = find_node(Node_kind::eeee, fs, root);
      if (n < 0) continue;
      // Compare the contact parameter on the first edge of the family.
      const auto it = eeee_params.find(n);
      if (it == eeee_params.end()) continue;
      std::vector<Feature> sorted = fs;
      std::sort(sorted.begin(), sorted.end());
      const Feature first{F.obj[0], false, F.edge[0]};
      const int slot = static_cast<int>(std::find(sorted.begin(), sorted.end(), first) - sorted.begin());
      if (it->second[slot] == c.t) return n;
    }
    return -1;
  }

  // The edge of the joint's face, other than the slot's edge, that the family's line crosses.
  int joint_other_edge(const Family& F, const Cut& c) {
    V3<Root> P, d;
    if (!family_line_root(F, c.t, P, d)) return -1;
    const int X = F.obj[c.which];
    const Polytope& poly = scene.objects[X].shape;
    const Face& face = poly.faces[c.face];
    const V3<Interval> iP = to_iv(P), id = to_iv(d);
    int found = -1;
    for (std::size_t i = 0; i < face.vertices.size(); ++i) {
      const int a = face.vertices[i], b = face.vertices[(i + 1) % face.vertices.size()];
      int eidx = -1;
      for (int e = 0; e < static_cast<int>(poly.edges.size()); ++e)
        if ((poly.edges[e].v0 == a && poly.edges[e].v1 == b) || (poly.edges[e].v0 == b && poly.edges[e].v1 == a)) eidx = e;
      if (eidx == F.edge[c.which]) continue;
      try {  // interval filter: an edge certainly missed needs no exact test
        CGAL::Protect_FPU_rounding<true> guard;
        const auto si = detail::meet_parameter(iP, id, g[X].iedges[eidx].first, g[X].iedges[eidx].second);
        if (si && (*si < Interval(0) || *si > Interval(1))) continue;
      } catch (const CGAL::Uncertain_conversion_exception&) {
      }
      const auto s = detail::meet_parameter(P, d, detail::lift<Root>(g[X].edges[eidx].first),
                                            detail::lift<Root>(g[X].edges[eidx].second));
      if (!s) continue;
      if (*s < Root(0) || Root(1) < *s) continue;
      if (CGAL::is_zero(*s) || *s == Root(1)) return -1;  // through a vertex of the face
      found = eidx;
    }
    return found;
  }



  // ---- face nodes of the classical skeleton ------------------------------------------------
  // Sides of every vertex of the other objects relative to face plane f of object A
  // (+1, -1, 0), filtered.
  std::vector<std::vector<signed char>> face_sides(int A, int f) const {
    const auto& [n, c] = g[A].halfspaces[f];
    std::vector<std::vector<signed char>> out(g.size());
    V3<Interval> in;
    Interval ic;
    {
      CGAL::Protect_FPU_rounding<true> guard;
      in = to_iv(n);
      ic = to_interval(c);
    }
    for (int B = 0; B < static_cast<int>(g.size()); ++B) {
      out[B].resize(g[B].vertices.size());
      for (std::size_t v = 0; v < g[B].vertices.size(); ++v) {
        int sgn = 2;
        {
          CGAL::Protect_FPU_rounding<true> guard;
          const Interval h = detail::dot(g[B].ivertices[v], in) + ic;
          if (h.inf() > 0) sgn = 1;
          else if (h.sup() < 0) sgn = -1;
        }
        if (sgn == 2) sgn = detail::sgn(detail::dot(g[B].vertices[v], n) + c);
        out[B][v] = static_cast<signed char>(sgn);
      }
    }
    return out;
  }

  // The chord of face f of object A on a line of its plane through p with direction d: the
  // parameter range [lo, hi] (along d from p) of the line inside the face polygon, if any.
  template <class NT>
  bool face_chord(int A, int f, const V3<NT>& p, const V3<NT>& d, NT& lo, NT& hi) const {
    const Polytope& P = scene.objects[A].shape;
    const Face& face = P.faces[f];
    const V3<NT>& n = detail::Data<NT>::normal(g[A], f);
    const std::size_t m = face.vertices.size();
    // Inside the polygon: for each side (a, b) (counter-clockwise around n), (n x (b - a)).(x - a) >= 0.
    lo = NT(0);
    hi = NT(0);
    bool has_lo = false, has_hi = false;
    for (std::size_t i = 0; i < m; ++i) {
      const V3<NT>& a = vert<NT>(A, face.vertices[i]);
      const V3<NT>& b = vert<NT>(A, face.vertices[(i + 1) % m]);
      const V3<NT> w = detail::cross(n, detail::sub(b, a));  // inward normal of the side in the plane
      const NT f0 = detail::dot(w, detail::sub(p, a)), f1 = detail::dot(w, d);
      const int s1 = detail::sgn(f1);
      if (s1 == 0) {
        if (detail::sgn(f0) < 0) return false;
        continue;
      }
      const NT t = -f0 / f1;
      if (s1 > 0) {
        if (!has_lo || t > lo) lo = t;
        has_lo = true;
      } else {
        if (!has_hi || t < hi) hi = t;
        has_hi = true;
      }
    }
    return has_lo && has_hi && !(hi < lo);
  }

  // FvE candidate: 0 no, 1 a node, 2 degenerate.
  template <class NT>
  int fve_status(int A, int f, int w, int B, int e, const V3<NT>& x) const {
    const V3<NT>& pw = vert<NT>(A, w);
    const V3<NT> d = detail::sub(x, pw);
    const int tb = detail::edge_tangency(scene, g, B, e, d);
    if (tb > 0) return 0;
    if (tb == 0) return 2;
    NT lo, hi;
    std::vector<Contact_point<NT>> cs{{A, true, w, pw}, {B, false, e, x}};
    if (face_chord(A, f, pw, d, lo, hi)) {
      cs.push_back({A, true, w, detail::add(pw, detail::scale(d, lo))});
      cs.push_back({A, true, w, detail::add(pw, detail::scale(d, hi))});
    }
    return free_span(cs, d) ? 1 : 0;
  }

  // FEE candidate through x1 (edge e1 of B) and x2 (edge e2 of C) in face f of A.
  template <class NT>
  int fee_status(int A, int f, int B, int e1, const V3<NT>& x1, int C, int e2, const V3<NT>& x2) const {
    const V3<NT> d = detail::sub(x2, x1);
    NT lo, hi;
    if (!face_chord(A, f, x1, d, lo, hi)) return 0;
    if (!(lo < hi)) return 2;  // through a vertex of the face
    const int t1 = detail::edge_tangency(scene, g, B, e1, d);
    const int t2 = detail::edge_tangency(scene, g, C, e2, d);
    if (t1 > 0 || t2 > 0) return 0;
    if (t1 == 0 || t2 == 0) return 2;
    std::vector<Contact_point<NT>> cs{{B, false, e1, x1}, {C, false, e2, x2}, {A, false, -1, detail::add(x1, detail::scale(d, lo))},
                                      {A, false, -1, detail::add(x1, detail::scale(d, hi))}};
    return free_span(cs, d) ? 1 : 0;
  }

  // 1 if the vertices have both strict sides, 2 if some lie on the plane and the others on one
  // side, 0 otherwise.
  static int straddles(const std::vector<int>& vertices, const std::vector<signed char>& side) {
    bool pos = false, neg = false, zero = false;
    for (int v : vertices) {
      pos = pos || side[v] > 0;
      neg = neg || side[v] < 0;
      zero = zero || side[v] == 0;
    }
    if (pos && neg) return 1;
    return zero && (pos || neg) ? 2 : 0;
  }

  // Counts the face nodes with a face of object A (FvE, FEE) and, for objects after A, FF.
  void face_nodes(int A, int f, const std::vector<std::vector<std::vector<signed char>>>& sides_of_A,
                  const std::vector<std::vector<std::vector<std::vector<signed char>>>>& all_sides, Classical_counts& cnt) {
    const std::vector<std::vector<signed char>>& side = sides_of_A[f];
    const auto& [n, c] = g[A].halfspaces[f];
    const Face& face = scene.objects[A].shape.faces[f];
    // Edges of other objects crossing the face plane, and their crossing points.
    struct Crossing {
      int object, edge;
      V3<Rational> x;
      V3<Interval> ix;
    };
    std::vector<Crossing> cross;
    for (int B = 0; B < static_cast<int>(g.size()); ++B) {
      if (B == A) continue;
      const Polytope& PB = scene.objects[B].shape;
      for (int e = 0; e < static_cast<int>(PB.edges.size()); ++e) {
        const int s0 = side[B][PB.edges[e].v0], s1 = side[B][PB.edges[e].v1];
        if (s0 == 0 || s1 == 0) {
          if (s0 != s1) ++cnt.degenerate;  // a vertex in another object's face plane
          continue;
        }
        if (s0 == s1) continue;
        const auto& [a, u] = g[B].edges[e];
        const Rational t = -(detail::dot(a, n) + c) / detail::dot(u, n);
        const V3<Rational> x = detail::add(a, detail::scale(u, t));
        cross.push_back({B, e, x, to_iv(x)});
      }
    }
    V3<Interval> in_face;
    {
      CGAL::Protect_FPU_rounding<true> guard;
      in_face = to_iv(n);
    }
    // FvE: through a vertex w of the face and a crossing point.
    for (int w : face.vertices)
      for (const Crossing& x : cross) {
        const int st = filtered([&](auto nt) {
          using NT = decltype(nt);
          if constexpr (std::is_same<NT, Interval>::value) return fve_status<NT>(A, f, w, x.object, x.edge, x.ix);
          else return fve_status<NT>(A, f, w, x.object, x.edge, x.x);
        });
        if (st == 1) ++cnt.fve;
        if (st == 2) ++cnt.degenerate;
      }
    // FEE: through two crossing points of edges of two other objects, meeting the face.
    for (std::size_t i = 0; i < cross.size(); ++i)
      for (std::size_t j = i + 1; j < cross.size(); ++j) {
        const Crossing& x1 = cross[i];
        const Crossing& x2 = cross[j];
        if (x1.object == x2.object) continue;
        // The line must meet the face polygon: quick interval test of the polygon's vertices
        // against the line (in the plane); then the filtered exact test.
        {
          bool pos = false, neg = false, unsure = false;
          CGAL::Protect_FPU_rounding<true> guard;
          const V3<Interval>& ip = x1.ix;
          const V3<Interval> w = detail::cross(in_face, detail::sub(x2.ix, x1.ix));
          for (int v : face.vertices) {
            const Interval h = detail::dot(w, detail::sub(g[A].ivertices[v], ip));
            if (h.inf() > 0) pos = true;
            else if (h.sup() < 0) neg = true;
            else unsure = true;
          }
          if (!unsure && !(pos && neg)) continue;  // the polygon lies strictly on one side
        }
        const int st = filtered([&](auto nt) {
          using NT = decltype(nt);
          if constexpr (std::is_same<NT, Interval>::value)
            return fee_status<NT>(A, f, x1.object, x1.edge, x1.ix, x2.object, x2.edge, x2.ix);
          else
            return fee_status<NT>(A, f, x1.object, x1.edge, x1.x, x2.object, x2.edge, x2.x);
        });
        if (st == 1) ++cnt.fee;
        if (st == 2) ++cnt.degenerate;
      }
    // FF: with a face of an object after A whose plane crosses this face and vice versa.
    for (int B = A + 1; B < static_cast<int>(g.size()); ++B) {
      const Polytope& PB = scene.objects[B].shape;
      for (int f2 = 0; f2 < (PB.flat ? 1 : static_cast<int>(PB.faces.size())); ++f2) {
        // Each face's vertices must lie strictly on both sides of the other's plane (a vertex on
        // it is non-generic).
        const int s1 = straddles(PB.faces[f2].vertices, side[B]);
        if (s1 != 1) {
          if (s1 == 2) ++cnt.degenerate;
          continue;
        }
        const int s2 = straddles(face.vertices, all_sides[B][f2][A]);
        if (s2 != 1) {
          if (s2 == 2) ++cnt.degenerate;
          continue;
        }
        // The common line: direction n1 x n2 through a point of both planes.
        const auto& [n2, c2] = g[B].halfspaces[f2];
        const V3<Rational> d = detail::cross(n, n2);
        if (detail::is_zero(d)) continue;
        // Point: solve n.x = -c, n2.x = -c2, d.x = 0.
        const Rational det = detail::dot(d, d);
        const V3<Rational> pnt = detail::scale(
            detail::add(detail::scale(detail::cross(n2, d), -c), detail::scale(detail::cross(d, n), -c2)), Rational(1) / det);
        Rational lo1, hi1, lo2, hi2;
        if (!face_chord(A, f, pnt, d, lo1, hi1) || !face_chord(B, f2, pnt, d, lo2, hi2)) continue;
        std::vector<Contact_point<Rational>> cs{{A, false, -1, detail::add(pnt, detail::scale(d, lo1))},
                                                {A, false, -1, detail::add(pnt, detail::scale(d, hi1))},
                                                {B, false, -1, detail::add(pnt, detail::scale(d, lo2))},
                                                {B, false, -1, detail::add(pnt, detail::scale(d, hi2))}};
        if (free_span(cs, d)) ++cnt.ff;
      }
    }
  }

  // ---- the product algorithm ---------------------------------------------------------------
  // Silhouette edges of object B seen from p: the two faces at the edge see p on opposite sides
  // (an edge with a face plane through p is kept too: the exact tests decide later).
  std::vector<int> silhouette(int B, const V3<Rational>& p, const V3<Interval>& ip) const {
    const Polytope& P = scene.objects[B].shape;
    const int nf = static_cast<int>(P.faces.size());
    // Interval signs of every face plane under one rounding-mode switch (switching per face cost
    // more than the arithmetic), exact ones where unsure.
    std::vector<int> side(nf, 2);
    {
      CGAL::Protect_FPU_rounding<true> guard;
      for (int f = 0; f < nf; ++f) {
        const auto& [in, ic] = g[B].ihalfspaces[f];
        const Interval v = detail::dot(ip, in) + ic;
        if (v.inf() > 0) side[f] = 1;
        else if (v.sup() < 0) side[f] = -1;
      }
    }
    for (int f = 0; f < nf; ++f)
      if (side[f] == 2) {
        const auto& [n, c] = g[B].halfspaces[f];
        side[f] = detail::sgn(detail::dot(p, n) + c);
      }
    std::vector<int> sil;
    for (int e = 0; e < static_cast<int>(P.edges.size()); ++e) {
      const int a = side[P.edges[e].face_left], b = side[P.edges[e].face_right];
      if (a != b || a == 0) sil.push_back(e);
    }
    return sil;
  }

  // Whether some line through p may meet the bounding spheres of both B and C.
  bool cones_overlap_maybe(const V3<Interval>& ip, int B, int C) const {
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      const V3<Interval> wb = detail::sub(spheres[B].c, ip), wc = detail::sub(spheres[C].c, ip);
      const Interval lb = detail::dot(wb, wb), lc = detail::dot(wc, wc);
      const Interval sb2 = spheres[B].r2 / lb, sc2 = spheres[C].r2 / lc;
      if (sb2.sup() >= 1 || sc2.sup() >= 1) return true;
      const Interval sb = CGAL::sqrt(sb2), sc = CGAL::sqrt(sc2);
      const Interval cb = CGAL::sqrt(1 - sb2), cc = CGAL::sqrt(1 - sc2);
      const Interval cos_sum = cb * cc - sb * sc;  // cos(alpha_B + alpha_C)
      if (cos_sum.inf() <= 0) return true;
      const Interval cosang = detail::dot(wb, wc) / CGAL::sqrt(lb * lc);
      return !(CGAL::abs(cosang) < cos_sum);
    } catch (const CGAL::Uncertain_conversion_exception&) {
      return true;
    }
  }

  // Whether plane(v, e) may support object A at v: no two neighbours of v certainly on
  // opposite sides.
  bool supports_maybe(int A, int v, const V3<Interval>& n) const {
    try {
      CGAL::Protect_FPU_rounding<true> guard;
      bool pos = false, neg = false;
      const V3<Interval>& pv = g[A].ivertices[v];
      for (const Edge& e : scene.objects[A].shape.edges) {
        if (e.v0 != v && e.v1 != v) continue;
        const int w = e.v0 == v ? e.v1 : e.v0;
        const Interval h = detail::dot(n, detail::sub(g[A].ivertices[w], pv));
        if (h.inf() > 0) pos = true;
        if (h.sup() < 0) neg = true;
        if (pos && neg) return false;
      }
      return true;
    } catch (const CGAL::Uncertain_conversion_exception&) {
      return true;
    }
  }

  // Nodes through vertex v of object A: vv (with objects after A), vee; and the ev families.
  void vertex_nodes(int A, int v, bool arcs) {
    const V3<Rational>& pv = g[A].vertices[v];
    const V3<Interval>& ipv = g[A].ivertices[v];
    const int k = static_cast<int>(scene.objects.size());
    std::vector<std::vector<int>> sil(k);
    for (int B = 0; B < k; ++B) {
      if (B == A) continue;
      // Shadows scope: B's silhouette is needed only with a light, or for a wanted triple.
      bool needed = !shadows || pair_wanted(A, B);
      for (int C = 0; C < k && !needed; ++C) needed = C != A && C != B && objects_wanted(A, B, C);
      if (needed) sil[B] = silhouette(B, pv, ipv);
    }
    if (arcs) {
      for (int B = 0; B < k; ++B) {
        if (B == A || !pair_wanted(A, B)) continue;
        for (int e : sil[B]) {
          const auto& [e0, u] = g[B].iedges[e];
          V3<Interval> n;
          {
            CGAL::Protect_FPU_rounding<true> guard;
            n = detail::cross(u, detail::sub(e0, ipv));
          }
          if (supports_maybe(A, v, n)) ev_family(A, v, B, e);
        }
      }
      return;
    }
    for (int B = A + 1; B < k; ++B) {
      if (!pair_wanted(A, B)) continue;
      std::set<int> verts;
      for (int e : sil[B]) {
        verts.insert(scene.objects[B].shape.edges[e].v0);
        verts.insert(scene.objects[B].shape.edges[e].v1);
      }
      for (int b : verts) vv_pair(A, v, B, b);
    }
    // The planes through v and each silhouette edge (interval normals), once per object.
    std::vector<std::vector<V3<Interval>>> normals(k);
    {
      CGAL::Protect_FPU_rounding<true> guard;
      for (int B = 0; B < k; ++B)
        for (int e : sil[B]) {
          const auto& [e0, u] = g[B].iedges[e];
          normals[B].push_back(detail::cross(u, detail::sub(e0, ipv)));
        }
    }
    // The distinct end vertices of each silhouette, and each silhouette edge's two ends among them.
    std::vector<std::vector<int>> sil_verts(k);
    std::vector<std::vector<std::pair<int, int>>> sil_ends(k);
    for (int C = 0; C < k; ++C) {
      const Polytope& P = scene.objects[C].shape;
      std::vector<int> local(P.vertices.size(), -1);
      const auto at = [&](int w) {
        if (local[w] < 0) {
          local[w] = static_cast<int>(sil_verts[C].size());
          sil_verts[C].push_back(w);
        }
        return local[w];
      };
      for (int e : sil[C]) {
        const int a = at(P.edges[e].v0);
        sil_ends[C].emplace_back(a, at(P.edges[e].v1));
      }
    }
    std::vector<signed char> sides_bc, sides_cb;
    for (int B = 0; B < k; ++B) {
      if (B == A || sil[B].empty()) continue;
      for (int C = B + 1; C < k; ++C) {
        if (C == A || sil[C].empty() || !objects_wanted(A, B, C) || !cones_overlap_maybe(ipv, B, C)) continue;
        // A line through v, e1 and e2 lies in the plane of v and e1, so e2 must meet that plane
        // (and e1 the plane of v and e2): a cheap certain rejection of most edge pairs.
        plane_sides(ipv, normals[B], C, sil_verts[C], sil_ends[C], sides_bc);
        plane_sides(ipv, normals[C], B, sil_verts[B], sil_ends[B], sides_cb);
        for (std::size_t i = 0; i < sil[B].size(); ++i)
          for (std::size_t j = 0; j < sil[C].size(); ++j) {
            if (!sides_bc[i * sil[C].size() + j] || !sides_cb[j * sil[B].size() + i]) continue;
            const int e1 = sil[B][i], e2 = sil[C][j];
            if (vee_maybe(A, v, B, e1, C, e2) && vee_wanted(A, v, B, e1, C, e2)) vee_candidate(A, v, B, e1, C, e2);
          }
      }
    }
  }

  // For each plane (through p, with the given interval normals) and each silhouette edge of
  // object C (given by its two ends among the vertices `verts`): 0 when the edge certainly misses
  // the plane (both ends strictly on one side), 1 otherwise. Row-major: planes x edges.
  void plane_sides(const V3<Interval>& ip, const std::vector<V3<Interval>>& normals, int C, const std::vector<int>& verts,
                   const std::vector<std::pair<int, int>>& ends, std::vector<signed char>& out) const {
    out.assign(normals.size() * ends.size(), 1);
    thread_local std::vector<signed char> side;  // +1, -1, 0 unsure
    side.resize(verts.size());
    thread_local std::vector<V3<Interval>> rel;
    rel.resize(verts.size());
    CGAL::Protect_FPU_rounding<true> guard;
    for (std::size_t w = 0; w < verts.size(); ++w) rel[w] = detail::sub(g[C].ivertices[verts[w]], ip);
    for (std::size_t i = 0; i < normals.size(); ++i) {
      const V3<Interval>& n = normals[i];
      for (std::size_t w = 0; w < verts.size(); ++w) {
        const Interval h = detail::dot(n, rel[w]);
        side[w] = h.inf() > 0 ? 1 : h.sup() < 0 ? -1 : 0;
      }
      for (std::size_t j = 0; j < ends.size(); ++j) {
        const signed char a = side[ends[j].first], b = side[ends[j].second];
        if (a != 0 && a == b) out[i * ends.size() + j] = 0;
      }
    }
  }

  // eee families reachable from the vee nodes (and, transitively, from eeee nodes and joints).
  // New families to walk after the pieces from `first` on: joint continuations.
  void continuations(std::size_t first, std::vector<std::array<std::pair<int, int>, 3>>& next) const {
    for (std::size_t i = first; i < pieces.size(); ++i)
      for (int side = 0; side < 2; ++side) {
        const auto [slot, other] = pieces[i].joint_next[side];
        if (slot < 0) continue;
        std::array<std::pair<int, int>, 3> t;
        for (int j = 0; j < 3; ++j) t[j] = {pieces[i].F.obj[j], j == slot ? other : pieces[i].F.edge[j]};
        next.push_back(t);
      }
  }

  static void triples_of_eeee(const Skeleton_node& n, std::vector<std::array<std::pair<int, int>, 3>>& next) {
    for (int drop = 0; drop < 4; ++drop) {
      std::array<std::pair<int, int>, 3> t;
      int j = 0;
      for (int i = 0; i < 4; ++i)
        if (i != drop) t[j++] = {n.features[i].object, n.features[i].index};
      next.push_back(t);
    }
  }

  void eee_walk(int nthreads) {
    Eeee_registry reg;
    reg.base = static_cast<int>(out.nodes.size());
    std::set<std::array<int, 6>> done;
    std::vector<std::array<int, 6>> round;
    auto enqueue_all = [&](std::vector<std::array<std::pair<int, int>, 3>>& ts) {
      std::vector<std::array<int, 6>> keys;
      for (auto t : ts) {
        std::sort(t.begin(), t.end());
        if (t[0].first == t[1].first || t[1].first == t[2].first) continue;
        keys.push_back({t[0].first, t[0].second, t[1].first, t[1].second, t[2].first, t[2].second});
      }
      std::sort(keys.begin(), keys.end());
      for (const auto& k : keys)
        if (done.insert(k).second) round.push_back(k);
    };
    std::vector<std::array<std::pair<int, int>, 3>> start;
    for (int n = 0; n < static_cast<int>(out.nodes.size()); ++n) {
      const Skeleton_node& node = out.nodes[n];
      if (node.kind != Node_kind::vee) continue;
      Feature w;
      std::vector<std::pair<int, int>> es;
      for (const Feature& f : node.features) {
        if (f.is_vertex) w = f;
        else es.push_back({f.object, f.index});
      }
      // The silhouette edges at w for the node's direction continue the tangency on w's object.
      const V3<Rational> d = detail::v3(node.line.direction);
      const Polytope& P = scene.objects[w.object].shape;
      for (int e = 0; e < static_cast<int>(P.edges.size()); ++e) {
        if (P.edges[e].v0 != w.index && P.edges[e].v1 != w.index) continue;
        if (detail::edge_tangency(scene, g, w.object, e, d) > 0) continue;
        start.push_back({{{w.object, e}, es[0], es[1]}});
      }
    }
    enqueue_all(start);
    std::vector<std::unique_ptr<Builder>> workers;
    for (int t = 0; t < nthreads; ++t) {
      workers.emplace_back(new Builder(scene, g, spheres));
      workers.back()->product = true;
      workers.back()->shared_index = &own_index;
      workers.back()->registry = &reg;
      workers.back()->shadows = shadows;
    }
    while (!round.empty()) {
      std::vector<std::vector<std::array<std::pair<int, int>, 3>>> next(nthreads);
      std::atomic<std::size_t> cursor{0};
      auto work = [&](int t) {
        Builder& b = *workers[t];
        for (std::size_t i = cursor++; i < round.size(); i = cursor++) {
          const auto& k = round[i];
          const std::size_t before = b.pieces.size();
          b.new_eeee.clear();
          b.eee_triple(k[0], k[1], k[2], k[3], k[4], k[5]);
          b.continuations(before, next[t]);
          if (!b.new_eeee.empty()) {
            std::lock_guard<std::mutex> lock(reg.m);
            for (int id : b.new_eeee) triples_of_eeee(reg.nodes[id - reg.base], next[t]);
          }
        }
      };
      std::vector<std::thread> pool;
      for (int t = 1; t < nthreads; ++t) pool.emplace_back(work, t);
      work(0);
      for (auto& th : pool) th.join();
      round.clear();
      std::vector<std::array<std::pair<int, int>, 3>> all;
      for (auto& v : next) all.insert(all.end(), v.begin(), v.end());
      enqueue_all(all);
    }
    for (auto& w : workers) {
      declined.insert(w->declined.begin(), w->declined.end());
      for (auto& p : w->pieces) pieces.push_back(std::move(p));
      for (auto& d : w->out.degeneracies) out.degeneracies.push_back(std::move(d));
    }
    for (auto& n : reg.nodes) out.nodes.push_back(std::move(n));
    for (auto& d : reg.degeneracies) out.degeneracies.push_back(std::move(d));
    // Pieces come from threads in any order: sort them so that chaining (which piece gives an
    // arc its sample) does not depend on the scheduling.
    std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) {
      const auto ka = std::make_tuple(a.F.obj[0], a.F.edge[0], a.F.obj[1], a.F.edge[1], a.F.obj[2], a.F.edge[2]);
      const auto kb = std::make_tuple(b.F.obj[0], b.F.edge[0], b.F.obj[1], b.F.edge[1], b.F.obj[2], b.F.edge[2]);
      if (ka != kb) return ka < kb;
      return a.sample_t < b.sample_t;
    });
    chain_pieces();
  }

  void eee_arcs() {
    const int k = static_cast<int>(scene.objects.size());
    for (int A = 0; A < k; ++A)
      for (int B = A + 1; B < k; ++B)
        for (int C = B + 1; C < k; ++C)
          for (int e1 = 0; e1 < static_cast<int>(g[A].edges.size()); ++e1)
            for (int e2 = 0; e2 < static_cast<int>(g[B].edges.size()); ++e2)
              for (int e3 = 0; e3 < static_cast<int>(g[C].edges.size()); ++e3) eee_triple(A, e1, B, e2, C, e3);
    chain_pieces();
  }

  // Shadows scope: whether the family continuing piece i through its joint on `side` was left
  // unwalked (the arc then ends at the joint: the rest of it is of no use to step 2).
  bool continuation_declined(int i, int side) const {
    const auto [slot, other] = pieces[i].joint_next[side];
    if (!shadows || slot < 0) return false;
    std::array<std::pair<int, int>, 3> t;
    for (int j = 0; j < 3; ++j) t[j] = {pieces[i].F.obj[j], j == slot ? other : pieces[i].F.edge[j]};
    std::sort(t.begin(), t.end());
    return declined.count({t[0].first, t[0].second, t[1].first, t[1].second, t[2].first, t[2].second}) > 0;
  }

  // Link the pieces through their joints into arcs.
  void chain_pieces() {
    std::map<std::string, std::vector<std::pair<int, int>>> by_joint;  // key -> (piece, side)
    for (int i = 0; i < static_cast<int>(pieces.size()); ++i)
      for (int side = 0; side < 2; ++side)
        if (!pieces[i].joint[side].empty()) by_joint[pieces[i].joint[side]].push_back({i, side});
    for (const auto& [key, v] : by_joint)
      if (v.size() != 2 && !(v.size() == 1 && continuation_declined(v[0].first, v[0].second)))
        out.degeneracies.push_back({"eee-joint-unmatched", key + ": a joint of a tritangent family is not matched exactly once"});
    std::vector<bool> used(pieces.size(), false);
    auto other_end = [&](int piece, int side) -> std::pair<int, int> {
      const auto it = by_joint.find(pieces[piece].joint[side]);
      if (it == by_joint.end() || it->second.size() != 2) return {-1, -1};
      for (auto [p, s2] : it->second)
        if (!(p == piece && s2 == side)) return {p, s2};
      return {-1, -1};
    };
    auto build = [&](int start, int start_side) {
      // Walk from `start`, entering at `start_side`.
      Skeleton_arc arc;
      arc.kind = Arc_kind::eee;
      const Piece& first = pieces[start];
      std::map<int, std::vector<int>> chain;  // object -> edges in order
      int p = start, side = start_side;
      arc.ends[0] = pieces[start].node[start_side];
      auto qn = [](const Root& r) {
        Quadratic_number q;
        q.a = r.a0();
        if (r.is_extended()) {
          q.b = r.a1();
          q.d = r.root();
        }
        return q;
      };
      while (true) {
        used[p] = true;
        Eee_piece ep;
        for (int i = 0; i < 3; ++i) ep.edges[i] = {pieces[p].F.obj[i], false, pieces[p].F.edge[i]};
        ep.t_from = qn(pieces[p].t[side]);
        ep.t_to = qn(pieces[p].t[1 - side]);
        arc.pieces.push_back(ep);
        for (int i = 0; i < 3; ++i) {
          auto& ch = chain[pieces[p].F.obj[i]];
          if (ch.empty() || ch.back() != pieces[p].F.edge[i]) ch.push_back(pieces[p].F.edge[i]);
        }
        const int exit_side = 1 - side;
        if (pieces[p].node[exit_side] >= 0 || pieces[p].joint[exit_side].empty()) {
          arc.ends[1] = pieces[p].node[exit_side];
          break;
        }
        auto [q, qs] = other_end(p, exit_side);
        if (q < 0 || used[q]) {
          arc.ends[1] = -1;
          break;
        }
        p = q;
        side = qs;
      }
      for (int i = 0; i < 3; ++i) arc.features.push_back({first.F.obj[i], false, first.F.edge[i]});
      for (int i = 0; i < 3; ++i) arc.chains.push_back(chain[first.F.obj[i]]);
      V3<Rational> P, d;
      {
        Rational ss, rr;  // validity was established when the piece was found
        family_line(first.F, first.sample_t, P, d, ss, rr);
      }
      arc.sample.point = Point_3(P[0], P[1], P[2]);
      arc.sample.direction = Vector_3(d[0], d[1], d[2]);
      for (int i : first.order) arc.sample_order.push_back({first.F.obj[i], false, first.F.edge[i]});
      out.arcs.push_back(std::move(arc));
    };
    // Arcs with a node (or a dead end) on one side first, then closed loops.
    for (int i = 0; i < static_cast<int>(pieces.size()); ++i)
      for (int side = 0; side < 2; ++side)
        if (!used[i] && (pieces[i].joint[side].empty() || other_end(i, side).first < 0)) build(i, side);
    for (int i = 0; i < static_cast<int>(pieces.size()); ++i)
      if (!used[i]) build(i, 0);
  }
};

}  // namespace

std::string node_descriptor(const Scene& s, const Skeleton_node& n) {
  std::string t = node_kind_name(n.kind);
  for (const auto& f : n.features) t += " " + feature_text(s, f);
  if (n.kind == Node_kind::eeee) t += " #" + std::to_string(n.root);
  return t;
}

std::string arc_descriptor(const Scene& s, const Skeleton& sk, const Skeleton_arc& a) {
  std::string t = arc_kind_name(a.kind);
  if (a.kind == Arc_kind::ev) {
    for (const auto& f : a.features) t += " " + feature_text(s, f);
  } else {
    // Every edge of each object's chain, sorted: independent of where the arc was sampled.
    std::vector<Feature> all;
    for (std::size_t i = 0; i < a.chains.size(); ++i)
      for (int e : a.chains[i]) all.push_back({a.features[i].object, false, e});
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    for (const auto& f : all) t += " " + feature_text(s, f);
  }
  std::vector<std::string> ends;
  for (int e : a.ends) ends.push_back(e < 0 ? std::string("-") : node_descriptor(s, sk.nodes[e]));
  std::sort(ends.begin(), ends.end());
  t += " [" + ends[0] + " | " + ends[1] + "]";
  return t;
}


namespace {
void annotate_arc(const Scene& scene, const std::vector<Object_geometry>& geo, const Skeleton& sk, Skeleton_arc& a,
                  std::vector<Degeneracy>& degeneracies, bool every_ray_end);
}  // namespace

void annotate_arcs(const Scene& scene, Skeleton& sk, Skeleton_scope scope) {
  const bool every_ray_end = scope == Skeleton_scope::full;
  const auto geo = detail::object_geometry(scene);
  const int nthreads = std::max(1, std::min(2, static_cast<int>(std::thread::hardware_concurrency())));
  std::vector<std::vector<Degeneracy>> degs(nthreads);
  std::atomic<std::size_t> next{0};
  auto work = [&](int t) {
    for (std::size_t i = next++; i < sk.arcs.size(); i = next++) annotate_arc(scene, geo, sk, sk.arcs[i], degs[t], every_ray_end);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < nthreads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (auto& d : degs)
    for (auto& x : d) sk.degeneracies.push_back(std::move(x));
  std::sort(sk.degeneracies.begin(), sk.degeneracies.end(),
            [](const Degeneracy& x, const Degeneracy& y) { return std::tie(x.kind, x.description) < std::tie(y.kind, y.description); });
}

namespace {
void annotate_arc(const Scene& scene, const std::vector<Object_geometry>& geo, const Skeleton& sk, Skeleton_arc& a,
                  std::vector<Degeneracy>& degeneracies, bool every_ray_end) {
  {
    const Oriented_line fwd = a.sample;
    try {
      if (a.kind == Arc_kind::ev) {
        const auto g = ev_germs(scene, fwd, a.features[0], a.features[1]);
        a.germ[0] = g[0];
        a.germ[1] = g[1];
      } else {
        const auto g = eee_germs(scene, fwd, a.features[0], a.features[1], a.features[2]);
        a.germ[0] = g[0];
        a.germ[1] = g[1];
      }
      a.germ_known = true;
    } catch (const std::invalid_argument& e) {
      a.germ_known = false;
      degeneracies.push_back({"arc-germ-degenerate", arc_descriptor(scene, sk, a) + ": " + e.what()});
    }
    const int sz = detail::sgn(a.sample.direction.z());
    a.up = sz > 0 ? 0 : sz < 0 ? 1 : -1;
    a.tangent_to_light = a.light_last = a.ends_on_light = a.relevant_a = a.relevant_b = false;
    a.light = -1;
    if (a.up < 0) return;
    // Contacts in the upward order.
    std::vector<Feature> order = a.sample_order;
    if (a.up == 1) std::reverse(order.begin(), order.end());
    for (const Feature& f : order) a.tangent_to_light = a.tangent_to_light || scene.objects[f.object].light;
    a.light_last = scene.objects[order.back().object].light;
    // In the shadows scope the ray's end matters only for type 3 (relevant_a); other arcs skip
    // the exact ray cast and keep ends_on_light false.
    if (!every_ray_end && a.germ_known && germ_type(a.germ[a.up]) != 3) {
      const int type = germ_type(a.germ[a.up]);
      a.relevant_a = type == 1 && a.light_last;
      a.relevant_b = type == 2 && a.light_last;
      if (a.relevant_a || a.relevant_b) a.light = order.back().object;
      return;
    }
    // Past the farthest contact: the first object the ray enters (exact clipping).
    const V3<Rational> d = detail::v3(a.up == 0 ? a.sample.direction : -a.sample.direction);
    const V3<Rational> p = detail::v3(a.sample.point);
    // Position of the farthest contact along d.
    const auto contact_position = [&](const Feature& f) {
      const Polytope& P = scene.objects[f.object].shape;
      if (f.is_vertex) return detail::dot(detail::sub(geo[f.object].vertices[f.index], p), d);
      const auto& [e0, u] = geo[f.object].edges[f.index];
      const auto s = detail::meet_parameter(p, d, e0, u);
      (void)P;
      return detail::dot(detail::sub(detail::add(e0, detail::scale(u, s ? *s : Rational(0))), p), d);
    };
    const Rational last = contact_position(order.back());
    // Interval pass: objects certainly missed, or certainly entered before the farthest contact,
    // are out; the others are decided exactly.
    std::vector<int> maybe;
    {
      const Interval il = to_interval(last);
      CGAL::Protect_FPU_rounding<true> guard;
      const V3<Interval> ip = to_iv(p), id = to_iv(d);
      for (int o = 0; o < static_cast<int>(scene.objects.size()); ++o) {
        bool contact = false;
        for (const Feature& f : order) contact = contact || f.object == o;
        if (contact) continue;
        try {
          Interval lo(-1e300), hi(1e300);
          bool has_lo = false, empty = false;
          for (const auto& [n, c] : geo[o].ihalfspaces) {
            const Interval f0 = detail::dot(ip, n) + c, sl = detail::dot(id, n);
            if (sl.inf() <= 0 && sl.sup() >= 0) throw CGAL::Uncertain_conversion_exception("parallel");
            const Interval t = -f0 / sl;
            if (sl.inf() > 0) hi = Interval(std::min(hi.inf(), t.inf()), std::min(hi.sup(), t.sup()));
            else {
              lo = Interval(std::max(lo.inf(), t.inf()), std::max(lo.sup(), t.sup()));
              has_lo = true;
            }
          }
          if (hi.sup() < lo.inf()) empty = true;
          if (empty || !has_lo || lo.sup() < il.inf()) continue;  // certainly missed or entered before
        } catch (const CGAL::Uncertain_conversion_exception&) {
        }
        maybe.push_back(o);
      }
    }
    int first_hit = -1;
    Rational best;
    for (int o : maybe) {
      // lambda with p + lambda d inside: intersect the ranges of n.(p + l d) + c <= 0.
      bool has_lo = false, empty = false;
      Rational lo, hi;
      bool has_hi = false;
      for (const auto& [n, c] : geo[o].halfspaces) {
        const Rational f0 = detail::dot(p, n) + c, sl = detail::dot(d, n);
        if (sl == 0) {
          if (f0 > 0) empty = true;
          continue;
        }
        const Rational t = -f0 / sl;
        if (sl > 0) {
          if (!has_hi || t < hi) hi = t;
          has_hi = true;
        } else {
          if (!has_lo || t > lo) lo = t;
          has_lo = true;
        }
      }
      if (empty || !has_lo || (has_hi && hi < lo)) continue;  // missed, or not entered from this side
      if (lo <= last) continue;                               // not past the farthest contact
      if (first_hit < 0 || lo < best) {
        first_hit = o;
        best = lo;
      }
    }
    a.ends_on_light = first_hit >= 0 && scene.objects[first_hit].light;
    if (!a.germ_known) return;
    const int type = germ_type(a.germ[a.up]);
    a.relevant_a = (type == 1 && a.light_last) || (type == 3 && a.ends_on_light);
    a.relevant_b = type == 2 && a.light_last;  // ev-3 / ev-4 with the light behind
    if (a.relevant_a || a.relevant_b) a.light = type == 3 ? first_hit : order.back().object;
  }
}
}  // namespace

namespace {

void lap(const char* what, std::chrono::steady_clock::time_point& t0, std::vector<std::pair<std::string, double>>& out) {
  const auto t1 = std::chrono::steady_clock::now();
  out.push_back({what, std::chrono::duration<double>(t1 - t0).count()});
  if (std::getenv("PENUMBRA_SKELETON_TIMES"))
    std::fprintf(stderr, "skeleton %s: %.3f s\n", what, std::chrono::duration<double>(t1 - t0).count());
  t0 = t1;
}

// Sorts nodes and arcs by descriptor (a canonical order, whatever the algorithm and threads).
// With `drop_isolated`, vv lines that no arc reaches are dropped: with no plane through them
// supporting both objects, the two apparent contours cross there and nothing changes
// topologically (docs/skeleton.md).
Skeleton canonical(const Scene& scene, Skeleton sk, bool drop_isolated = false) {
  std::vector<int> degree(sk.nodes.size(), 0);
  for (const auto& a : sk.arcs)
    for (int e : a.ends)
      if (e >= 0) ++degree[e];
  std::vector<std::pair<std::string, int>> nd;
  std::size_t vv_lines = 0;
  for (int i = 0; i < static_cast<int>(sk.nodes.size()); ++i) {
    if (sk.nodes[i].kind == Node_kind::vv) ++vv_lines;
    if (!drop_isolated || degree[i] > 0 || sk.nodes[i].kind != Node_kind::vv)
      nd.push_back({node_descriptor(scene, sk.nodes[i]), i});
  }
  std::sort(nd.begin(), nd.end());
  std::vector<int> renum(sk.nodes.size(), -1);
  Skeleton out;
  for (int i = 0; i < static_cast<int>(nd.size()); ++i) {
    renum[nd[i].second] = i;
    out.nodes.push_back(std::move(sk.nodes[nd[i].second]));
  }
  for (auto& a : sk.arcs)
    for (int& e : a.ends)
      if (e >= 0) e = renum[e];
  // Arc descriptors name their end nodes: read them through the renumbered nodes.
  std::vector<std::pair<std::string, int>> ad;
  out.arcs.reserve(sk.arcs.size());
  for (int i = 0; i < static_cast<int>(sk.arcs.size()); ++i) ad.push_back({arc_descriptor(scene, out, sk.arcs[i]), i});
  std::sort(ad.begin(), ad.end());
  for (auto& [d, i] : ad) out.arcs.push_back(std::move(sk.arcs[i]));
  out.vv_lines = drop_isolated ? vv_lines : sk.vv_lines;
  out.degeneracies = std::move(sk.degeneracies);
  std::sort(out.degeneracies.begin(), out.degeneracies.end(),
            [](const Degeneracy& x, const Degeneracy& y) { return std::tie(x.kind, x.description) < std::tie(y.kind, y.description); });
  out.degeneracies.erase(std::unique(out.degeneracies.begin(), out.degeneracies.end(),
                                     [](const Degeneracy& x, const Degeneracy& y) { return x.kind == y.kind && x.description == y.description; }),
                         out.degeneracies.end());
  return out;
}

}  // namespace

namespace {
std::string q(const Rational& r) { return "\"" + to_string(r) + "\""; }
std::string qv(const Point_3& p) { return "[" + q(p.x()) + ", " + q(p.y()) + ", " + q(p.z()) + "]"; }
std::string qv(const Vector_3& p) { return "[" + q(p.x()) + ", " + q(p.y()) + ", " + q(p.z()) + "]"; }
std::string dv(const std::array<double, 3>& a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", a[0], a[1], a[2]);
  return buf;
}
std::array<double, 3> dbl(const Point_3& p) { return {to_double(p.x()), to_double(p.y()), to_double(p.z())}; }
std::array<double, 3> dbl(const Vector_3& p) { return {to_double(p.x()), to_double(p.y()), to_double(p.z())}; }
std::string json_text(const std::string& s) { return detail::json_string(s); }
std::string features_json(const Scene& s, const std::vector<Feature>& fs) {
  std::string o = "[";
  for (std::size_t i = 0; i < fs.size(); ++i) o += (i ? ", " : "") + json_text(feature_text(s, fs[i]));
  return o + "]";
}
}  // namespace

std::string skeleton_to_json(const Scene& scene, const Skeleton& sk) {
  std::ostringstream os;
  const Skeleton_stats st = sk.stats();
  os << "{\n  \"scene\": " << json_text(scene.source) << ",\n  \"stats\": {\"nodes\": " << sk.nodes.size()
     << ", \"vv\": " << st.vv << ", \"vee\": " << st.vee << ", \"eeee\": " << st.eeee << ", \"arcs\": " << sk.arcs.size()
     << ", \"ev\": " << st.ev << ", \"eee\": " << st.eee << ", \"relevant_a\": " << st.relevant_a
     << ", \"relevant_b\": " << st.relevant_b << ", \"no_trace\": " << st.no_trace << ", \"germs\": {";
  for (int g = 0; g < 8; ++g) os << (g ? ", " : "") << "\"" << germ_name(static_cast<Germ>(g)) << "\": " << st.germ[g];
  os << "}, \"types\": {";
  for (int t = 1; t <= 4; ++t) os << (t > 1 ? ", " : "") << "\"" << t << "\": " << st.type[t];
  os << "}, \"vv_lines\": " << sk.vv_lines;
  if (sk.classical.computed) {
    const Classical_counts& c = sk.classical;
    os << ", \"classical\": {\"nodes\": " << c.total() << ", \"vv\": " << c.vv << ", \"vee\": " << c.vee
       << ", \"eeee\": " << c.eeee << ", \"fve\": " << c.fve << ", \"fee\": " << c.fee << ", \"ff\": " << c.ff
       << ", \"non_generic\": " << c.degenerate << "}";
  }
  os << "},\n  \"nodes\": [";
  for (std::size_t i = 0; i < sk.nodes.size(); ++i) {
    const Skeleton_node& n = sk.nodes[i];
    os << (i ? ",\n" : "\n") << "    {\"kind\": \"" << node_kind_name(n.kind) << "\", \"features\": " << features_json(scene, n.features)
       << ", \"order\": " << features_json(scene, n.order) << ", ";
    if (n.kind == Node_kind::eeee) {
      os << "\"root\": " << n.root << ", \"line\": {\"disc\": " << q(n.disc) << ", \"point\": [";
      for (int k = 0; k < 3; ++k) os << (k ? ", " : "") << "[" << q(n.point_a[k]) << ", " << q(n.point_b[k]) << "]";
      os << "], \"direction\": [";
      for (int k = 0; k < 3; ++k) os << (k ? ", " : "") << "[" << q(n.dir_a[k]) << ", " << q(n.dir_b[k]) << "]";
      os << "]}";
    } else {
      os << "\"line\": {\"point\": " << qv(n.line.point) << ", \"direction\": " << qv(n.line.direction) << "}";
    }
    os << ", \"approx\": {\"point\": " << dv(n.approx_point) << ", \"direction\": " << dv(n.approx_direction) << "}}";
  }
  os << "\n  ],\n  \"arcs\": [";
  for (std::size_t i = 0; i < sk.arcs.size(); ++i) {
    const Skeleton_arc& a = sk.arcs[i];
    os << (i ? ",\n" : "\n") << "    {\"kind\": \"" << arc_kind_name(a.kind) << "\", \"features\": " << features_json(scene, a.features);
    if (a.kind == Arc_kind::eee) {
      os << ", \"chains\": [";
      for (std::size_t c = 0; c < a.chains.size(); ++c) {
        std::vector<Feature> ch;
        for (int e : a.chains[c]) ch.push_back({a.features[c].object, false, e});
        os << (c ? ", " : "") << features_json(scene, ch);
      }
      os << "], \"pieces\": [";
      auto qj = [&](const Quadratic_number& x) {
        return "[" + q(x.a) + ", " + q(x.b) + ", " + q(x.d) + "]";
      };
      for (std::size_t k = 0; k < a.pieces.size(); ++k) {
        std::vector<Feature> ed(a.pieces[k].edges.begin(), a.pieces[k].edges.end());
        os << (k ? ", " : "") << "{\"edges\": " << features_json(scene, ed) << ", \"t\": [" << qj(a.pieces[k].t_from)
           << ", " << qj(a.pieces[k].t_to) << "]}";
      }
      os << "]";
    } else {
      os << ", \"tau\": [" << q(a.tau[0]) << ", " << q(a.tau[1]) << "]";
    }
    os << ", \"ends\": [" << a.ends[0] << ", " << a.ends[1] << "], \"sample\": {\"point\": " << qv(a.sample.point)
       << ", \"direction\": " << qv(a.sample.direction) << ", \"order\": " << features_json(scene, a.sample_order)
       << ", \"approx_point\": " << dv(dbl(a.sample.point)) << ", \"approx_direction\": " << dv(dbl(a.sample.direction)) << "}";
    if (a.germ_known)
      os << ", \"germ\": [\"" << germ_name(a.germ[0]) << "\", \"" << germ_name(a.germ[1]) << "\"]";
    os << ", \"up\": " << a.up;
    if (a.germ_known && a.up >= 0) os << ", \"type_up\": " << germ_type(a.germ[a.up]);
    os << ", \"tangent_to_light\": " << (a.tangent_to_light ? "true" : "false") << ", \"light_last\": "
       << (a.light_last ? "true" : "false") << ", \"ends_on_light\": " << (a.ends_on_light ? "true" : "false")
       << ", \"relevant_a\": " << (a.relevant_a ? "true" : "false") << ", \"relevant_b\": " << (a.relevant_b ? "true" : "false")
       << "}";
  }
  os << "\n  ],\n  \"degeneracies\": [";
  for (std::size_t i = 0; i < sk.degeneracies.size(); ++i)
    os << (i ? ",\n" : "\n") << "    {\"kind\": " << json_text(sk.degeneracies[i].kind)
       << ", \"description\": " << json_text(sk.degeneracies[i].description) << "}";
  os << "\n  ]\n}\n";
  return os.str();
}

Skeleton brute_force_skeleton(const Scene& scene) {
  const auto geo = detail::object_geometry(scene);
  const auto spheres = bounding_spheres(geo);
  Builder b(scene, geo, spheres);
  std::vector<std::pair<std::string, double>> timings;
  auto t0 = std::chrono::steady_clock::now();
  b.vv_nodes();
  lap("vv", t0, timings);
  b.vee_nodes();
  lap("vee", t0, timings);
  b.eeee_nodes();
  lap("eeee", t0, timings);
  b.index_nodes();
  b.ev_arcs();
  lap("ev", t0, timings);
  b.eee_arcs();
  lap("eee", t0, timings);
  Skeleton sk = canonical(scene, std::move(b.out), true);
  annotate_arcs(scene, sk);
  lap("germs", t0, timings);
  sk.timings = std::move(timings);
  return sk;
}

// The classical skeleton's node count (docs/skeleton.md): VV, VEE, EEEE from the topological
// computation (VV including the lines without arcs), and the face nodes counted per face.
Classical_counts classical_counts(const Scene& scene, const std::vector<Object_geometry>& geo,
                                  const std::vector<Sphere>& spheres, const Skeleton& sk, int nthreads) {
  Classical_counts cnt;
  cnt.computed = true;
  const Skeleton_stats st = sk.stats();
  cnt.vv = sk.vv_lines;
  cnt.vee = st.vee;
  cnt.eeee = st.eeee;
  const int k = static_cast<int>(scene.objects.size());
  std::vector<std::vector<std::vector<std::vector<signed char>>>> sides(k);
  std::vector<std::pair<int, int>> faces;
  {
    Builder b(scene, geo, spheres);
    for (int A = 0; A < k; ++A) {
      sides[A].resize(scene.objects[A].shape.faces.size());
      // A flat polygon's two faces share one plane: one of them stands for both.
      const int nf = scene.objects[A].shape.flat ? 1 : static_cast<int>(scene.objects[A].shape.faces.size());
      for (int f = 0; f < nf; ++f) faces.push_back({A, f});
    }
    std::atomic<std::size_t> next{0};
    auto fill = [&]() {
      for (std::size_t i = next++; i < faces.size(); i = next++)
        sides[faces[i].first][faces[i].second] = b.face_sides(faces[i].first, faces[i].second);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < nthreads; ++t) pool.emplace_back(fill);
    fill();
    for (auto& th : pool) th.join();
  }
  std::vector<Classical_counts> part(nthreads);
  std::atomic<std::size_t> next{0};
  auto work = [&](int t) {
    Builder b(scene, geo, spheres);
    for (std::size_t i = next++; i < faces.size(); i = next++)
      b.face_nodes(faces[i].first, faces[i].second, sides[faces[i].first], sides, part[t]);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < nthreads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (const auto& p : part) {
    cnt.fve += p.fve;
    cnt.fee += p.fee;
    cnt.ff += p.ff;
    cnt.degenerate += p.degenerate;
  }
  return cnt;
}

Skeleton compute_skeleton(const Scene& scene, const Skeleton_options& opt) {
  const auto geo = detail::object_geometry(scene);
  const auto spheres = bounding_spheres(geo);
  std::vector<std::pair<std::string, double>> timings;
  auto t0 = std::chrono::steady_clock::now();
  // Every vertex of the scene, in a fixed order; threads take them in turn.
  std::vector<std::pair<int, int>> verts;
  for (int o = 0; o < static_cast<int>(scene.objects.size()); ++o)
    for (int v = 0; v < static_cast<int>(geo[o].vertices.size()); ++v) verts.push_back({o, v});
  int nthreads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  nthreads = std::max(1, std::min(nthreads, static_cast<int>(verts.size())));
  Builder main(scene, geo, spheres);
  main.product = true;
  std::unique_ptr<Shadow_scope> scope;
  if (opt.scope == Skeleton_scope::shadows) {
    if (opt.light >= static_cast<int>(scene.light_indices().size()))
      throw std::invalid_argument("compute_skeleton: no light number " + std::to_string(opt.light));
    scope.reset(new Shadow_scope(scene, opt.light));
    main.shadows = scope.get();
  }
  // Phase 1: vv and vee nodes, per vertex.
  auto per_vertex = [&](bool arcs) {
    std::vector<std::unique_ptr<Builder>> local;
    for (int t = 0; t < nthreads; ++t) {
      local.emplace_back(new Builder(scene, geo, spheres));
      local.back()->product = true;
      local.back()->shadows = main.shadows;
      if (arcs) local.back()->shared_index = &main.own_index;
    }
    std::atomic<std::size_t> next{0};
    auto work = [&](Builder* b) {
      for (std::size_t i = next++; i < verts.size(); i = next++) b->vertex_nodes(verts[i].first, verts[i].second, arcs);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < nthreads; ++t) pool.emplace_back(work, local[t].get());
    work(local[0].get());
    for (auto& th : pool) th.join();
    for (auto& b : local) {
      for (auto& n : b->out.nodes) main.out.nodes.push_back(std::move(n));
      for (auto& a : b->out.arcs) main.out.arcs.push_back(std::move(a));
      for (auto& d : b->out.degeneracies) main.out.degeneracies.push_back(std::move(d));
    }
  };
  per_vertex(false);
  // Nodes come from threads in any order: sort them before indexing, so that eeee numbering
  // below (and everything after) is deterministic.
  {
    Skeleton tmp;
    tmp.nodes = std::move(main.out.nodes);
    tmp = canonical(scene, std::move(tmp));
    main.out.nodes = std::move(tmp.nodes);
    for (auto& d : tmp.degeneracies) main.out.degeneracies.push_back(std::move(d));
  }
  lap("vv+vee nodes", t0, timings);
  main.index_nodes();
  // Phase 2: ev arcs, per vertex (ends are looked up among the nodes of phase 1).
  per_vertex(true);
  lap("ev arcs", t0, timings);
  // Phase 3: eee arcs and eeee nodes, walking from the vee nodes.
  main.eee_walk(nthreads);
  lap("eee arcs + eeee nodes", t0, timings);
  Skeleton sk = canonical(scene, std::move(main.out), true);
  annotate_arcs(scene, sk, opt.scope);
  lap("germs", t0, timings);
  if (opt.classical) {
    sk.classical = classical_counts(scene, geo, spheres, sk, nthreads);
    lap("classical", t0, timings);
  }
  sk.scope = opt.scope;
  sk.timings = std::move(timings);
  return sk;
}

}  // namespace penumbra
