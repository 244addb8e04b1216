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
//
// Two families of degenerate scenes (issue 13), made of axis-aligned boxes with small integer
// coordinates: touching objects, objects resting on the floor z = 0, faces parallel to the
// light, equal heights, collinear and coplanar vertices everywhere. `k` is the number of
// non-light objects, the lights come on top of them (k + lights objects); `p` has no meaning
// and is ignored (it does not enter the random stream: any p gives the same scene; the CLI
// refuses --p for them). Same determinism as above (splitmix64 from (seed, family, k), integer
// rejection sampling, no floating point). Invariants (exact): every box has integer corners, no
// two objects' interiors meet (the generator tests the boxes' open intervals), the lights touch
// nothing, and the scene passes validate_scene (Scene::contacts, Scene::resting set).
//   boxes   k boxes "B0", "B1", ... with integer sides 1 to 3 inside [0, n]^2 x [0, 6],
//           n = smallest integer with n^2 >= 3 k (k = 2 -> 3, k = 6 -> 5, k = 200 -> 25). Each box
//           is, at random (1/2, 1/4, 1/4): placed against a box placed before, on a random side
//           (above, below or beside it) with its other two coordinates overlapping that box's or
//           meeting them at an end, so the two share part of a face, an edge or a corner; standing
//           on the floor (z = 0) at a random place; floating (bottom at z = 1 ... 5). A placement
//           that leaves the region or meets a placed box's interior is redrawn. B0 always stands on
//           the floor and B1 (k >= 2) is always placed against B0. Lights "L0",
//           "L1", ... (1 <= lights <= k): in a row along x (pitch 4), each at random an axis-aligned
//           flat rectangle (parallel to the box tops) or a box of height 1 or 2, sides 1 to 3, its
//           bottom 1 or 2 above the highest box top.
//   city    a grid of g x g blocks, g = smallest integer with g^2 >= k, block sides 2 to 4
//           (per column and per row), streets of width 1 or 2 between them; filled row by row,
//           each block gets one building (the whole block) or, at random when two are still to
//           place, two buildings sharing a wall (the block cut at an integer across its longer
//           side, x on ties); "B0", "B1", ..., every one standing on the floor, integer heights
//           1 to 6. One light "L0", the sky: a flat rectangle over the whole city [0, X] x [0, Y]
//           at height (tallest building) + max(X, Y). lights must be 1.
//   Generated_scene::centres are the centres of the objects' bounding boxes (lights last).
#pragma once

#include "penumbra/kernel.h"
#include "penumbra/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace penumbra {

enum class Scene_family { cube, slices, cone, boxes, city };

struct Generator_options {
  Scene_family family = Scene_family::cube;
  int k = 10;              // number of spheres, >= 1 (cone: >= 2); boxes, city: non-light boxes
  int p = 16;              // points per sphere, >= 4; ignored by boxes and city
  std::uint64_t seed = 1;
  int lights = 1;          // 1 <= lights <= k
};

// "cube" | "slices" | "cone" | "boxes" | "city"; anything else throws Error (bad input) listing them.
Scene_family parse_family(const std::string& name);
std::string family_name(Scene_family family);

// A generated scene together with the exact centre of each object's sphere
// (centres[i] belongs to scene.objects[i]).
struct Generated_scene {
  Scene scene;
  std::vector<Point_3> centres;
};

// Throws Error (error.h): bad input for bad options (p < 4 for the sphere families, k < 1, cone
// with k < 2, lights outside [1, k], city with lights != 1), not supported when the rejection sampling gives up (cannot happen for the
// densities above in practice).
Generated_scene generate_scene_with_centres(const Generator_options& opt);
Scene generate_scene(const Generator_options& opt);

}  // namespace penumbra
