// `verify` passes on the default bakes of every shared mesh (issue 9; found failing in
// session 9 on a third of them: dragon, asteroid and kuka at 384², dragon at 512², fandisk,
// dragon and asteroid at 1024²). A re-segmentation of the decoded file differs from the bake's
// by a few small segments or in label order (quantized positions, normals and K; a segment at
// the minimum size kept or dropped), which the old count-and-index comparison took for a broken
// bake. The file's segment anchors let verify find each segment again
// (segment/match_segments.h). Among the meshes: a CAD part (fandisk: flat faces, K = 0 on the
// Draco grid), open and repaired scans (bunny, dragon), a many-part robot (kuka).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/oracle.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

TEST(VerifyShared, TheDefaultBakeOfEverySharedMeshPasses) {
  const std::vector<std::string>& stems = test::OracleMeshNames();  // the 8 shared meshes
  for (const std::string& m : stems) ST_REQUIRE_SHARED_MESH(m + ".obj");
  const fs::path dir = test::MakeTempDir("verify_shared");
  std::vector<std::string> bake = {"bake"};
  for (const std::string& m : stems) bake.push_back(test::SharedMeshPath(m + ".obj").string());
  bake.insert(bake.end(), {"--out-dir", dir.string(), "--size", "384x384", "-q"});
  const test::CliResult b = test::RunBinary(bake);
  ASSERT_EQ(b.code, 0) << b.err;
  for (const std::string& stem : stems) {
    const fs::path report = dir / (stem + ".verify.json");
    const test::CliResult v = test::RunBinary({"verify", (dir / (stem + ".glb")).string(),
                                               "--size", "384x384", "--report", report.string()});
    EXPECT_EQ(v.code, 0) << stem << ": " << v.err;
    const auto j = nlohmann::json::parse(test::ReadAll(report));
    for (const auto& k : j["keyframes"]) {
      EXPECT_TRUE(k["ratios_compared"].get<bool>()) << stem << ": " << k["ratio_check"];
      EXPECT_GE(k["segment_pixels_reproduced"].get<double>(), 0.95) << stem;
      EXPECT_LE(k["max_ratio_beyond_precision"].get<double>(), 0.05) << stem;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
