// penumbra/generate.h -- the paper's random test scenes: k disjoint "random spheres" above Pi.
//
// Concept: object i is the convex hull of p distinct random points lying EXACTLY on the unit
// sphere around a rational centre c_i. The points are rational with one common denominator
// N = 1048573 (the prime 2^20 - 3): a random integer quaternion q = a + b i + c j + d k of norm
// a^2 + b^2 + c^2 + d^2 = N (uniform among them: (a, b, c) uniform in the cube |a|, |b|, |c| <=
// floor(sqrt(N)), kept when N - a^2 - b^2 - c^2 is a square d^2, the sign of d a fair coin)
// rotates i to the integer vector
//   (a^2 + b^2 - c^2 - d^2, 2 (b c + a d), 2 (b d - a c)),   of length exactly N,
// so the point c_i + that / N is exactly on the unit sphere. Points on a sphere are in convex
// position, so every object has exactly p hull vertices. All coordinates of a scene have
// denominators dividing 1000 N, as input read from decimal files shares a power of ten: the
// exact arithmetic downstream works on numbers about half the size that per-point denominators
// would give (measured: the skeleton of cube k = 30, p = 32 twice as fast).
// Invariants (exact): the scene passes validate_scene; centres are multiples of 1/1000 and
// pairwise at squared distance > 4 + 1/10 (strictly disjoint balls, hence disjoint hulls);
// the receiving plane is the default z = 0 and the lowest centre has z = 2, so every vertex has
// z >= 1. Determinism: no floating point and no std distributions anywhere; a splitmix64 stream
// seeded from (seed, family, k, p) and integer rejection sampling only, so the same options give
// a byte-identical scene_to_json on every machine (make_polytope numbers hulls canonically).
// Families (all lengths before the final translation; thousandths grid for centres):
//   cube    centres uniform in [0, s]^3, s = smallest integer with s^3 >= 42 k (k = 10 -> 8,
//           k = 30 -> 11, k = 50 -> 13): about 10 % of the cube's volume is filled.
//   slices  3 horizontal slices at heights 0, 3, 6 (spheres of different slices never meet);
//           slice j gets k / 3 spheres plus one when j < k mod 3; centres uniform in the square
//           [0, s]^2, s = smallest integer with s^2 >= 3.5 k.
//   cone    the last sphere S(k-1) sits at the apex of a downward cone of half-angle 45 degrees;
//           the other k - 1 lie on 3 slices at depths d0 (j + 1), j = 0, 1, 2, below the apex,
//           d0 = max(3, ceil(sqrt(k - 1) / 2)), with centres uniform in the disk of radius equal
//           to the depth; slice j gets a share of the k - 1 proportional to (j + 1)^2 (largest
//           remainder, ties to the lower slice).
// Lights: cube and slices: the `lights` spheres with the highest centres (ties: lower index).
//         cone: the apex sphere, plus the `lights - 1` highest other spheres (ties: lower index).
// Names "S0", "S1", ... in generation order; Scene_object::origin = "generated".
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra {

enum class Scene_family { cube, slices, cone };

struct Generator_options {
  Scene_family family = Scene_family::cube;
  int k = 10;              // number of spheres, >= 1 (cone: >= 2)
  int p = 16;              // points per sphere, >= 4
  std::uint64_t seed = 1;
  int lights = 1;          // 1 <= lights <= k
};

// "cube" | "slices" | "cone"; anything else throws Error (bad input) listing the three.
Scene_family parse_family(const std::string& name);
std::string family_name(Scene_family family);

// A generated scene together with the exact centre of each object's sphere
// (centres[i] belongs to scene.objects[i]).
struct Generated_scene {
  Scene scene;
  std::vector<Point_3> centres;
};

// Throws Error (error.h): bad input for bad options (p < 4, k < 1, cone with k < 2, lights
// outside [1, k]), not supported when the rejection sampling gives up (cannot happen for the
// densities above in practice).
Generated_scene generate_scene_with_centres(const Generator_options& opt);
Scene generate_scene(const Generator_options& opt);

}  // namespace penumbra
