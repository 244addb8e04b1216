#include "penumbra/skeleton.h"

#include "skeleton_geometry.h"

#include <algorithm>
#include <map>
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

struct Builder {
  const Scene& scene;
  std::vector<Object_geometry> g;
  Skeleton out;

  explicit Builder(const Scene& s) : scene(s), g(detail::object_geometry(s)) {}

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

  // ---- vv ----------------------------------------------------------------------------------
  void vv_nodes() {
    const int k = static_cast<int>(scene.objects.size());
    for (int A = 0; A < k; ++A)
      for (int B = A + 1; B < k; ++B)
        for (int a = 0; a < static_cast<int>(g[A].vertices.size()); ++a)
          for (int b = 0; b < static_cast<int>(g[B].vertices.size()); ++b) {
            const V3<Rational>& pa = g[A].vertices[a];
            const V3<Rational>& pb = g[B].vertices[b];
            const V3<Rational> d = detail::sub(pb, pa);
            const int ta = detail::vertex_tangency(g, A, a, d);
            if (ta > 0) continue;
            const int tb = detail::vertex_tangency(g, B, b, d);
            if (tb > 0) continue;
            std::vector<Contact_point<Rational>> c{{A, true, a, pa}, {B, true, b, pb}};
            std::vector<int> order;
            if (!detail::contacts_free(g, c, d, &order)) continue;
            const std::vector<Feature> fs{{A, true, a}, {B, true, b}};
            if (ta == 0 || tb == 0) {
              degenerate("vv-in-face-plane", fs, "a free line through two vertices lies in a face plane");
              continue;
            }
            add_node(Node_kind::vv, fs, c, order, pa, d, 0);
          }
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
              for (int e2 = 0; e2 < static_cast<int>(g[C].edges.size()); ++e2) vee_candidate(A, v, B, e1, C, e2);
          }
        }
  }

  void vee_candidate(int A, int v, int B, int e1, int C, int e2) {
    const V3<Rational>& pv = g[A].vertices[v];
    const auto& [a1, u1] = g[B].edges[e1];
    const auto& [a2, u2] = g[C].edges[e2];
    const V3<Rational> n1 = detail::cross(u1, detail::sub(a1, pv));
    const V3<Rational> n2 = detail::cross(u2, detail::sub(a2, pv));
    const V3<Rational> d = detail::cross(n1, n2);
    const std::vector<Feature> fs{{A, true, v}, {B, false, e1}, {C, false, e2}};
    if (detail::is_zero(d)) {
      if (!detail::is_zero(n1) && !detail::is_zero(n2))
        degenerate("vee-coplanar", fs, "the vertex and both edge lines are coplanar");
      return;
    }
    const auto s1 = detail::meet_parameter(pv, d, a1, u1);
    const auto s2 = detail::meet_parameter(pv, d, a2, u2);
    if (!s1 || !s2) return;  // parallel to an edge: the line meets it at infinity
    if (*s1 < 0 || *s1 > 1 || *s2 < 0 || *s2 > 1) return;
    const V3<Rational> c1 = detail::add(a1, detail::scale(u1, *s1));
    const V3<Rational> c2 = detail::add(a2, detail::scale(u2, *s2));
    const int tv = detail::vertex_tangency(g, A, v, d);
    if (tv > 0) return;
    const bool at_end = *s1 == 0 || *s1 == 1 || *s2 == 0 || *s2 == 1;
    const int t1 = at_end ? -1 : detail::edge_tangency(scene, g, B, e1, d);
    const int t2 = at_end ? -1 : detail::edge_tangency(scene, g, C, e2, d);
    if (t1 > 0 || t2 > 0) return;
    std::vector<Contact_point<Rational>> c{{A, true, v, pv}, {B, false, e1, c1}, {C, false, e2, c2}};
    std::vector<int> order;
    if (!detail::contacts_free(g, c, d, &order)) return;
    if (at_end) {
      degenerate("vee-through-second-vertex", fs, "a free line through a vertex and two edges passes through an edge's endpoint");
      return;
    }
    if (tv == 0 || t1 == 0 || t2 == 0) {
      degenerate("vee-in-face-plane", fs, "a free line through a vertex and two edges lies in a face plane");
      return;
    }
    add_node(Node_kind::vee, fs, c, order, pv, d, 0);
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
          for (int l = k + 1; l < n; ++l) {
            const int ol = edges[l].object;
            if (ol == edges[i].object || ol == edges[j].object || ol == edges[k].object) continue;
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

  template <class FT>
  void eeee_line(const std::array<Edge_ref, 4>& E, const std::vector<Feature>& fs, const FT& t, int root) {
    if (t < 0 || t > 1) return;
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
    if (!detail::contacts_free(g, c, d, &order)) return;
    if (at_end) {
      degenerate("eeee-through-vertex", fs, "a free line through four edges passes through an edge's endpoint");
      return;
    }
    for (int tg : tang)
      if (tg == 0) {
        degenerate("eeee-in-face-plane", fs, "a free line through four edges lies in a face plane");
        return;
      }
    add_node(Node_kind::eeee, fs, c, order, P, d, root);
  }

  // ---- node lookup -------------------------------------------------------------------------
  std::map<std::string, int> node_index;
  void index_nodes() {
    node_index.clear();
    for (int i = 0; i < static_cast<int>(out.nodes.size()); ++i) node_index[node_descriptor(scene, out.nodes[i])] = i;
  }
  int find_node(Node_kind kind, std::vector<Feature> fs, int root = 0) {
    Skeleton_node n;
    n.kind = kind;
    std::sort(fs.begin(), fs.end());
    n.features = fs;
    n.root = root;
    auto it = node_index.find(node_descriptor(scene, n));
    return it == node_index.end() ? -1 : it->second;
  }

  // ---- ev arcs -----------------------------------------------------------------------------
  // Side of every vertex of object o relative to the plane n.(x - p) = 0: +1 / -1 if all on one
  // closed side with some strictly, 0 if some vertex other than those on `allowed` lies on it, 2 if
  // the plane cuts the object.
  int plane_side(int o, const V3<Rational>& n, const V3<Rational>& p, int on_count_allowed) {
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

  void ev_family(int A, int v, int B, int e) {
    const V3<Rational>& pv = g[A].vertices[v];
    const auto& [e0, u] = g[B].edges[e];
    const V3<Rational> n = detail::cross(u, detail::sub(e0, pv));
    const std::vector<Feature> fs{{A, true, v}, {B, false, e}};
    if (detail::is_zero(n)) return;  // v on the edge's line: a collinear triple, reported by the scene check
    const int sa = plane_side(A, n, pv, 1);
    const int sb = plane_side(B, n, pv, 2);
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
    std::vector<Event> events;
    for (int C = 0; C < static_cast<int>(scene.objects.size()); ++C) {
      if (C == A || C == B) continue;
      for (int f = 0; f < static_cast<int>(g[C].edges.size()); ++f) {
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
      if (current.ends[0] < 0 || current.ends[1] < 0)
        degenerate("ev-arc-without-end-node", fs, "an ev arc ends where no node was found");
      out.arcs.push_back(current);
      open_start = -1;
    };
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (cuts[i] == cuts[i + 1]) continue;
      const Rational tau = (cuts[i] + cuts[i + 1]) / 2;
      const V3<Rational> q = detail::add(e0, detail::scale(u, tau));
      const V3<Rational> d = detail::sub(q, pv);
      const bool valid = detail::vertex_tangency(g, A, v, d) < 0 && detail::edge_tangency(scene, g, B, e, d) < 0 &&
                         detail::contacts_free(g, std::vector<Contact_point<Rational>>{{A, true, v, pv}, {B, false, e, q}}, d);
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
  for (const auto& f : a.features) t += " " + feature_text(s, f);
  std::vector<std::string> ends;
  for (int e : a.ends) ends.push_back(e < 0 ? std::string("-") : node_descriptor(s, sk.nodes[e]));
  std::sort(ends.begin(), ends.end());
  t += " [" + ends[0] + " | " + ends[1] + "]";
  return t;
}

Skeleton brute_force_skeleton(const Scene& scene) {
  Builder b(scene);
  b.vv_nodes();
  b.vee_nodes();
  b.eeee_nodes();
  b.index_nodes();
  b.ev_arcs();
  return std::move(b.out);
}

}  // namespace penumbra
