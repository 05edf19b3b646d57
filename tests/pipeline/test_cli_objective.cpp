// `bake --objective ratio|depth|both` end to end on shared meshes (small analysis size to
// keep CI short): the depth bake's raw harmonic error against an independent ratio bake's,
// its chosen, initial and ratio lights re-measured in-process, each with its own offsets,
// the report names what was used, outputs are byte-identical for 1 and 2 threads, and bad
// values are usage errors (exit 1).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "image/png_io.h"
#include "pipeline/analyze_mesh.h"
#include "shading/compute_offsets.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

class CliObjective : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::MakeTempDir("objective"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Raw metrics from two independent runs: the depth bake's final harmonic error (its chosen
// light with that light's own offsets) against the ratio bake's (the ratio solution with its
// own offsets, measured by a pipeline that never ran the depth solver). The depth objective
// trades error against the direction prior λ·|d − d₀|², so the bound allows exactly the prior
// the chosen light saves: E_depth / E_ratio <= 1 + prior(ratio) − prior(chosen).
TEST_F(CliObjective, DepthBeatsTheRatioBakeOnRawHarmonicErrorOnSharedMeshes) {
  for (const char* name : {"spot.obj", "fandisk.obj", "knot1.obj"}) {
    ST_REQUIRE_SHARED_MESH(name);
    const fs::path mesh = test::SharedMeshPath(name);
    ASSERT_TRUE(fs::exists(mesh)) << mesh;
    nlohmann::json k[2];
    const char* objectives[2] = {"depth", "ratio"};
    for (int i = 0; i < 2; ++i) {
      const fs::path glb = dir_ / "out.glb", report = dir_ / "report.json";
      const test::CliResult r = test::RunCli(
          {"bake", mesh.string(), "-o", glb.string(), "--size", "256x256", "--objective",
           objectives[i], "--objective-size", "128", "--report", report.string(), "-q"});
      ASSERT_EQ(r.code, 0) << name << ": " << r.err;
      k[i] = ReadJson(report)["inputs"][0]["keyframes"][0];
    }
    EXPECT_EQ(k[0]["objective"], "depth");
    EXPECT_EQ(k[1]["objective"], "ratio");
    // The two runs agree on the ratio solver's light (the depth solver never patches it).
    EXPECT_EQ(k[0]["light_ratio"], k[1]["light"]) << name;
    const double e_depth = k[0]["depth_mse_harmonic_offsets"];
    // Where the depth bake dropped the offsets (they made the matcher worse than no offsets,
    // optimize_light_depth.h), its light is held to the ratio bake's light without offsets.
    const bool dropped = k[0]["aggressiveness"].get<double>() == 0;
    const double e_ratio = k[1][dropped ? "depth_mse_harmonic" : "depth_mse_harmonic_offsets"];
    double prior_ratio = 0, prior_chosen = 0;
    for (const auto& c : k[0]["objective_candidates"]) {
      if (c["name"] == "ratio") prior_ratio = c["prior"];
      if (c["name"] == k[0]["objective_chosen"]) prior_chosen = c["prior"];
    }
    std::printf("%s: harmonic with own offsets, depth %.6f (%s) vs ratio %.6f\n", name, e_depth,
                k[0]["objective_chosen"].get<std::string>().c_str(), e_ratio);
    EXPECT_LE(e_depth, e_ratio * (1 + prior_ratio - prior_chosen) + 1e-12) << name;
    // When the depth solver keeps the ratio light, both pipelines measured the same light with
    // the same offsets: the numbers must be equal, not merely close.
    if (k[0]["objective_chosen"] == (dropped ? "ratio_a0" : "ratio")) {
      EXPECT_EQ(e_depth, e_ratio) << name;
    }
    // The report's light fields are the depth solver's own record: its light is the chosen
    // candidate's, its trace starts at the search's start.
    for (const auto& c : k[0]["objective_candidates"]) {
      if (c["name"] == k[0]["objective_chosen"]) {
        EXPECT_EQ(c["light"], k[0]["light"]) << name;
      }
    }
    EXPECT_EQ(k[0]["ratio_solution"]["light"], k[1]["light"]) << name;
    EXPECT_GT(k[0]["objective_search"]["evaluations"].get<int>(), 0);
  }
}

Eigen::Vector3d Vec(const nlohmann::json& j) {
  return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

// The depth bake's three lights — the one it chose, the artist's initial light and the ratio
// solution — re-measured here, independently of the depth solver's own numbers: a fresh
// pipeline run that never ran the depth solver (objective ratio) gives the keyframe's
// evaluator at the bake's size; each light gets its OWN offsets (ComputeOffsets at that light)
// and a cold harmonic solve. Raw metric claims that can fail:
//  - the chosen light's harmonic error is never worse than the initial light's (the depth
//    objective must not make the depth read worse than the artist's start; its prior is 0
//    there; the start is the initial light with its offsets, or without them where they made
//    the matcher worse), nor than the ratio light's beyond the prior the chosen light saves;
//  - the report's numbers for each candidate are these re-measured ones (a candidate
//    measured with another light's offsets, or warm-started into another value, fails).
TEST_F(CliObjective, ChosenLightReMeasuredBeatsTheInitialAndTheRatioLightWithTheirOwnOffsets) {
  for (const char* name : {"spot.obj", "fandisk.obj", "knot1.obj"}) {
    ST_REQUIRE_SHARED_MESH(name);
    const fs::path mesh = test::SharedMeshPath(name);
    const fs::path glb = dir_ / "out.glb", report = dir_ / "report.json";
    const test::CliResult r = test::RunCli(
        {"bake", mesh.string(), "-o", glb.string(), "--size", "256x256", "--objective", "depth",
         "--objective-size", "128", "--report", report.string(), "-q"});
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    const nlohmann::json k = ReadJson(report)["inputs"][0]["keyframes"][0];

    AnalysisOptions ao;
    ao.width = ao.height = 256;
    ao.objective.objective = LightObjective::kRatio;
    ao.last_stage = "light";
    Result<MeshAnalysis> a = AnalyzeMesh(mesh, {}, ao);
    ASSERT_TRUE(a.ok()) << name << ": " << a.status().message();
    const KeyframeAnalysis& ka = a->keyframes[0];
    // The same analysis as the bake's (same defaults, same size): the same ratio solution.
    ASSERT_EQ(ka.light.light, Vec(k["light_ratio"])) << name;
    ASSERT_EQ(ka.light.light_initial, Vec(k["light_initial"])) << name;
    // Each light with its own offsets at the candidate's aggressiveness (0: without offsets).
    auto harmonic = [&](const Eigen::Vector3d& light, double aggressiveness) {
      const OffsetResult off = ComputeOffsets(a->mesh, *ka.toon, ka.center, light, ao.offset);
      return ka.toon->Depth(light, off.offset, aggressiveness).mse_harmonic;
    };
    const double a0 = ao.toon.aggressiveness;
    const std::string chosen = k["objective_chosen"];
    // The acceptance's start: the initial light with its offsets, or without them where
    // they made the matcher worse (optimize_light_depth.h).
    const std::string start = k["objective_acceptance"]["start"]["name"];
    const double e_chosen = harmonic(Vec(k["light"]), k["aggressiveness"].get<double>());
    const double e_initial = harmonic(Vec(k["light_initial"]), start == "initial" ? a0 : 0.0);
    // Where the bake dropped the offsets, the ratio light is held to without its offsets too.
    const bool dropped = k["aggressiveness"].get<double>() == 0;
    const double e_ratio = harmonic(Vec(k["light_ratio"]), dropped ? 0.0 : a0);
    double prior_ratio = 0, prior_chosen = 0;
    for (const auto& c : k["objective_candidates"]) {
      const double e = harmonic(Vec(c["light"]), c["aggressiveness"].get<double>());
      const double reported = c["depth_mse_harmonic_offsets"];
      EXPECT_NEAR(reported, e, 1e-9 * e) << name << ", candidate " << c["name"];
      if (c["name"] == "ratio") prior_ratio = c["prior"];
      if (c["name"] == chosen) prior_chosen = c["prior"];
    }
    std::printf("%s: harmonic with own offsets, re-measured: chosen (%s) %.6f, initial %.6f, "
                "ratio %.6f\n",
                name, chosen.c_str(), e_chosen, e_initial, e_ratio);
    EXPECT_LE(e_chosen, e_initial * (1 + 1e-9)) << name << ": worse than the initial light";
    EXPECT_LE(e_chosen, e_ratio * (1 + prior_ratio - prior_chosen) * (1 + 1e-9)) << name;
  }
}

TEST_F(CliObjective, ByteIdenticalForOneAndTwoThreads) {
  const fs::path mesh = test::SharedMeshPath("spot.obj");
  std::string out[2];
  for (int t = 1; t <= 2; ++t) {
    // Appended piecewise: "t" + std::string trips GCC 12's false -Wrestrict positive.
    std::string name = "t";
    name += std::to_string(t);
    name += ".glb";
    const fs::path glb = dir_ / name;
    const test::CliResult r =
        test::RunCli({"bake", mesh.string(), "-o", glb.string(), "--size", "256x256", "--objective",
                      "both", "--objective-size", "128", "--threads", std::to_string(t), "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    out[t - 1] = test::ReadAll(glb);
  }
  ASSERT_FALSE(out[0].empty());
  EXPECT_TRUE(out[0] == out[1]) << "--objective both differs between 1 and 2 threads";
}

// The depth objective's switches reach the analysis (issue 23, session 9): with
// `--objective-offsets-test on` the report carries the test of the start's offsets against
// none, its full-size losses (with − without offsets, px RMS) and the floor; the verdict is
// the floor's exactly when both losses are at most the floor; where the offsets pass, the bake
// is the default bake's, byte for byte (the test only adds measurements). With
// `--objective-line-features on` the report says J counted the lines.
TEST_F(CliObjective, TheObjectiveSwitchesReachTheReport) {
  ST_REQUIRE_SHARED_MESH("fandisk.obj");
  const std::string mesh = test::SharedMeshPath("fandisk.obj").string();
  auto bake = [&](const std::string& tag, std::vector<std::string> extra) {
    const fs::path glb = dir_ / (tag + ".glb"), report = dir_ / (tag + ".json");
    std::vector<std::string> a = {"bake", mesh, "-o", glb.string(), "--size", "256x256",
                                  "--objective-size", "128", "--report", report.string(), "-q"};
    a.insert(a.end(), extra.begin(), extra.end());
    const test::CliResult r = test::RunCli(a);
    EXPECT_EQ(r.code, 0) << r.err;
    return ReadJson(report)["inputs"][0]["keyframes"][0]["objective_acceptance"];
  };
  const nlohmann::json plain = bake("default", {});
  EXPECT_FALSE(plain.contains("offsets_against_none"));
  EXPECT_EQ(plain["line_features"], false);
  const nlohmann::json tested = bake("tested", {"--objective-offsets-test", "on"});
  ASSERT_TRUE(tested.contains("offsets_against_none"));
  const nlohmann::json& t = tested["offsets_against_none"];
  std::printf("fandisk 256²: offsets against none: %s (loss %.4f px, with lines %.4f px)\n",
              t["verdict"].get<std::string>().c_str(), t["matcher_loss_px"].get<double>(),
              t["matcher_lines_loss_px"].get<double>());
  EXPECT_DOUBLE_EQ(t["floor_px"].get<double>(), 1.0 / 16);
  const bool below = t["matcher_loss_px"].get<double>() <= 1.0 / 16 &&
                     t["matcher_lines_loss_px"].get<double>() <= 1.0 / 16;
  EXPECT_EQ(t["verdict"] == "accepted: no loss above the matcher's step", below);
  if (t["verdict"].get<std::string>().rfind("accepted", 0) == 0) {
    EXPECT_EQ(t["start"], "initial");
    EXPECT_TRUE(test::ReadAll(dir_ / "tested.glb") == test::ReadAll(dir_ / "default.glb"));
  }
  const nlohmann::json lined = bake("lined", {"--objective-line-features", "on"});
  EXPECT_EQ(lined["line_features"], true);
}

TEST_F(CliObjective, BadValuesAreUsageErrors) {
  const std::string mesh = test::SharedMeshPath("spot.obj").string();
  const std::string glb = (dir_ / "x.glb").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"bake", mesh, "-o", glb, "--objective", "shape"},
        {"bake", mesh, "-o", glb, "--objective", "both", "--objective-weight", "1.5"},
        {"bake", mesh, "-o", glb, "--objective", "depth", "--objective-size", "4"},
        {"light", mesh, "--objective", "nearest"},
        {"bake", mesh, "-o", glb, "--objective-line-features", "maybe"}}) {
    const test::CliResult r = test::RunCli(args);
    EXPECT_EQ(r.code, 1) << args[3] << " " << args.back() << ": " << r.err;
    EXPECT_FALSE(fs::exists(glb));
  }
  const test::CliResult r = test::RunCli({"bake", mesh, "-o", glb, "--objective", "shape"});
  EXPECT_NE(r.err.find("shape"), std::string::npos) << r.err;
}

TEST_F(CliObjective, CompareWritesTheLabelledGrid) {
  const fs::path png = dir_ / "cmp.png";
  const test::CliResult r =
      test::RunCli({"compare", test::SharedMeshPath("spot.obj").string(), "-o", png.string(),
                    "--size", "128x128", "--cell", "64", "--objective-evaluations", "6", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  Result<Image8> img = ReadPng(png);
  ASSERT_TRUE(img.ok());
  // Six columns of 64 px with 4 px gaps; two rows of pictures plus header and captions.
  EXPECT_EQ(img->width, 6 * 64 + 7 * 4);
  EXPECT_GT(img->height, 2 * 64);
  EXPECT_EQ(test::RunCli({"compare", test::SharedMeshPath("spot.obj").string()}).code, 1);
}

}  // namespace
}  // namespace st
