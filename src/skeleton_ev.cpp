// skeleton_ev.cpp -- ev arcs: the fan of lines through a vertex v and the points of an edge e, where
// plane(v, e) supports both objects, cut at its events (lines meeting a third object's edge).
// Members of Builder (skeleton_builder.h).
#include "skeleton_builder.h"

#include <algorithm>
#include <set>
#include <tuple>

namespace penumbra::detail {

int Builder::plane_side(int o, const V3<Rational>& n, const V3<Rational>& p, int on_count_allowed, int skip0,
               int skip1) {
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

std::string Builder::ev_plane_candidate(int A, int B, const V3<Rational>& n0, const V3<Rational>& p,
                                        const std::vector<Feature>& fs, bool window) {
  // H: n . x = c, scaled so that its first non-zero coefficient is 1.
  Rational k = n0[0] != 0 ? n0[0] : n0[1] != 0 ? n0[1] : n0[2];
  const V3<Rational> n{n0[0] / k, n0[1] / k, n0[2] / k};
  const Rational c = detail::dot(n, p);
  const bool lightA = scene.objects[A].light, lightB = scene.objects[B].light;
  if (!lightA && !lightB && !window)
    return "resolved: no candidate (no light among its objects: by relevance_of an ev family bounds a shadow only "
           "with a light as its farther contact)";
  if (n[0] == 0 && n[1] == 0) return "resolved: no candidate (the plane is parallel to the receiving plane: no trace)";
  Candidate_curve cc;
  cc.features = fs;
  cc.objects = {std::min(A, B), std::max(A, B)};
  cc.plane = {n[0], n[1], n[2], c};
  cc.direction = {-n[1], n[0]};
  cc.point = n[0] != 0 ? std::array<Rational, 2>{c / n[0], Rational(0)} : std::array<Rational, 2>{Rational(0), c / n[1]};
  if (window) {
    cc.light_objects = scene.light_indices();
  } else {
    if (lightA) cc.light_objects.push_back(A);
    if (lightB) cc.light_objects.push_back(B);
  }
  std::sort(cc.light_objects.begin(), cc.light_objects.end());
  // The vertices of each object in H (a face, an edge or a vertex of it: H supports it).
  std::vector<V3<Rational>> in[2];
  Rational zlo[2], zhi[2];
  for (int i = 0; i < 2; ++i) {
    const int o = i == 0 ? A : B;
    for (const auto& w : g[o].vertices)
      if (detail::dot(n, w) == c) in[i].push_back(w);
    zlo[i] = zhi[i] = in[i].at(0)[2];
    for (const auto& w : in[i]) {
      zlo[i] = CGAL::min(zlo[i], w[2]);
      zhi[i] = CGAL::max(zhi[i], w[2]);
    }
  }
  const Rational dd = cc.direction[0] * cc.direction[0] + cc.direction[1] * cc.direction[1];
  if (CGAL::max(zlo[0], zlo[1]) <= CGAL::min(zhi[0], zhi[1])) {
    // A line of H parallel to Π meets both: the traces pass through infinity.
    cc.unbounded = true;
  } else {
    bool first = true;
    for (const auto& a : in[0])
      for (const auto& b : in[1]) {
        const Rational lambda = a[2] / (a[2] - b[2]);
        const Rational x = a[0] + lambda * (b[0] - a[0]), y = a[1] + lambda * (b[1] - a[1]);
        const Rational s = ((x - cc.point[0]) * cc.direction[0] + (y - cc.point[1]) * cc.direction[1]) / dd;
        if (first || s < cc.s0) cc.s0 = s;
        if (first || s > cc.s1) cc.s1 = s;
        first = false;
      }
    if (!(cc.s0 < cc.s1)) return "resolved: no candidate (its lines trace a single point)";
  }
  if (window) return window_extents(std::move(cc), n, c, in);
  std::string light_names;
  for (int l : cc.light_objects) light_names += (light_names.empty() ? "" : ", ") + scene.objects[l].name;
  std::string text = "resolved: emitted 1 candidate (ev_plane on the line " + to_string(n[0]) + " x + " + to_string(n[1]) +
                     " y = " + to_string(c) + " of the plane, ";
  text += cc.unbounded ? std::string("the whole line") : "s in [" + to_string(cc.s0) + ", " + to_string(cc.s1) + "]";
  text += "; to arrangements (a) and (b) of " + light_names + ")";
  out.candidates.push_back(std::move(cc));
  return text;
}

std::string Builder::window_extents(Candidate_curve cc, const V3<Rational>& n, const Rational& c,
                                    const std::vector<V3<Rational>> in[2]) {
  // Per light: the lines that matter meet both occluders' parts in H and the light's section
  // L ∩ H, so their traces lie in the traces of the lines from L ∩ H through A ∩ H, and in those
  // through B ∩ H. With every point of L ∩ H above every point of X ∩ H, the traces of the lines
  // from a segment through a segment (or a point) form the interval spanned by the endpoint pairs
  // (a projective map of each end); otherwise that set is unbounded (the whole line, as before).
  const Rational dd = cc.direction[0] * cc.direction[0] + cc.direction[1] * cc.direction[1];
  const auto param = [&](const V3<Rational>& q) {
    return ((q[0] - cc.point[0]) * cc.direction[0] + (q[1] - cc.point[1]) * cc.direction[1]) / dd;
  };
  std::string text = "resolved:";
  int emitted = 0;
  for (int L : scene.light_indices()) {
    std::vector<V3<Rational>> sec;  // the extreme points of L ∩ H
    for (const auto& w : g[L].vertices)
      if (detail::dot(n, w) == c) sec.push_back(w);
    for (const auto& [a, u] : g[L].edges) {
      const Rational h0 = detail::dot(n, a) - c, h1 = detail::dot(n, detail::add(a, u)) - c;
      if ((h0 < 0 && h1 > 0) || (h0 > 0 && h1 < 0)) sec.push_back(detail::add(a, detail::scale(u, h0 / (h0 - h1))));
    }
    if (sec.empty()) continue;  // H misses the light: no line of H reaches it
    bool bounded[2] = {true, true};
    Rational lo[2], hi[2];
    for (int i = 0; i < 2; ++i) {
      bool first = true;
      for (const auto& l : sec)
        for (const auto& a : in[i]) {
          if (!(l[2] > a[2])) {
            bounded[i] = false;
            continue;
          }
          const Rational t = l[2] / (l[2] - a[2]);
          const Rational s = param(detail::add(l, detail::scale(detail::sub(a, l), t)));
          if (first || s < lo[i]) lo[i] = s;
          if (first || s > hi[i]) hi[i] = s;
          first = false;
        }
    }
    Candidate_curve one = cc;
    one.light_objects = {L};
    one.unbounded = !bounded[0] && !bounded[1];
    if (!one.unbounded) {
      const int only = bounded[0] && bounded[1] ? -1 : bounded[0] ? 0 : 1;
      one.s0 = only < 0 ? CGAL::max(lo[0], lo[1]) : lo[only];
      one.s1 = only < 0 ? CGAL::min(hi[0], hi[1]) : hi[only];
      if (!(one.s0 < one.s1)) continue;  // no common trace (or a single point)
    }
    text += std::string(emitted ? ";" : "") + " candidate for " + scene.objects[L].name + " (ev_plane on the line " +
            to_string(n[0]) + " x + " + to_string(n[1]) + " y = " + to_string(c) + ", " +
            (one.unbounded ? std::string("the whole line") : "s in [" + to_string(one.s0) + ", " + to_string(one.s1) + "]") +
            ")";
    out.candidates.push_back(std::move(one));
    ++emitted;
  }
  if (!emitted) text += " no candidate (no light's section of the plane sees both objects' parts in it)";
  return text;
}

void Builder::window_plane_candidates() {
  const int k = static_cast<int>(scene.objects.size());
  // Every occluder edge with its direction scaled so that its first non-zero coordinate is 1:
  // parallel edges get equal keys.
  struct Dir_edge {
    V3<Rational> key;
    int obj, edge;
  };
  std::vector<Dir_edge> all;
  for (int o = 0; o < k; ++o) {
    if (scene.objects[o].light) continue;
    for (int e = 0; e < static_cast<int>(g[o].edges.size()); ++e) {
      const V3<Rational>& u = g[o].edges[e].second;
      const Rational s = u[0] != 0 ? u[0] : u[1] != 0 ? u[1] : u[2];
      all.push_back({{u[0] / s, u[1] / s, u[2] / s}, o, e});
    }
  }
  const auto less = [](const Dir_edge& a, const Dir_edge& b) {
    if (a.key[0] != b.key[0]) return a.key[0] < b.key[0];
    if (a.key[1] != b.key[1]) return a.key[1] < b.key[1];
    if (a.key[2] != b.key[2]) return a.key[2] < b.key[2];
    return std::make_pair(a.obj, a.edge) < std::make_pair(b.obj, b.edge);
  };
  std::sort(all.begin(), all.end(), less);
  std::set<std::tuple<int, int, Rational, Rational, Rational>> seen;  // (A, B, plane) emitted
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].key == all[i].key) ++j;
    for (std::size_t x = i; x < j; ++x)
      for (std::size_t y = x + 1; y < j; ++y) {
        const int A = all[x].obj, B = all[y].obj;
        if (A == B) continue;
        const auto& [a0, u] = g[A].edges[all[x].edge];
        const auto& [b0, w] = g[B].edges[all[y].edge];
        // H supports both (the interval pass first: almost every pair is cut by one of them).
        const bool cut = filtered(
            [&]() -> bool {
              const V3<Interval> in = detail::cross(g[A].iedges[all[x].edge].second,
                                                    detail::sub(g[B].iedges[all[y].edge].first, g[A].iedges[all[x].edge].first));
              for (int o : {A, B}) {
                bool pos = false, neg = false;
                for (const auto& v : g[o].ivertices) {
                  const Interval h = detail::dot(in, detail::sub(v, g[A].iedges[all[x].edge].first));
                  pos = pos || h.inf() > 0;
                  neg = neg || h.sup() < 0;
                }
                if (pos && neg) return true;
              }
              return false;
            },
            [] { return false; });
        if (cut) continue;
        const V3<Rational> n = detail::cross(u, detail::sub(b0, a0));
        if (detail::is_zero(n)) continue;  // one line: no single plane
        const int total = 1 << 20;
        if (plane_side(A, n, a0, total) == 2 || plane_side(B, n, a0, total) == 2) continue;
        if (n[0] == 0 && n[1] == 0) continue;  // H parallel to the receiving plane: no trace
        const Rational s = n[0] != 0 ? n[0] : n[1];
        const Rational c = detail::dot(n, a0) / s;
        if (!seen.insert({A, B, n[1] / s, n[2] / s, c}).second) continue;
        const std::vector<Feature> fs{{A, false, all[x].edge}, {B, false, all[y].edge}};
        degenerate("window-plane", fs, "two parallel edges of occluders in a plane that supports both",
                   ev_plane_candidate(A, B, n, a0, fs, true));
      }
    i = j;
  }
}

void Builder::contact_fan_candidate(int A, int v, int B, int e) {
  const V3<Rational>& pv = g[A].vertices[v];
  const auto& [e0, u] = g[B].edges[e];
  const V3<Rational> n = detail::cross(u, detail::sub(e0, pv));
  if (detail::is_zero(n)) return;
  const Edge& EB = scene.objects[B].shape.edges[e];
  const int sb = plane_side(B, n, pv, 2, EB.v0, EB.v1);
  if (sb == 2) return;  // the plane cuts B: the fan's lines cross B's image
  const int sa = plane_side(A, n, pv, 1, v);
  if (sa == 1 || sa == -1) return;  // supports A at v alone: an ordinary fan (relevant only with a light)
  const std::vector<Feature> fs{{A, true, v}, {B, false, e}};
  degenerate("contact-fan-window", fs, "a fan through a contact vertex of an occluder and another occluder's edge",
             ev_plane_candidate(A, B, n, pv, fs, true));
}

void Builder::contact_fan_candidates() {
  if (contact_vertices.empty()) return;
  const int k = static_cast<int>(scene.objects.size());
  for (int A = 0; A < k; ++A) {
    if (scene.objects[A].light) continue;
    for (int v = 0; v < static_cast<int>(g[A].vertices.size()); ++v) {
      if (!contact_vertices[A][v]) continue;
      for (int B = 0; B < k; ++B) {
        if (B == A || scene.objects[B].light) continue;
        for (int e : silhouette(B, g[A].vertices[v], g[A].ivertices[v])) contact_fan_candidate(A, v, B, e);
      }
    }
  }
}

void Builder::ev_arcs() {
  const int k = static_cast<int>(scene.objects.size());
  for (int A = 0; A < k; ++A)
    for (int v = 0; v < static_cast<int>(g[A].vertices.size()); ++v)
      for (int B = 0; B < k; ++B) {
        if (B == A) continue;
        for (int e = 0; e < static_cast<int>(g[B].edges.size()); ++e) ev_family(A, v, B, e);
      }
}

void Builder::ev_family(int A, int v, int B, int e) {
  const V3<Rational>& pv = g[A].vertices[v];
  const auto& [e0, u] = g[B].edges[e];
  const V3<Rational> n = detail::cross(u, detail::sub(e0, pv));
  const std::vector<Feature> fs{{A, true, v}, {B, false, e}};
  if (detail::is_zero(n)) return;  // v on the edge's line: a collinear triple, reported by the scene check
  const Edge& EB = scene.objects[B].shape.edges[e];
  const int sa = plane_side(A, n, pv, 1, v);
  const int sb = plane_side(B, n, pv, 2, EB.v0, EB.v1);
  // plane(v, e) does not support both: no event of the shadows' labels (the image of v crosses the
  // image of e inside A's image or B's). Except at a contact vertex of A (on another object that A
  // touches, touching scenes only): there the union of the two may be tangent where A alone is not
  // (a box's corner on the edge of the box above it leaves a gap beside the corner), so the fan is
  // walked and each piece decided by its own lines (tangency at v, freeness by the blocking rule),
  // with cuts where a line of the fan crosses a face plane at v (the tangency at v changes there).
  const bool contact_fan = sa == 2 && sb != 2 && sb != 0 && !contact_vertices.empty() && contact_vertices[A][v];
  if ((sa == 2 || sb == 2) && !contact_fan) return;
  if (!contact_fan && (sa == 0 || sb == 0)) {
    // Only after an exact zero: generic scenes never get here.
    degenerate("ev-plane-through-vertex", fs, "plane(v, e) contains another vertex of its objects",
               ev_plane_candidate(A, B, n, pv, fs));
    return;
  }
  // Events: the lines of the fan that meet an edge of a third object.
  struct Event {
    Rational tau;
    Feature edge;
    bool face_plane = false;  // contact_fan: a line of the fan in a face plane at v (no node there)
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
  // The objects whose boxes may meet the plane (increasing; the others certainly miss it).
  std::vector<int> near;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    object_tree.collect([&](const Box3d& b) { return plane_may_meet_box(in, ip, b); }, near);
  }
  for (int C : near) {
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
  if (contact_fan)
    for (int f : g[A].vertex_faces[v]) {
      // N . (e0 + tau u - v) = 0
      const V3<Rational>& N = g[A].face_normals[f];
      const Rational nu = detail::dot(N, u);
      if (nu == 0) continue;
      const Rational tau = -detail::dot(N, detail::sub(e0, pv)) / nu;
      if (tau > 0 && tau < 1) events.push_back({tau, {A, true, v}, true});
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
    if (events[i - 1].face_plane) return -1;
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
    // The sample line of the piece. A sample whose line lies in a face plane at v or at e (a tangency
    // exactly 0: finitely many tau in the piece, e.g. the middle of a light edge when a flat occluder's
    // plane passes through it) says nothing about its neighbours: sample again nearer cuts[i].
    // Generic scenes take one sample, as before.
    Rational lo = cuts[i], hi = cuts[i + 1], tau;
    V3<Rational> q, d;
    bool valid = false;
    for (int tries = 0;; ++tries) {
      tau = simple_between(lo, hi);
      q = detail::add(e0, detail::scale(u, tau));
      d = detail::sub(q, pv);
      bool zero_tangency = false;
      valid = interval_then_exact([&](auto nt) {
        using NT = decltype(nt);
        const V3<NT>& p = vert<NT>(A, v);
        const auto& [f0, fu] = edge_of<NT>(B, e);
        const V3<NT> qq = detail::add(f0, detail::scale(fu, as<NT>(tau)));
        const V3<NT> dd = detail::sub(qq, p);
        const int tv = detail::vertex_tangency(g, A, v, dd);
        if (tv >= 0) {
          zero_tangency = tv == 0;  // a certain 0 (an interval [0, 0]) or an exact one
          return false;
        }
        const int te = detail::edge_tangency(scene, g, B, e, dd);
        if (te >= 0) {
          zero_tangency = te == 0;
          return false;
        }
        return free_span(std::vector<Contact_point<NT>>{{A, true, v, p}, {B, false, e, qq}}, dd);
      });
      if (!zero_tangency) break;
      if (tries == 16) {
        degenerate("ev-sample-in-face-plane", fs, "every sample line of an ev piece lies in a face plane");
        break;
      }
      hi = tau;
    }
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

}  // namespace penumbra::detail
