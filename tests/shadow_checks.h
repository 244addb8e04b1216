// Checks of the exact shadows against the exact point classifier (an independent computation:
// it never builds an arrangement), shared by shadows_test and real_families_test: the exact maps
// and the regions of result.json read back as a user would, at random points.
#pragma once

#include "penumbra/shadows.h"
#include "penumbra/skeleton.h"
#include "penumbra/view.h"

#include <nlohmann/json.hpp>

#include <array>
#include <memory>
#include <random>
#include <string>
#include <utility>

namespace penumbra::testing {

struct Computed {
  Skeleton skeleton;
  std::unique_ptr<View_classifier> vc;
  Shadow_result result;
  nlohmann::json json;
};

// The skeleton (by default the one `penumbra shadows` computes: only the arcs step 2 can use),
// the classifier, the shadows (with the self-check of verify_grid^2 points when > 0; it throws
// Inconsistent_shadows as `penumbra shadows` does) and result.json parsed back.
std::unique_ptr<Computed> compute(const Scene& s, Skeleton_scope scope = Skeleton_scope::shadows, int verify_grid = 0);

// Rational point in the window with a random 2^20 grid position plus a prime-denominator offset.
std::pair<Rational, Rational> random_point(const Window& w, std::mt19937& rng);

// The classifier's label of layer `layer` (a light's name or "*") at (x, y).
Label truth(const Computed& c, const std::string& layer, const Rational& x, const Rational& y);

// 1. The exact maps: labels_at equals the classifier at n random points per layer (every point
// not on an edge; points the classifier puts exactly on a penumbra/full boundary are skipped).
void check_exact_maps(const Computed& c, int n, std::mt19937& rng, const std::string& what);

// 2. result.json read back: labels of n random points per layer away from every boundary (3
// tolerances), from the GeoJSON polygons, equal the classifier's; the regions of each layer tile
// the window; ring orientations.
void check_json_regions(const Computed& c, int n, std::mt19937& rng, const std::string& what);

using P2d = std::array<double, 2>;
double segment_distance(const P2d& p, const P2d& a, const P2d& b);
bool in_ring(const P2d& p, const nlohmann::json& ring);
double ring_area(const nlohmann::json& ring);

}  // namespace penumbra::testing
