#include "penumbra/half_planes.h"

namespace penumbra {

namespace {

using P2 = Kernel::Point_2;

// Part of the convex polygon (counter-clockwise) where a x + b y + c <= 0.
std::vector<P2> clip(const std::vector<P2>& poly, const Rational& a, const Rational& b, const Rational& c) {
  std::vector<P2> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const P2& p = poly[i];
    const P2& q = poly[(i + 1) % n];
    const Rational fp = a * p.x() + b * p.y() + c, fq = a * q.x() + b * q.y() + c;
    if (fp <= 0) out.push_back(p);
    if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
      const Rational t = fp / (fp - fq);
      out.push_back(P2(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y())));
    }
  }
  // Drop repeated points (a vertex on the clipping line appears once; keep the ring simple).
  std::vector<P2> ring;
  for (const P2& p : out)
    if (ring.empty() || ring.back() != p) ring.push_back(p);
  while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  return ring;
}

}  // namespace

std::vector<P2> clip_to_half_planes(const Window& w, const std::vector<View_classifier::Half_plane_2>& hp) {
  std::vector<P2> poly{P2(w.x0, w.y0), P2(w.x1, w.y0), P2(w.x1, w.y1), P2(w.x0, w.y1)};
  for (const auto& h : hp) {
    poly = clip(poly, h.a, h.b, h.c);
    if (poly.size() < 3) return {};
  }
  return poly;
}

}  // namespace penumbra
