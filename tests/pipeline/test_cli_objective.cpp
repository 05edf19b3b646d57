// `bake --objective ratio|depth|both` end to end on shared meshes (small analysis size to
// keep CI short): the depth bake's raw harmonic error against an independent ratio bake's,
// the report names what was used, outputs are byte-identical for 1 and 2 threads, and bad
// values are usage errors (exit 1).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "image/png_io.h"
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
    const double e_ratio = k[1]["depth_mse_harmonic_offsets"];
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
    if (k[0]["objective_chosen"] == "ratio") {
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

TEST_F(CliObjective, BadValuesAreUsageErrors) {
  const std::string mesh = test::SharedMeshPath("spot.obj").string();
  const std::string glb = (dir_ / "x.glb").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"bake", mesh, "-o", glb, "--objective", "shape"},
        {"bake", mesh, "-o", glb, "--objective", "both", "--objective-weight", "1.5"},
        {"bake", mesh, "-o", glb, "--objective", "depth", "--objective-size", "4"},
        {"light", mesh, "--objective", "nearest"}}) {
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
