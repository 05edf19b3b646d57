// `stereotoon light` end to end on a shared mesh (OSMesa G-buffer, small size to stay fast).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/test_util.h"

namespace st {
namespace {

TEST(CliLight, PrintsTheSegmentTableAndWritesTheReport) {
  const auto dir = test::MakeTempDir("cli_light");
  const std::string report = (dir / "light.json").string();
  const test::CliResult r =
      test::RunCli({"light", test::SharedMeshPath("spot.obj").string(), "--size", "256x256",
                    "--solver", "thesis", "--report", report});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("keyframe 0 (time 0): solver thesis"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ratio before -> after"), std::string::npos);
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& k = j["inputs"][0]["keyframes"][0];
  EXPECT_EQ(k["solver"], "thesis");
  EXPECT_GT(k["segments"].size(), 3u);
  EXPECT_GE(k["in_range"].get<double>(), k["in_range_initial"].get<double>());
  EXPECT_EQ(k["light_initial"].size(), 3u);
}

TEST(CliLight, RejectsAnUnknownSolver) {
  const test::CliResult r =
      test::RunCli({"light", test::SharedMeshPath("spot.obj").string(), "--solver", "newton"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("newton"), std::string::npos);
}

}  // namespace
}  // namespace st
