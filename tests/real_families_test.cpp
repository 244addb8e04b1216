// Issue 13's acceptance on the random degenerate families (generate.h: `boxes` and `city`,
// axis-aligned boxes with integer corners, touching one another and standing on the floor):
// 200 small scenes of each (k = 2 ... 6 non-light boxes), each through the shadows pipeline
// with its self-check (as `penumbra shadows`), and the labels of the exact maps and of
// result.json's regions compared with the exact classifier (an independent computation: it
// never builds an arrangement) at random points away from the boundaries, per light and
// combined (shadow_checks.h, the checks of ShadowsTouching and ShadowsResting).
//
// A scene the pipeline refuses (Inconsistent_shadows or another not-supported error: exit
// status 2 of `penumbra shadows`; the degenerate-scene support is not complete yet) is counted
// and its seed printed, not failed. A wrong label, an internal error or any other error fails.
// The scenes run in chunks of 25 (one ctest test each: 10-30 s in Release on a loaded 2-core
// machine); built with the sanitizers (PENUMBRA_SANITIZE_BUILD) only the first 5 of each chunk
// (40 per family).
#include "penumbra/error.h"
#include "penumbra/generate.h"
#include "penumbra/shadows.h"
#include "shadow_checks.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <iostream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

using namespace penumbra;

namespace {

constexpr int kChunk = 25;  // scenes per test
constexpr int kChunks = 8;  // 200 scenes per family
#ifdef PENUMBRA_SANITIZE_BUILD
constexpr int kPerChunk = 5;
#else
constexpr int kPerChunk = kChunk;
#endif
constexpr int kPoints = 150;  // random points per layer and check

// Scene i of a family: k = 2 + i mod 5, seed i + 1; boxes with two lights for every third scene.
Generator_options scene_options(Scene_family f, int i) {
  const int k = 2 + i % 5;
  const int lights = f == Scene_family::boxes && i % 3 == 2 ? 2 : 1;
  return penumbra::testing::generator_options(f, k, 4, static_cast<std::uint64_t>(i + 1), lights);
}

class Real_families : public ::testing::TestWithParam<std::tuple<Scene_family, int>> {};

TEST_P(Real_families, ShadowsAgreeWithTheClassifierOrAreRefused) {
  const auto [family, chunk] = GetParam();
  int answered = 0;
  std::vector<std::string> refused;
  for (int i = chunk * kChunk; i < chunk * kChunk + kPerChunk; ++i) {
    const Generator_options o = scene_options(family, i);
    const Scene s = generate_scene(o);
    SCOPED_TRACE(s.source);
    std::unique_ptr<penumbra::testing::Computed> c;
    try {
      c = penumbra::testing::compute(s, Skeleton_scope::shadows, 40);  // with the self-check, as penumbra shadows
    } catch (const Error& e) {
      if (e.kind() != Error_kind::not_supported) {
        ADD_FAILURE() << s.source << ": " << error_kind_name(e.kind()) << " error: " << e.what();
        continue;
      }
      refused.push_back(s.source + ": " + std::string(e.what()).substr(0, 160));
      continue;
    }
    std::mt19937 rng(static_cast<std::uint32_t>(1000 + i));
    penumbra::testing::check_exact_maps(*c, kPoints, rng, s.source);
    penumbra::testing::check_json_regions(*c, kPoints, rng, s.source);
    ++answered;
  }
  std::cout << family_name(family) << " scenes " << chunk * kChunk << " .. " << chunk * kChunk + kPerChunk - 1
            << ": answered " << answered << ", refused " << refused.size() << "\n";
  for (const std::string& r : refused) std::cout << "  refused: " << r << "\n";
}

INSTANTIATE_TEST_SUITE_P(BoxesAndCity, Real_families,
                         ::testing::Combine(::testing::Values(Scene_family::boxes, Scene_family::city),
                                            ::testing::Range(0, kChunks)),
                         [](const ::testing::TestParamInfo<std::tuple<Scene_family, int>>& info) {
                           return family_name(std::get<0>(info.param)) + "_" + std::to_string(std::get<1>(info.param));
                         });

}  // namespace
