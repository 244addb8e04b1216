// Test helpers: test data paths, an independent brute-force visibility oracle, running the CLI,
// expectations on penumbra::Error.
#pragma once

#include "penumbra/error.h"
#include "penumbra/generate.h"
#include "penumbra/kernel.h"
#include "penumbra/scene.h"
#include "penumbra/view.h"
#include "penumbra/window.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <exception>
#include <random>
#include <string>
#include <vector>

namespace penumbra::testing {

std::string data(const std::string& name);  // path of tests/data/NAME
Scene load(const std::string& name);        // read_scene(data(name))

// Options of a generated scene of the paper's families.
Generator_options generator_options(Scene_family family, int k, int p, std::uint64_t seed, int lights = 1);

// Brute force, independent of View_classifier: many exact points l of the light's faces that
// face q, and for each two exact segment/polytope tests of [q, l) against every other object:
// whether it meets the closed object, and whether it is blocked by the blocking rule of
// docs/classifier.md (it meets the interior of a solid or the relative interior of a flat
// polygon; a segment that only touches boundaries, e.g. through the common edge of two
// touching squares, is not blocked).
//
// Objects resting on the plane (docs/classifier.md, the footprint rule): when q lies in an object
// (closed; for q on the plane that is its footprint O n Pi, boundary included) `footprint` is set
// and no segment is tested: q receives no light, only umbra is consistent. Otherwise q is in no
// object, and the same two tests decide, unchanged: a segment from q rises into z > 0 at once
// (or runs along the plane to a point of a resting light's footprint), and meets a resting object
// like any other; sliding along its footprint face or grazing its edges on the plane touches the
// closed object without meeting its interior (not blocked), like any contact of the blocking rule.
struct Brute_result {
  int samples = 0;
  int meets = 0;    // segments meeting another object (closed sets)
  int blocked = 0;  // segments blocked (interiors; an open condition): blocked <= meets
  bool footprint = false;  // q lies in an object resting on the plane (then samples = 0)
};
Brute_result brute_force(const Scene& scene, int light_object, const Rational& x, const Rational& y, int samples,
                         std::mt19937& rng);

// The closed object as inequalities n.x + c <= 0 (faces; for a flat polygon also its side walls).
std::vector<std::pair<Vector_3, Rational>> inequalities(const Polytope& P);

// Whether the closed segment [a, b] meets the closed object (exact).
bool closed_segment_meets(const Polytope& P, const Point_3& a, const Point_3& b);

// The blocking rule (exact): whether the open segment (a, b) meets the interior of a solid P,
// or the relative interior of a flat P (crossing it, or lying in its plane and overlapping it).
bool segment_blocked(const Polytope& P, const Point_3& a, const Point_3& b);

// Whether a label is consistent with a brute-force result: a sample meeting an object rules
// out full; a blocked sample (an open set of the light hidden) rules out full and
// penumbra/full; a sample meeting nothing (an open set seen) rules out umbra; a point of a
// footprint must be umbra.
bool consistent(Label l, const Brute_result& b);

// Both witnesses: some sample blocked and some sample free: the label must be penumbra.
inline bool both_witnesses(const Brute_result& b) { return !b.footprint && b.blocked > 0 && b.meets < b.samples; }

// Whether the point (x, y) of the plane lies in some object of the scene (closed): for a resting
// object, in its footprint (exact, from the objects' inequalities).
bool in_some_object(const Scene& scene, const Rational& x, const Rational& y);

// Runs the penumbra binary with arguments; returns the exit status and captures output.
struct Run {
  int status = -1;
  std::string out, err;
};
Run run_cli(const std::string& args, const std::string& stdin_text = "");

std::string temp_dir();  // a fresh directory under /tmp

// n rational points drawn uniformly in the window (odd numerators over 2000002: off the grid of
// short rationals that curves and window sides go through).
std::vector<std::pair<Rational, Rational>> random_points(const Window& w, int n, std::mt19937& rng);

// Expects fn() to throw an E (penumbra::Error or a subclass) of kind `kind` whose message
// contains `part`; fails the test (ADD_FAILURE) on no exception, another type, another kind or
// another message. Returns the message.
template <class E = Error, class F>
std::string expect_error_kind(F&& fn, Error_kind kind, const std::string& part = "") {
  try {
    fn();
  } catch (const E& e) {
    EXPECT_EQ(error_kind_name(e.kind()), std::string(error_kind_name(kind))) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "'" << part << "' not in: " << e.what();
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "an exception of another type: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no exception; expected a " << error_kind_name(kind) << " error mentioning '" << part << "'";
  return "";
}
}  // namespace penumbra::testing
