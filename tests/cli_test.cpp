// The command-line tool: outputs, exit statuses, error messages, and no output file on failure.
#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>

using penumbra::testing::data;
using penumbra::testing::run_cli;

TEST(Cli, ClassifyReadsPointsAndPrintsLabels) {
  const auto r = run_cli("classify " + data("single_occluder.json"), "0 0\n# a comment\n\n2 0.5\n3 0\n7/2 1/3\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "0 0 umbra L=umbra\n2 0.5 penumbra L=penumbra\n3 0 penumbra/full L=penumbra/full\n7/2 1/3 full L=full\n");
}

TEST(Cli, ClassifyTwoLights) {
  const auto r = run_cli("classify " + data("light_behind_light.json"), "0 0\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "0 0 penumbra L1=full L2=umbra\n");
}

TEST(Cli, ClassifyRejectsBadPointLines) {
  const auto r = run_cli("classify " + data("single_occluder.json"), "0 0\n1 x\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("<stdin>:2:"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");  // nothing printed for the good lines either
}

TEST(Cli, InvalidSceneExitsWithStatus2AndWritesNoFile) {
  const std::string out = penumbra::testing::temp_dir() + "/ref.png";
  const auto r = run_cli("raster " + data("invalid/touching.json") + " --window -1 -1 1 1 --size 8 -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("touching.json:5: object 'O'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, EveryInvalidFileIsRejectedWithStatus2) {
  for (const auto& e : std::filesystem::directory_iterator(data("invalid"))) {
    const auto r = run_cli("check " + e.path().string());
    EXPECT_EQ(r.status, 2) << e.path();
    EXPECT_NE(r.err.find(e.path().filename().string()), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  }
}

TEST(Cli, RasterWritesAPng) {
  const std::string out = penumbra::testing::temp_dir() + "/ref.png";
  const auto r = run_cli("raster " + data("single_occluder.json") + " --window -4 -4 4 4 --size 16 8 -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_NE(r.err.find("16x8"), std::string::npos);
}

TEST(Cli, RasterUnknownLightIsAUsageError) {
  const std::string out = penumbra::testing::temp_dir() + "/ref.png";
  const auto r = run_cli("raster " + data("single_occluder.json") + " --window -4 -4 4 4 --size 8 --light X -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'X' is not a light"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, GenerateIsDeterministic) {
  const std::string d = penumbra::testing::temp_dir();
  const auto a = run_cli("generate cube --k 5 --p 8 --seed 7 -o " + d + "/a.json");
  const auto b = run_cli("generate cube --k 5 --p 8 --seed 7 -o " + d + "/b.json");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto ca = run_cli("check " + d + "/a.json");
  EXPECT_EQ(ca.status, 0) << ca.err;
  EXPECT_NE(ca.out.find("5 objects (1 lights)"), std::string::npos) << ca.out;
  std::ifstream fa(d + "/a.json"), fb(d + "/b.json");
  std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(sa, sb);
  EXPECT_FALSE(sa.empty());
}

TEST(Cli, UnknownCommandAndOption) {
  EXPECT_EQ(run_cli("frobnicate").status, 2);
  const auto r = run_cli("classify " + data("single_occluder.json") + " --pionts x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown option '--pionts'"), std::string::npos);
}

TEST(Cli, DemoWritesItsFiles) {
  const std::string d = penumbra::testing::temp_dir();
  const auto r = run_cli("demo --out " + d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d + "/scene.json"));
  EXPECT_TRUE(std::filesystem::exists(d + "/regions.png"));
  EXPECT_NE(r.out.find("regions.png"), std::string::npos);
}
