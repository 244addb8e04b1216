// reach.cpp -- see reach.h.
#include "reach.h"

#include "interval_filter.h"

#include <CGAL/Interval_nt.h>

namespace penumbra::detail {

Box3 bounding_box(const std::vector<Point_3>& points) {
  Box3 b;
  b.lo = {points.at(0).x(), points.at(0).y(), points.at(0).z()};
  b.hi = b.lo;
  for (const Point_3& q : points) {
    const Q3 c = {q.x(), q.y(), q.z()};
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = CGAL::min(b.lo[k], c[k]);
      b.hi[k] = CGAL::max(b.hi[k], c[k]);
    }
  }
  return b;
}

std::vector<Light_box> light_boxes(const Scene& scene) {
  std::vector<Light_box> out;
  for (int l : scene.light_indices()) out.push_back(bounding_box(scene.objects[l].shape.vertices));
  return out;
}

namespace {
template <class FT, class B>
bool boxes_may_reach_in(const B& far, const B& near, const B& target) {
  // Coordinate k of f + s (f - n) = a - b, a in (1 + s) [far.lo, far.hi], b in s [near.lo,
  // near.hi], ranges over [far.lo + s (far.lo - near.hi), far.hi + s (far.hi - near.lo)]; it must
  // meet [target.lo, target.hi]. Each condition reads alpha s <= beta.
  FT s_min(0), s_max(0);
  bool bounded = false;
  const auto constrain = [&](const FT& alpha, const FT& beta) -> bool {
    if (CGAL::is_zero(alpha)) return static_cast<bool>(!(beta < 0));
    const FT q = beta / alpha;
    if (alpha > 0) {
      if (!bounded || q < s_max) s_max = q;
      bounded = true;
    } else if (q > s_min) {
      s_min = q;
    }
    return true;
  };
  for (int k = 0; k < 3; ++k) {
    if (!constrain(far.lo[k] - near.hi[k], target.hi[k] - far.lo[k])) return false;
    if (!constrain(near.lo[k] - far.hi[k], far.hi[k] - target.lo[k])) return false;
  }
  return !bounded || static_cast<bool>(!(s_max < s_min));
}
}  // namespace

bool boxes_may_reach(const Box3& far, const Box3& near, const Box3& target) {
  return boxes_may_reach_in<Rational>(far, near, target);
}

bool boxes_may_reach(const Interval_box& far, const Interval_box& near, const Interval_box& target) {
  return maybe([&] { return boxes_may_reach_in<Interval>(far, near, target); });
}

bool boxes_reach(const Box3& far, const Box3& near, const Box3& target, const Interval_box& ifar, const Interval_box& inear,
                 const Interval_box& itarget) {
  // Every comparison certain: the interval run takes the rational run's branches (its numbers
  // enclose the rational ones), so its answer is the rational answer.
  return filtered([&] { return boxes_may_reach_in<Interval>(ifar, inear, itarget); },
                  [&] { return boxes_may_reach_in<Rational>(far, near, target); });
}

Interval_box to_interval_box(const Box3& b) {
  Interval_box out;
  for (int k = 0; k < 3; ++k) {
    out.lo[k] = to_interval(b.lo[k]);
    out.hi[k] = to_interval(b.hi[k]);
  }
  return out;
}

// Can a half-line {f + s (f - n) : s >= 0} with f on the segment [f0, f0 + df] and n on
// [n0, n0 + dn] reach the box [lo, hi]? Substituting a = (1 + s) alpha, b = s beta makes the
// question a linear program in (s, a, b); Fourier-Motzkin elimination in interval arithmetic
// proves infeasibility ("false") or gives up ("true"): a conservative, exact-safe filter (rows
// whose coefficient has an uncertain sign are dropped, which only relaxes the system).
bool half_lines_may_reach(const Q3& f0, const Q3& df, const Q3& n0, const Q3& dn, const Q3& lo, const Q3& hi) {
  I3 a, b, c, d, l, h;
  for (int k = 0; k < 3; ++k) {
    a[k] = to_interval(f0[k]);
    b[k] = to_interval(df[k]);
    c[k] = to_interval(n0[k]);
    d[k] = to_interval(dn[k]);
    l[k] = to_interval(lo[k]);
    h[k] = to_interval(hi[k]);
  }
  return half_lines_may_reach(a, b, c, d, l, h);
}

namespace {
struct Row {
  Interval a[3];
  bool zero[3];
  Interval c;  // a . x <= c
};
bool is_exact_zero(const Interval& x) { return x.inf() == 0 && x.sup() == 0; }
}  // namespace

bool half_lines_may_reach(const I3& f0, const I3& df, const I3& n0, const I3& dn, const I3& lo, const I3& hi) {
  CGAL::Protect_FPU_rounding<true> guard;
  // Rows are kept in per-thread buffers: this runs millions of times in the skeleton.
  thread_local std::vector<Row> rows, pos, neg, next;
  rows.clear();
  const auto add = [&](std::array<double, 3> exact_coeffs, const Interval& c) {
    Row r;
    for (int i = 0; i < 3; ++i) {
      r.zero[i] = exact_coeffs[i] == 0;
      r.a[i] = Interval(exact_coeffs[i]);
    }
    r.c = c;
    rows.push_back(r);
  };
  add({-1, 0, 0}, Interval(0));
  add({0, -1, 0}, Interval(0));
  add({-1, 1, 0}, Interval(1));
  add({0, 0, -1}, Interval(0));
  add({-1, 0, 1}, Interval(0));
  for (int k = 0; k < 3; ++k) {
    const Interval fk = f0[k], nk = n0[k], dfk = df[k], dnk = dn[k];
    const Interval coef[3] = {fk - nk, dfk, -dnk};
    Row r1, r2;
    for (int i = 0; i < 3; ++i) {
      // An exactly zero interval comes from exactly zero data (a rational whose interval is a
      // point is that double); anything else keeps its (possibly uncertain) sign.
      const bool z = is_exact_zero(coef[i]);
      r1.a[i] = coef[i];
      r2.a[i] = -coef[i];
      r1.zero[i] = r2.zero[i] = z;
    }
    r1.c = hi[k] - fk;
    r2.c = fk - lo[k];
    rows.push_back(r1);
    rows.push_back(r2);
  }
  for (int var = 2; var >= 0; --var) {
    pos.clear();
    neg.clear();
    next.clear();
    for (const Row& r : rows) {
      if (r.zero[var]) next.push_back(r);
      else if (r.a[var].inf() > 0) pos.push_back(r);
      else if (r.a[var].sup() < 0) neg.push_back(r);
      // Sign unknown: drop the row. A relaxed system that is infeasible proves the original one
      // infeasible, so the filter stays conservative.
    }
    for (const Row& p : pos)
      for (const Row& q : neg) {
        // p.a[var] x_var + ... <= p.c and q.a[var] x_var + ... <= q.c with q.a[var] < 0:
        // multiply p by -q.a[var] > 0 and q by p.a[var] > 0 and add.
        const Interval mp = -q.a[var], mq = p.a[var];
        Row r;
        for (int i = 0; i < 3; ++i) {
          r.zero[i] = (i == var) || (p.zero[i] && q.zero[i]);
          r.a[i] = i == var ? Interval(0) : mp * p.a[i] + mq * q.a[i];
        }
        r.c = mp * p.c + mq * q.c;
        next.push_back(r);
      }
    rows.swap(next);
    if (rows.size() > 4000) return true;
  }
  // Only constants remain: 0 <= c for each.
  for (const Row& r : rows)
    if (r.c.sup() < 0) return false;
  return true;
}

}  // namespace penumbra::detail
