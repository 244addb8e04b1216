// penumbra/window.h -- the rectangle of the receiving plane that results are clipped to.
//
// Invariant: x0 < x1 and y0 < y1, exact rationals in plane coordinates. Closed.
#pragma once

#include "penumbra/kernel.h"

namespace penumbra {

struct Window {
  Rational x0, y0, x1, y1;  // x0 < x1, y0 < y1
  bool contains(const Rational& x, const Rational& y) const { return x0 <= x && x <= x1 && y0 <= y && y <= y1; }
};

}  // namespace penumbra
