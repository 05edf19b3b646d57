// End to end: README command 1's steps (scripts/main-job.sh) on the default asset, with the
// binary this build made.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/test_util.h"

namespace st {
namespace {

TEST(MainJob, RunsOnDefaultAsset) {
  auto out = test::MakeTempDir("mainjob");
  std::string cmd = "bash '" + std::string(STEREOTOON_SOURCE_DIR) + "/scripts/main-job.sh' '" +
                    STEREOTOON_BINARY + "' '" + out.string() + "' > '" + (out / "log").string() +
                    "' 2>&1";
  int rc = std::system(cmd.c_str());
  ASSERT_EQ(rc, 0) << test::ReadAll(out / "log");
  auto j = nlohmann::json::parse(test::ReadAll(out / "inspect.json"));
  EXPECT_EQ(j["vertices"], 11533);
  EXPECT_EQ(j["triangles"], 23062);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_NE(test::ReadAll(out / "log").find("== done"), std::string::npos);
  EXPECT_NE(test::ReadAll(out / "log").find("verify: passed"), std::string::npos);
  // README's figures are this bake's (scripts/readme-figures.py; no hand-typed numbers).
  const std::string check = "python3 '" + std::string(STEREOTOON_SOURCE_DIR) +
                            "/scripts/readme-figures.py' '" + out.string() + "' --check '" +
                            STEREOTOON_SOURCE_DIR + "/README.md' > '" + (out / "readme").string() +
                            "' 2>&1";
  EXPECT_EQ(std::system(check.c_str()), 0)
      << test::ReadAll(out / "readme") << "\n"
      << test::ReadAll(out / "readme_figures.md");
  for (const char* f : {"spot.glb", "spot.drc", "spot_report.json", "spot_anaglyph.png",
                        "spot_sbs.png", "spot_before.png", "spot_after.png", "spot_t05.png",
                        "spot_verify.json"})
    EXPECT_GT(std::filesystem::file_size(out / f), 100u) << f;
  // The report follows interfaces.md and what the bake shows (light + offsets at the baked
  // aggressiveness) beats the starting light on both measures. The light alone need not: the
  // default depth objective may keep the start light when it is best once offsets are added.
  auto r = nlohmann::json::parse(test::ReadAll(out / "spot_report.json"));
  ASSERT_EQ(r["inputs"].size(), 1u);
  ASSERT_EQ(r["inputs"][0]["keyframes"].size(), 2u);
  for (const auto& k : r["inputs"][0]["keyframes"]) {
    EXPECT_GT(k["in_range_offsets"].get<double>(), k["in_range_initial"].get<double>());
    EXPECT_GE(k["in_range_offsets"].get<double>(), k["in_range"].get<double>());
    EXPECT_LT(k["depth_mse_harmonic_offsets"].get<double>(),
              k["depth_mse_harmonic_initial"].get<double>());
    EXPECT_GT(k["lines"]["strokes"].get<int>(), 0);
  }
  std::filesystem::remove_all(out);
}

TEST(MainJob, DefaultAssetIsTheSharedSpot) {
  ST_REQUIRE_FILE(test::SharedPath("assets/meshes/spot.obj"));
  const std::string a = test::ReadAll(std::filesystem::path(STEREOTOON_SOURCE_DIR) / "assets/spot.obj");
  const std::string b = test::ReadAll(test::SharedPath("assets/meshes/spot.obj"));
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

// The repository's copies of the textured Spot (tests/data/textured) are the shared ones.
TEST(MainJob, TexturedCopiesAreTheSharedFiles) {
  for (const char* name : {"spot_uv.obj", "spot_uv.mtl", "spot_texture.png", "spot_textured.glb"}) {
    ST_REQUIRE_FILE(test::SharedPath(std::string("assets/textured/") + name));
    const std::string own = test::ReadAll(test::TexturedAssetPath(name));
    ASSERT_FALSE(own.empty()) << name;
    EXPECT_EQ(own, test::ReadAll(test::SharedPath(std::string("assets/textured/") + name))) << name;
  }
}

}  // namespace
}  // namespace st
