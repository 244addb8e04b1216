// skeleton_classical.cpp -- the node count of the classical visibility skeleton: face nodes FvE, FEE, FF
// per face plane (the VV, VEE, EEEE counts come from the topological skeleton).
// Members of Builder (skeleton_builder.h).
#include "skeleton_builder.h"

#include "parallel.h"

#include <algorithm>
#include <memory>

namespace penumbra::detail {

std::vector<std::vector<signed char>> Builder::face_sides(int A, int f) const {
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

template <class NT>
bool Builder::face_chord(int A, int f, const V3<NT>& p, const V3<NT>& d, NT& lo, NT& hi) const {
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

template <class NT>
int Builder::fve_status(int A, int f, int w, int B, int e, const V3<NT>& x) const {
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

template <class NT>
int Builder::fee_status(int A, int f, int B, int e1, const V3<NT>& x1, int C, int e2, const V3<NT>& x2) const {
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

int Builder::straddles(const std::vector<int>& vertices, const std::vector<signed char>& side) {
  bool pos = false, neg = false, zero = false;
  for (int v : vertices) {
    pos = pos || side[v] > 0;
    neg = neg || side[v] < 0;
    zero = zero || side[v] == 0;
  }
  if (pos && neg) return 1;
  return zero && (pos || neg) ? 2 : 0;
}

void Builder::face_nodes(int A, int f, const std::vector<std::vector<std::vector<signed char>>>& sides_of_A,
                         const std::vector<std::vector<std::vector<std::vector<signed char>>>>& all_sides, Classical_counts& cnt) {
  const std::vector<Face_crossing> cross = face_crossings(A, f, sides_of_A[f], cnt);
  fve_fee_nodes(A, f, cross, cnt);
  ff_nodes(A, f, sides_of_A[f], all_sides, cnt);
}

std::vector<Builder::Face_crossing> Builder::face_crossings(int A, int f, const std::vector<std::vector<signed char>>& side,
                                                            Classical_counts& cnt) const {
  const auto& [n, c] = g[A].halfspaces[f];
  std::vector<Face_crossing> cross;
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
  return cross;
}

void Builder::fve_fee_nodes(int A, int f, const std::vector<Face_crossing>& cross, Classical_counts& cnt) const {
  const auto& n = g[A].halfspaces[f].first;
  const Face& face = scene.objects[A].shape.faces[f];
  V3<Interval> in_face;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    in_face = to_iv(n);
  }
  // FvE: through a vertex w of the face and a crossing point.
  for (int w : face.vertices)
    for (const Face_crossing& x : cross) {
      const int st = interval_then_exact([&](auto nt) {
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
      const Face_crossing& x1 = cross[i];
      const Face_crossing& x2 = cross[j];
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
      const int st = interval_then_exact([&](auto nt) {
        using NT = decltype(nt);
        if constexpr (std::is_same<NT, Interval>::value)
          return fee_status<NT>(A, f, x1.object, x1.edge, x1.ix, x2.object, x2.edge, x2.ix);
        else
          return fee_status<NT>(A, f, x1.object, x1.edge, x1.x, x2.object, x2.edge, x2.x);
      });
      if (st == 1) ++cnt.fee;
      if (st == 2) ++cnt.degenerate;
    }
}

void Builder::ff_nodes(int A, int f, const std::vector<std::vector<signed char>>& side,
                       const std::vector<std::vector<std::vector<std::vector<signed char>>>>& all_sides, Classical_counts& cnt) const {
  const auto& [n, c] = g[A].halfspaces[f];
  const Face& face = scene.objects[A].shape.faces[f];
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
    const Builder b(scene, geo, spheres);
    for (int A = 0; A < k; ++A) {
      sides[A].resize(scene.objects[A].shape.faces.size());
      // A flat polygon's two faces share one plane: one of them stands for both.
      const int nf = scene.objects[A].shape.flat ? 1 : static_cast<int>(scene.objects[A].shape.faces.size());
      for (int f = 0; f < nf; ++f) faces.push_back({A, f});
    }
    parallel_for_workers(nthreads, faces.size(), [&](int, std::size_t i) {
      sides[faces[i].first][faces[i].second] = b.face_sides(faces[i].first, faces[i].second);
    });
  }
  std::vector<Classical_counts> part(nthreads);
  std::vector<std::unique_ptr<Builder>> builders;
  for (int t = 0; t < nthreads; ++t) builders.emplace_back(new Builder(scene, geo, spheres));
  parallel_for_workers(nthreads, faces.size(), [&](int t, std::size_t i) {
    builders[t]->face_nodes(faces[i].first, faces[i].second, sides[faces[i].first], sides, part[t]);
  });
  for (const auto& p : part) {
    cnt.fve += p.fve;
    cnt.fee += p.fee;
    cnt.ff += p.ff;
    cnt.degenerate += p.degenerate;
  }
  return cnt;
}

}  // namespace penumbra::detail
