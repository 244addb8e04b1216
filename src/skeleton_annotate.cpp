// skeleton_annotate.cpp -- germs, types and relevance of every arc of a skeleton (annotate_arcs),
// read on the arc's rational sample line: the germs of both orientations (germs.h), the contacts
// in the orientation leaving the plane, the first object the ray enters past them (exact ray
// cast, interval filter first), and the relevance rule of step 2 (relevance_of).
#include "penumbra/skeleton.h"

#include "parallel.h"
#include "skeleton_builder.h"

#include <algorithm>
#include <stdexcept>
#include <thread>
#include <tuple>

namespace penumbra {

using detail::Object_geometry;
using detail::V3;

Arc_relevance relevance_of(int type, bool light_last, bool ends_on_light) {
  Arc_relevance r;
  r.a = (type == 1 && light_last) || (type == 3 && ends_on_light);
  r.b = type == 2 && light_last;  // ev-3 / ev-4 with the light behind
  if (r.a || r.b) r.light = type == 3 ? Relevant_light::ray_end : Relevant_light::last_contact;
  return r;
}

namespace {

// The germs of the arc's sample ray in both orientations; a configuration the germ predicates
// reject leaves germ_known false and is recorded as a degeneracy.
void annotate_germs(const Scene& scene, const Skeleton& sk, Skeleton_arc& a, std::vector<Degeneracy>& degeneracies) {
  const Oriented_line fwd = a.sample;
  try {
    const auto g = a.kind == Arc_kind::ev ? ev_germs(scene, fwd, a.features[0], a.features[1])
                                          : eee_germs(scene, fwd, a.features[0], a.features[1], a.features[2]);
    a.germ[0] = g[0];
    a.germ[1] = g[1];
    a.germ_known = true;
  } catch (const Precondition_error& e) {
    a.germ_known = false;
    degeneracies.push_back({"arc-germ-degenerate", arc_descriptor(scene, sk, a) + ": " + e.what()});
  }
}

// The objects (other than the contacts' own) that the ray p + l d may enter past l = last:
// those certainly missed, or certainly entered before, are left out (interval filter).
std::vector<int> objects_maybe_past(const Scene& scene, const std::vector<Object_geometry>& geo, const std::vector<Feature>& order,
                                    const V3<Rational>& p, const V3<Rational>& d, const Rational& last) {
  std::vector<int> maybe;
  const Interval il = to_interval(last);
  CGAL::Protect_FPU_rounding<true> guard;
  const V3<Interval> ip = detail::to_iv(p), id = detail::to_iv(d);
  for (int o = 0; o < static_cast<int>(scene.objects.size()); ++o) {
    bool contact = false;
    for (const Feature& f : order) contact = contact || f.object == o;
    if (contact) continue;
    const bool out = detail::filtered_unguarded(
        [&] {
          Interval lo(-1e300), hi(1e300);
          bool has_lo = false;
          for (const auto& [n, c] : geo[o].ihalfspaces) {
            const Interval f0 = detail::dot(ip, n) + c, sl = detail::dot(id, n);
            if (sl.inf() <= 0 && sl.sup() >= 0) throw CGAL::Uncertain_conversion_exception("parallel");
            const Interval t = -f0 / sl;
            if (sl.inf() > 0) hi = Interval(std::min(hi.inf(), t.inf()), std::min(hi.sup(), t.sup()));
            else {
              lo = Interval(std::max(lo.inf(), t.inf()), std::max(lo.sup(), t.sup()));
              has_lo = true;
            }
          }
          const bool empty = hi.sup() < lo.inf();
          return empty || !has_lo || lo.sup() < il.inf();  // certainly missed or entered before
        },
        [] { return false; });
    if (!out) maybe.push_back(o);
  }
  return maybe;
}

// The first object among `candidates` that the ray p + l d enters at some l > last (exact
// clipping against each object's half-spaces), or -1.
int first_object_past(const std::vector<Object_geometry>& geo, const std::vector<int>& candidates, const V3<Rational>& p,
                      const V3<Rational>& d, const Rational& last) {
  int first_hit = -1;
  Rational best;
  for (int o : candidates) {
    // lambda with p + lambda d inside: intersect the ranges of n.(p + l d) + c <= 0.
    bool has_lo = false, has_hi = false, empty = false;
    Rational lo, hi;
    for (const auto& [n, c] : geo[o].halfspaces) {
      const Rational f0 = detail::dot(p, n) + c, sl = detail::dot(d, n);
      if (sl == 0) {
        if (f0 > 0) empty = true;
        continue;
      }
      const Rational t = -f0 / sl;
      if (sl > 0) {
        if (!has_hi || t < hi) hi = t;
        has_hi = true;
      } else {
        if (!has_lo || t > lo) lo = t;
        has_lo = true;
      }
    }
    if (empty || !has_lo || (has_hi && hi < lo)) continue;  // missed, or not entered from this side
    if (lo <= last) continue;                               // not past the farthest contact
    if (first_hit < 0 || lo < best) {
      first_hit = o;
      best = lo;
    }
  }
  return first_hit;
}

// Sets relevant_a, relevant_b and light_object from relevance_of; `first_hit` is the object the
// ray enters past its farthest contact (only read for type 3).
void set_relevance(Skeleton_arc& a, const std::vector<Feature>& order, int first_hit) {
  const Arc_relevance r = relevance_of(germ_type(a.germ[a.up]), a.light_last, a.ends_on_light);
  a.relevant_a = r.a;
  a.relevant_b = r.b;
  if (r.light == Relevant_light::last_contact) a.light_object = order.back().object;
  if (r.light == Relevant_light::ray_end) a.light_object = first_hit;
}

void annotate_arc(const Scene& scene, const std::vector<Object_geometry>& geo, const Skeleton& sk, Skeleton_arc& a,
                  std::vector<Degeneracy>& degeneracies, bool every_ray_end) {
  annotate_germs(scene, sk, a, degeneracies);
  const int sz = detail::sgn(a.sample.direction.z());
  a.up = sz > 0 ? 0 : sz < 0 ? 1 : -1;
  a.tangent_to_light = a.light_last = a.ends_on_light = a.relevant_a = a.relevant_b = false;
  a.light_object = -1;
  if (a.up < 0) return;
  // Contacts in the upward order.
  std::vector<Feature> order = a.sample_order;
  if (a.up == 1) std::reverse(order.begin(), order.end());
  for (const Feature& f : order) a.tangent_to_light = a.tangent_to_light || scene.objects[f.object].light;
  a.light_last = scene.objects[order.back().object].light;
  // In the shadows scope the ray's end matters only for type 3 (relevant_a); other arcs skip
  // the exact ray cast and keep ends_on_light false.
  if (!every_ray_end && a.germ_known && germ_type(a.germ[a.up]) != 3) {
    set_relevance(a, order, -1);
    return;
  }
  // Past the farthest contact: the first object the ray enters (exact clipping).
  const V3<Rational> d = detail::v3(a.up == 0 ? a.sample.direction : -a.sample.direction);
  const V3<Rational> p = detail::v3(a.sample.point);
  // Position of the farthest contact along d.
  const Feature& far = order.back();
  Rational last;
  if (far.is_vertex) {
    last = detail::dot(detail::sub(geo[far.object].vertices[far.index], p), d);
  } else {
    const auto& [e0, u] = geo[far.object].edges[far.index];
    const auto s = detail::meet_parameter(p, d, e0, u);
    last = detail::dot(detail::sub(detail::add(e0, detail::scale(u, s ? *s : Rational(0))), p), d);
  }
  const int first_hit = first_object_past(geo, objects_maybe_past(scene, geo, order, p, d, last), p, d, last);
  a.ends_on_light = first_hit >= 0 && scene.objects[first_hit].light;
  if (!a.germ_known) return;
  set_relevance(a, order, first_hit);
}

}  // namespace

void annotate_arcs(const Scene& scene, Skeleton& sk, Skeleton_scope scope) {
  const bool every_ray_end = scope == Skeleton_scope::full;
  const auto geo = detail::object_geometry(scene);
  // Two threads at most: the germ predicates are cheap next to the rest of the skeleton.
  const int nthreads = std::max(1, std::min(2, static_cast<int>(std::thread::hardware_concurrency())));
  std::vector<std::vector<Degeneracy>> degs(nthreads);
  detail::parallel_for_workers(nthreads, sk.arcs.size(), [&](int t, std::size_t i) {
    annotate_arc(scene, geo, sk, sk.arcs[i], degs[t], every_ray_end);
  });
  for (auto& d : degs)
    for (auto& x : d) sk.degeneracies.push_back(std::move(x));
  std::sort(sk.degeneracies.begin(), sk.degeneracies.end(),
            [](const Degeneracy& x, const Degeneracy& y) { return std::tie(x.kind, x.description) < std::tie(y.kind, y.description); });
}

}  // namespace penumbra
