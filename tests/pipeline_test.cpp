// The pipeline entry point (pipeline.h): option checks, the same result as the stages wired by
// hand, the error kinds; read_points (io.h); write_files_atomically (files.h).
#include "penumbra/files.h"
#include "penumbra/io.h"
#include "penumbra/limits.h"
#include "penumbra/pipeline.h"
#include "penumbra/shadows.h"
#include "penumbra/skeleton.h"
#include "penumbra/view.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

using namespace penumbra;
using penumbra::testing::data;
using penumbra::testing::load;

namespace {

Window square(const Rational& h) { return Window{-h, -h, h, h}; }

// The kind and message of the Error `f` throws (fails the test when it throws none).
template <class F>
std::pair<Error_kind, std::string> error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return {e.kind(), e.what()};
  }
  ADD_FAILURE() << "no penumbra::Error thrown";
  return {Error_kind::internal, ""};
}

void expect_bad(const Pipeline_options& o, const std::string& words) {
  const auto [kind, what] = error_of([&] { validate_pipeline_options(o); });
  EXPECT_EQ(kind, Error_kind::bad_input) << what;
  EXPECT_NE(what.find(words), std::string::npos) << what;
}

// result.json without its timings ("seconds").
std::string without_seconds(const std::string& json) {
  const auto i = json.find("\"seconds\"");
  return i == std::string::npos ? json : json.substr(0, i);
}

Scene two_lights() { return generate_scene(penumbra::testing::generator_options(Scene_family::cone, 6, 8, 21, 2)); }

}  // namespace

TEST(Pipeline, ThreadsMustBeZeroOrWithinTheLimit) {
  Pipeline_options o;
  for (int t : {0, 1, limits::max_threads}) {
    o.threads = t;
    EXPECT_NO_THROW(validate_pipeline_options(o)) << t;
  }
  for (int t : {-1, -3, limits::max_threads + 1, 100000}) {
    o.threads = t;
    expect_bad(o, "threads: " + std::to_string(t));
  }
}

TEST(Pipeline, ToleranceMustBeFiniteAndNotNegative) {
  Pipeline_options o;
  for (double t : {std::nan(""), std::numeric_limits<double>::infinity(), -1.0, -0.0 - 1e-9}) {
    o.tolerance = t;
    expect_bad(o, "tolerance");
  }
  o.tolerance = 0;  // the default
  EXPECT_NO_THROW(validate_pipeline_options(o));
}

TEST(Pipeline, ToleranceHasAFloorRelativeToTheWindow) {
  Pipeline_options o;
  o.window = square(1);  // diagonal 2 sqrt 2: floor 2.83e-7
  o.tolerance = 1e-12;
  expect_bad(o, "below 1e-07 of the window's diagonal");
  o.tolerance = 2.8e-7;
  expect_bad(o, "tolerance");
  o.tolerance = 2.9e-7;
  EXPECT_NO_THROW(validate_pipeline_options(o));
  EXPECT_NO_THROW(validate_tolerance(1e-3, square(1)));
  EXPECT_THROW(validate_tolerance(1e-300, square(1)), Error);
}

TEST(Pipeline, WindowCoordinatesAndSidesAreBounded) {
  Pipeline_options o;
  o.window = Window{Rational(0), Rational(0), Rational(1e30), Rational(1)};
  expect_bad(o, "window: x1");
  o.window = Window{Rational(0), Rational(0), Rational(1e308), Rational(1)};
  expect_bad(o, "outside the coordinate range");
  o.window = Window{Rational(0), Rational(0), Rational(1), Rational(1)};
  o.window->y1 = Rational(1) / Rational(CGAL::Gmpz("1" + std::string(400, '0')));  // 1e-400
  expect_bad(o, "window: y1");
  o.window = Window{Rational(0), Rational(0), Rational(1), Rational(1, 10000000)};  // 1e-7 high, 1 wide
  expect_bad(o, "the height");
  o.window = Window{Rational(1000000), Rational(0), Rational(1000000) + Rational(1, 10000000), Rational(1)};  // narrow far out
  expect_bad(o, "the width");
  o.window = Window{Rational(1), Rational(0), Rational(0), Rational(1)};
  expect_bad(o, "x0 < x1");
  o.window = Window{Rational(-1000), Rational(-1000), Rational(1000), Rational(1000)};
  EXPECT_NO_THROW(validate_pipeline_options(o));
}

TEST(Pipeline, SameResultAsTheStagesWiredByHand) {
  const Scene scene = load("four_triangles.json");
  Pipeline_options o;
  o.threads = 1;
  const Shadow_result got = shadows_of_scene(scene, o);
  ASSERT_FALSE(got.timings.empty());
  EXPECT_EQ(got.timings.front().first, "skeleton");
  Skeleton_options sko;
  sko.threads = 1;
  sko.scope = Skeleton_scope::shadows;
  const Skeleton sk = compute_skeleton(scene, sko);
  const View_classifier vc(scene);
  const Shadow_result want = compute_shadows(scene, sk, vc, Shadow_options());
  EXPECT_EQ(without_seconds(shadows_to_json(got)), without_seconds(shadows_to_json(want)));
  // The phases of the stages, after the skeleton's, in the same order.
  ASSERT_EQ(got.timings.size(), want.timings.size() + 1);
  for (std::size_t i = 0; i < want.timings.size(); ++i) EXPECT_EQ(got.timings[i + 1].first, want.timings[i].first);
}

TEST(Pipeline, PhaseNamesAreTheOnesResultJsonAlwaysHad) {
  const Scene scene = two_lights();  // verify and output of "*" too
  Pipeline_options o;
  o.keep_arrangement_curves = true;
  const Shadow_result r = shadows_of_scene(scene, o);
  std::vector<std::string> names;
  for (const auto& [n, s] : r.timings) names.push_back(n);
  EXPECT_EQ(names, (std::vector<std::string>{"skeleton", "traces", "trim", "side_marks", "arrangement_a", "filter_a",
                                             "arrangement_b", "filter_b", "map", "verify", "output", "combined"}));
}

TEST(Pipeline, AnIncompleteSkeletonIsRefusedNamingWhatItSkipped) {
  // No scene of tests/data is refused any more (degenerate/packed_boxes.json was the example until
  // 2026-12-22), so the refusal is made by hand: the skeleton of that degenerate scene without its
  // candidate curves (footprints, ev planes, windows) leaves boundaries out, the self-check finds
  // one, and the message users see (inconsistency_message, as shadows_of_scene and the CLI build
  // it) names the file, what the skeleton skipped and the first defect of general position.
  const Scene scene = load("degenerate/packed_boxes.json");
  Skeleton_options so;
  so.scope = Skeleton_scope::shadows;
  Skeleton sk = compute_skeleton(scene, so);
  ASSERT_FALSE(sk.candidates.empty());
  sk.candidates.clear();
  const View_classifier vc(scene);
  Shadow_options o;
  o.verify_grid = 40;
  try {
    (void)compute_shadows(scene, sk, vc, o);
    ADD_FAILURE() << "a map without its footprints passed the self-check";
  } catch (const Inconsistent_shadows& e) {
    const std::string what = inconsistency_message(scene, sk, e);
    EXPECT_NE(what.find("packed_boxes.json"), std::string::npos) << what;
    EXPECT_NE(what.find("the skeleton skipped"), std::string::npos) << what;
    EXPECT_NE(what.find("not in general position"), std::string::npos) << what;
  }
  // The whole skeleton passes: the same scene through the pipeline is answered.
  EXPECT_NO_THROW((void)shadows_of_scene(scene, Pipeline_options()));
}

TEST(Pipeline, ALightRankOutOfRangeIsBadInput) {
  const Scene scene = load("four_triangles.json");
  Pipeline_options o;
  o.light_rank = 1;
  EXPECT_EQ(error_of([&] { shadows_of_scene(scene, o); }).first, Error_kind::bad_input);
}

TEST(Pipeline, Gain3IsComputedOnTheResult) {
  const Scene scene = two_lights();
  const Shadow_result r = shadows_of_scene(scene, Pipeline_options());
  std::size_t ea = 0, ka = 0, eb = 0, kb = 0;
  for (const Shadow_layer& L : r.layers) {
    if (L.light == "*") continue;
    ea += L.a.edges;
    ka += L.a.kept_edges;
    eb += L.b.edges;
    kb += L.b.kept_edges;
    EXPECT_DOUBLE_EQ(L.a.gain3(), L.a.edges ? double(L.a.edges - L.a.kept_edges) / L.a.edges : 0.0);
  }
  ASSERT_GT(ea, 0u);
  EXPECT_DOUBLE_EQ(r.gain3_a(), double(ea - ka) / ea);
  EXPECT_DOUBLE_EQ(r.gain3_b(), eb ? double(eb - kb) / eb : 0.0);
  EXPECT_EQ(Arrangement_counts().gain3(), 0.0);
}

TEST(ReadPoints, ExactCoordinatesCommentsAndBlankLines) {
  std::istringstream in("0 0\n# a comment\n\n  1/3 -2.5e-1  # trailing\n7 8\n");
  const auto pts = read_points(in, "pts");
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[1].x, Rational(1, 3));
  EXPECT_EQ(pts[1].y, Rational(-1, 4));
  EXPECT_EQ(pts[1].x_text, "1/3");
  EXPECT_EQ(pts[1].y_text, "-2.5e-1");
  EXPECT_EQ(pts[1].line, 4);
  EXPECT_EQ(pts[2].line, 5);
}

TEST(ReadPoints, ErrorsNameTheFileAndLine) {
  const auto bad = [](const std::string& text, const std::string& words) {
    std::istringstream in(text);
    const auto [kind, what] = error_of([&] { read_points(in, "pts.txt"); });
    EXPECT_EQ(kind, Error_kind::bad_input) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  };
  bad("0 0\n1\n", "pts.txt:2: expected two numbers");
  bad("0 0\n1 2 3\n", "pts.txt:2: expected two numbers");
  bad("0 x\n", "pts.txt:1: ");
  bad("0 1e16\n", "pts.txt:1: '1e16' is outside the coordinate range");
  bad("0 1e-16\n", "pts.txt:1: '1e-16' is outside the coordinate range");
  bad("0 0\n" + std::string(1001, '1') + " 0\n", "pts.txt:2: a number of 1001 characters");
}

TEST(ReadPoints, ANulByteIsAnErrorNotATruncation) {
  std::istringstream in(std::string("0 0\n1 1\0 junk\n2 2\n", 18));
  const auto [kind, what] = error_of([&] { read_points(in, "pts.txt"); });
  EXPECT_EQ(kind, Error_kind::bad_input);
  EXPECT_NE(what.find("pts.txt:2: the file contains a NUL byte"), std::string::npos) << what;
}

TEST(ReadPoints, AMissingFileIsBadInput) {
  EXPECT_EQ(error_of([] { read_points(penumbra::testing::temp_dir() + "/none.txt"); }).first, Error_kind::bad_input);
}

TEST(WriteFiles, AllOrNothing) {
  const std::string dir = penumbra::testing::temp_dir();
  EXPECT_THROW(write_files_atomically({{dir + "/a.json", "a"}, {dir + "/missing/b.png", "b"}}), Output_error);
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.json"));
  for (const auto& e : std::filesystem::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
  EXPECT_THROW(write_files_atomically({{dir + "/a.json", "a"}, {dir + "/./a.json", "b"}}), Output_error);
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.json"));
  write_files_atomically({{dir + "/a.json", "a"}, {dir + "/b.svg", "bb"}});
  std::ifstream a(dir + "/a.json"), b(dir + "/b.svg");
  std::string sa, sb;
  a >> sa;
  b >> sb;
  EXPECT_EQ(sa, "a");
  EXPECT_EQ(sb, "bb");
}
