// The view of a light from a point of the plane: its projection and the fronts hiding it
// (light_view), its visible pieces in three tiers of arithmetic (visible_pieces), the visibility
// of a small part of it (local_visibility), and one occluder's not-fully-lit region. The
// classifier itself (construction, classify) is src/view.cpp; what both share, view_detail.h.
#include "penumbra/view.h"

#include "penumbra/error.h"

#include "view_detail.h"

#include <CGAL/FPU.h>

#include <mpfi.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <vector>

namespace penumbra {

namespace view_detail {
namespace {

// An MPFI interval at 128 bits with the arithmetic and the certain comparisons the geometry below
// needs: an uncertain comparison throws Uncertain, as with CGAL::Interval_nt. The middle tier of
// visible_pieces, between double intervals and rationals.
class Mp {
 public:
  static constexpr mpfr_prec_t precision = 128;
  Mp() { mpfi_init2(v_, precision); mpfi_set_si(v_, 0); }
  explicit Mp(const Rational& r) { mpfi_init2(v_, precision); mpfi_set_q(v_, r.mpq()); }
  Mp(int i) { mpfi_init2(v_, precision); mpfi_set_si(v_, i); }  // NOLINT: literals in the templates
  Mp(const Mp& o) { mpfi_init2(v_, precision); mpfi_set(v_, o.v_); }
  Mp(Mp&& o) noexcept { mpfi_init2(v_, precision); mpfi_swap(v_, o.v_); }
  Mp& operator=(const Mp& o) { mpfi_set(v_, o.v_); return *this; }
  Mp& operator=(Mp&& o) noexcept { mpfi_swap(v_, o.v_); return *this; }
  ~Mp() { mpfi_clear(v_); }
  mpfi_srcptr get() const { return v_; }
  mpfr_srcptr lo() const { return &v_->left; }
  mpfr_srcptr hi() const { return &v_->right; }

  friend Mp operator+(const Mp& a, const Mp& b) { Mp r; mpfi_add(r.v_, a.v_, b.v_); return r; }
  friend Mp operator-(const Mp& a, const Mp& b) { Mp r; mpfi_sub(r.v_, a.v_, b.v_); return r; }
  friend Mp operator*(const Mp& a, const Mp& b) { Mp r; mpfi_mul(r.v_, a.v_, b.v_); return r; }
  friend Mp operator/(const Mp& a, const Mp& b) { Mp r; mpfi_div(r.v_, a.v_, b.v_); return r; }
  friend Mp operator*(int a, const Mp& b) { Mp r; mpfi_mul_si(r.v_, b.v_, a); return r; }
  friend Mp operator-(const Mp& a) { Mp r; mpfi_neg(r.v_, a.v_); return r; }
  // Certain order, else Uncertain (NaN endpoints compare false everywhere: uncertain).
  friend bool operator<(const Mp& a, const Mp& b) {
    if (mpfr_less_p(a.hi(), b.lo())) return true;
    if (mpfr_greaterequal_p(a.lo(), b.hi())) return false;
    throw Uncertain("Mp <");
  }
  friend bool operator==(const Mp& a, const Mp& b) {
    if (mpfr_less_p(a.hi(), b.lo()) || mpfr_less_p(b.hi(), a.lo())) return false;
    if (mpfr_equal_p(a.lo(), a.hi()) && mpfr_equal_p(b.lo(), b.hi()) && mpfr_equal_p(a.lo(), b.lo())) return true;
    throw Uncertain("Mp ==");
  }
  friend int sgn(const Mp& a) {
    if (mpfr_cmp_si(a.lo(), 0) > 0 && !mpfr_nan_p(a.lo())) return 1;
    if (mpfr_cmp_si(a.hi(), 0) < 0 && !mpfr_nan_p(a.hi())) return -1;
    if (mpfr_zero_p(a.lo()) && mpfr_zero_p(a.hi())) return 0;
    throw Uncertain("Mp sign");
  }

 private:
  mpfi_t v_;
};

// Certainly non-zero (parallel3 of view_detail.h; found by argument-dependent lookup).
bool surely_nonzero(const Mp& v) {
  return (mpfr_cmp_si(v.lo(), 0) > 0 && !mpfr_nan_p(v.lo())) || (mpfr_cmp_si(v.hi(), 0) < 0 && !mpfr_nan_p(v.hi()));
}

}  // namespace

template <>
P2<Mp> project(const Point_3& w, const std::array<Interval, 3>&, const Mp& qx, const Mp& qy) {
  const Mp z(w.z());
  return {(Mp(w.x()) - qx) / z, (Mp(w.y()) - qy) / z};
}

template <>
H3<Mp> generator(const Point_3& w, const std::array<Interval, 3>&, const Mp& qx, const Mp& qy) {
  return {Mp(w.x()) - qx, Mp(w.y()) - qy, Mp(w.z())};
}

template <>
void outer_box(const std::vector<P2<Mp>>& P, Frame<Mp>& f) {
  const auto down = [](mpfr_srcptr v) { return mpfr_get_d(v, MPFR_RNDD); };
  const auto up = [](mpfr_srcptr v) { return mpfr_get_d(v, MPFR_RNDU); };
  double lo[2] = {down(P[0].x.lo()), down(P[0].y.lo())}, hi[2] = {up(P[0].x.hi()), up(P[0].y.hi())};
  for (const auto& p : P) {
    lo[0] = std::min(lo[0], down(p.x.lo()));
    hi[0] = std::max(hi[0], up(p.x.hi()));
    lo[1] = std::min(lo[1], down(p.y.lo()));
    hi[1] = std::max(hi[1], up(p.y.hi()));
  }
  double c[3];
  if (!triangle_around(lo, hi, c)) throw Uncertain("outer_box: not finite");
  for (int i = 0; i < 3; ++i) f.c[i] = Mp(Rational(c[i]));
  f.has_box = true;
}

template <>
Mp sep_value(const Impl::Pair& p, const Mp& qx, const Mp& qy) {
  return Mp(p.sa) * qx + Mp(p.sb) * qy + Mp(p.sc);
}

}  // namespace view_detail

namespace {

using namespace view_detail;

// The objects in front of L at q whose projections meet the interior of proj(L) and have area
// (the only ones that can hide area of L): `cands` are the classifier's candidates at q.
template <class NT>
std::vector<std::vector<P2<NT>>> front_projections(const Impl& impl, const Scene& scene, const Impl::Light& L,
                                                   const std::vector<Candidate>& cands, const std::vector<P2<NT>>& P,
                                                   const NT& qx, const NT& qy, Frame<NT>& frame) {
  std::vector<std::vector<P2<NT>>> fronts;
  for (const Candidate& c : cands) {
    const Impl::Pair& pr = L.pairs[c.pair];
    // Inside the not-fully-lit region the object is in front and overlaps (view_test).
    if (c.status != Region_status::inside && sgn(sep_value(pr, qx, qy)) >= 0) continue;  // not in front
    std::vector<P2<NT>> Q = image(impl, scene, pr.object, qx, qy, frame, P);
    if (Q.size() < 3) continue;  // edge-on: hides no area
    if (c.status != Region_status::inside && overlap(P, Q) != Overlap::interior) continue;
    fronts.push_back(std::move(Q));
  }
  return fronts;
}

// P (a convex polygon with area) minus the union of the convex polygons Qs: interior-disjoint
// convex polygons with area (view_detail::pieces_outside, the pieces `covered` tests for).
template <class NT>
std::vector<std::vector<P2<NT>>> subtract(const std::vector<P2<NT>>& P, const std::vector<std::vector<P2<NT>>>& Qs) {
  return pieces_outside(P, Qs, 2);
}

std::vector<Candidate> candidates_at(const Impl::Light& L, const Rational& x, const Rational& y) {
  const Interval ix = to_interval(x), iy = to_interval(y);
  CGAL::Protect_FPU_rounding<true> guard;
  std::vector<Candidate> cands;
  for (int i = 0; i < static_cast<int>(L.pairs.size()); ++i) {
    const Region_status s = region_status(L.pairs[i], x, y, ix, iy);
    if (s != Region_status::outside) cands.push_back({i, s});
  }
  return cands;
}

View_classifier::Image_point image_point(const P2<Rational>& p) { return {p.x, p.y}; }

// The image of a light resting on the plane is unbounded in the projection plane: what is seen of
// it is not a polygon of that plane (the classifier labels it in another chart, view_detail.h).
void require_light_off_plane(const Impl& impl, const Scene& scene, const Impl::Light& L, const char* what) {
  if (impl.rests[L.object])
    throw Error(Error_kind::not_supported, std::string(what) + ": light '" + scene.objects[L.object].name +
                                               "' rests on the receiving plane: its view from the plane is "
                                               "unbounded (not supported; classify handles it)");
}

// The exact end points of an MPFI interval (dyadic rationals).
std::array<Rational, 2> end_points(const Mp& v) {
  std::array<Rational, 2> out;
  mpfr_get_q(out[0].mpq(), v.lo());
  mpfr_get_q(out[1].mpq(), v.hi());
  return out;
}

std::vector<View_classifier::Image_point> image_points(const std::vector<P2<Rational>>& v) {
  std::vector<View_classifier::Image_point> out;
  out.reserve(v.size());
  for (const auto& p : v) out.push_back(image_point(p));
  return out;
}
}  // namespace

View_classifier::Local View_classifier::local_visibility(int light_rank, const Rational& x, const Rational& y,
                                                         const Vector_3& d, const Rational& r) const {
  if (d.z() <= 0) throw Error(Error_kind::bad_input, "local_visibility: the direction must point away from the plane");
  const Impl::Light& L = impl_->lights.at(light_rank);
  require_light_off_plane(*impl_, scene_, L, "local_visibility");
  if (in_footprint(*impl_, x, y)) return Local::hidden;  // nothing reaches a footprint
  std::vector<P2<Rational>> P = projection(*impl_, scene_, L.object, x, y);
  const Rational cx = d.x() / d.z(), cy = d.y() / d.z();
  const P2<Rational> corner[4] = {{cx - r, cy - r}, {cx + r, cy - r}, {cx + r, cy + r}, {cx - r, cy + r}};
  for (int i = 0; i < 4 && !P.empty(); ++i) P = clip(P, corner[i], corner[(i + 1) % 4], +1);
  if (dim(P) < 2) return Local::no_light;
  P = hull(P);
  std::vector<std::vector<P2<Rational>>> fronts;
  bool occluded = false;
  Frame<Rational> frame;
  // Occluders whose not-fully-lit region excludes (x, y) hide nothing of the light, so nothing of
  // this part of it either (the classifier's own filter).
  std::vector<const Impl::Pair*> near;
  {
    const Interval ix = to_interval(x), iy = to_interval(y);
    CGAL::Protect_FPU_rounding<true> guard;
    for (const Impl::Pair& pr : L.pairs)
      if (region_status(pr, x, y, ix, iy) != Region_status::outside) near.push_back(&pr);
  }
  for (const Impl::Pair* prp : near) {
    const Impl::Pair& pr = *prp;
    if (sgn(sep_value(pr, x, y)) >= 0) continue;  // not in front of the light
    std::vector<P2<Rational>> Q = image(*impl_, scene_, pr.object, x, y, frame, P);
    if (overlap(P, Q) != Overlap::interior) continue;
    occluded = true;
    if (Q.size() >= 3) fronts.push_back(std::move(Q));
  }
  if (!occluded) return Local::fully;
  return covered(P, fronts) ? Local::hidden : Local::partly;
}

View_classifier::Light_view View_classifier::light_view(int light_rank, const Rational& x, const Rational& y) const {
  Light_view out;
  const Impl::Light& L = impl_->lights.at(light_rank);
  require_light_off_plane(*impl_, scene_, L, "light_view");
  out.label = classify_light(light_rank, x, y);
  if (in_footprint(*impl_, x, y)) return out;  // umbra, and nothing of the light reaches q
  const std::vector<P2<Rational>> P = projection(*impl_, scene_, L.object, x, y);
  out.light = image_points(P);
  if (out.label == Label::full || out.label == Label::penumbra_full) return out;
  Frame<Rational> frame;
  for (const auto& Q : front_projections(*impl_, scene_, L, candidates_at(L, x, y), P, x, y, frame))
    out.fronts.push_back(image_points(Q));
  return out;
}

View_classifier::Visible_pieces View_classifier::visible_pieces(int light_rank, const Rational& x, const Rational& y,
                                                                Tier start) const {
  Visible_pieces out;
  const Impl::Light& L = impl_->lights.at(light_rank);
  require_light_off_plane(*impl_, scene_, L, "visible_pieces");
  out.label = classify_light(light_rank, x, y);
  if (out.label == Label::umbra) return out;  // footprints included
  const bool partial = out.label == Label::penumbra;
  const std::vector<Candidate> cands = partial ? candidates_at(L, x, y) : std::vector<Candidate>{};
  if (start == Tier::double_interval) {
    try {
      std::vector<std::vector<P2<Interval>>> pcs;
      {
        const Interval ix = to_interval(x), iy = to_interval(y);
        CGAL::Protect_FPU_rounding<true> guard;
        std::vector<P2<Interval>> P = projection(*impl_, scene_, L.object, ix, iy);
        Frame<Interval> frame;
        if (dim(P) < 2) return out;  // edge-on: no area
        if (partial)
          pcs = subtract(P, front_projections(*impl_, scene_, L, cands, P, ix, iy, frame));
        else
          pcs.push_back(std::move(P));
      }
      for (const auto& pc : pcs) {
        auto& b = out.boxes.emplace_back();
        b.reserve(pc.size());
        for (const auto& p : pc) b.push_back({p.x, p.y});
      }
      return out;
    } catch (const Uncertain&) {
      out.boxes.clear();
    }
  }
  if (start != Tier::exact) {
    try {
      const Mp mx(x), my(y);
      std::vector<P2<Mp>> P = projection(*impl_, scene_, L.object, mx, my);
      Frame<Mp> frame;
      if (dim(P) < 2) return out;
      std::vector<std::vector<P2<Mp>>> pcs;
      if (partial)
        pcs = subtract(P, front_projections(*impl_, scene_, L, cands, P, mx, my, frame));
      else
        pcs.push_back(std::move(P));
      for (const auto& pc : pcs) {
        auto& b = out.fine_boxes.emplace_back();
        b.reserve(pc.size());
        for (const auto& p : pc) {
          const auto sx = end_points(p.x), sy = end_points(p.y);
          b.push_back({sx[0], sx[1], sy[0], sy[1]});
        }
      }
      out.fine = true;
      return out;
    } catch (const Uncertain&) {
      out.fine_boxes.clear();
    }
  }
  out.exact = true;
  std::vector<P2<Rational>> P = projection(*impl_, scene_, L.object, x, y);
  if (dim(P) < 2) return out;
  if (partial) {
    Frame<Rational> frame;
    for (const auto& pc : subtract(P, front_projections(*impl_, scene_, L, cands, P, x, y, frame)))
      out.pieces.push_back(image_points(pc));
  } else {
    out.pieces.push_back(image_points(P));
  }
  return out;
}

std::vector<View_classifier::Half_plane_2> View_classifier::not_fully_lit_region(int light_rank, int object, bool& never) const {
  const Impl::Light& L = impl_->lights.at(light_rank);
  for (const Impl::Pair& p : L.pairs)
    if (p.object == object) {
      never = p.never;
      std::vector<Half_plane_2> out;
      for (const Half_plane& h : p.region) out.push_back({h.a, h.b, h.c});
      return out;
    }
  throw Error(Error_kind::bad_input, "not_fully_lit_region: no such occluder");
}
}  // namespace penumbra
