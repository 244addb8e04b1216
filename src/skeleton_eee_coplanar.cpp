// skeleton_eee_coplanar.cpp -- eee triples with two coplanar edge lines (parallel, or meeting in a
// point X): a configuration of scenes not in general position (boxes with parallel edges in one
// plane, two occluders' edges above one another: tests/data/joint_umbra.json).
//
// The transversals of lines l1, l2 coplanar in a plane H and a third line l3 (not in H) are two
// one-parameter families: (i) the lines of H through Y = l3 ∩ H (a fan in H; empty when l3 is
// parallel to H), and (ii) the lines through X = l1 ∩ l2 meeting l3 (a fan in plane(X, l3); empty
// when l1 and l2 are parallel: X at infinity). The family of make_family, parametrised by t on
// its first edge, with its contacts s on the second edge (in the plane through P(t) and the third
// line) and r on the third (in the plane through P(t) and the second), is
//   (i)  when the pair comes first, (l1, l2, l3): s(t) = the meet of P(t)Y with l2, r(t) = Y;
//   (ii) when the pair comes last, (l3, l1, l2): s(t) = r(t) = X;
// and is identically undefined (the denominator r_d vanishes for every t) in the remaining order
// (l3 first and the pair... in the order (x, l1, l2) with the pair parallel), or covers only part of
// the two families in the sorted order the walk uses. So such a triple is walked in the orders (i)
// and (ii), each by the ordinary eee_triple (cuts, joints, pieces, degenerate end nodes reported as
// such); the arcs' germs are degenerate there and their traces go to every arrangement.
// Generic scenes: one interval determinant per pair of edge lines, certainly non-zero.
// Members of Builder (skeleton_builder.h).
#include "skeleton_builder.h"

#include <algorithm>

namespace penumbra::detail {

namespace {

// Whether edge lines i and j (point a, direction u) are coplanar: det[u_i, u_j, a_j - a_i] = 0.
// Decided on intervals when certainly non-zero.
bool coplanar_lines(const V3<Interval>& ia, const V3<Interval>& iu, const V3<Interval>& ja, const V3<Interval>& ju,
                    const V3<Rational>& a, const V3<Rational>& u, const V3<Rational>& b, const V3<Rational>& w) {
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const Interval d = det3(iu, ju, sub(ja, ia));
    if (d.inf() > 0 || d.sup() < 0) return false;
  }
  return sgn(det3(u, w, sub(b, a))) == 0;
}

}  // namespace

bool Builder::eee_coplanar_orders(int A, int e1, int B, int e2, int C, int e3) {
  const std::array<std::pair<int, int>, 3> t{{{A, e1}, {B, e2}, {C, e3}}};
  bool pair[3] = {false, false, false};  // pair[k]: the two lines other than k are coplanar
  int pairs = 0;
  for (int k = 0; k < 3; ++k) {
    const auto [X, ex] = t[(k + 1) % 3];
    const auto [Y, ey] = t[(k + 2) % 3];
    pair[k] = coplanar_lines(g[X].iedges[ex].first, g[X].iedges[ex].second, g[Y].iedges[ey].first,
                             g[Y].iedges[ey].second, g[X].edges[ex].first, g[X].edges[ex].second,
                             g[Y].edges[ey].first, g[Y].edges[ey].second);
    pairs += pair[k];
  }
  if (pairs == 0) return false;
  const std::vector<Feature> fs{{A, false, e1}, {B, false, e2}, {C, false, e3}};
  if (pairs > 1) {
    // Three pairwise coplanar lines: all in one plane, or all through one point, or parallel.
    // Their transversals are two-parameter sets; the ev_plane and vee candidates of their
    // vertices are what bounds shadows there.
    degenerate("eee-three-coplanar-pairs", fs, "the three edge lines are pairwise coplanar",
               "resolved: no eee family walked (covered by the candidates of their planes and vertices)");
    return true;
  }
  const int k = pair[0] ? 0 : pair[1] ? 1 : 2;
  const auto& third = t[k];
  const auto& l1 = t[(k + 1) % 3];
  const auto& l2 = t[(k + 2) % 3];
  const V3<Rational>& u1 = g[l1.first].edges[l1.second].second;
  const V3<Rational>& u2 = g[l2.first].edges[l2.second].second;
  const bool parallel = is_zero(cross(u1, u2));
  in_coplanar_orders = true;
  eee_triple(l1.first, l1.second, l2.first, l2.second, third.first, third.second);  // (i) the fan in H
  if (!parallel) eee_triple(third.first, third.second, l1.first, l1.second, l2.first, l2.second);  // (ii) through X
  in_coplanar_orders = false;
  degenerate("eee-coplanar-edges", fs,
             std::string("two of the three edge lines are ") + (parallel ? "parallel" : "coplanar and meet"),
             parallel ? "resolved: walked the family of lines in their plane through the third line's crossing"
                      : "resolved: walked the two families (the lines in their plane through the third line's crossing, "
                        "and the lines through their common point)");
  return true;
}

}  // namespace penumbra::detail
