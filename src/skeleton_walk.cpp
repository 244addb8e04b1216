// skeleton_walk.cpp -- the eee walk (product algorithm: from the vee nodes along the tritangent families,
// through joints and eeee nodes, on several threads), the enumeration of every family (reference
// algorithm), and the chaining of pieces through their joints into arcs.
// Members of Builder (skeleton_builder.h).
#include "skeleton_builder.h"

#include "parallel.h"

#include <algorithm>
#include <memory>
#include <tuple>

namespace penumbra::detail {

void Builder::continuations(std::size_t first, std::vector<std::array<std::pair<int, int>, 3>>& next) const {
  for (std::size_t i = first; i < pieces.size(); ++i)
    for (int side = 0; side < 2; ++side) {
      const auto [slot, other] = pieces[i].joint_next[side];
      if (slot < 0) continue;
      std::array<std::pair<int, int>, 3> t;
      for (int j = 0; j < 3; ++j) t[j] = {pieces[i].F.obj[j], j == slot ? other : pieces[i].F.edge[j]};
      next.push_back(t);
    }
}

void Builder::triples_of_eeee(const Skeleton_node& n, std::vector<std::array<std::pair<int, int>, 3>>& next) {
  for (int drop = 0; drop < 4; ++drop) {
    std::array<std::pair<int, int>, 3> t;
    int j = 0;
    for (int i = 0; i < 4; ++i)
      if (i != drop) t[j++] = {n.features[i].object, n.features[i].index};
    next.push_back(t);
  }
}

void Builder::eee_walk(int nthreads) {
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
  start.insert(start.end(), degenerate_starts.begin(), degenerate_starts.end());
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
    parallel_for_workers(nthreads, round.size(), [&](int t, std::size_t i) {
      Builder& b = *workers[t];
      const auto& k = round[i];
      const std::size_t before = b.pieces.size();
      b.new_eeee.clear();
      b.eee_triple(k[0], k[1], k[2], k[3], k[4], k[5]);
      b.continuations(before, next[t]);
      if (!b.new_eeee.empty()) {
        std::lock_guard<std::mutex> lock(reg.m);
        for (int id : b.new_eeee) triples_of_eeee(reg.nodes[id - reg.base], next[t]);
      }
    });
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

void Builder::eee_arcs() {
  const int k = static_cast<int>(scene.objects.size());
  for (int A = 0; A < k; ++A)
    for (int B = A + 1; B < k; ++B)
      for (int C = B + 1; C < k; ++C)
        for (int e1 = 0; e1 < static_cast<int>(g[A].edges.size()); ++e1)
          for (int e2 = 0; e2 < static_cast<int>(g[B].edges.size()); ++e2)
            for (int e3 = 0; e3 < static_cast<int>(g[C].edges.size()); ++e3) eee_triple(A, e1, B, e2, C, e3);
  chain_pieces();
}

bool Builder::continuation_declined(int i, int side) const {
  const auto [slot, other] = pieces[i].joint_next[side];
  if (!shadows || slot < 0) return false;
  std::array<std::pair<int, int>, 3> t;
  for (int j = 0; j < 3; ++j) t[j] = {pieces[i].F.obj[j], j == slot ? other : pieces[i].F.edge[j]};
  std::sort(t.begin(), t.end());
  return declined.count({t[0].first, t[0].second, t[1].first, t[1].second, t[2].first, t[2].second}) > 0;
}

void Builder::chain_pieces() {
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

}  // namespace penumbra::detail
