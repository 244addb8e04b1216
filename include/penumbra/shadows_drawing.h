// penumbra/shadows_drawing.h -- the picture of a shadows result (src/shadows_drawing.cpp).
//
// Concept: one layer of a Shadow_result (shadows.h) as a Drawing (drawing.h): the three regions
// in the legend's colours (colour.h), the kept boundaries in black and, on request, the unfiltered
// edges of arrangements (a) (red) and (b) (blue) with ticks on their lit side. Doubles only: the
// picture is drawn from the result's polylines and never feeds a decision.
#pragma once

#include "penumbra/drawing.h"
#include "penumbra/shadows.h"

#include <string>

namespace penumbra {

// The picture of one layer ("*" by default): the three regions and, when `curves` is set and the
// layer kept them (Shadow_options::keep_arrangement_curves), the edges of arrangements (a) (red)
// and (b) (blue) and the kept boundaries. Throws a bad-input Error for a layer that does not exist.
Drawing shadows_drawing(const Shadow_result& result, const std::string& layer = "*", bool curves = false);

}  // namespace penumbra
