// skeleton_vertex_nodes.cpp -- vv and vee nodes: by enumeration (reference algorithm) and, per vertex, from the
// silhouettes of the other objects seen from it (product algorithm); node lookup by descriptor.
// Members of Builder (skeleton_builder.h).
#include "skeleton_builder.h"

#include <algorithm>

namespace penumbra::detail {

void Builder::degenerate(const std::string& kind, const std::vector<Feature>& fs, const std::string& what,
                         const std::string& resolution) {
  std::string t;
  for (const auto& f : fs) t += (t.empty() ? "" : ", ") + feature_text(scene, f);
  out.degeneracies.push_back({kind, what + " (" + t + ")" + (resolution.empty() ? "" : "; " + resolution)});
}

void Builder::set_line(Skeleton_node& n, const V3<Rational>& p, const V3<Rational>& d) {
  n.line.point = Point_3(p[0], p[1], p[2]);
  n.line.direction = Vector_3(d[0], d[1], d[2]);
}

void Builder::set_line(Skeleton_node& n, const V3<Root>& p, const V3<Root>& d) {
  for (int i = 0; i < 3; ++i) {
    n.point_a[i] = p[i].a0();
    n.point_b[i] = p[i].is_extended() ? p[i].a1() : Rational(0);
    n.dir_a[i] = d[i].a0();
    n.dir_b[i] = d[i].is_extended() ? d[i].a1() : Rational(0);
    if (p[i].is_extended()) n.disc = p[i].root();
    if (d[i].is_extended()) n.disc = d[i].root();
  }
}

void Builder::vv_nodes() {
  const int k = static_cast<int>(scene.objects.size());
  for (int A = 0; A < k; ++A)
    for (int B = A + 1; B < k; ++B)
      for (int a = 0; a < static_cast<int>(g[A].vertices.size()); ++a)
        for (int b = 0; b < static_cast<int>(g[B].vertices.size()); ++b) vv_pair(A, a, B, b);
}

template <class NT>
int Builder::vv_status(int A, int a, int B, int b, std::vector<int>& order) const {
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

void Builder::vv_pair(int A, int a, int B, int b) {
  std::vector<int> order;
  const int st = interval_then_exact([&](auto nt) { return vv_status<decltype(nt)>(A, a, B, b, order); });
  if (st == 0) return;
  const std::vector<Feature> fs{{A, true, a}, {B, true, b}};
  if (st == 2) {
    // Rule vv-in-face-plane (docs/skeleton.md, "Degenerate configurations"): no node; what can
    // bound a shadow here are the ev fans at its two vertices, which ev_family computes on their
    // own (ordinary ev arcs, then without this end node, or ev_plane candidates where their plane
    // contains further vertices: the face plane's fan through the other vertex is one of those
    // when the plane supports both objects).
    degenerate("vv-in-face-plane", fs, "a free line through two vertices lies in a face plane",
               "resolved: no node; the ev fans at its vertices are computed on their own (ev arcs or ev_plane candidates)");
    return;
  }
  const V3<Rational>& pa = g[A].vertices[a];
  const V3<Rational>& pb = g[B].vertices[b];
  add_node(Node_kind::vv, fs, std::vector<Contact_point<Rational>>{{A, true, a, pa}, {B, true, b, pb}}, order, pa,
           detail::sub(pb, pa), 0);
}

void Builder::vee_nodes() {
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

template <class NT>
int Builder::vee_status(int A, int v, int B, int e1, int C, int e2, std::vector<int>& order) const {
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

void Builder::vee_candidate(int A, int v, int B, int e1, int C, int e2) {
  std::vector<int> order;
  const int st = interval_then_exact([&](auto nt) { return vee_status<decltype(nt)>(A, v, B, e1, C, e2, order); });
  if (st == vee_none) return;
  const std::vector<Feature> fs{{A, true, v}, {B, false, e1}, {C, false, e2}};
  if (st == vee_coplanar) {
    degenerate("vee-coplanar", fs, "the vertex and both edge lines are coplanar");
    return;
  }
  if (st == vee_at_end || st == vee_in_face) {
    // No node; the families of the vertex's edges with the two edges are walked from here.
    const Polytope& P = scene.objects[A].shape;
    for (int e = 0; e < static_cast<int>(P.edges.size()); ++e)
      if (P.edges[e].v0 == v || P.edges[e].v1 == v) degenerate_starts.push_back({{{A, e}, {B, e1}, {C, e2}}});
    if (st == vee_at_end)
      degenerate("vee-through-second-vertex", fs, "a free line through a vertex and two edges passes through an edge's endpoint",
                 "resolved: the eee walk starts at the families of the vertex's edges with the two edges");
    else
      degenerate("vee-in-face-plane", fs, "a free line through a vertex and two edges lies in a face plane",
                 "resolved: the eee walk starts at the families of the vertex's edges with the two edges");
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

void Builder::index_nodes() {
  own_index.clear();
  for (int i = 0; i < static_cast<int>(out.nodes.size()); ++i) own_index[node_descriptor(scene, out.nodes[i])] = i;
}

int Builder::find_node(Node_kind kind, std::vector<Feature> fs, int root) const {
  Skeleton_node n;
  n.kind = kind;
  std::sort(fs.begin(), fs.end());
  n.features = fs;
  n.root = root;
  auto it = node_index().find(node_descriptor(scene, n));
  return it == node_index().end() ? -1 : it->second;
}

std::vector<int> Builder::silhouette(int B, const V3<Rational>& p, const V3<Interval>& ip) const {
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

void Builder::vertex_nodes(int A, int v, bool arcs) {
  const V3<Rational>& pv = g[A].vertices[v];
  const V3<Interval>& ipv = g[A].ivertices[v];
  const int k = static_cast<int>(scene.objects.size());
  // Per object B: its silhouette seen from v, the planes through v and each silhouette edge
  // (interval normals), the distinct end vertices of the silhouette and each edge's two ends
  // among them; computed when first needed (every use below asks for it, so the work done on a
  // silhouette does not depend on the order of the uses).
  struct Sil {
    bool done = false;
    std::vector<int> edges;
    std::vector<V3<Interval>> normals;
    std::vector<int> verts;
    std::vector<std::pair<int, int>> ends;
  };
  std::vector<Sil> sil(k);
  const auto sil_of = [&](int B) -> const Sil& {
    Sil& s = sil[B];
    if (s.done) return s;
    s.done = true;
    s.edges = silhouette(B, pv, ipv);
    const Polytope& P = scene.objects[B].shape;
    {
      CGAL::Protect_FPU_rounding<true> guard;
      for (int e : s.edges) {
        const auto& [e0, u] = g[B].iedges[e];
        s.normals.push_back(detail::cross(u, detail::sub(e0, ipv)));
      }
    }
    std::vector<int> local(P.vertices.size(), -1);
    const auto at = [&](int w) {
      if (local[w] < 0) {
        local[w] = static_cast<int>(s.verts.size());
        s.verts.push_back(w);
      }
      return local[w];
    };
    for (int e : s.edges) {
      const int a = at(P.edges[e].v0);
      s.ends.emplace_back(a, at(P.edges[e].v1));
    }
    return s;
  };
  if (arcs) {
    // A contact vertex of an occluder: the fans through it and the edges of another occluder
    // may close a slot of the union of the touching objects (the gap beside a box's corner on
    // the box it touches, seen through a third object's edge), which no fan of a light gives:
    // rule contact-fan-window, a candidate in both scopes (window_plane_candidates' reason).
    if (!scene.objects[A].light && !contact_vertices.empty() && contact_vertices[A][v])
      for (int B = 0; B < k; ++B) {
        if (B == A || scene.objects[B].light) continue;
        for (int e : sil_of(B).edges) contact_fan_candidate(A, v, B, e);
      }
    for (int B = 0; B < k; ++B) {
      if (B == A || !pair_wanted(A, B)) continue;
      const Sil& sb = sil_of(B);
      // A contact vertex's fans are walked even where plane(v, e) cuts A (ev_family, contact_fan).
      const bool contact = !contact_vertices.empty() && contact_vertices[A][v];
      for (std::size_t i = 0; i < sb.edges.size(); ++i)
        if (contact || supports_maybe(A, v, sb.normals[i])) ev_family(A, v, B, sb.edges[i]);
    }
    return;
  }
  for (int B = A + 1; B < k; ++B) {
    if (!pair_wanted(A, B)) continue;
    std::set<int> verts;
    for (int e : sil_of(B).edges) {
      verts.insert(scene.objects[B].shape.edges[e].v0);
      verts.insert(scene.objects[B].shape.edges[e].v1);
    }
    for (int b : verts) vv_pair(A, v, B, b);
  }
  // Pairs (B, C) of objects with a vee node through v need a line through v meeting both: their
  // cone boxes (cone_boxes) meet. The index gives, per B, the C > B whose boxes meet one of B's;
  // the tests below then run on these pairs in the order of the loop over every pair.
  std::vector<Box2> boxes;
  std::vector<int> owner;
  std::vector<std::pair<std::size_t, std::size_t>> box_range(k, {0, 0});
  {
    CGAL::Protect_FPU_rounding<true> guard;
    for (int B = 0; B < k; ++B) {
      if (B == A) continue;
      box_range[B].first = boxes.size();
      cone_boxes(ipv, spheres[B], boxes);
      box_range[B].second = boxes.size();
      owner.resize(boxes.size(), B);
    }
  }
  const Box_index cones(boxes);
  std::vector<int> partners;
  std::vector<signed char> sides_bc, sides_cb;
  for (int B = 0; B < k; ++B) {
    if (B == A) continue;
    partners.clear();
    for (std::size_t i = box_range[B].first; i < box_range[B].second; ++i)
      cones.for_each_meeting(boxes[i], [&](std::size_t j) {
        if (owner[j] > B) partners.push_back(owner[j]);
        return true;
      });
    std::sort(partners.begin(), partners.end());
    partners.erase(std::unique(partners.begin(), partners.end()), partners.end());
    for (int C : partners) {
      if (!objects_wanted(A, B, C) || !cones_overlap_maybe(ipv, B, C)) continue;
      const Sil& sb = sil_of(B);
      const Sil& sc = sil_of(C);
      if (sb.edges.empty() || sc.edges.empty()) continue;
      // A line through v, e1 and e2 lies in the plane of v and e1, so e2 must meet that plane
      // (and e1 the plane of v and e2): a cheap certain rejection of most edge pairs.
      plane_sides(ipv, sb.normals, C, sc.verts, sc.ends, sides_bc);
      plane_sides(ipv, sc.normals, B, sb.verts, sb.ends, sides_cb);
      for (std::size_t i = 0; i < sb.edges.size(); ++i)
        for (std::size_t j = 0; j < sc.edges.size(); ++j) {
          if (!sides_bc[i * sc.edges.size() + j] || !sides_cb[j * sb.edges.size() + i]) continue;
          const int e1 = sb.edges[i], e2 = sc.edges[j];
          if (vee_maybe(A, v, B, e1, C, e2) && vee_wanted(A, v, B, e1, C, e2)) vee_candidate(A, v, B, e1, C, e2);
        }
    }
  }
}

}  // namespace penumbra::detail
