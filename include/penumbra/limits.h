// penumbra/limits.h -- the bounds penumbra puts on its input, in one place.
//
// Concept: an input beyond one of these bounds is refused with a bad-input Error (error.h) whose
// message names the file, the object or option, the value and the bound; none is silently
// clamped. They keep every run bounded in time and memory and keep the interval filters'
// doubles finite (docs/scene-format.md lists them for users). Exactness is unaffected: inside
// the bounds every decision stays exact.
#pragma once

#include <cstddef>

namespace penumbra::limits {

// JSON nesting depth of a scene file (a valid scene nests at most 5 levels).
constexpr int max_json_depth = 64;
// Characters of one number as written (digits, sign, point, exponent, "/"): a decimal, a
// fraction, or a mesh file's coordinate.
constexpr std::size_t max_number_length = 1000;
// Size of a scene file or of a mesh file, in bytes.
constexpr std::size_t max_file_bytes = std::size_t(1) << 30;
// Magnitude range of coordinates (scene points, the plane's frame, windows, query points):
// |x| <= max_coordinate, and every non-zero |x| >= min_coordinate.
constexpr double max_coordinate = 1e15;
constexpr double min_coordinate = 1e-15;
// Threads of one run (0 means every core).
constexpr int max_threads = 1024;

}  // namespace penumbra::limits
