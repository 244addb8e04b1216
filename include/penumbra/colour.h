// penumbra/colour.h -- the colour of each label in every picture penumbra draws (the README's legend).
#pragma once

#include "penumbra/view.h"

#include <array>
#include <cstdint>

namespace penumbra {

// RGB of label `l`: umbra near black, penumbra grey-blue, full light cream, exactly on the
// penumbra/full boundary red.
inline std::array<std::uint8_t, 3> label_colour(Label l) {
  switch (l) {
    case Label::umbra: return {32, 32, 48};
    case Label::penumbra: return {128, 128, 150};
    case Label::full: return {250, 245, 220};
    case Label::penumbra_full: return {230, 60, 40};
  }
  return {0, 0, 0};
}

}  // namespace penumbra
