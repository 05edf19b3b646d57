// The bake report's stereo-matcher fields (issue 23, interfaces.md "Additions"): present for
// every keyframe, consistent with their detail, identical for 1 and 2 threads, and the same
// numbers `verify` measures with the GL renderer on the baked file (within the two renderers'
// pixel differences).
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadJson(const fs::path& p) {
  return nlohmann::json::parse(test::ReadAll(p));
}

TEST(MatcherReport, FieldsThreadInvariantAndAgreeWithVerify) {
  const fs::path dir = test::MakeTempDir("matcher_report");
  const fs::path mesh = test::SharedMeshPath("spot.obj");
  ASSERT_TRUE(fs::exists(mesh)) << mesh;
  nlohmann::json k[2];
  for (int t = 1; t <= 2; ++t) {
    std::string stem = "t";
    stem += std::to_string(t);
    const fs::path glb = dir / (stem + ".glb"), report = dir / (stem + ".json");
    const test::CliResult r =
        test::RunCli({"bake", mesh.string(), "-o", glb.string(), "--size", "256x256", "--objective",
                      "ratio", "--report", report.string(), "--threads", std::to_string(t), "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    k[t - 1] = ReadJson(report)["inputs"][0]["keyframes"][0];
  }
  for (const char* key :
       {"depth_matcher_initial", "depth_matcher", "depth_matcher_offsets", "depth_matcher_detail",
        "depth_matcher_lines_initial", "depth_matcher_lines", "depth_matcher_lines_offsets",
        "depth_matcher_lines_detail"}) {
    ASSERT_TRUE(k[0].contains(key)) << key;
    EXPECT_EQ(k[0][key], k[1][key]) << key << " differs between 1 and 2 threads";
  }
  const nlohmann::json& d = k[0]["depth_matcher_detail"];
  EXPECT_EQ(d["offsets"]["rmse_px"], k[0]["depth_matcher_offsets"]);
  EXPECT_EQ(d["initial"]["rmse_px"], k[0]["depth_matcher_initial"]);
  for (const char* s : {"initial", "light", "offsets"}) {
    const double rmse = d[s]["rmse_px"], within = d[s]["within_1px"];
    EXPECT_GT(rmse, 0.0) << s;
    EXPECT_LT(rmse, 5.0) << s;  // a toon sphere-like animal: well under the disparity range
    EXPECT_GT(within, 0.5) << s;
    EXPECT_LE(within, 1.0) << s;
    EXPECT_GT(d[s]["scored_pixels"].get<int>(), 2000) << s;
  }

  // verify renders the same pairs with the GL reference renderer.
  const fs::path vr = dir / "verify.json";
  const test::CliResult v = test::RunCli(
      {"verify", (dir / "t1.glb").string(), "--size", "256x256", "--report", vr.string(), "-q"});
  ASSERT_TRUE(v.code == 0 || v.code == 5) << v.err;
  const nlohmann::json m = ReadJson(vr)["keyframes"][0]["matcher"];
  EXPECT_NEAR(m["baked"]["rmse_px"].get<double>(), k[0]["depth_matcher_offsets"].get<double>(),
              0.1 * k[0]["depth_matcher_offsets"].get<double>() + 0.05);
  EXPECT_NEAR(m["initial"]["rmse_px"].get<double>(), k[0]["depth_matcher_initial"].get<double>(),
              0.1 * k[0]["depth_matcher_initial"].get<double>() + 0.05);
  // With lines: the bake's CPU-drawn lines on its eyes against verify's GL renders of the file.
  EXPECT_NEAR(m["baked_lines"]["rmse_px"].get<double>(),
              k[0]["depth_matcher_lines_offsets"].get<double>(),
              0.1 * k[0]["depth_matcher_lines_offsets"].get<double>() + 0.05);
  EXPECT_NEAR(m["initial_lines"]["rmse_px"].get<double>(),
              k[0]["depth_matcher_lines_initial"].get<double>(),
              0.1 * k[0]["depth_matcher_lines_initial"].get<double>() + 0.05);
  EXPECT_EQ(k[0]["depth_matcher_lines_detail"]["offsets"]["rmse_px"],
            k[0]["depth_matcher_lines_offsets"]);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st

namespace st {
namespace {

// The matcher's eye images carry the input's albedo (issue 21's texture into issue 23's eyes):
// the textured Spot glTF against the untextured Spot OBJ, same shape and default view — the
// texture's edges give the matcher points to match that two flat tones do not.
TEST(MatcherReport, TextureEdgesReachTheMatchersEyeImages) {
  const fs::path dir = test::MakeTempDir("matcher_texture");
  const fs::path textured = test::TexturedAssetPath("spot_textured.glb");
  const fs::path plain = test::SharedMeshPath("spot.obj");
  ST_REQUIRE_FILE(textured);
  ST_REQUIRE_FILE(plain);
  double rmse[2] = {0, 0};
  const fs::path inputs[2] = {textured, plain};
  for (int i = 0; i < 2; ++i) {
    const fs::path report = dir / (std::to_string(i) + ".json");
    const test::CliResult r = test::RunCli(
        {"bake", inputs[i].string(), "-o", (dir / (std::to_string(i) + ".glb")).string(), "--size",
         "256x256", "--objective", "ratio", "--report", report.string(), "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    rmse[i] = ReadJson(report)["inputs"][0]["keyframes"][0]["depth_matcher_initial"].get<double>();
  }
  std::printf("matcher RMSE, front light: textured %.4f px, plain %.4f px\n", rmse[0], rmse[1]);
  EXPECT_LT(rmse[0], 0.8 * rmse[1]);  // measured 0.214 vs 0.331 px
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
