// skeleton_builder.h (private) -- the state of the skeleton computation and the members of its
// phases, spread over one file per phase (as Manifold spreads its Impl):
//   skeleton_filters.cpp       interval and bounding-sphere filters, the shadows-scope cuts
//   skeleton_vertex_nodes.cpp  vv and vee nodes (enumeration and, per vertex, from silhouettes)
//   skeleton_eeee.cpp          eeee nodes (enumeration, and on demand while walking)
//   skeleton_ev.cpp            ev arcs (the fan of lines through a vertex and an edge)
//   skeleton_eee.cpp           eee families: cuts and valid stretches of one family
//   skeleton_walk.cpp          the eee walk from the vee nodes, and chaining pieces into arcs
//   skeleton_classical.cpp     node counts of the classical skeleton (face nodes)
//   skeleton_annotate.cpp      germs, types and relevance of every arc
//   skeleton_json.cpp          descriptors, canonical order, JSON
//   skeleton.cpp               compute_skeleton, brute_force_skeleton, stats
// Invariants: a Builder reads the scene through `g` (exact and interval copies of every object)
// and appends to `out`; nodes and arcs found in any order are put in canonical order (sorted by
// descriptor) before anything depends on their indices, so results do not depend on threads.
// Exact: every decision is an exact sign; interval filters (interval_filter.h) only ever discard
// what is certainly not a solution, or answer a predicate when every sign is certain.
#pragma once

#include "penumbra/skeleton.h"

#include "box_index.h"
#include "interval_filter.h"
#include "reach.h"
#include "skeleton_geometry.h"

#include <CGAL/FPU.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace penumbra::detail {

// "A.v3" / "A.e1-2": the name of a feature in descriptors, JSON and messages.
std::string feature_text(const Scene& s, const Feature& f);

// Conservative bounding sphere of an object, in intervals (for culling only).
struct Sphere {
  V3<Interval> c;
  Interval r2;  // upper bound of the squared radius
};

std::vector<Sphere> bounding_spheres(const std::vector<Object_geometry>& g);

// The bounding box of object o's interval vertices (doubles; the object lies inside it).
Box3d object_box(const Object_geometry& o);

// Whether the closed segment {a + t u : t in [0, 1]} may meet the closed box b, for every point
// of the interval enclosures a and u (false is certain: the slab intervals of t are enclosed in
// interval arithmetic, their intersection shown empty). Rounding mode: upwards, set by the caller.
bool segment_may_meet_box(const V3<Interval>& a, const V3<Interval>& u, const Box3d& b);

// Whether some line {p + s d : s real} with p, d in the interval enclosures may meet the closed
// box b (false is certain; the slab test of segment_may_meet_box with s unbounded). Rounding
// mode: upwards, set by the caller.
bool line_may_meet_box(const V3<Interval>& p, const V3<Interval>& d, const Box3d& b);

// Whether the plane n.(x - p) = 0 may meet the closed box b (false: n.(x - p) has one strict sign
// on the box, shown in interval arithmetic). Rounding mode: upwards, set by the caller.
bool plane_may_meet_box(const V3<Interval>& n, const V3<Interval>& p, const Box3d& b);

// Lines through a point p, as unit directions v taken with v_z >= 0 (either one when v_z = 0),
// and their projections (v_x, v_y) on the unit disc. Appends to `out` one or two boxes of that
// disc containing the projection of every line through p that meets the bounding sphere s
// (certain: from interval enclosures of the sphere's direction and angular radius seen from p; a
// single box covering the disc when p may lie in the sphere). Two objects' spheres can meet a
// common line through p only if some box of one meets some box of the other. Rounding mode:
// upwards, set by the caller.
void cone_boxes(const V3<Interval>& p, const Sphere& s, std::vector<Box2>& out);

// Skeleton_scope::shadows: what the builders need to leave out what step 2 cannot use.
struct Shadow_scope {
  std::vector<char> light;                      // per object
  std::vector<Light_box> boxes;                 // per light
  std::vector<std::vector<Interval_box>> edge_boxes;  // per object, per edge
  std::vector<Interval_box> light_iboxes;       // `boxes` as intervals
  std::vector<char> objects_may_reach;          // [far * k + near]: boxes_may_reach for some light

  // light_rank: a position in Scene::light_indices() (the other lights are then occluders like
  // any object), or -1 for every light.
  Shadow_scope(const Scene& scene, int light_rank);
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
  bool triple_wanted(int A, int e1, int B, int e2, int C, int e3) const;
  // Whether a half-line from a point of edge `far` away from a point of edge `near` may reach a
  // light's box (cached per builder: the same pairs come back for many triples).
  mutable std::unordered_map<std::uint64_t, bool> reach_cache;
  bool pair_may_reach(std::pair<int, int> far, std::pair<int, int> near) const;
  // Shadows scope, vee node (vertex v of A, edges e1 of B, e2 of C): needed by an ev arc with a
  // light or as the end of a wanted eee family (an edge of A at v with e1 and e2).
  bool vee_wanted(int A, int v, int B, int e1, int C, int e2) const;
  bool pair_wanted(int A, int B) const { return !shadows || shadows->light[A] || shadows->light[B]; }
  // Shadows scope, objects only: whether some family on these three objects may be wanted (the
  // bounding-box version of triple_wanted, exact).
  bool objects_wanted(int A, int B, int C) const;

  Builder(const Scene& s, const std::vector<Object_geometry>& geo, const std::vector<Sphere>& sph)
      : scene(s), g(geo), spheres(sph) {
    std::vector<Box3d> boxes;
    for (const Object_geometry& o : geo) boxes.push_back(object_box(o));
    object_tree = Box_tree3(boxes);
    touching.assign(geo.size(), 0);
    for (const Contact& c : s.contacts) touching[c.a] = touching[c.b] = 1;
    if (!s.contacts.empty()) {
      contact_vertices.resize(geo.size());
      for (std::size_t o = 0; o < geo.size(); ++o) contact_vertices[o].assign(geo[o].vertices.size(), 0);
      for (const Contact& c : s.contacts)
        for (const auto& [X, O] : {std::pair<int, int>{c.a, c.b}, std::pair<int, int>{c.b, c.a}})
          for (std::size_t w = 0; w < geo[X].vertices.size(); ++w) {
            bool inside = true;  // in the closed object O: every n . x + c <= 0
            for (const auto& [n, k] : geo[O].halfspaces) inside = inside && detail::dot(n, geo[X].vertices[w]) + k <= 0;
            if (inside) contact_vertices[X][w] = 1;
          }
    }
  }
  // A fresh builder on the same scene data as `like` (its object tree and contacts copied, not
  // rebuilt: find_eeee makes one per new quadruple of edges).
  struct Same_scene {};
  Builder(const Builder& like, Same_scene)
      : scene(like.scene), g(like.g), spheres(like.spheres), object_tree(like.object_tree), touching(like.touching),
        contact_vertices(like.contact_vertices) {}

  // The objects' boxes (object_box) in a tree: the loops over every object that ask whether a
  // segment or a plane meets it visit only the objects whose boxes may meet it (in increasing
  // order, as the loops did), then apply their own tests.
  Box_tree3 object_tree;
  // touching[o]: o touches another object (Scene::contacts); free_span then asks whether a
  // segment is blocked by o (segment_blocked), not whether it meets o.
  std::vector<char> touching;
  // contact_vertices[o][w]: vertex w of o lies in (the closed) another object that o touches; empty
  // when the scene has no contacts.
  std::vector<std::vector<char>> contact_vertices;

  // The objects, in increasing order, whose boxes and bounding spheres may meet the closed segment
  // [a, b] (every other object certainly misses it), in `out`.
  template <class FT>
  void objects_near_segment(const V3<FT>& a, const V3<FT>& b, std::vector<int>& out) const {
    CGAL::Protect_FPU_rounding<true> guard;
    const V3<Interval> ia = to_iv(a), ib = to_iv(b);
    const V3<Interval> u = detail::sub(ib, ia);
    const Interval uu = detail::dot(u, u);
    object_tree.collect([&](const Box3d& box) { return segment_may_meet_box(ia, u, box); }, out);
    out.erase(std::remove_if(out.begin(), out.end(), [&](int o) { return !sphere_may_meet_segment(o, ia, ib, u, uu); }),
              out.end());
  }

  // The test of spheres_meeting_segment_maybe for one object (rounding mode: upwards).
  bool sphere_may_meet_segment(int o, const V3<Interval>& ia, const V3<Interval>& ib, const V3<Interval>& u,
                               const Interval& uu) const {
    return maybe_unguarded([&]() -> bool {
      const V3<Interval> ca = detail::sub(spheres[o].c, ia);
      const V3<Interval> x = detail::cross(ca, u);
      if (detail::dot(x, x) > spheres[o].r2 * uu) return false;  // the whole line misses
      const Interval t = detail::dot(ca, u);
      const Interval t2 = detail::dot(detail::sub(spheres[o].c, ib), u);
      // before a, or beyond b
      return !((t < Interval(0) && t * t > spheres[o].r2 * uu) || (t2 > Interval(0) && t2 * t2 > spheres[o].r2 * uu));
    });
  }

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

  // Whether the plane n.(x - p) = 0 may meet object o's bounding sphere.
  bool sphere_meets_plane_maybe(int o, const V3<Rational>& n, const V3<Rational>& p) const;

  // Whether the contacts lie on one free segment: the closed segment spanning them meets no object
  // but theirs (the contacts' own objects are tangent, so they meet the line only at the contact).
  // The object tree and the bounding spheres cull the objects certainly away from the segment
  // (objects_near_segment); the others are tested exactly, in increasing order.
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
    thread_local std::vector<int> near;
    objects_near_segment(a, b, near);
    for (int o : near) {
      bool mine = false;
      for (const auto& x : c) mine = mine || x.object == o;
      if (mine) continue;
      if (touching[o] ? detail::segment_blocked(g, o, scene.objects[o].shape.flat, a, b) : detail::segment_meets(g, o, a, b))
        return false;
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
    for (int o = 0; o < static_cast<int>(g.size()); ++o) out[o] = sphere_may_meet_segment(o, ia, ib, u, uu);
    return out;
  }

  // Records a degenerate configuration: "`what` (features)", then "; `resolution`" when given
  // (how it was resolved: the candidates emitted, or why none is needed).
  void degenerate(const std::string& kind, const std::vector<Feature>& fs, const std::string& what,
                  const std::string& resolution = std::string());

  // Rule ev-plane-through-vertex (skeleton.h, Candidate_curve): the ev_plane candidate of objects
  // A and B in the plane n.(x - p) = 0, which supports both; appended to out.candidates when it
  // has a trace and a light among A, B. Returns the resolution text for the report.
  // With `window`: A and B are occluders (the plane of two of their parallel edges, below), and
  // the candidate goes to every light.
  std::string ev_plane_candidate(int A, int B, const V3<Rational>& n, const V3<Rational>& p,
                                 const std::vector<Feature>& fs, bool window = false);

  // Rule window-plane (skeleton.h, Candidate_curve): two parallel edges of two occluders on
  // distinct lines whose plane H supports both objects. The lines of H between the two edges
  // form a slot through which a light may be seen from the trace of H, so that trace may bound an
  // umbra (tests/data/degenerate/slot_window.json), which no ev or eee family of a light gives:
  // an ev_plane candidate to every light. Both scopes and both algorithms (the pass does not
  // depend on which families are walked); a generic scene has no parallel edges and pays one
  // sort of its edge directions.
  void window_plane_candidates();
  // The candidates of an occluder-only plane (window-plane, contact-fan-window), one per light
  // whose section of H can be seen through both objects' parts in H (`in`), each with the extent
  // of the traces of the lines from that section through both parts.
  std::string window_extents(Candidate_curve cc, const V3<Rational>& n, const Rational& c,
                             const std::vector<V3<Rational>> in[2]);

  // Rule contact-fan-window: v is a contact vertex of occluder A (it lies in another object A
  // touches), e an edge of occluder B on B's silhouette seen from v, and plane(v, e) supports B
  // but not A alone: the ev_plane candidate of that plane (the extent of the lines through A's
  // and B's vertices in it), to every light. Called for every such (v, B, e) in both scopes.
  void contact_fan_candidate(int A, int v, int B, int e);
  // The same for every contact vertex (the reference algorithm; the product algorithm calls
  // contact_fan_candidate from vertex_nodes, with the same silhouettes).
  void contact_fan_candidates();

  template <class FT>
  void add_node(Node_kind kind, std::vector<Feature> fs, const std::vector<Contact_point<FT>>& c,
                const std::vector<int>& order, const V3<FT>& p, const V3<FT>& d, int root) {
    Skeleton_node n;
    n.kind = kind;
    for (int i : order) n.order.push_back({c[i].object, c[i].vertex, c[i].index});
    std::sort(fs.begin(), fs.end());
    n.features = fs;
    n.root = root;
    n.approx_point = to_doubles(p);
    n.approx_direction = to_doubles(d);
    set_line(n, p, d);
    out.nodes.push_back(std::move(n));
  }
  void set_line(Skeleton_node& n, const V3<Rational>& p, const V3<Rational>& d);
  void set_line(Skeleton_node& n, const V3<Root>& p, const V3<Root>& d);

  // ---- interval filters: false only when the candidate certainly fails (skeleton_filters.cpp) ---
  using I3 = V3<Interval>;

  bool vee_maybe(int A, int v, int B, int e1, int C, int e2) const;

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
  static unsigned moebius_parts(const I3 a[3], const I3 u[3]);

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

  bool family_maybe(const I3 a[3], const I3 u[3], const Interval* quad /* 3 coefficients or null */);

  bool triple_maybe(int A, int e1, int B, int e2, int C, int e3);

  // Whether four edges can have a common transversal meeting them within [0, 1] on the first.
  bool quadruple_maybe(const std::array<std::pair<int, int>, 4>& E);

  // ---- vv nodes (skeleton_vertex_nodes.cpp) -----------------------------------------------------
  void vv_nodes();

  // 0 not a node, 1 a node, 2 degenerate.
  template <class NT>
  int vv_status(int A, int a, int B, int b, std::vector<int>& order) const;

  void vv_pair(int A, int a, int B, int b);

  // ---- vee nodes (skeleton_vertex_nodes.cpp) ----------------------------------------------------
  void vee_nodes();

  // What a vee candidate is: 0 not a node, 1 a node, 2..4 degenerate (coplanar, through an edge's
  // endpoint, in a face plane). Templated to run first in interval arithmetic.
  enum Vee_status { vee_none = 0, vee_node, vee_coplanar, vee_at_end, vee_in_face };
  template <class NT>
  int vee_status(int A, int v, int B, int e1, int C, int e2, std::vector<int>& order) const;

  void vee_candidate(int A, int v, int B, int e1, int C, int e2);

  // ---- eeee nodes (skeleton_eeee.cpp) -----------------------------------------------------------
  struct Edge_ref {
    int object, edge;
  };

  void eeee_nodes();

  // Lines meeting four edge lines: parametrised by t on the first, q(t) = A t^2 + B t + C = 0.
  void eeee_candidate(const std::array<Edge_ref, 4>& E);

  // Interval version of the checks below, at an enclosure of t: false when the line certainly is
  // not a node.
  bool eeee_line_maybe(const std::array<Edge_ref, 4>& E, const Interval& t) const;
  // Whether the intervals at an enclosure of t prove the line a generic node: its direction not
  // zero, every contact strictly inside its edge and strictly tangent, the contacts on one free
  // segment (then `order` is their order along the line, as the exact test would give). The
  // exact tangency and freeness tests are then skipped (the exact line is still computed).
  bool eeee_line_certain(const std::array<Edge_ref, 4>& E, const Interval& t, std::vector<int>& order) const;

  template <class FT>
  void eeee_line(const std::array<Edge_ref, 4>& E, const std::vector<Feature>& fs, const FT& t, int root);

  std::vector<std::pair<std::vector<Feature>, std::vector<Root>>> pending_params;
  template <class FT>
  void record_eeee_params(const std::vector<Feature>& fs, const std::array<Edge_ref, 4>& E, const std::vector<Contact_point<FT>>& c);

  // ---- node lookup (skeleton_vertex_nodes.cpp) --------------------------------------------------
  std::map<std::string, int> own_index;
  const std::map<std::string, int>* shared_index = nullptr;  // read-only index of another builder
  const std::map<std::string, int>& node_index() const { return shared_index ? *shared_index : own_index; }
  void index_nodes();
  int find_node(Node_kind kind, std::vector<Feature> fs, int root = 0) const;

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

  // ---- ev arcs (skeleton_ev.cpp) ----------------------------------------------------------------
  // Side of every vertex of object o relative to the plane n.(x - p) = 0: +1 / -1 if all on one
  // closed side with some strictly, 0 if some vertex other than those on `allowed` lies on it, 2 if
  // the plane cuts the object.
  int plane_side(int o, const V3<Rational>& n, const V3<Rational>& p, int on_count_allowed, int skip0 = -1,
                 int skip1 = -1);

  void ev_arcs();

  // Whether the fan line through v and the point where edge (a, u) crosses plane(v, e) may meet
  // edge (e0, eu) strictly inside (interval filter).
  static bool event_maybe(const V3<Interval>& n, const V3<Interval>& pv, const std::pair<V3<Interval>, V3<Interval>>& edge,
                          const V3<Interval>& e0, const V3<Interval>& eu);

  void ev_family(int A, int v, int B, int e);

  // ---- eee families (skeleton_eee.cpp; the walk: skeleton_walk.cpp) -----------------------------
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
    // parameter on the fourth edge (pairs: constant, coefficient of t) where it crosses the plane
    // through P(t) and the second line; alt_num / alt_den: the same parameter from the plane
    // through P(t) and the third line. q = den alt_num - num alt_den, so at a root both give
    // sigma unless a denominator vanishes; den vanishes at a root only when the fourth line is
    // parallel to the first plane (a fourth edge parallel to the second edge, in scenes not in
    // general position), and then the meet, if any, is alt_num / alt_den.
    struct Lins {
      std::pair<NT, NT> num, den, alt_num, alt_den;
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
      L.alt_num = {-f.first, -f.second};
      L.alt_den = h;
      return L;
    }
  };

  struct Family {
    int obj[3], edge[3];
    V3<Rational> a[3], u[3];
    // s(t) = (sn0 + sn1 t) / (sd0 + sd1 t), r(t) likewise
    Rational sn0, sn1, sd0, sd1, rn0, rn1, rd0, rd1;
    // The same coefficients as intervals: isn = {sn0, sn1}, ...
    Interval isn[2], isd[2], irn[2], ird[2];
    // Exact meet products: set by eee_triple when a meet with a fourth edge is first computed
    // (meet_ready), not by make_family (families left unwalked, or with no candidate meet, never
    // need them).
    Meet_products<Rational> meet;
    bool meet_ready = false;
    Meet_products<Interval> imeet;
    V3<Interval> ia[3], iu[3];
    unsigned moebius_parts = 0;  // see moebius_parts()
  };

  Family make_family(int A, int e1, int B, int e2, int C, int e3);

  // The line of the family at t (rational), or nothing at a pole.
  bool family_line(const Family& F, const Rational& t, V3<Rational>& P, V3<Rational>& d, Rational& s, Rational& r);

  // The same test on intervals: its answer when every interval comparison is certain, nothing
  // otherwise (family_valid then decides exactly).
  std::optional<bool> family_valid_interval(const Family& F, const Rational& t, std::vector<int>* order) const;

  bool family_valid(const Family& F, const Rational& t, V3<Rational>* P_out = nullptr, V3<Rational>* d_out = nullptr,
                    std::vector<int>* order = nullptr);

  // Rational critical parameters of the Moebius contacts: where s or r is 0, 1 or infinite.
  void moebius_cuts(const Rational& n0, const Rational& n1, const Rational& d0, const Rational& d1,
                    std::vector<Rational>& cuts);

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

  static Rational simple_between(const Rational& lo, const Rational& hi);

  static Rational between(const Root& lo, const Root& hi);

  // The family's lines over the kParts parts of t in [0, 1], as interval points P(T) on the first edge
  // and directions D(T) = rd(T) (a3 - P(T)) + rn(T) u3, with D.D: the same for every object.
  struct Family_sweep {
    bool known = false;  // false: the intervals could not be formed (every object "may" meet)
    std::array<V3<Interval>, kParts> P, D;
    std::array<Interval, kParts> DD;
  };
  static Family_sweep family_sweep(const Family& F);

  // Whether some line of the family (t in [0, 1]) may pass through object X's bounding sphere.
  bool sphere_meets_family_maybe(int X, const Family_sweep& w) const;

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

  std::string joint_key(const Family& F, int slot, int face, int other_edge);

  // The family's line at an irrational parameter (in Q(sqrt D)).
  bool family_line_root(const Family& F, const Root& t, V3<Root>& P, V3<Root>& d);

  // Whether some line of the family meets the three edge segments (closed): a cheap exact test.
  bool triple_admissible(const Family& F);
  // Whether the family's line at t exists (family_line) with both Moebius contacts in the closed
  // [0, 1]: decided in intervals when they are certain, exactly otherwise.
  bool contacts_in_edges(const Family& F, const Rational& t);
  // Whether the intervals prove that the family's line at t exists (family_line succeeds) with a
  // Moebius contact outside the open (0, 1) (false: unsure, or not so).
  bool contacts_outside_edges(const Family& F, const Rational& t) const;
  // The admissible stretches of t: the closed intervals between consecutive critical parameters
  // of the Moebius contacts (moebius_cuts, 0 and 1) where both contacts lie in their edges, as
  // outward-rounded double intervals. A cut outside all of them bounds no valid stretch (every
  // such stretch lies inside one of them, whose ends are end_vertex or pole cuts).
  using Stretches = std::vector<std::pair<double, double>>;
  Stretches admissible_stretches(const Family& F);
  static bool meets_stretches(const std::pair<double, double>& iv, const Stretches& adm) {
    for (const auto& [lo, hi] : adm)
      if (!(iv.second < lo || iv.first > hi)) return true;
    return false;
  }

  // The valid stretches (pieces) of the family of edges e1 of A, e2 of B, e3 of C, appended to
  // `pieces` with their ends (nodes, or joints to be chained): the steps below in order.
  void eee_triple(int A, int e1, int B, int e2, int C, int e3);
  // Three edge lines two of which are coplanar (parallel or meeting: not in general position) have
  // transversal families that the parametrisation by t on the first edge sees only in some orders:
  // the lines of the pair's plane H through the point where the third line crosses H (pair first),
  // and the lines through the pair's common point X meeting the third line (pair last, X finite).
  // When the triple has such a pair, runs eee_triple in those orders and returns true (skeleton_eee_coplanar.cpp).
  bool eee_coplanar_orders(int A, int e1, int B, int e2, int C, int e3);
  // eee_triple called by eee_coplanar_orders: no second dispatch, and weak tangency (a line lying in
  // a face plane at its edge, edge_tangency 0, does not enter the object: the blocking rule) counts
  // as tangency in family_valid: the lines of a coplanar pair's plane often lie in the face planes of
  // both (two boxes with a common face plane). Generic scenes never set it.
  bool in_coplanar_orders = false;
  // Edge triples at which the eee walk also starts: the vertex's edges and the two edges of each
  // vee configuration skipped as degenerate (vee-in-face-plane, vee-through-second-vertex), whose
  // families no node would start (product algorithm; the reference enumerates every triple).
  std::vector<std::array<std::pair<int, int>, 3>> degenerate_starts;
  // Where a contact reaches its edge's end vertex (t = 0, 1 on the first edge; s, r = 0, 1) and
  // the poles of the Moebius contacts, in [0, 1].
  std::vector<Cut> end_cuts(const Family& F);
  // The joints: zeros of the tangency conditions N . D(t) on the faces at each edge (roots only
  // where an interval enclosure of the quadratic may vanish on an admissible part).
  void joint_cuts(const Family& F, std::vector<Cut>& cuts, const std::vector<Feature>& fs);
  // Irrational cuts certainly outside every admissible stretch of t (where both Moebius contacts
  // lie in their edges) cannot bound a valid interval: dropped before the exact sort.
  void drop_inadmissible_cuts(const Stretches& adm, std::vector<Cut>& cuts);
  // The pieces between the sorted cuts: a rational sample decides each interval; a cut between
  // two valid intervals splits them only at an eeee node.
  void family_pieces(const Family& F, const std::vector<Cut>& cuts, const std::vector<Feature>& fs);
  // What bounds `cur` on `side` at the cuts `grp` (one parameter): a vee node, an eeee node or a
  // joint (degeneracies otherwise).
  void piece_end(const Family& F, const std::vector<Cut>& grp, const std::vector<Feature>& fs, Piece& cur, int side);

  void decline(int A, int e1, int B, int e2, int C, int e3);

  // Whether the family may have a stretch of valid lines with a W germ. `cuts` holds the zeros of
  // the contact conditions (end vertices, poles) and of the tangency conditions (joints): between
  // two consecutive ones, "all contacts inside their edges and tangent" holds everywhere or
  // nowhere, and where it holds the germ is constant (D_XY cannot vanish for skew edge lines), so
  // one rational line per stretch decides, exactly. A germ the predicates reject counts as "may".
  bool may_be_window(const Family& F, std::vector<Cut> cuts, const std::vector<Feature>& fs);

  void add_quadratic_roots(const Rational& qa, const Rational& qb, const Rational& qc, const Cut& proto,
                           std::vector<Cut>& cuts, const std::vector<Feature>& fs);

  // Interval version of meet_cuts' question: can a root t in [0, 1] of q have sigma(t) in [0, 1]?
  // Whether the family may meet edge ex of X at a t in [0, 1] with the meet inside the edge
  // (interval filter; false is certain): first as quadruple_maybe does (subdivision of [0, 1]
  // with the Moebius contacts and q), then on q's roots.
  // Roots whose enclosure misses every admissible stretch (adm) count as failing too: their cuts
  // would be dropped by drop_inadmissible_cuts.
  bool meet_maybe(const Family& F, int X, int ex, const Stretches& adm);

  // The meets of the family with edge ex of X (call after meet_maybe, with F.meet_ready), those
  // certainly outside every admissible stretch left out (drop_inadmissible_cuts would drop them).
  void meet_cuts(const Family& F, int X, int ex, std::vector<Cut>& cuts, const std::vector<Feature>& fs, const Stretches& adm);

  // The eeee node at a meet cut, if it exists: same four edges, same line (same parameter on the
  // fourth edge).
  std::map<int, std::vector<Root>> eeee_params;  // node index -> contact parameter per sorted feature
  std::vector<int> new_eeee;  // product: eeee nodes found on demand, to explore from
  int find_eeee(const Family& F, const Cut& c);

  // The edge of the joint's face, other than the slot's edge, that the family's line crosses.
  int joint_other_edge(const Family& F, const Cut& c);



  // ---- the product algorithm: per vertex (skeleton_vertex_nodes.cpp; its filters in
  //      skeleton_filters.cpp) and the walk (skeleton_walk.cpp) --------------------------------
  // Silhouette edges of object B seen from p: the two faces at the edge see p on opposite sides
  // (an edge with a face plane through p is kept too: the exact tests decide later).
  std::vector<int> silhouette(int B, const V3<Rational>& p, const V3<Interval>& ip) const;

  // Whether some line through p may meet the bounding spheres of both B and C.
  bool cones_overlap_maybe(const V3<Interval>& ip, int B, int C) const;

  // Whether plane(v, e) may support object A at v: no two neighbours of v certainly on
  // opposite sides.
  bool supports_maybe(int A, int v, const V3<Interval>& n) const;

  // Nodes through vertex v of object A: vv (with objects after A), vee; and the ev families.
  void vertex_nodes(int A, int v, bool arcs);

  // For each plane (through p, with the given interval normals) and each silhouette edge of
  // object C (given by its two ends among the vertices `verts`): 0 when the edge certainly misses
  // the plane (both ends strictly on one side, or C's bounding sphere certainly on one side), 1
  // otherwise. Row-major: planes x edges.
  void plane_sides(const V3<Interval>& ip, const std::vector<V3<Interval>>& normals, int C, const std::vector<int>& verts,
                   const std::vector<std::pair<int, int>>& ends, std::vector<signed char>& out) const;

  // eee families reachable from the vee nodes (and, transitively, from eeee nodes and joints).
  // New families to walk after the pieces from `first` on: joint continuations.
  void continuations(std::size_t first, std::vector<std::array<std::pair<int, int>, 3>>& next) const;

  static void triples_of_eeee(const Skeleton_node& n, std::vector<std::array<std::pair<int, int>, 3>>& next);

  void eee_walk(int nthreads);

  void eee_arcs();

  // Shadows scope: whether the family continuing piece i through its joint on `side` was left
  // unwalked (the arc then ends at the joint: the rest of it is of no use to step 2).
  bool continuation_declined(int i, int side) const;

  // Link the pieces through their joints into arcs.
  void chain_pieces();
};

// Sorts nodes and arcs by descriptor (a canonical order, whatever the algorithm and threads).
// With `drop_isolated`, vv lines that no arc reaches are dropped: with no plane through them
// supporting both objects, the two apparent contours cross there and nothing changes
// topologically (docs/skeleton.md).
Skeleton canonical(const Scene& scene, Skeleton sk, bool drop_isolated = false);

// The classical skeleton's node count (docs/skeleton.md): VV, VEE, EEEE from the topological
// computation (VV including the lines without arcs), and the face nodes counted per face, on
// `nthreads` threads (skeleton_classical.cpp; the face nodes do not depend on `sk`). `phases`,
// when given, receives the seconds of its phases ("sides", "fve+fee", "ff").
Classical_counts classical_counts(const Scene& scene, const std::vector<Object_geometry>& geo,
                                  const std::vector<Sphere>& spheres, const Skeleton& sk, int nthreads,
                                  std::vector<std::pair<std::string, double>>* phases = nullptr);

}  // namespace penumbra::detail
