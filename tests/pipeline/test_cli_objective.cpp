// `bake --objective ratio|depth|both` end to end on shared meshes (small analysis size to
// keep CI short): the depth objective is never worse than its start (initial light and ratio
// solution) on its own objective, the report names what was used, outputs are byte-identical
// for 1 and 2 threads, and bad values are usage errors (exit 1).
#include <gtest/gtest.h>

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

TEST_F(CliObjective, DepthIsNeverWorseThanItsStartOnSharedMeshes) {
  for (const char* name : {"spot.obj", "fandisk.obj", "knot1.obj"}) {
    ST_REQUIRE_SHARED_MESH(name);
    const fs::path mesh = test::SharedMeshPath(name);
    const fs::path glb = dir_ / "out.glb", report = dir_ / "report.json";
    const test::CliResult r =
        test::RunCli({"bake", mesh.string(), "-o", glb.string(), "--size", "256x256", "--objective",
                      "depth", "--objective-size", "128", "--report", report.string(), "-q"});
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    const nlohmann::json k = ReadJson(report)["inputs"][0]["keyframes"][0];
    EXPECT_EQ(k["objective"], "depth");
    const nlohmann::json& v = k["objective_values"];
    const std::string chosen = k["objective_chosen"];
    ASSERT_TRUE(v.contains(chosen)) << v.dump();
    const double best = v[chosen];
    EXPECT_LE(best, v["initial"].get<double>()) << name;
    EXPECT_LE(best, v["ratio"].get<double>()) << name;
    // The reported final metric is the chosen candidate's; it is not worse than the ratio
    // solution's harmonic error with offsets (the depth objective's term, prior aside).
    const double h = k["depth_mse_harmonic_offsets"];
    for (const auto& c : k["objective_candidates"]) {
      if (c["name"] == chosen) {
        EXPECT_DOUBLE_EQ(c["depth_mse_harmonic_offsets"].get<double>(), h);
      }
    }
    EXPECT_GT(k["objective_search"]["evaluations"].get<int>(), 0);
    EXPECT_EQ(k["light_ratio"].size(), 3u);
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
