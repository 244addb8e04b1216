// classical_brute.h (tests) -- a brute-force count of the classical skeleton's face nodes (FvE,
// FEE, FF; docs/skeleton.md), the oracle for src/skeleton_classical.cpp.
//
// Written apart from the library's code on purpose: every object is the intersection of closed
// half-spaces built here from the polytope's face planes (a flat polygon: its plane twice and one
// plane per side, oriented by another vertex); a line meets an object in the chord clipped by
// these half-spaces; "tangent" is "the chord is one point", "meets the face" is "the chord of the
// face's object is not empty"; free is "no other object's chord meets the closed segment spanning
// the contacts". No filter, no culling, no edge normals, no polygon sides: every feature tuple,
// exact GMP rationals. For small scenes only.
#pragma once

#include "penumbra/scene.h"

#include <cstddef>
#include <vector>

namespace penumbra::test {

struct Brute_classical {
  std::size_t fve = 0, fee = 0, ff = 0;
  std::size_t degenerate = 0;  // tuples skipped as non-generic (a vertex in a plane, a chord of one point, ...)
};

Brute_classical brute_classical_counts(const Scene& scene);

}  // namespace penumbra::test
