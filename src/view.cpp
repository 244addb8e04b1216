// The exact classifier: its construction (per light and occluder a separating plane and the
// not-fully-lit region, from the planes through a vertex and an edge) and the classification of
// a point (classify, classify_light). What a light looks like from a point is src/light_view.cpp;
// what both share, view_detail.h.
#include "penumbra/view.h"

#include "penumbra/error.h"
#include "penumbra/separation.h"
#include "parallel.h"
#include "view_detail.h"

#include <CGAL/FPU.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace penumbra {

const char* label_name(Label l) {
  switch (l) {
    case Label::umbra: return "umbra";
    case Label::penumbra: return "penumbra";
    case Label::full: return "full";
    case Label::penumbra_full: return "penumbra/full";
  }
  return "?";
}

Label combine_labels(const std::vector<Label>& per_light) {
  bool all_umbra = true, all_fullish = true, any_boundary = false;
  for (Label l : per_light) {
    if (l != Label::umbra) all_umbra = false;
    if (l != Label::full && l != Label::penumbra_full) all_fullish = false;
    if (l == Label::penumbra_full) any_boundary = true;
  }
  if (per_light.empty()) return Label::umbra;
  if (all_umbra) return Label::umbra;
  if (all_fullish) return any_boundary ? Label::penumbra_full : Label::full;
  return Label::penumbra;
}

namespace {

using namespace view_detail;

// Sign of n.(w - v) for n = (e0 - v) x (e1 - v), filtered.
int plane_side(const Point_3& v, const Point_3& e0, const Point_3& e1, const Point_3& w,
               const std::array<Interval, 3>* iv, const std::array<Interval, 3>* ie0,
               const std::array<Interval, 3>* ie1, const std::array<Interval, 3>& iw) {
  try {
    CGAL::Protect_FPU_rounding<true> guard;
    const Interval ax = (*ie0)[0] - (*iv)[0], ay = (*ie0)[1] - (*iv)[1], az = (*ie0)[2] - (*iv)[2];
    const Interval bx = (*ie1)[0] - (*iv)[0], by = (*ie1)[1] - (*iv)[1], bz = (*ie1)[2] - (*iv)[2];
    const Interval cx = iw[0] - (*iv)[0], cy = iw[1] - (*iv)[1], cz = iw[2] - (*iv)[2];
    const Interval d = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    return sgn(d);
  } catch (const Uncertain&) {
    return static_cast<int>(CGAL::sign(CGAL::cross_product(e0 - v, e1 - v) * (w - v)));
  }
}

// Tries the plane through vertex v of `vobj` and edge (e0, e1) of `eobj`: if it weakly separates
// the light from the occluder, appends the half-plane of z = 0 on the occluder's closed side.
void try_plane(const Impl& impl, int light_object, int occ, int vobj, int vi, int eobj, int e0i, int e1i,
               const Scene& scene, std::set<std::tuple<Rational, Rational, Rational>>& out, bool& never) {
  const Polytope& V = scene.objects[vobj].shape;
  const Polytope& E = scene.objects[eobj].shape;
  const Point_3& v = V.vertices[vi];
  const Point_3& e0 = E.vertices[e0i];
  const Point_3& e1 = E.vertices[e1i];
  // (Collinear v, e0, e1 give a null normal: every side is 0 below and the plane is skipped.)
  const auto* iv = &impl.ivert[vobj][vi];
  const auto* ie0 = &impl.ivert[eobj][e0i];
  const auto* ie1 = &impl.ivert[eobj][e1i];
  // Light on one closed side, occluder on the other.
  int light_side = 0, occ_side = 0;
  // The plane's own points (v, e0, e1) are on it: no sign to compute.
  const auto on_plane = [&](int obj, int w) {
    return (obj == vobj && w == vi) || (obj == eobj && (w == e0i || w == e1i));
  };
  const auto side_of = [&](int obj, int w) {
    return on_plane(obj, w) ? 0 : plane_side(v, e0, e1, scene.objects[obj].shape.vertices[w], iv, ie0, ie1, impl.ivert[obj][w]);
  };
  // A necessary condition first, on a few vertices: the plane supports vobj at v (its neighbours
  // on one side) and eobj along the edge (the other vertices of the edge's two faces on one side).
  {
    int sv = 0, se = 0;
    const auto agree = [](int& side, int s) {
      if (s == 0) return true;
      if (side == 0) side = s;
      return s == side;
    };
    for (int w : impl.neighbours[vobj][vi])
      if (!agree(sv, side_of(vobj, w))) return;
    for (int w : {e0i, e1i})
      for (int u : impl.neighbours[eobj][w])
        if (!agree(se, side_of(eobj, u))) return;
    if (sv != 0 && se != 0 && sv == se) return;
  }
  auto scan = [&](int obj, int& side_out) -> bool {
    const Polytope& P = scene.objects[obj].shape;
    for (int w = 0; w < static_cast<int>(P.vertices.size()); ++w) {
      const int s = side_of(obj, w);
      if (s == 0) continue;
      if (side_out == 0) side_out = s;
      else if (s != side_out) return false;
    }
    return true;
  };
  if (!scan(light_object, light_side) || !scan(occ, occ_side)) return;
  if (light_side != 0 && occ_side != 0 && light_side == occ_side) return;
  if (light_side == 0 && occ_side == 0) {
    // Both flat, in one plane (impossible for solids). In a plane parallel to z = 0 (two
    // ceiling panels side by side) a segment from a point of z = 0 to the light stays below
    // that plane until its end point: the occluder never hides any of the light.
    const Vector_3 m = CGAL::cross_product(e0 - v, e1 - v);
    if (m.x() == 0 && m.y() == 0 && m.z() != 0) never = true;
    return;
  }
  // Orient: occluder negative.
  Vector_3 n = CGAL::cross_product(e0 - v, e1 - v);
  const int osign = occ_side != 0 ? occ_side : -light_side;
  if (osign > 0) n = -n;
  const Rational a = n.x(), b = n.y(), c = -(n.x() * v.x() + n.y() * v.y() + n.z() * v.z());
  if (a == 0 && b == 0) {
    if (c > 0) never = true;  // the plane z = 0 lies on the light's side
    return;
  }
  const Rational s = CGAL::abs(a) > CGAL::abs(b) ? CGAL::abs(a) : CGAL::abs(b);
  out.emplace(a / s, b / s, c / s);
}
template <class NT>
Label view_test(const Impl& impl, const Scene& scene, const Impl::Light& L, const std::vector<Candidate>& cands,
                const NT& qx, const NT& qy) {
  Frame<NT> frame;
  const std::vector<P2<NT>> P = light_image(impl, scene, L.object, qx, qy, frame);
  std::vector<std::vector<P2<NT>>> fronts;
  bool occluded = false, touching = false;
  for (const Candidate& c : cands) {
    const Impl::Pair& pr = L.pairs[c.pair];
    // Not in front: q on the light's side of the separating plane. From q on the plane itself
    // (possible only for a weak plane: the two touch) the projections meet at most in
    // boundary points: `overlap` says none or touch.
    if (c.status == Region_status::boundary && sgn(sep_value(pr, qx, qy)) > 0) continue;
    std::vector<P2<NT>> Q = image(impl, scene, pr.object, qx, qy, frame, P);
    bool counts = c.status == Region_status::inside;
    if (!counts) {
      const Overlap ov = overlap(P, Q);
      if (ov == Overlap::none) continue;
      if (ov == Overlap::touch) {
        touching = true;
        continue;
      }
      counts = true;
    }
    occluded = true;
    if (Q.size() >= 3) fronts.push_back(std::move(Q));
  }
  if (!occluded) return touching ? Label::penumbra_full : Label::full;
  return covered(P, fronts) ? Label::umbra : Label::penumbra;
}

// The exact region (clipped to a large square) to bound it with a box when it is bounded.
void bound_region(Impl::Pair& p, const Rational& M) {
  using R2 = P2<Rational>;
  std::vector<R2> poly{{-M, -M}, {M, -M}, {M, M}, {-M, M}};
  for (const Half_plane& h : p.region) {
    // Keep a x + b y + c <= 0: clip against the line through two of its points.
    R2 a, b;
    if (h.b != 0) {
      a = {0, -h.c / h.b};
      b = {1, -(h.c + h.a) / h.b};
    } else {
      a = {-h.c / h.a, 0};
      b = {-h.c / h.a, 1};
    }
    // orient(a, b, x) has the sign of -(a x + b y + c) * (sign depending on the direction).
    const R2 probe{a.x + h.a, a.y + h.b};  // a point where a x + b y + c > 0
    const int bad_side = sgn(orient(a, b, probe));
    poly = clip(poly, a, b, -bad_side);
    if (poly.empty()) break;
  }
  if (poly.empty()) {
    p.boxed = false;  // empty inside the square: the region may lie farther away
    return;
  }
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (const R2& q : poly) {
    if (CGAL::abs(q.x) == M || CGAL::abs(q.y) == M) {
      p.boxed = false;
      return;
    }
    const auto ix = CGAL::to_interval(q.x), iy = CGAL::to_interval(q.y);
    lo[0] = std::min(lo[0], ix.first);
    hi[0] = std::max(hi[0], ix.second);
    lo[1] = std::min(lo[1], iy.first);
    hi[1] = std::max(hi[1], iy.second);
  }
  p.boxed = true;
  for (int i = 0; i < 2; ++i) {
    p.lo[i] = lo[i];
    p.hi[i] = hi[i];
  }
}
}  // namespace

View_classifier::View_classifier(const Scene& scene) : scene_(scene), lights_(scene.light_indices()), impl_(new Impl) {
  const int k = static_cast<int>(scene.objects.size());
  impl_->ivert.resize(k);
  Rational extent = 1;
  for (int o = 0; o < k; ++o)
    for (const Point_3& p : scene.objects[o].shape.vertices) {
      impl_->ivert[o].push_back({to_interval(p.x()), to_interval(p.y()), to_interval(p.z())});
      for (int i = 0; i < 3; ++i) extent = std::max(extent, Rational(CGAL::abs(p[i])));
    }
  const Rational M = extent * Rational(1 << 20);
  impl_->neighbours.resize(k);
  for (int o = 0; o < k; ++o) {
    const Polytope& P = scene.objects[o].shape;
    impl_->neighbours[o].resize(P.vertices.size());
    for (const Edge& e : P.edges) {
      impl_->neighbours[o][e.v0].push_back(e.v1);
      impl_->neighbours[o][e.v1].push_back(e.v0);
    }
  }
  // Objects resting on the plane and their footprints (docs/classifier.md).
  impl_->rests.assign(k, 0);
  for (int o = 0; o < k; ++o) {
    std::vector<P2<Rational>> on;
    for (const Point_3& p : scene.objects[o].shape.vertices)
      if (CGAL::is_zero(p.z())) on.push_back({p.x(), p.y()});
    if (on.empty()) continue;
    impl_->rests[o] = 1;
    Impl::Footprint fp;
    fp.object = o;
    fp.ring = hull(std::move(on));
    fp.lo[0] = fp.lo[1] = std::numeric_limits<double>::infinity();
    fp.hi[0] = fp.hi[1] = -std::numeric_limits<double>::infinity();
    for (const P2<Rational>& p : fp.ring) {
      const auto ix = CGAL::to_interval(p.x), iy = CGAL::to_interval(p.y);
      fp.lo[0] = std::min(fp.lo[0], ix.first);
      fp.hi[0] = std::max(fp.hi[0], ix.second);
      fp.lo[1] = std::min(fp.lo[1], iy.first);
      fp.hi[1] = std::max(fp.hi[1], iy.second);
    }
    impl_->footprints.push_back(std::move(fp));
  }
  impl_->twins.resize(k);
  for (int o = 0; o < k; ++o) {
    const auto& V = scene.objects[o].shape.vertices;
    Twins& t = impl_->twins[o];
    t.twin.assign(V.size(), -1);
    t.below.assign(V.size(), 0);
    std::map<std::pair<Rational, Rational>, int> seen;
    for (int v = 0; v < static_cast<int>(V.size()); ++v) {
      const auto [it, fresh] = seen.emplace(std::make_pair(V[v].x(), V[v].z()), v);
      if (fresh) continue;
      // Two vertices of a convex object on one line parallel to y: never three.
      const int w = it->second;
      t.twin[v] = w;
      t.twin[w] = v;
      t.below[v] = V[v].y() < V[w].y();
      t.below[w] = !t.below[v];
    }
  }
  for (int l : lights_) {
    Impl::Light L;
    L.object = l;
    for (int o = 0; o < k; ++o)
      if (o != l) L.pairs.emplace_back().object = o;
    // The pairs are independent (exact rationals and intervals only): on all cores.
    detail::parallel_for(L.pairs.size(), [&](std::size_t i) {
      Impl::Pair& p = L.pairs[i];
      const int o = p.object;
      // Touching objects are separated weakly (docs/classifier.md, the blocking rule).
      const Weak_separation sep = weak_separate(scene.objects[o].shape, scene.objects[l].shape);
      if (sep.kind == Contact_kind::overlapping)
        throw Error(Error_kind::bad_input, "View_classifier: objects '" + scene.objects[o].name + "' and '" +
                                               scene.objects[l].name + "' overlap");
      p.sa = sep.plane.a();
      p.sb = sep.plane.b();
      p.sc = sep.plane.d();
      p.isa = to_interval(p.sa);
      p.isb = to_interval(p.sb);
      p.isc = to_interval(p.sc);
      std::set<std::tuple<Rational, Rational, Rational>> hp;
      const Polytope& LP = scene.objects[l].shape;
      const Polytope& OP = scene.objects[o].shape;
      for (int v = 0; v < static_cast<int>(LP.vertices.size()); ++v)
        for (const Edge& e : OP.edges) try_plane(*impl_, l, o, l, v, o, e.v0, e.v1, scene, hp, p.never);
      for (int v = 0; v < static_cast<int>(OP.vertices.size()); ++v)
        for (const Edge& e : LP.edges) try_plane(*impl_, l, o, o, v, l, e.v0, e.v1, scene, hp, p.never);
      // Touching objects may have no such plane: when the only planes separating them are
      // parallel to z = 0 with the receiving plane on O's side (a light resting on a wider box),
      // O hides part of L from every point: NF(O, L) is the whole plane (no half-plane).
      if (!p.never && hp.empty() && sep.kind == Contact_kind::disjoint)
        throw Error(Error_kind::internal, "View_classifier: no separating plane found for '" + scene.objects[o].name +
                                              "' and '" + scene.objects[l].name + "'");
      for (const auto& [a, b, c] : hp)
        p.region.push_back({a, b, c, to_interval(a), to_interval(b), to_interval(c)});
      if (!p.never) bound_region(p, M);
    });
    impl_->lights.push_back(std::move(L));
  }
}

View_classifier::~View_classifier() = default;

std::uint64_t View_classifier::exact_fallbacks() const { return impl_->fallbacks.load(std::memory_order_relaxed); }

std::size_t View_classifier::region_half_planes() const {
  std::size_t n = 0;
  for (const auto& L : impl_->lights)
    for (const auto& p : L.pairs) n += p.region.size();
  return n;
}

Label View_classifier::classify_light(int light_rank, const Rational& x, const Rational& y) const {
  const Impl::Light& L = impl_->lights.at(light_rank);
  // The footprint rule: a point of an object resting on the plane receives no light.
  if (in_footprint(*impl_, x, y)) return Label::umbra;
  const Interval ix = to_interval(x), iy = to_interval(y);
  CGAL::Protect_FPU_rounding<true> guard;  // interval arithmetic needs rounding towards +infinity
  std::vector<Candidate> cands;
  for (int i = 0; i < static_cast<int>(L.pairs.size()); ++i) {
    const Region_status s = region_status(L.pairs[i], x, y, ix, iy);
    if (s != Region_status::outside) cands.push_back({i, s});
  }
  if (cands.empty()) return Label::full;
  try {
    return view_test<Interval>(*impl_, scene_, L, cands, ix, iy);
  } catch (const Uncertain&) {
  }
  impl_->fallbacks.fetch_add(1, std::memory_order_relaxed);
  return view_test<Rational>(*impl_, scene_, L, cands, x, y);
}
Classification View_classifier::classify(const Rational& x, const Rational& y) const {
  Classification c;
  for (int i = 0; i < static_cast<int>(lights_.size()); ++i) c.per_light.push_back(classify_light(i, x, y));
  c.combined = combine_labels(c.per_light);
  return c;
}

Classification classify(const Scene& scene, const Rational& x, const Rational& y) {
  View_classifier vc(scene);
  return vc.classify(x, y);
}

}  // namespace penumbra
