// `verify`: passes on a good bake of the default asset, exits 5 when the light was tampered
// with (the baked solution is then worse than the initial light) and when the stored ratios
// no longer match.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

#include "bake/read_baked.h"
#include "bake/write_baked.h"
#include "render/verify_baked.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

class Verify : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::MakeTempDir("verify"));
    const std::string src = STEREOTOON_SOURCE_DIR;
    auto r = test::RunBinary({"bake", src + "/assets/spot.obj", "--views",
                              src + "/assets/spot_views.json", "--size", "256x256", "-o",
                              (*dir_ / "spot.glb").string(), "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static void Write(const BakedAsset& a, const fs::path& p) {
    Result<std::vector<std::uint8_t>> bytes = EncodeGlb(a);
    ASSERT_TRUE(bytes.ok()) << bytes.status().message();
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
  }
  // A light straight behind the object: nearly all dark, worse than the front light.
  static void LightFromBehind(BakedAsset& a) {
    for (auto& k : a.keyframes) {
      const Eigen::Vector3d c = k.camera.target;
      k.light = c - 3.0 * (k.camera.eye - c);
    }
  }
  static fs::path* dir_;
};
fs::path* Verify::dir_ = nullptr;

TEST_F(Verify, GoodBakePasses) {
  auto r = test::RunBinary({"verify", (*dir_ / "spot.glb").string(), "--size", "256x256",
                            "--report", (*dir_ / "m.json").string()});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("verify: passed"), std::string::npos);
  EXPECT_TRUE(fs::exists(*dir_ / "m.json"));
}

TEST_F(Verify, TamperedLightFailsWithExit5) {
  Result<BakedAsset> a = ReadBakedFile(*dir_ / "spot.glb");
  ASSERT_TRUE(a.ok());
  LightFromBehind(*a);
  Write(*a, *dir_ / "tampered.glb");
  auto r = test::RunBinary({"verify", (*dir_ / "tampered.glb").string(), "--size", "256x256"});
  EXPECT_EQ(r.code, 5) << r.out << r.err;
  EXPECT_NE(r.err.find("worse than the initial light"), std::string::npos) << r.err;
}

// The with-lines matcher bound (issue 23: lines are what players see) on its own: the other
// bounds are switched off, the tampered (back) light leaves only the dark tone and the lines,
// which the matcher recovers worse than the front light with the same lines: exit 5, the
// failure names the lines; with the bound disabled the same file passes.
TEST_F(Verify, TamperedLightFailsTheWithLinesMatcherBound) {
  Result<BakedAsset> a = ReadBakedFile(*dir_ / "spot.glb");
  ASSERT_TRUE(a.ok());
  LightFromBehind(*a);
  Write(*a, *dir_ / "tampered_lines.glb");
  const std::vector<std::string> others = {"verify",
                                           (*dir_ / "tampered_lines.glb").string(),
                                           "--size",
                                           "256x256",
                                           "--mse-tolerance",
                                           "1e9",
                                           "--matcher-tolerance",
                                           "-1",
                                           "--ratio-tolerance",
                                           "1",
                                           "--report",
                                           (*dir_ / "lines.json").string()};
  auto r = test::RunBinary(others);
  EXPECT_EQ(r.code, 5) << r.out << r.err;
  EXPECT_NE(r.err.find("RMS with lines"), std::string::npos) << r.err;
  const nlohmann::json m = nlohmann::json::parse(test::ReadAll(*dir_ / "lines.json"));
  const nlohmann::json& k0 = m["keyframes"][0]["matcher"];
  EXPECT_GT(k0["baked_lines"]["rmse_px"].get<double>(),
            k0["initial_lines"]["rmse_px"].get<double>());
  std::vector<std::string> off = others;
  off.insert(off.end(), {"--matcher-lines-tolerance", "-1"});
  auto p = test::RunBinary(off);
  EXPECT_EQ(p.code, 0) << p.out << p.err;
}

TEST_F(Verify, StoredRatiosThatNoLongerMatchFail) {
  Result<BakedAsset> a = ReadBakedFile(*dir_ / "spot.glb");
  ASSERT_TRUE(a.ok());
  for (auto& k : a->keyframes)
    for (auto& r : k.segment_ratio) r = r > 0.5f ? 0.0f : 1.0f;
  Write(*a, *dir_ / "ratios.glb");
  VerifyOptions o;
  o.width = o.height = 256;
  Result<Verification> v = VerifyBaked(*a, o);
  ASSERT_TRUE(v.ok());
  EXPECT_FALSE(v->passed);
  ASSERT_FALSE(v->keyframes.empty());
  EXPECT_TRUE(v->keyframes[0].ratios_compared);
  EXPECT_GT(v->keyframes[0].max_ratio_difference, 0.3);
}

// Segments are found again by their anchors, not by index: the stored record in another
// order (ratio, size and anchor together) still verifies; the ratios alone in another order
// do not (each now meets the anchor of another segment).
TEST_F(Verify, SegmentsAreFoundByTheirAnchorsNotByTheirIndex) {
  Result<BakedAsset> a = ReadBakedFile(*dir_ / "spot.glb");
  ASSERT_TRUE(a.ok());
  BakedAsset moved = *a, ratios_only = *a;
  for (BakedAsset* x : {&moved, &ratios_only}) {
    BakedKeyframe& k = x->keyframes[0];
    ASSERT_GE(k.segment_ratio.size(), 3u);
    ASSERT_EQ(k.segment_anchor.size(), k.segment_ratio.size());
    std::reverse(k.segment_ratio.begin(), k.segment_ratio.end());
    if (x == &ratios_only) continue;
    std::reverse(k.segment_pixels.begin(), k.segment_pixels.end());
    std::reverse(k.segment_anchor.begin(), k.segment_anchor.end());
  }
  VerifyOptions o;
  o.width = o.height = 256;
  Result<Verification> v = VerifyBaked(moved, o);
  ASSERT_TRUE(v.ok());
  EXPECT_TRUE(v->passed) << (v->keyframes[0].failures.empty() ? "" : v->keyframes[0].failures[0]);
  EXPECT_EQ(v->keyframes[0].segments_reproduced, a->keyframes[0].segment_ratio.size());
  Result<Verification> w = VerifyBaked(ratios_only, o);
  ASSERT_TRUE(w.ok());
  EXPECT_FALSE(w->passed);
  EXPECT_GT(w->keyframes[0].max_ratio_beyond_precision, 0.05);
}

TEST_F(Verify, MinSegmentPixelsAndDepthOnlyBakeComparesRatios) {
  const std::string src = STEREOTOON_SOURCE_DIR;
  const fs::path glb = *dir_ / "depth_only.glb", report = *dir_ / "depth_only.json";
  auto b = test::RunBinary({"bake", src + "/assets/spot.obj", "--size", "256x256",
                            "--min-segment-pixels", "200", "--depth-only", "-o", glb.string(),
                            "-q"});
  ASSERT_EQ(b.code, 0) << b.err;
  Result<BakedAsset> a = ReadBakedFile(glb);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->keyframes[0].segment_min_pixels, 200);
  EXPECT_EQ(a->keyframes[0].segment_rule, "depth_only");
  EXPECT_EQ(MissingAnalysisFields(a->keyframes[0]), "");
  auto r = test::RunBinary(
      {"verify", glb.string(), "--size", "256x256", "--report", report.string()});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& k = j["keyframes"][0];
  EXPECT_TRUE(k["ratios_compared"].get<bool>()) << k.dump();
  const std::string check = k["ratio_check"];
  EXPECT_NE(check.find("depth_only"), std::string::npos) << check;
  EXPECT_NE(check.find("min 200"), std::string::npos) << check;
  EXPECT_LE(k["max_ratio_difference"].get<double>(), 0.05);
}

TEST_F(Verify, AnIncompleteAnalysisRecordFailsWithTheReasonInsteadOfSkipping) {
  Result<BakedAsset> a = ReadBakedFile(*dir_ / "spot.glb");
  ASSERT_TRUE(a.ok());
  for (auto& k : a->keyframes) k.segment_min_pixels = 0;  // as a file without the record
  VerifyOptions o;
  o.width = o.height = 256;
  Result<Verification> v = VerifyBaked(*a, o);
  ASSERT_TRUE(v.ok());
  EXPECT_FALSE(v->passed);
  ASSERT_FALSE(v->keyframes.empty());
  EXPECT_FALSE(v->keyframes[0].ratios_compared);
  bool said = false;
  for (const std::string& f : v->keyframes[0].failures)
    said = said || f.find("lacks segment_min_pixels") != std::string::npos;
  EXPECT_TRUE(said);
  Write(*a, *dir_ / "norecord.glb");
  auto r = test::RunBinary({"verify", (*dir_ / "norecord.glb").string(), "--size", "256x256"});
  EXPECT_EQ(r.code, 5) << r.out << r.err;
  EXPECT_NE(r.err.find("cannot re-measure the segment ratios"), std::string::npos) << r.err;
}

// Without --size, every keyframe is checked at the size it was analysed at (the fixture's
// 256², where the depth objective's acceptance holds its bounds), not at a fixed 512²: the
// report says so and its numbers are those of an explicit --size 256x256 run; an explicit
// size still wins.
TEST_F(Verify, WithoutSizeEachKeyframeIsCheckedAtItsAnalysisSize) {
  const fs::path dflt = *dir_ / "default_size.json", given = *dir_ / "given_size.json",
                 other = *dir_ / "other_size.json";
  const std::string glb = (*dir_ / "spot.glb").string();
  ASSERT_EQ(test::RunBinary({"verify", glb, "--report", dflt.string(), "-q"}).code, 0);
  ASSERT_EQ(
      test::RunBinary({"verify", glb, "--size", "256x256", "--report", given.string(), "-q"}).code,
      0);
  ASSERT_EQ(
      test::RunBinary({"verify", glb, "--size", "192x192", "--report", other.string(), "-q"}).code,
      0);
  const nlohmann::json d = nlohmann::json::parse(test::ReadAll(dflt));
  const nlohmann::json g = nlohmann::json::parse(test::ReadAll(given));
  const nlohmann::json o = nlohmann::json::parse(test::ReadAll(other));
  EXPECT_EQ(d["size_from"], "bake");
  EXPECT_EQ(g["size_from"], "option");
  EXPECT_EQ(d["size"], nlohmann::json::array({256, 256}));
  ASSERT_EQ(d["keyframes"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(d["keyframes"][k]["size"], nlohmann::json::array({256, 256}));
    EXPECT_EQ(o["keyframes"][k]["size"], nlohmann::json::array({192, 192}));
    EXPECT_EQ(d["keyframes"][k]["matcher"], g["keyframes"][k]["matcher"]) << k;
    EXPECT_NE(d["keyframes"][k]["matcher"], o["keyframes"][k]["matcher"]) << k;
  }
}

TEST_F(Verify, AnUnknownMetricIsAnError) {
  auto r = test::RunBinary({"verify", (*dir_ / "spot.glb").string(), "--metric", "closest"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("closest"), std::string::npos) << r.err;
  VerifyMetric m;
  EXPECT_FALSE(ParseVerifyMetric("closest", &m));
  VerifyOptions o;
  o.metric = static_cast<VerifyMetric>(5);
  EXPECT_NE(ValidateVerifyOptions(o), "");
}

}  // namespace
}  // namespace st
