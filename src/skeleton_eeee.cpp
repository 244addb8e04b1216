// skeleton_eeee.cpp -- eeee nodes: the (at most two) common transversals of four edge lines, by enumeration
// (reference algorithm) or on demand when an eee family meets a fourth edge (product algorithm,
// shared by the walking threads through the Eeee_registry).
// Members of Builder (skeleton_builder.h).
#include "skeleton_builder.h"

#include <algorithm>

namespace penumbra::detail {

void Builder::eeee_nodes() {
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

void Builder::eeee_candidate(const std::array<Edge_ref, 4>& E) {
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
void Builder::eeee_line(const std::array<Edge_ref, 4>& E, const std::vector<Feature>& fs, const FT& t, int root) {
  if (t < 0 || t > 1) return;
  const Interval it(CGAL::to_interval(t));
  if (!eeee_line_maybe(E, it)) return;
  // Proven a generic node in intervals: only the exact line and contacts are left to compute.
  std::vector<int> order;
  const bool certain = eeee_line_certain(E, it, order);
  const V3<FT> aa = detail::lift<FT>(g[E[0].object].edges[E[0].edge].first);
  const V3<FT> ua = detail::lift<FT>(g[E[0].object].edges[E[0].edge].second);
  const V3<FT> P = detail::add(aa, detail::scale(ua, t));
  // The point on the fourth line in the plane through P and the second line.
  const V3<FT> ab = detail::lift<FT>(g[E[1].object].edges[E[1].edge].first);
  const V3<FT> ub = detail::lift<FT>(g[E[1].object].edges[E[1].edge].second);
  const V3<FT> ad = detail::lift<FT>(g[E[3].object].edges[E[3].edge].first);
  const V3<FT> ud = detail::lift<FT>(g[E[3].object].edges[E[3].edge].second);
  V3<FT> nb = detail::cross(ub, detail::sub(ab, P));
  FT dn = detail::dot(nb, ud);
  if (CGAL::is_zero(dn)) {
    // The fourth line is parallel to the plane through P and the second line (a fourth edge
    // parallel to the second, as in boxes): its point from the plane through P and the third
    // line; parallel to that one too, it is parallel to the line (no meet).
    const V3<FT> ac = detail::lift<FT>(g[E[2].object].edges[E[2].edge].first);
    const V3<FT> uc = detail::lift<FT>(g[E[2].object].edges[E[2].edge].second);
    nb = detail::cross(uc, detail::sub(ac, P));
    dn = detail::dot(nb, ud);
    if (CGAL::is_zero(dn)) return;  // meets the fourth line at infinity
  }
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
    const int tg = certain ? -1 : detail::edge_tangency(scene, g, E[i].object, E[i].edge, d);
    if (tg > 0) return;
    tang.push_back(tg);
    c.push_back({E[i].object, false, E[i].edge, detail::add(a, detail::scale(u, *s))});
  }
  if (!certain && !free_span(c, d, &order)) return;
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

template <class FT>
void Builder::record_eeee_params(const std::vector<Feature>& fs, const std::array<Edge_ref, 4>& E, const std::vector<Contact_point<FT>>& c) {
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

int Builder::find_eeee(const Family& F, const Cut& c) {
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
        Builder local(*this, Same_scene{});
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

}  // namespace penumbra::detail
