// skeleton_filters.cpp -- the interval and bounding-sphere filters of the skeleton builder, and the shadows-scope cuts
// (which triples, vee nodes and object pairs step 2 can use), and the box tests of the spatial
// culling (object boxes against segments, lines and planes; the cones of directions of the
// objects seen from a vertex). Every filter answers "false" only when the candidate certainly
// fails; "true" means "maybe" and the exact test decides.
// Members of Builder (skeleton_builder.h).
#include "skeleton_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace penumbra::detail {

Box3d object_box(const Object_geometry& o) {
  Box3d b;
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = std::numeric_limits<double>::infinity();
    b.hi[k] = -std::numeric_limits<double>::infinity();
  }
  for (const auto& v : o.ivertices)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], v[k].inf());
      b.hi[k] = std::max(b.hi[k], v[k].sup());
    }
  return b;
}

bool segment_may_meet_box(const V3<Interval>& a, const V3<Interval>& u, const Box3d& b) {
  // For every real a', u' in the enclosures, the t where coordinate k of a' + t u' lies in
  // [lo, hi] form an interval inside [enter.inf, leave.sup]; a component of u that may vanish
  // only contributes the test of the segment's coordinate range.
  double t0 = 0, t1 = 1;
  for (int k = 0; k < 3; ++k) {
    const Interval& ak = a[k];
    const Interval& uk = u[k];
    if (uk.inf() > 0 || uk.sup() < 0) {
      const Interval ta = (Interval(b.lo[k]) - ak) / uk, tb = (Interval(b.hi[k]) - ak) / uk;
      const bool up = uk.inf() > 0;
      t0 = std::max(t0, (up ? ta : tb).inf());
      t1 = std::min(t1, (up ? tb : ta).sup());
    } else {
      const Interval r = ak + uk * Interval(0, 1);
      if (r.sup() < b.lo[k] || r.inf() > b.hi[k]) return false;
    }
    if (t1 < t0) return false;
  }
  return true;
}

bool line_may_meet_box(const V3<Interval>& p, const V3<Interval>& d, const Box3d& b) {
  double s0 = -std::numeric_limits<double>::infinity(), s1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Interval& dk = d[k];
    if (!(dk.inf() > 0 || dk.sup() < 0)) continue;  // may be parallel to the slab: no bound on s
    const Interval sa = (Interval(b.lo[k]) - p[k]) / dk, sb = (Interval(b.hi[k]) - p[k]) / dk;
    const bool up = dk.inf() > 0;
    s0 = std::max(s0, (up ? sa : sb).inf());
    s1 = std::min(s1, (up ? sb : sa).sup());
    if (s1 < s0) return false;
  }
  return true;
}

bool plane_may_meet_box(const V3<Interval>& n, const V3<Interval>& p, const Box3d& b) {
  Interval h(0);
  for (int k = 0; k < 3; ++k) h += n[k] * (Interval(b.lo[k], b.hi[k]) - p[k]);
  return !(h.inf() > 0 || h.sup() < 0);
}

void cone_boxes(const V3<Interval>& p, const Sphere& s, std::vector<Box2>& out) {
  // For any centre c' in the enclosure s.c (the sphere of radius sqrt(s.r2) about c' holds the
  // object), the lines through p meeting it have unit directions within the chord
  // rho' = sqrt(2 - 2 cos alpha') of +-w' (w' = (c' - p) / |c' - p|, sin^2 alpha' = r2 / |c' - p|^2);
  // the canonical direction v (v_z >= 0) is within rho' of w' (possible only if w'_z + rho' >= 0)
  // or of -w' (only if w'_z - rho' <= 0), so (v_x, v_y) lies in the box of (w'_x, w'_y) or of
  // -(w'_x, w'_y) grown by rho'. Intervals enclose w' and rho' for every c'.
  const V3<Interval> w = detail::sub(s.c, p);
  const Interval lw = detail::dot(w, w);
  if (lw.inf() > 0) {
    const Interval s2 = s.r2 / lw;
    if (s2.sup() < 1) {
      const Interval len = CGAL::sqrt(lw);
      const Interval wx = w[0] / len, wy = w[1] / len, wz = w[2] / len;
      const Interval rho2 = Interval(2) - Interval(2) * CGAL::sqrt(Interval(1) - s2);
      const double rho = CGAL::sqrt(rho2).sup();
      if (std::isfinite(rho)) {
        const Interval grow(-rho, rho);
        if ((wz + Interval(rho)).sup() >= 0) {
          const Interval x = wx + grow, y = wy + grow;
          out.push_back({x.inf(), x.sup(), y.inf(), y.sup()});
        }
        if ((wz - Interval(rho)).inf() <= 0) {
          const Interval x = grow - wx, y = grow - wy;
          out.push_back({x.inf(), x.sup(), y.inf(), y.sup()});
        }
        return;
      }
    }
  }
  out.push_back({-2, 2, -2, 2});  // every line through p
}

bool Builder::triple_wanted(int A, int e1, int B, int e2, int C, int e3) const {
  if (!shadows || shadows->light[A] || shadows->light[B] || shadows->light[C]) return true;
  const std::pair<int, int> f[3] = {{A, e1}, {B, e2}, {C, e3}};
  for (int far = 0; far < 3; ++far)
    for (int near = 0; near < 3; ++near)
      if (far != near && pair_may_reach(f[far], f[near])) return true;
  return false;
}

bool Builder::pair_may_reach(std::pair<int, int> far, std::pair<int, int> near) const {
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

bool Builder::vee_wanted(int A, int v, int B, int e1, int C, int e2) const {
  if (!shadows || shadows->light[A] || shadows->light[B] || shadows->light[C]) return true;
  const Polytope& P = scene.objects[A].shape;
  for (int e = 0; e < static_cast<int>(P.edges.size()); ++e)
    if ((P.edges[e].v0 == v || P.edges[e].v1 == v) && triple_wanted(A, e, B, e1, C, e2)) return true;
  return false;
}

bool Builder::objects_wanted(int A, int B, int C) const {
  if (!shadows || shadows->light[A] || shadows->light[B] || shadows->light[C]) return true;
  const std::size_t k = scene.objects.size();
  const int o[3] = {A, B, C};
  for (int far = 0; far < 3; ++far)
    for (int near = 0; near < 3; ++near)
      if (far != near && shadows->objects_may_reach[o[far] * k + o[near]]) return true;
  return false;
}

bool Builder::sphere_meets_plane_maybe(int o, const V3<Rational>& n, const V3<Rational>& p) const {
  return maybe([&]() -> bool {
    const V3<Interval> in = to_iv(n);
    const Interval h = detail::dot(in, detail::sub(spheres[o].c, to_iv(p)));
    return !(h * h > spheres[o].r2 * detail::dot(in, in));
  });
}

bool Builder::vee_maybe(int A, int v, int B, int e1, int C, int e2) const {
  return maybe([&]() -> bool {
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
  });
}

unsigned Builder::moebius_parts(const I3 a[3], const I3 u[3]) {
  return filtered(
      [&] {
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
      },
      [] { return (1u << kParts) - 1; });
}

bool Builder::family_maybe(const I3 a[3], const I3 u[3], const Interval* quad /* 3 coefficients or null */) {
  const unsigned parts = moebius_parts(a, u);
  if (!quad || !parts) return parts != 0;
  CGAL::Protect_FPU_rounding<true> guard;
  return quadratic_maybe_on(parts, quad);
}

bool Builder::triple_maybe(int A, int e1, int B, int e2, int C, int e3) {
  const I3 a[3] = {g[A].iedges[e1].first, g[B].iedges[e2].first, g[C].iedges[e3].first};
  const I3 u[3] = {g[A].iedges[e1].second, g[B].iedges[e2].second, g[C].iedges[e3].second};
  return family_maybe(a, u, nullptr);
}

bool Builder::quadruple_maybe(const std::array<std::pair<int, int>, 4>& E) {
  return maybe([&]() -> bool {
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
  });
}

bool Builder::eeee_line_maybe(const std::array<Edge_ref, 4>& E, const Interval& t) const {
  return maybe([&]() -> bool {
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
  });
}

bool Builder::eeee_line_certain(const std::array<Edge_ref, 4>& E, const Interval& t, std::vector<int>& order) const {
  return filtered(
      [&]() -> bool {
        const auto& [aa, ua] = g[E[0].object].iedges[E[0].edge];
        const auto& [ab, ub] = g[E[1].object].iedges[E[1].edge];
        const auto& [ad, ud] = g[E[3].object].iedges[E[3].edge];
        const V3<Interval> P = detail::add(aa, detail::scale(ua, t));
        const V3<Interval> nb = detail::cross(ub, detail::sub(ab, P));
        const Interval dn = detail::dot(nb, ud);
        if (!(dn.inf() > 0 || dn.sup() < 0)) return false;
        const Interval sigma = detail::dot(nb, detail::sub(P, ad)) / dn;
        const V3<Interval> d = detail::sub(detail::add(ad, detail::scale(ud, sigma)), P);
        bool nonzero = false;
        for (int k = 0; k < 3; ++k) nonzero = nonzero || d[k].inf() > 0 || d[k].sup() < 0;
        if (!nonzero) return false;
        std::vector<Contact_point<Interval>> c;
        for (int i = 0; i < 4; ++i) {
          const auto& [a, u] = g[E[i].object].iedges[E[i].edge];
          const auto s = detail::meet_parameter(P, d, a, u);
          if (!s || !(s->inf() > 0 && s->sup() < 1)) return false;
          if (detail::edge_tangency(scene, g, E[i].object, E[i].edge, d) >= 0) return false;
          c.push_back({E[i].object, false, E[i].edge, detail::add(a, detail::scale(u, *s))});
        }
        return free_span(c, d, &order);
      },
      [] { return false; });
}

bool Builder::event_maybe(const V3<Interval>& n, const V3<Interval>& pv, const std::pair<V3<Interval>, V3<Interval>>& edge,
                        const V3<Interval>& e0, const V3<Interval>& eu) {
  return maybe([&]() -> bool {
    const Interval nu = detail::dot(n, edge.second);
    if (CGAL::is_zero(nu)) return true;
    const Interval sC = detail::dot(n, detail::sub(pv, edge.first)) / nu;
    if (sC < Interval(0) || sC > Interval(1)) return false;
    const V3<Interval> X = detail::add(edge.first, detail::scale(edge.second, sC));
    const auto tau = detail::meet_parameter(pv, detail::sub(X, pv), e0, eu);
    if (!tau) return true;
    return !(*tau < Interval(0) || *tau > Interval(1));
  });
}

std::optional<bool> Builder::family_valid_interval(const Family& F, const Rational& t, std::vector<int>* order) const {
  const Interval it = to_interval(t);
  return filtered([&]() -> std::optional<bool> {
    auto mob = [&](const Interval n[2], const Interval d[2]) { return (n[0] + n[1] * it) / (d[0] + d[1] * it); };
    const Interval si = mob(F.isn, F.isd), ri = mob(F.irn, F.ird);
    if (si <= Interval(0) || si >= Interval(1) || ri <= Interval(0) || ri >= Interval(1)) return false;
    const auto& e1 = g[F.obj[0]].iedges[F.edge[0]];
    const auto& e2 = g[F.obj[1]].iedges[F.edge[1]];
    const auto& e3 = g[F.obj[2]].iedges[F.edge[2]];
    const V3<Interval> P = detail::add(e1.first, detail::scale(e1.second, it));
    const V3<Interval> Q2 = detail::add(e2.first, detail::scale(e2.second, si));
    const V3<Interval> Q3 = detail::add(e3.first, detail::scale(e3.second, ri));
    const V3<Interval> d = detail::sub(Q3, P);
    for (int i = 0; i < 3; ++i)
      if (detail::edge_tangency(scene, g, F.obj[i], F.edge[i], d) > (in_coplanar_orders ? 0 : -1)) return false;
    return free_span(std::vector<Contact_point<Interval>>{{F.obj[0], false, F.edge[0], P}, {F.obj[1], false, F.edge[1], Q2},
                                                         {F.obj[2], false, F.edge[2], Q3}},
                     d, order);
  }, [] { return std::optional<bool>(); });
}

Builder::Family_sweep Builder::family_sweep(const Family& F) {
  Family_sweep w;
  filtered(
      [&] {
        const V3<Interval> a1 = to_iv(F.a[0]), u1 = to_iv(F.u[0]), a3 = to_iv(F.a[2]), u3 = to_iv(F.u[2]);
        const Interval rn0 = to_interval(F.rn0), rn1 = to_interval(F.rn1), rd0 = to_interval(F.rd0), rd1 = to_interval(F.rd1);
        for (int i = 0; i < kParts; ++i) {
          const Interval T(static_cast<double>(i) / kParts, static_cast<double>(i + 1) / kParts);
          w.P[i] = detail::add(a1, detail::scale(u1, T));
          w.D[i] = detail::add(detail::scale(detail::sub(a3, w.P[i]), rd0 + rd1 * T), detail::scale(u3, rn0 + rn1 * T));
          w.DD[i] = detail::dot(w.D[i], w.D[i]);
          if (w.DD[i].inf() <= 0) return;
        }
        w.known = true;
      },
      [] {});
  return w;
}

bool Builder::sphere_meets_family_maybe(int X, const Family_sweep& w) const {
  if (!w.known) return true;
  return maybe([&]() -> bool {
    for (int i = 0; i < kParts; ++i) {
      const V3<Interval> x = detail::cross(detail::sub(spheres[X].c, w.P[i]), w.D[i]);
      if (!(detail::dot(x, x) > spheres[X].r2 * w.DD[i])) return true;
    }
    return false;
  });
}

bool Builder::meet_maybe(const Family& F, int X, int ex, const Stretches& adm) {
  return maybe([&]() -> bool {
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
      // t encloses the root: missing every admissible stretch, its cut would be dropped.
      if (!meets_stretches({t.inf(), t.sup()}, adm)) continue;
      const Interval dn = den.first + den.second * t;
      if (dn.inf() <= 0 && dn.sup() >= 0) return true;
      const Interval sigma = (num.first + num.second * t) / dn;
      if (sigma.sup() < 0 || sigma.inf() > 1) continue;
      return true;
    }
    return false;
  });
}

bool Builder::cones_overlap_maybe(const V3<Interval>& ip, int B, int C) const {
  return maybe([&]() -> bool {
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
  });
}

bool Builder::supports_maybe(int A, int v, const V3<Interval>& n) const {
  return maybe([&]() -> bool {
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
  });
}

void Builder::plane_sides(const V3<Interval>& ip, const std::vector<V3<Interval>>& normals, int C, const std::vector<int>& verts,
                 const std::vector<std::pair<int, int>>& ends, std::vector<signed char>& out) const {
  out.assign(normals.size() * ends.size(), 1);
  thread_local std::vector<signed char> side;  // +1, -1, 0 unsure
  side.resize(verts.size());
  thread_local std::vector<V3<Interval>> rel;
  rel.resize(verts.size());
  CGAL::Protect_FPU_rounding<true> guard;
  for (std::size_t w = 0; w < verts.size(); ++w) rel[w] = detail::sub(g[C].ivertices[verts[w]], ip);
  // C's bounding sphere certainly on one side of a plane: every vertex of C strictly on that
  // side, so every edge misses the plane (the vertex test would answer 0 or "unsure" for each;
  // an unsure edge only goes on to exact tests that reject it: its line through v in both planes
  // meets e2's line outside the edge).
  const V3<Interval> cs = detail::sub(spheres[C].c, ip);
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const V3<Interval>& n = normals[i];
    const Interval h = detail::dot(n, cs);
    if (CGAL::square(h).inf() > (spheres[C].r2 * detail::dot(n, n)).sup()) {
      std::fill(out.begin() + i * ends.size(), out.begin() + (i + 1) * ends.size(), 0);
      continue;
    }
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

}  // namespace penumbra::detail
