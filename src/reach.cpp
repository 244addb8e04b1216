// reach.cpp -- see reach.h.
#include "reach.h"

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

bool boxes_may_reach(const Box3& far, const Box3& near, const Box3& target) {
  // Coordinate k of f + s (f - n) = a - b, a in (1 + s) [far.lo, far.hi], b in s [near.lo,
  // near.hi], ranges over [far.lo + s (far.lo - near.hi), far.hi + s (far.hi - near.lo)]; it must
  // meet [target.lo, target.hi]. Each condition reads alpha s <= beta.
  Rational s_min = 0, s_max = 0;
  bool bounded = false;
  const auto constrain = [&](const Rational& alpha, const Rational& beta) {
    if (alpha == 0) return beta >= 0;
    const Rational q = beta / alpha;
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
  return !bounded || s_min <= s_max;
}

// Can a half-line {f + s (f - n) : s >= 0} with f on the segment [f0, f0 + df] and n on
// [n0, n0 + dn] reach the box [lo, hi]? Substituting a = (1 + s) alpha, b = s beta makes the
// question a linear program in (s, a, b); Fourier-Motzkin elimination in interval arithmetic
// proves infeasibility ("false") or gives up ("true"): a conservative, exact-safe filter (rows
// whose coefficient has an uncertain sign are dropped, which only relaxes the system).
bool half_lines_may_reach(const Q3& f0, const Q3& df, const Q3& n0, const Q3& dn, const Q3& lo, const Q3& hi) {
  CGAL::Protect_FPU_rounding<true> guard;
  struct Row {
    Interval a[3];
    bool zero[3];
    Interval c;  // a . x <= c
  };
  std::vector<Row> rows;
  const auto add = [&](std::array<double, 3> exact_coeffs, const Interval* iv, const Interval& c) {
    Row r;
    for (int i = 0; i < 3; ++i) {
      r.zero[i] = iv == nullptr ? exact_coeffs[i] == 0 : false;
      r.a[i] = iv == nullptr ? Interval(exact_coeffs[i]) : iv[i];
    }
    r.c = c;
    rows.push_back(r);
  };
  add({-1, 0, 0}, nullptr, Interval(0));
  add({0, -1, 0}, nullptr, Interval(0));
  add({-1, 1, 0}, nullptr, Interval(1));
  add({0, 0, -1}, nullptr, Interval(0));
  add({-1, 0, 1}, nullptr, Interval(0));
  for (int k = 0; k < 3; ++k) {
    const Interval fk = to_interval(f0[k]), nk = to_interval(n0[k]), dfk = to_interval(df[k]), dnk = to_interval(dn[k]);
    const Interval coef[3] = {fk - nk, dfk, -dnk};
    const Interval neg[3] = {-(fk - nk), -dfk, dnk};
    Row r1, r2;
    for (int i = 0; i < 3; ++i) {
      const bool z = (i == 0 ? f0[k] == n0[k] : i == 1 ? df[k] == 0 : dn[k] == 0);
      r1.a[i] = coef[i];
      r2.a[i] = neg[i];
      r1.zero[i] = r2.zero[i] = z;
    }
    r1.c = to_interval(hi[k]) - fk;
    r2.c = fk - to_interval(lo[k]);
    rows.push_back(r1);
    rows.push_back(r2);
  }
  for (int var = 2; var >= 0; --var) {
    std::vector<Row> pos, neg, next;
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
