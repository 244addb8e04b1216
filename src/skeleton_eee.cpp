// skeleton_eee.cpp -- eee families: the transversals of three edge lines, parametrised by t on the first
// edge; their cuts (contacts at edge ends, joints, meets with fourth edges), sorted exactly, and the
// valid stretches between them (pieces, chained into arcs by skeleton_walk.cpp).
// Members of Builder (skeleton_builder.h).
#include "skeleton_builder.h"

#include "penumbra/error.h"

#include <algorithm>

namespace penumbra::detail {

Builder::Family Builder::make_family(int A, int e1, int B, int e2, int C, int e3) {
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
  F.isn[0] = to_interval(F.sn0), F.isn[1] = to_interval(F.sn1), F.isd[0] = to_interval(F.sd0), F.isd[1] = to_interval(F.sd1);
  F.irn[0] = to_interval(F.rn0), F.irn[1] = to_interval(F.rn1), F.ird[0] = to_interval(F.rd0), F.ird[1] = to_interval(F.rd1);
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

bool Builder::family_line(const Family& F, const Rational& t, V3<Rational>& P, V3<Rational>& d, Rational& s, Rational& r) {
  const Rational sd = F.sd0 + F.sd1 * t, rd = F.rd0 + F.rd1 * t;
  if (sd == 0 || rd == 0) return false;
  s = (F.sn0 + F.sn1 * t) / sd;
  r = (F.rn0 + F.rn1 * t) / rd;
  P = detail::add(F.a[0], detail::scale(F.u[0], t));
  d = detail::sub(detail::add(F.a[2], detail::scale(F.u[2], r)), P);
  return !detail::is_zero(d);
}

bool Builder::family_valid(const Family& F, const Rational& t, V3<Rational>* P_out, V3<Rational>* d_out,
                  std::vector<int>* order) {
  if (t <= 0 || t >= 1) return false;
  if (!P_out && !d_out)
    if (const std::optional<bool> certain = family_valid_interval(F, t, order)) return *certain;
  V3<Rational> P, d;
  Rational s, r;
  if (!family_line(F, t, P, d, s, r)) return false;
  if (s <= 0 || s >= 1 || r <= 0 || r >= 1) return false;
  for (int i = 0; i < 3; ++i)
    if (detail::edge_tangency(scene, g, F.obj[i], F.edge[i], d) > (in_coplanar_orders ? 0 : -1)) return false;
  const std::vector<Contact_point<Rational>> c{{F.obj[0], false, F.edge[0], P},
                                               {F.obj[1], false, F.edge[1], detail::add(F.a[1], detail::scale(F.u[1], s))},
                                               {F.obj[2], false, F.edge[2], detail::add(F.a[2], detail::scale(F.u[2], r))}};
  if (!free_span(c, d, order)) return false;
  if (P_out) *P_out = P;
  if (d_out) *d_out = d;
  return true;
}

void Builder::moebius_cuts(const Rational& n0, const Rational& n1, const Rational& d0, const Rational& d1,
                  std::vector<Rational>& cuts) {
  if (n1 != 0) cuts.push_back(-n0 / n1);                         // value 0
  if (n1 - d1 != 0) cuts.push_back((d0 - n0) / (n1 - d1));       // value 1
  if (d1 != 0) cuts.push_back(-d0 / d1);                         // pole
}

Rational Builder::simple_between(const Rational& lo, const Rational& hi) {
  // A closed sub-interval well inside (lo, hi), then its simplest rational.
  const Rational w = (hi - lo) / 4;
  return simplest_rational(lo + w, hi - w);
}

Rational Builder::between(const Root& lo, const Root& hi) {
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
  throw Error(Error_kind::internal, "between: no rational found");
}

std::string Builder::joint_key(const Family& F, int slot, int face, int other_edge) {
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

bool Builder::family_line_root(const Family& F, const Root& t, V3<Root>& P, V3<Root>& d) {
  const Root rd = Root(F.rd0) + Root(F.rd1) * t;
  if (CGAL::is_zero(rd)) return false;
  const Root r = (Root(F.rn0) + Root(F.rn1) * t) / rd;
  P = detail::add(detail::lift<Root>(F.a[0]), detail::scale(detail::lift<Root>(F.u[0]), t));
  d = detail::sub(detail::add(detail::lift<Root>(F.a[2]), detail::scale(detail::lift<Root>(F.u[2]), r)), P);
  return !detail::is_zero(d);
}

bool Builder::triple_admissible(const Family& F) {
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
    for (const Rational& m : probes)
      if (contacts_in_edges(F, m)) return true;
  }
  return false;
}

bool Builder::contacts_outside_edges(const Family& F, const Rational& t) const {
  return filtered(
      [&]() -> bool {
        const Interval T = to_interval(t);
        const Interval sd = F.isd[0] + F.isd[1] * T, rd = F.ird[0] + F.ird[1] * T;
        if (!(sd.inf() > 0 || sd.sup() < 0) || !(rd.inf() > 0 || rd.sup() < 0)) return false;
        const Interval s = (F.isn[0] + F.isn[1] * T) / sd, r = (F.irn[0] + F.irn[1] * T) / rd;
        if (!(s.sup() <= 0 || s.inf() >= 1 || r.sup() <= 0 || r.inf() >= 1)) return false;
        for (int k = 0; k < 3; ++k) {
          const Interval dk = F.ia[2][k] + F.iu[2][k] * r - (F.ia[0][k] + F.iu[0][k] * T);
          if (dk.inf() > 0 || dk.sup() < 0) return true;  // family_line succeeds
        }
        return false;
      },
      [] { return false; });
}

bool Builder::contacts_in_edges(const Family& F, const Rational& t) {
  const std::optional<bool> certain = filtered(
      [&]() -> std::optional<bool> {
        const Interval T = to_interval(t);
        const Interval sd = F.isd[0] + F.isd[1] * T, rd = F.ird[0] + F.ird[1] * T;
        if (!(sd.inf() > 0 || sd.sup() < 0) || !(rd.inf() > 0 || rd.sup() < 0)) return std::nullopt;
        const Interval s = (F.isn[0] + F.isn[1] * T) / sd, r = (F.irn[0] + F.irn[1] * T) / rd;
        // Certainly outside: family_line fails, or gives s or r outside [0, 1].
        if (s.sup() < 0 || s.inf() > 1 || r.sup() < 0 || r.inf() > 1) return false;
        if (!(s.inf() >= 0 && s.sup() <= 1 && r.inf() >= 0 && r.sup() <= 1)) return std::nullopt;
        // Certainly inside: family_line succeeds when d = a3 + r u3 - P(t) is certainly not zero.
        for (int k = 0; k < 3; ++k) {
          const Interval dk = F.ia[2][k] + F.iu[2][k] * r - (F.ia[0][k] + F.iu[0][k] * T);
          if (dk.inf() > 0 || dk.sup() < 0) return true;
        }
        return std::nullopt;
      },
      [] { return std::optional<bool>(); });
  if (certain) return *certain;
  V3<Rational> P, d;
  Rational s, r;
  return family_line(F, t, P, d, s, r) && s >= 0 && s <= 1 && r >= 0 && r <= 1;
}

void Builder::eee_triple(int A, int e1, int B, int e2, int C, int e3) {
  if (!in_coplanar_orders && eee_coplanar_orders(A, e1, B, e2, C, e3)) return;
  // 1. Quick admissibility tests (all contacts inside their edges somewhere).
  if (!triple_maybe(A, e1, B, e2, C, e3)) return;
  if (!triple_wanted(A, e1, B, e2, C, e3)) {
    decline(A, e1, B, e2, C, e3);
    return;
  }
  Family F = make_family(A, e1, B, e2, C, e3);
  if (!triple_admissible(F)) return;
  const std::vector<Feature> fs{{A, false, e1}, {B, false, e2}, {C, false, e3}};
  // 2. All cuts in [0, 1].
  std::vector<Cut> cuts = end_cuts(F);
  joint_cuts(F, cuts, fs);
  // Shadows scope: a family of three occluders is used only through type 3 (window) arcs.
  if (shadows && !shadows->light[A] && !shadows->light[B] && !shadows->light[C] && !may_be_window(F, cuts, fs)) {
    decline(A, e1, B, e2, C, e3);
    return;
  }
  // Meets with every other edge: q(t) = 0 as for eeee nodes.
  const Family_sweep sweep = family_sweep(F);
  // The objects whose boxes may meet a line of the family (increasing; every object when the
  // sweep is unknown), then their spheres.
  std::vector<int> near;
  if (sweep.known) {
    CGAL::Protect_FPU_rounding<true> guard;
    object_tree.collect(
        [&](const Box3d& b) {
          for (int i = 0; i < kParts; ++i)
            if (line_may_meet_box(sweep.P[i], sweep.D[i], b)) return true;
          return false;
        },
        near);
  } else {
    for (int X = 0; X < static_cast<int>(scene.objects.size()); ++X) near.push_back(X);
  }
  const Stretches adm = admissible_stretches(F);
  for (int X : near) {
    if (X == A || X == B || X == C || !sphere_meets_family_maybe(X, sweep)) continue;
    for (int ex = 0; ex < static_cast<int>(g[X].edges.size()); ++ex)
      if (meet_maybe(F, X, ex, adm)) {
        if (!F.meet_ready) {
          F.meet.set(F.a, F.u);
          F.meet_ready = true;
        }
        meet_cuts(F, X, ex, cuts, fs, adm);
      }
  }
  drop_inadmissible_cuts(adm, cuts);
  std::sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.t < b.t; });
  // 3. Walk the intervals between distinct cuts.
  family_pieces(F, cuts, fs);
}

std::vector<Builder::Cut> Builder::end_cuts(const Family& F) {
  std::vector<Cut> cuts;
  auto add_rational = [&](const Rational& t, Cut c) {
    if (t < 0 || t > 1) return;
    c.t = to_root(t);
    cuts.push_back(c);
  };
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
  return cuts;
}

void Builder::joint_cuts(const Family& F, std::vector<Cut>& cuts, const std::vector<Feature>& fs) {
  // Tangency zeros: N . D~(t) = 0, D~(t) = rd(t) (a3 - P(t)) + rn(t) u3, quadratic in t.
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
  const bool filter = filtered(
      [&] {
        const V3<Interval> iw = detail::sub(F.ia[2], F.ia[0]);
        const Interval rd0 = to_interval(F.rd0), rd1 = to_interval(F.rd1), rn0 = to_interval(F.rn0), rn1 = to_interval(F.rn1);
        for (int i = 0; i < 3; ++i) {
          iK0[i] = rd0 * iw[i] + rn0 * F.iu[2][i];
          iK1[i] = rd1 * iw[i] - rd0 * F.iu[0][i] + rn1 * F.iu[2][i];
          iK2[i] = -rd1 * F.iu[0][i];
        }
        return true;
      },
      [] { return false; });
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

Builder::Stretches Builder::admissible_stretches(const Family& F) {
  Stretches adm;
  std::vector<Rational> rc{Rational(0), Rational(1)};
  moebius_cuts(F.sn0, F.sn1, F.sd0, F.sd1, rc);
  moebius_cuts(F.rn0, F.rn1, F.rd0, F.rd1, rc);
  std::sort(rc.begin(), rc.end());
  rc.erase(std::unique(rc.begin(), rc.end()), rc.end());
  for (std::size_t i = 0; i + 1 < rc.size(); ++i) {
    if (rc[i] < 0 || rc[i + 1] > 1) continue;
    const Rational m = (rc[i] + rc[i + 1]) / 2;
    if (contacts_in_edges(F, m)) adm.push_back({to_interval(rc[i]).inf(), to_interval(rc[i + 1]).sup()});
  }
  return adm;
}

void Builder::drop_inadmissible_cuts(const Stretches& adm, std::vector<Cut>& cuts) {
  cuts.erase(std::remove_if(cuts.begin(), cuts.end(),
                            [&](const Cut& c) {
                              if (c.kind != Cut_kind::joint && c.kind != Cut_kind::meet) return false;
                              return !meets_stretches(c.t.to_interval(), adm);
                            }),
             cuts.end());
}

void Builder::family_pieces(const Family& F, const std::vector<Cut>& cuts, const std::vector<Feature>& fs) {
  std::vector<std::vector<Cut>> groups;  // cuts at the same parameter
  for (const Cut& c : cuts) {
    if (!groups.empty() && groups.back()[0].t == c.t) groups.back().push_back(c);
    else groups.push_back({c});
  }
  int open = -1;  // index of the group where the current piece starts
  Piece cur;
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
        piece_end(F, groups[gi], fs, cur, 0);
      }
    } else if (open >= 0) {
      piece_end(F, groups[gi], fs, cur, 1);
      cur.t[1] = groups[gi][0].t;
      pieces.push_back(cur);
      open = -1;
    }
  }
  if (open >= 0) {
    piece_end(F, groups.back(), fs, cur, 1);
    cur.t[1] = groups.back()[0].t;
    pieces.push_back(cur);
  }
}

void Builder::piece_end(const Family& F, const std::vector<Cut>& grp, const std::vector<Feature>& fs, Piece& cur, int side) {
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
}

void Builder::decline(int A, int e1, int B, int e2, int C, int e3) {
  std::array<std::pair<int, int>, 3> t{{{A, e1}, {B, e2}, {C, e3}}};
  std::sort(t.begin(), t.end());
  declined.insert({t[0].first, t[0].second, t[1].first, t[1].second, t[2].first, t[2].second});
}

bool Builder::may_be_window(const Family& F, std::vector<Cut> cuts, const std::vector<Feature>& fs) {
  std::sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.t < b.t; });
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    if (!(cuts[i].t < cuts[i + 1].t)) continue;
    const Rational t = between(cuts[i].t, cuts[i + 1].t);
    if (t <= 0 || t >= 1) continue;
    if (contacts_outside_edges(F, t)) continue;  // what the exact test below would conclude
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
    } catch (const Precondition_error&) {  // a degenerate configuration: keep the window
      return true;
    }
  }
  return false;
}

void Builder::add_quadratic_roots(const Rational& qa, const Rational& qb, const Rational& qc, const Cut& proto,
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

void Builder::meet_cuts(const Family& F, int X, int ex, std::vector<Cut>& cuts, const std::vector<Feature>& fs,
                        const Stretches& adm) {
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
    // A meet certainly outside every admissible stretch: drop_inadmissible_cuts would drop it.
    if (!meets_stretches(c.t.to_interval(), adm)) continue;
    // Keep only meets inside the edge segment: sigma(t) = num(t) / den(t) in [0, 1], decided by
    // signs (no division in Q(sqrt D)): sigma < 0 iff num and den have opposite signs, sigma > 1
    // iff num - den and den have the same strict sign.
    Root dn = Root(den.first) + Root(den.second) * c.t;
    CGAL::Sign sd = CGAL::sign(dn);
    Root nm = Root(num.first) + Root(num.second) * c.t;
    if (sd == CGAL::ZERO) {
      // The fourth line is parallel to the plane through P(t) and the second line (a fourth edge
      // parallel to the second, as in boxes): sigma from the plane through the third line; both
      // denominators zero means the fourth line is parallel to the family's line (no meet).
      dn = Root(L.alt_den.first) + Root(L.alt_den.second) * c.t;
      sd = CGAL::sign(dn);
      if (sd == CGAL::ZERO) continue;
      nm = Root(L.alt_num.first) + Root(L.alt_num.second) * c.t;
    }
    if (CGAL::sign(nm) * sd < 0 || CGAL::sign(nm - dn) * sd > 0) continue;
    c.root = -1;  // resolved against the node set on demand
    cuts.push_back(c);
  }
}

int Builder::joint_other_edge(const Family& F, const Cut& c) {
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
    // Interval filter: an edge certainly missed needs no exact test.
    const bool missed = filtered(
        [&]() -> bool {
          const auto si = detail::meet_parameter(iP, id, g[X].iedges[eidx].first, g[X].iedges[eidx].second);
          return si && (*si < Interval(0) || *si > Interval(1));
        },
        [] { return false; });
    if (missed) continue;
    const auto s = detail::meet_parameter(P, d, detail::lift<Root>(g[X].edges[eidx].first),
                                          detail::lift<Root>(g[X].edges[eidx].second));
    if (!s) continue;
    if (*s < Root(0) || Root(1) < *s) continue;
    if (CGAL::is_zero(*s) || *s == Root(1)) return -1;  // through a vertex of the face
    found = eidx;
  }
  return found;
}

}  // namespace penumbra::detail
