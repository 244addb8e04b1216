// Hardening (issue 14), through the whole CLI: bad scenes and meshes end in exit status 2 with a
// message naming the file and the problem, never in a signal, an internal error or a runaway.
// Inputs are generated in a temporary folder.
#include "test_support.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <sys/wait.h>

using penumbra::testing::run_cli;

namespace {

std::string write(const std::string& dir, const std::string& name, const std::string& contents) {
  const std::string p = dir + "/" + name;
  std::ofstream(p, std::ios::binary) << contents;
  return p;
}

const char* kLight = R"({"name": "L", "light": true, "vertices": [[0, 0, 10], [1, 0, 10], [0, 1, 10]]})";

// Exit 2, a message naming `file` and containing `part`, no internal error.
void expect_bad_input(const penumbra::testing::Run& r, const std::string& file, const std::string& part) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

// The scene of tests/data/NAME with every coordinate multiplied by 10^e (as exact text).
std::string scaled(const std::string& json_text, int e) {
  std::string out;
  const std::string suffix = "e" + std::to_string(e);
  for (std::size_t i = 0; i < json_text.size();) {
    const char c = json_text[i];
    const bool starts_number = (std::isdigit(static_cast<unsigned char>(c)) || c == '-') && i > 0 &&
                               (json_text[i - 1] == '[' || json_text[i - 1] == ' ' || json_text[i - 1] == ',');
    if (!starts_number) {
      out += c;
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < json_text.size() && (std::isdigit(static_cast<unsigned char>(json_text[j])) || json_text[j] == '.')) ++j;
    out += json_text.substr(i, j - i) + suffix;
    i = j;
  }
  return out;
}

}  // namespace

TEST(CliHardening, DeeplyNestedSceneIsBadInput) {
  const std::string dir = penumbra::testing::temp_dir();
  const std::string f = write(dir, "deep.json", std::string(500000, '[') + std::string(500000, ']'));
  expect_bad_input(run_cli("check " + f), "deep.json", "nested more than");
  const std::string g = write(dir, "deep2.json", R"({"objects": [)" + std::string(kLight) + R"(], "comment": )" +
                                                     std::string(500000, '[') + std::string(500000, ']') + "}");
  expect_bad_input(run_cli("check " + g), "deep2.json", "nested more than");
}

TEST(CliHardening, BrokenMeshesAreBadInput) {
  const std::string dir = penumbra::testing::temp_dir();
  write(dir, "bad.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n");
  std::string stl(80, ' ');
  const std::uint32_t n = 1;
  stl.append(reinterpret_cast<const char*>(&n), 4);
  const float tri[12] = {0, 0, 1, 0, 0, 5, 1, 0, 5, 0, std::numeric_limits<float>::quiet_NaN(), 5};
  stl.append(reinterpret_cast<const char*>(tri), 48);
  stl.append(2, '\0');
  write(dir, "nan.stl", stl);
  write(dir, "w.obj", "v 0 0 5 1e99999\nv 1 0 5\nv 0 1 5\n");
  write(dir, "tiny.obj", "v 0 0 5\nv 1 0 5\nv 4.9e-324 1 5\n");
  const std::pair<const char*, const char*> cases[] = {{"bad.ply", "before any element"},
                                                       {"nan.stl", "not a finite number"},
                                                       {"w.obj", "too large or too small"},
                                                       {"tiny.obj", "limit 1e-15"},
                                                       {"missing.off", "does not exist"}};
  for (const auto& [mesh, part] : cases) {
    const std::string scene = write(dir, std::string(mesh) + ".json",
                                    R"({"objects": [)" + std::string(kLight) + R"(, {"name": "M", "mesh": ")" + mesh + "\"}]}");
    const auto t0 = std::chrono::steady_clock::now();
    expect_bad_input(run_cli("check " + scene), mesh, part);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0) << mesh;
  }
  const std::string longname = write(dir, "long.json", R"({"objects": [)" + std::string(kLight) +
                                                           R"(, {"name": "M", "mesh": ")" + std::string(300, 'm') + ".off\"}]}");
  expect_bad_input(run_cli("check " + longname), "long.json", "limit of 255");
}

TEST(CliHardening, ScaledScenesAreRefusedOrComputed) {
  std::ifstream in(penumbra::testing::data("triangle_light_generic.json"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string dir = penumbra::testing::temp_dir();
  for (int e : {300, -300, 20, -20}) {
    const std::string f = write(dir, "s" + std::to_string(e) + ".json", scaled(text, e));
    expect_bad_input(run_cli("shadows " + f + " -o " + dir + "/r.json"), f, "limit 1e");
    EXPECT_FALSE(std::filesystem::exists(dir + "/r.json"));
  }
  // Near the bounds: scaled by 1e13 and 1e-13, the scene runs to completion within 20 s.
  for (int e : {13, -13}) {
    const std::string f = write(dir, "n" + std::to_string(e) + ".json", scaled(text, e));
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_cli("shadows " + f + " -o " + dir + "/n.json");
    EXPECT_TRUE(r.status == 0 || r.status == 2) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0) << e;
  }
}

TEST(CliHardening, BadNamesAreBadInput) {
  const std::string dir = penumbra::testing::temp_dir();
  const std::string star = write(dir, "star.json", R"({"objects": [{"name": "*", "light": true, "vertices": [[0, 0, 10], [1, 0, 10], [0, 1, 10]]}]})");
  expect_bad_input(run_cli("classify " + star, "0 0\n"), "star.json", "must not be named '*'");
  const std::string nl = write(dir, "nl.json", R"({"objects": [{"name": "a\nb", "light": true, "vertices": [[0, 0, 10], [1, 0, 10], [0, 1, 10]]}]})");
  expect_bad_input(run_cli("classify " + nl, "0 0\n"), "nl.json", "control character");
}

TEST(CliHardening, HugeGenerateOptionsAreRefused) {
  const std::string dir = penumbra::testing::temp_dir();
  for (const char* opts : {"--k 100000 --p 4", "--k 10 --p 1000000", "--k 10000 --p 10000"}) {
    const auto r = run_cli(std::string("generate cube ") + opts + " -o " + dir + "/g.json");
    EXPECT_EQ(r.status, 2) << opts << ": " << r.err;
    EXPECT_NE(r.err.find("limit"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/g.json"));
  }
}

// Accepted scenes that `shadows` used to fail on (tests/data/hardening/, each file's comment says
// how): exit 0, well inside a few seconds, a result without non-finite numbers, and pictures.
// The tool's own self-check (a 40 x 40 grid of the maps against the exact classifier) runs on
// each; hardening_test checks the maps against the classifier at more points.
class CliHardeningScene : public ::testing::TestWithParam<const char*> {};

TEST_P(CliHardeningScene, ShadowsExitZero) {
  const std::string f = penumbra::testing::data(std::string("hardening/") + GetParam());
  const std::string dir = penumbra::testing::temp_dir();
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_cli("shadows " + f + " -o " + dir + "/result.json --svg " + dir + "/s.svg --curves");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_LT(seconds, 30.0);  // each takes under a second; the failures ran 20 s into bad_alloc
  std::ifstream in(dir + "/result.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"regions\""), std::string::npos);
  for (const char* bad : {"nan", "NaN", "inf"}) EXPECT_EQ(text.find(bad), std::string::npos) << bad;
  EXPECT_TRUE(std::filesystem::exists(dir + "/s.svg"));
  // classify reads the scene and answers a few points.
  const auto c = run_cli("classify " + f, "0 0\n1/3 -1/7\n2.5 2.5\n");
  EXPECT_EQ(c.status, 0) << c.err;
}

INSTANTIATE_TEST_SUITE_P(AcceptedScenes, CliHardeningScene,
                         ::testing::Values("digits28_cube.json", "digits100_cube.json", "fractions10_cube.json",
                                           "sliver_face.json", "sliver_faces_conic.json", "sliver_window_side.json"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           std::string n = i.param;
                           n = n.substr(0, n.find('.'));
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// The benchmarks' numeric options (bench/bench_common.h): a bad number is a message and exit 2
// (was an uncaught std::invalid_argument from std::stoi, or "12abc" read as 12).
TEST(CliHardening, BenchmarkOptionsAreChecked) {
  const std::string bench = std::filesystem::path(PENUMBRA_BINARY).parent_path().string() + "/bench/classify_bench";
  if (!std::filesystem::exists(bench)) GTEST_SKIP() << "no " << bench;
  const std::string dir = penumbra::testing::temp_dir();
  for (const char* opts : {"--k abc", "--k 12abc", "--k 0", "--p 99999999999", "--seed -1", "--threads x", "--points 1e6",
                           "--family sphere", "--k 5000 --p 10", "--k"}) {
    const std::string cmd = bench + " " + opts + " >" + dir + "/out 2>" + dir + "/err";
    const int st = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(st)) << opts;
    EXPECT_EQ(WEXITSTATUS(st), 2) << opts;
    std::ifstream in(dir + "/err");
    const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(err.rfind("classify_bench: ", 0), 0u) << opts << ": " << err;
    EXPECT_EQ(err.find("terminate"), std::string::npos) << err;
  }
}
