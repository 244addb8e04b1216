#include "penumbra/irradiance.h"

#include "penumbra/error.h"

#include <CGAL/FPU.h>
#include <CGAL/Polygon_set_2.h>

#include <mpfi.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace penumbra {

namespace {

// The acceptance criterion, with room (a relative 1e-5 of it) for the final rounding of the
// enclosures to doubles (2 ulps) and for the rounding of the criterion's own product (1 ulp).
constexpr double kInternalRelativeWidth = (1 - 1e-5) * kIrradianceRelativeWidth;
constexpr mpfr_prec_t kExactPrecision = 128;   // first try with exact vertices
constexpr mpfr_prec_t kMaxPrecision = 1 << 15;

// An MPFI variable (RAII).
struct Mpfi {
  mpfi_t v;
  explicit Mpfi(mpfr_prec_t p) { mpfi_init2(v, p); }
  ~Mpfi() { mpfi_clear(v); }
  Mpfi(const Mpfi&) = delete;
  Mpfi& operator=(const Mpfi&) = delete;
  operator mpfi_ptr() { return v; }
};

void set_q(mpfi_ptr out, const Rational& r) { mpfi_set_q(out, r.mpq()); }

Irradiance_interval to_doubles(mpfi_srcptr x) {
  mpfr_t e;
  mpfr_init2(e, mpfi_get_prec(x));
  Irradiance_interval out;
  mpfi_get_left(e, x);
  out.lo = mpfr_get_d(e, MPFR_RNDD);
  mpfi_get_right(e, x);
  out.hi = mpfr_get_d(e, MPFR_RNDU);
  mpfr_clear(e);
  return out;
}

// Certified width test: hi - lo <= rel * lo with lo > 0 (an interval at 0 only when exactly [0, 0]).
bool accurate(mpfi_srcptr x, double rel) {
  if (mpfi_is_zero(x) > 0) return true;
  if (mpfi_is_strictly_pos(x) <= 0) return false;
  mpfr_t w, l;
  mpfr_init2(w, mpfi_get_prec(x));
  mpfr_init2(l, mpfi_get_prec(x));
  mpfi_diam_abs(w, x);  // rounded up
  mpfi_get_left(l, x);
  mpfr_mul_d(l, l, rel, MPFR_RNDD);
  const bool ok = mpfr_lessequal_p(w, l) != 0;
  mpfr_clear(w);
  mpfr_clear(l);
  return ok;
}

// Lambert's formula in the image coordinates of a receiving plane. With r = s u + t v + n
// (n = u x v), for an edge from (s0, t0) to (s1, t1):
//   r0 x r1 = det n + ds (u x n) + dt (v x n),   det = s0 t1 - t0 s1, ds = s0 - s1, dt = t0 - t1,
//   |r0 x r1|^2 = |n|^2 w,   w = det^2 + |ds u + dt v|^2   (n is orthogonal to u and v),
//   n . (r0 x r1) / (|n| |r0 x r1|) = det / sqrt(w),   r0 . r1 = (s0 u + t0 v) . (s1 u + t1 v) + |n|^2,
// so the edge's term is  atan2(sqrt(|n|^2 w), r0 . r1) * det / sqrt(w), and E = half the sum.
class Image_lambert {
 public:
  Image_lambert(const Receiving_plane& plane, mpfr_prec_t prec)
      : prec_(prec), uu_(plane.u * plane.u), uv_(plane.u * plane.v), vv_(plane.v * plane.v),
        nn_(CGAL::cross_product(plane.u, plane.v).squared_length()), sum_(prec), det_(prec), w_(prec), d_(prec),
        a_(prec), g_(prec), m_(prec) {
    mpfi_set_si(sum_, 0);
  }

  // An edge with exact end points: det, w and r0 . r1 in rationals, then four MPFI operations.
  void edge(const Rational& s0, const Rational& t0, const Rational& s1, const Rational& t1) {
    const Rational det = s0 * t1 - t0 * s1, ds = s0 - s1, dt = t0 - t1;
    const Rational w = det * det + ds * ds * uu_ + 2 * ds * dt * uv_ + dt * dt * vv_;
    const Rational d = s0 * s1 * uu_ + (s0 * t1 + t0 * s1) * uv_ + t0 * t1 * vv_ + nn_;
    set_q(det_, det);
    set_q(w_, w);
    set_q(d_, d);
    set_q(a_, w * nn_);
    finish();
  }

  // An edge whose end points are known by MPFI enclosures [s_lo, s_hi] x [t_lo, t_hi] (exact
  // rational end points): det, w and r0 . r1 in MPFI.
  void edge(const View_classifier::Image_fine_box& p0, const View_classifier::Image_fine_box& p1) {
    Mpfi s0(prec_), t0(prec_), s1(prec_), t1(prec_), ds(prec_), dt(prec_), b(prec_);
    mpfi_interv_q(s0, p0[0].mpq(), p0[1].mpq());
    mpfi_interv_q(t0, p0[2].mpq(), p0[3].mpq());
    mpfi_interv_q(s1, p1[0].mpq(), p1[1].mpq());
    mpfi_interv_q(t1, p1[2].mpq(), p1[3].mpq());
    mpfi_mul(det_, s0, t1);  // det = s0 t1 - t0 s1
    mpfi_mul(a_, t0, s1);
    mpfi_sub(det_, det_, a_);
    mpfi_sub(ds, s0, s1);
    mpfi_sub(dt, t0, t1);
    mpfi_sqr(w_, det_);  // w = det^2 + ds^2 uu + 2 ds dt uv + dt^2 vv
    mpfi_sqr(a_, ds);
    mpfi_mul_q(a_, a_, uu_.mpq());
    mpfi_add(w_, w_, a_);
    mpfi_sqr(a_, dt);
    mpfi_mul_q(a_, a_, vv_.mpq());
    mpfi_add(w_, w_, a_);
    mpfi_mul(a_, ds, dt);
    mpfi_mul_q(a_, a_, uv_.mpq());
    mpfi_mul_2ui(a_, a_, 1);
    mpfi_add(w_, w_, a_);
    mpfi_mul(d_, s0, s1);  // d = s0 s1 uu + (s0 t1 + t0 s1) uv + t0 t1 vv + nn
    mpfi_mul_q(d_, d_, uu_.mpq());
    mpfi_mul(a_, s0, t1);
    mpfi_mul(b, t0, s1);
    mpfi_add(a_, a_, b);
    mpfi_mul_q(a_, a_, uv_.mpq());
    mpfi_add(d_, d_, a_);
    mpfi_mul(a_, t0, t1);
    mpfi_mul_q(a_, a_, vv_.mpq());
    mpfi_add(d_, d_, a_);
    mpfi_add_q(d_, d_, nn_.mpq());
    mpfi_mul_q(a_, w_, nn_.mpq());
    finish();
  }

  // Half the sum so far.
  void result(mpfi_ptr out) {
    mpfi_set_prec(out, prec_);
    mpfi_div_2ui(out, sum_, 1);
  }

 private:
  // With det_, w_, d_ and a_ = |n|^2 w set: sum += atan2(sqrt(a), d) * det / sqrt(w).
  void finish() {
    mpfi_sqrt(a_, a_);
    mpfi_atan2(g_, a_, d_);  // gamma in [0, pi]: sqrt(a) > 0
    mpfi_sqrt(m_, w_);
    mpfi_div(m_, det_, m_);
    mpfi_mul(g_, g_, m_);
    mpfi_add(sum_, sum_, g_);
  }

  mpfr_prec_t prec_;
  Rational uu_, uv_, vv_, nn_;
  Mpfi sum_, det_, w_, d_, a_, g_, m_;
};

// ---------------------------------------------------------------------------------------------
// The fast path: Lambert's formula in double interval arithmetic (CGAL::Interval_nt, rounding set
// upward by the caller) on the interval pieces, with a certified arctangent: argument halvings
// atan z = 2 atan(z / (1 + sqrt(1 + z^2))) down to |z| <= 0.1, then the alternating Taylor series
// plus the bound |z|^(2K+3) / (2K+3) on its remainder (the series' terms decrease for |z| < 1).

using I = CGAL::Interval_nt<false>;

const I& pi_interval() {
  static const I pi(M_PI, std::nextafter(M_PI, 4.0));  // M_PI < pi < the next double
  return pi;
}

double magnitude(const I& z) { return std::max(std::abs(z.inf()), std::abs(z.sup())); }

// atan z for |z| <= 1 (a little more after rounding is fine): halvings while |z| > 0.1 (at most
// three for |z| <= 1), then the Taylor series z - z^3/3 + ... to the first K with
// |z|^(2K+2) <= 2^-60, plus the remainder bound |z|^(2K+3) / (2K+3).
I atan_reduced(I z) {
  int halvings = 0;
  while (magnitude(z) > 0.1) {
    if (++halvings > 4) throw CGAL::Uncertain_conversion_exception("atan: argument not reduced");
    z = z / (1 + CGAL::sqrt(1 + CGAL::square(z)));
  }
  const double m = magnitude(z);
  if (!(m <= 0.1)) throw CGAL::Uncertain_conversion_exception("atan: argument not finite");  // NaN, infinity
  const double m2 = m * m;  // rounding is upward: every bound below is rounded up
  int K = 0;
  double r = m2;  // m^(2K+2)
  while (r > 0x1p-60 && K < 16) {
    r *= m2;
    ++K;
  }
  const I z2 = CGAL::square(z);
  I p = I(K % 2 ? -1 : 1) / (2 * K + 1);
  for (int k = K - 1; k >= 0; --k) p = p * z2 + I(k % 2 ? -1 : 1) / (2 * k + 1);
  const double rem = m * r / (2 * K + 3);
  return (z * p + I(-rem, rem)) * static_cast<double>(1 << halvings);
}

// atan2(y, x) for y > 0 (certainly): the angle between two directions, in (0, pi).
I angle(const I& y, const I& x) {
  // Certainly positive and finite operands: no infinite or NaN bounds can enter the sum.
  if (!(y.inf() > 0) || !std::isfinite(y.sup()) || !std::isfinite(x.inf()) || !std::isfinite(x.sup()))
    throw CGAL::Uncertain_conversion_exception("angle: operands not certainly positive and finite");
  if (x.inf() > 0) {
    const I z = y / x;
    return z.sup() <= 1 ? atan_reduced(z) : pi_interval() / 2 - atan_reduced(x / y);
  }
  if (x.sup() < 0) {
    const I z = y / -x;
    return z.sup() <= 1 ? pi_interval() - atan_reduced(z) : pi_interval() / 2 + atan_reduced(-x / y);
  }
  return pi_interval() / 2 - atan_reduced(x / y);  // x near 0: |x / y| small
}

// Half the Lambert sum over closed rings of vertex boxes; false when an operation was uncertain.
bool lambert_boxes(const Receiving_plane& plane, const std::vector<std::vector<View_classifier::Image_box>>& rings,
                   Irradiance_interval& out) {
  try {
    const I uu = to_interval(plane.u * plane.u), uv = to_interval(plane.u * plane.v), vv = to_interval(plane.v * plane.v);
    const I nn = to_interval(CGAL::cross_product(plane.u, plane.v).squared_length());
    I sum(0);
    for (const auto& ring : rings) {
      const std::size_t n = ring.size();
      for (std::size_t i = 0; i < n; ++i) {
        const I &s0 = ring[i][0], &t0 = ring[i][1], &s1 = ring[(i + 1) % n][0], &t1 = ring[(i + 1) % n][1];
        const I det = s0 * t1 - t0 * s1, ds = s0 - s1, dt = t0 - t1;
        const I w = CGAL::square(det) + CGAL::square(ds) * uu + 2 * ds * dt * uv + CGAL::square(dt) * vv;
        if (!(w.inf() > 0)) return false;
        const I d = s0 * s1 * uu + (s0 * t1 + t0 * s1) * uv + t0 * t1 * vv + nn;
        sum += angle(CGAL::sqrt(nn * w), d) * det / CGAL::sqrt(w);
      }
    }
    sum /= 2;
    // (Rounding is upward: sup - inf is rounded up; the product rounds up by at most an ulp, which
    // the margin in kInternalRelativeWidth absorbs.)
    if (!(sum.inf() > 0) || !(sum.sup() - sum.inf() <= kInternalRelativeWidth * sum.inf())) return false;
    out = {sum.inf(), sum.sup()};
    return true;
  } catch (const CGAL::Uncertain_conversion_exception&) {
    return false;
  }
}

// Lambert over exact closed rings in image coordinates, at increasing precision until accurate.
template <class Rings>
void lambert_exact(const Receiving_plane& plane, const Rings& rings, mpfi_ptr out, int& precision,
                   double relative_width = kInternalRelativeWidth) {
  for (mpfr_prec_t prec = kExactPrecision;; prec *= 2) {
    Image_lambert L(plane, prec);
    for (const auto& ring : rings) {
      const std::size_t n = ring.size();
      for (std::size_t i = 0; i < n; ++i) {
        const auto& a = ring[i];
        const auto& b = ring[(i + 1) % n];
        if (a[0] == b[0] && a[1] == b[1]) continue;  // a repeated vertex: no edge
        L.edge(a[0], a[1], b[0], b[1]);
      }
    }
    L.result(out);
    if (accurate(out, relative_width)) {
      precision = static_cast<int>(prec);
      return;
    }
    if (prec >= kMaxPrecision)
      throw Error(Error_kind::not_supported,
                  "irradiance: no certified enclosure within " + std::to_string(kMaxPrecision) + " bits");
  }
}

using Ring = std::vector<std::array<Rational, 2>>;

Ring ring_of(const Image_polygon& p) {
  Ring r;
  r.reserve(p.size());
  for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it) r.push_back({it->x(), it->y()});
  return r;
}

Image_polygon polygon_of(const std::vector<View_classifier::Image_point>& ring) {
  Image_polygon p;
  for (const auto& q : ring) p.push_back(Point_2(q[0], q[1]));
  return p;
}

}  // namespace

Light_irradiance light_irradiance(const View_classifier& vc, int light_rank, const Rational& x, const Rational& y,
                                  View_classifier::Tier start) {
  using Tier = View_classifier::Tier;
  Light_irradiance out;
  View_classifier::Visible_pieces vp = vc.visible_pieces(light_rank, x, y, start);
  out.label = vp.label;
  const auto no_area = [](const View_classifier::Visible_pieces& v) {
    return v.boxes.empty() && v.fine_boxes.empty() && v.pieces.empty();
  };
  if (no_area(vp)) {  // E = 0 exactly
    out.exact_geometry = vp.exact;
    return out;
  }
  if (!vp.fine && !vp.exact) {  // double intervals
    bool ok;
    {
      CGAL::Protect_FPU_rounding<true> guard;
      ok = lambert_boxes(vc.scene().plane, vp.boxes, out.bound);
    }
    if (ok) {
      out.precision = 53;
      return out;
    }
    vp = vc.visible_pieces(light_rank, x, y, Tier::mpfi);  // the enclosures are too wide
    if (no_area(vp))
      throw Error(Error_kind::internal, "irradiance: the finer visible part lost the area of the filtered one");
  }
  Mpfi e(kExactPrecision);
  if (vp.fine) {
    out.mpfi_geometry = true;
    Image_lambert L(vc.scene().plane, kExactPrecision);
    for (const auto& ring : vp.fine_boxes)
      for (std::size_t i = 0; i < ring.size(); ++i) L.edge(ring[i], ring[(i + 1) % ring.size()]);
    L.result(e);
    if (accurate(e, kInternalRelativeWidth)) {
      out.bound = to_doubles(e);
      out.precision = static_cast<int>(kExactPrecision);
      return out;
    }
    vp = vc.visible_pieces(light_rank, x, y, Tier::exact);  // still too wide: exact vertices
    if (no_area(vp))
      throw Error(Error_kind::internal, "irradiance: the exact visible part lost the area of the filtered one");
  }
  out.exact_geometry = true;
  lambert_exact(vc.scene().plane, vp.pieces, e, out.precision);
  out.bound = to_doubles(e);
  return out;
}

void release_thread_caches() { mpfr_free_cache2(MPFR_FREE_LOCAL_CACHE); }

Irradiance irradiance(const View_classifier& vc, const Rational& x, const Rational& y) {
  Irradiance out;
  CGAL::Interval_nt<false> total(0);
  for (int l = 0; l < static_cast<int>(vc.lights().size()); ++l) {
    Light_irradiance li = light_irradiance(vc, l, x, y);
    out.per_light.push_back(li.bound.value());
    {
      CGAL::Protect_FPU_rounding<true> guard;
      total += CGAL::Interval_nt<false>(li.bound.lo, li.bound.hi);
    }
    out.lights.push_back(li);
  }
  out.bound = {total.inf(), total.sup()};
  out.value = out.bound.value();
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const CGAL::Interval_nt<false> v(out.value);
    out.error_bound = std::max((CGAL::Interval_nt<false>(total.sup()) - v).sup(), (v - total.inf()).sup());
  }
  return out;
}

std::vector<Image_polygon_with_holes> visible_part(const View_classifier& vc, int light_rank, const Rational& x,
                                                   const Rational& y) {
  std::vector<Image_polygon_with_holes> out;
  const View_classifier::Light_view lv = vc.light_view(light_rank, x, y);
  if (lv.light.size() < 3) return out;  // a flat light seen edge-on: no area
  CGAL::Polygon_set_2<Kernel> S(polygon_of(lv.light));
  if (!lv.fronts.empty()) {
    std::vector<Image_polygon> fronts;
    for (const auto& f : lv.fronts) fronts.push_back(polygon_of(f));
    CGAL::Polygon_set_2<Kernel> U;
    U.join(fronts.begin(), fronts.end());
    S.difference(U);
  }
  S.polygons_with_holes(std::back_inserter(out));
  return out;
}

Irradiance_interval lambert(const Receiving_plane& plane, const std::vector<Image_polygon_with_holes>& polygons,
                            double relative_width) {
  std::vector<Ring> rings;
  for (const auto& p : polygons) {
    rings.push_back(ring_of(p.outer_boundary()));
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) rings.push_back(ring_of(*h));
  }
  if (rings.empty()) return {};
  Mpfi e(kExactPrecision);
  int prec = 0;
  lambert_exact(plane, rings, e, prec, std::min(kInternalRelativeWidth, relative_width));
  return to_doubles(e);
}

Irradiance_interval lambert_directions(const Vector_3& normal, const std::vector<Vector_3>& r) {
  const Rational nn = normal.squared_length();
  for (mpfr_prec_t prec = kExactPrecision;; prec *= 2) {
    Mpfi sum(prec), a(prec), d(prec), g(prec), m(prec), nc(prec);
    mpfi_set_si(sum, 0);
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Vector_3& r0 = r[i];
      const Vector_3& r1 = r[(i + 1) % r.size()];
      const Vector_3 c = CGAL::cross_product(r0, r1);
      const Rational c2 = c.squared_length();
      if (c2 == 0) throw Error(Error_kind::bad_input, "lambert_directions: consecutive directions are parallel");
      // atan2(|c|, r0 . r1) (n . c) / (|n| |c|)
      set_q(a, c2);
      mpfi_sqrt(a, a);
      set_q(d, r0 * r1);
      mpfi_atan2(g, a, d);
      set_q(m, c2 * nn);
      mpfi_sqrt(m, m);
      set_q(nc, normal * c);
      mpfi_div(m, nc, m);
      mpfi_mul(g, g, m);
      mpfi_add(sum, sum, g);
    }
    mpfi_div_2ui(sum, sum, 1);
    // A signed sum (a clockwise polygon counts negatively): test the width on |E|.
    Mpfi absval(prec);
    mpfi_abs(absval, sum);
    if (accurate(absval, kInternalRelativeWidth)) return to_doubles(sum);
    if (prec >= kMaxPrecision) throw Error(Error_kind::not_supported, "lambert_directions: no certified enclosure");
  }
}

}  // namespace penumbra
