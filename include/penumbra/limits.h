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
// fraction, or a mesh file's coordinate. Measured (docs/scene-format.md, "Limits"): reading and
// checking 1,000 tetrahedra costs about 4 ms per object per 100 characters of their numbers; 128
// holds the exact decimal expansion of every double in the coordinate range below and the
// generator's rationals (at most 23 characters).
constexpr std::size_t max_number_length = 128;
// Size of a scene file or of a mesh file, in bytes (a scene is held as a tree of about 100
// bytes per number while it is read: a 98 MB scene took 8 GB).
constexpr std::size_t max_file_bytes = std::size_t(64) << 20;
// Points of one scene: the "vertices" of all objects and the vertices of their mesh files.
constexpr std::size_t max_scene_points = 1000000;
// Magnitude range of coordinates (scene points, the plane's frame, windows, query points):
// |x| <= max_coordinate, and every non-zero |x| >= min_coordinate.
// Written as powers of ten: the bounds are the exact decimals 10^15 and 10^-15.
constexpr double max_coordinate = 1e15;
constexpr double min_coordinate = 1e-15;
// The receiving plane's axes u, v: the sine of their angle, |u x v| / (|u| |v|), is at least
// this (a frame sheared beyond it makes the shadows' faces too thin for the arrangement's
// double-precision sampling: v = (1e12, 1, 0) fails, (1e10, 1, 0) works).
constexpr double min_plane_axes_sine = 1e-6;
// generate_scene (the CLI's and Python's `generate`): spheres k, points per sphere p, and all
// points k * p of one scene (measured: about 0.6 ms per point, k = 100, p = 20 in 1.2 s; the
// paper's scenes have at most 50 * 64 = 3,200 points).
constexpr int max_generate_k = 5000;
constexpr int max_generate_p = 10000;
constexpr long long max_generate_points = 20000;
// Bytes of an object's name, the '#k' of a mesh piece included (a name is printed on every line
// of `classify` and in every message: 20,000 points under a light named with 100,000 characters
// made a 2 GB output and std::bad_alloc).
constexpr std::size_t max_name_length = 256;
// Threads of one run (0 means every core).
constexpr int max_threads = 1024;

}  // namespace penumbra::limits
