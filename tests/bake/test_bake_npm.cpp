// Third-party readers accept our files (issue 8 "Checks"): the Khronos glTF validator on the
// uncompressed twin (0 errors, 0 warnings), @gltf-transform/core + KHRDracoMeshCompression +
// draco3dgltf on the Draco .glb, draco3d on the .drc. The npm packages come from the
// committed lock file in tests/npm (scripts/install-npm.sh). The node scripts compare with a
// JSON dump of what our reader decodes (same codec order) and the documented tolerances.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bake/read_baked.h"
#include "bake/write_baked.h"
#include "bake_test_util.h"
#include "core/atomic_file.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

const std::filesystem::path kNpmDir = std::filesystem::path(STEREOTOON_SOURCE_DIR) / "tests/npm";

struct NodeRun {
  int code = -1;
  std::string output;
};

// Runs `node tests/npm/<script> args...`, stdout+stderr captured.
NodeRun Node(const std::string& script, const std::vector<std::filesystem::path>& args) {
  const auto dir = test::MakeTempDir("node");
  std::string cmd = "cd '" + kNpmDir.string() + "' && node " + script;
  for (const auto& a : args) cmd += " '" + a.string() + "'";
  cmd += " >'" + (dir / "log").string() + "' 2>&1 </dev/null";
  const int status = std::system(cmd.c_str());
  NodeRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  std::ifstream in(dir / "log");
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  std::filesystem::remove_all(dir);
  return r;
}

bool NpmReady() {
  return std::filesystem::exists(kNpmDir / "node_modules/gltf-validator");
}

// The dump the node scripts compare with: decoded values in the file's vertex order.
nlohmann::json Expected(const BakedAsset& decoded, const BakeWriteOptions& o) {
  nlohmann::json j;
  j["triangles"] = decoded.triangles.size();
  j["keyframes"] = decoded.keyframes.size();
  j["attributes"] = nlohmann::json::array();
  auto add = [&](const std::string& name, const float* d, int comps) {
    const std::size_t n = decoded.vertex_count();
    const double range = test::ComponentRange(d, n, comps);
    // Same decoder algorithm: differences are float rounding at most; allow the documented
    // quantization bound so a different Draco build may dequantize differently.
    const double tol =
        std::max(test::Tolerance(decoded, name, range, o), 1e-6 * std::max(range, 1.0));
    j["attributes"].push_back({{"name", name},
                               {"count", n},
                               {"components", comps},
                               {"tolerance", tol},
                               {"values", std::vector<float>(d, d + n * comps)}});
  };
  add(kAttrPosition, decoded.positions[0].data(), 3);
  add(kAttrNormal, decoded.normals[0].data(), 3);
  add(kAttrCurvature, decoded.curvature[0].data(), 2);
  add(kAttrPrincipalDir, decoded.principal_dir[0].data(), 3);
  add(kAttrCurvatureDeriv, decoded.curvature_deriv[0].data(), 4);
  add(kAttrGaussSmooth, decoded.gauss_smooth.data(), 1);
  for (std::size_t k = 0; k < decoded.keyframes.size(); ++k) {
    add(kAttrShadingOffsetPrefix + std::to_string(k), decoded.keyframes[k].shading_offset.data(),
        1);
    add(kAttrRidgeThresholdPrefix + std::to_string(k), decoded.keyframes[k].ridge_threshold.data(),
        1);
  }
  return j;
}

class BakeNpm : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(NpmReady()) << "npm packages missing: run scripts/install-npm.sh";
    dir_ = test::MakeTempDir("npm");
    Mesh m = test::Torus(1.0, 0.35, 48, 24);
    test::Jitter(m, 0.002, 7);
    asset_ = test::MakeAsset(m, 2);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path Write(const std::string& name, const std::vector<std::uint8_t>& b) {
    const auto p = dir_ / name;
    EXPECT_TRUE(WriteFileAtomic(p, b).ok());
    return p;
  }
  std::filesystem::path dir_;
  BakedAsset asset_;
};

TEST_F(BakeNpm, UncompressedTwinPassesKhronosValidator) {
  BakeWriteOptions o;
  o.draco = false;
  const auto glb = Write("plain.glb", *EncodeGlb(asset_, o));
  const NodeRun r = Node("validate.mjs", {glb});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("0 errors, 0 warnings"), std::string::npos) << r.output;
}

TEST_F(BakeNpm, DracoGlbPassesKhronosValidatorStructure) {
  // The validator does not decode Draco, but it checks the extension's structure.
  const auto glb = Write("draco.glb", *EncodeGlb(asset_));
  const NodeRun r = Node("validate.mjs", {glb});
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST_F(BakeNpm, GltfTransformReadsEveryDracoAttribute) {
  for (bool lossless : {false, true}) {
    BakeWriteOptions o;
    o.lossless = lossless;
    const auto bytes = *EncodeGlb(asset_, o);
    const auto glb = Write("draco.glb", bytes);
    auto back = ReadBakedFile(glb);
    ASSERT_TRUE(back.ok()) << back.status().message();
    const auto exp = dir_ / "expected.json";
    ASSERT_TRUE(WriteFileAtomic(exp, Expected(*back, o).dump()).ok());
    const NodeRun r = Node("check_gltf_transform.mjs", {glb, exp});
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("_RIDGE_THRESHOLD_1"), std::string::npos) << r.output;
  }
}

TEST_F(BakeNpm, Draco3dDecodesTheDrc) {
  BakeWriteOptions o;
  const auto drc = Write("t.drc", *EncodeDrc(asset_, o));
  auto back = ReadBakedFile(drc);
  ASSERT_TRUE(back.ok()) << back.status().message();
  const auto exp = dir_ / "expected.json";
  ASSERT_TRUE(WriteFileAtomic(exp, Expected(*back, o).dump()).ok());
  const NodeRun r = Node("check_drc.mjs", {drc, exp});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("_CURVATURE_DERIV"), std::string::npos) << r.output;
}

// A real bake through the CLI (shared mesh): the uncompressed twin validates too.
TEST_F(BakeNpm, CliBakeOfSpotValidates) {
  const auto mesh = test::SharedMeshPath("spot.obj");
  ASSERT_TRUE(std::filesystem::exists(mesh)) << mesh;
  const auto glb = dir_ / "spot_plain.glb";
  const auto r = test::RunCli({"bake", mesh.string(), "-o", glb.string(), "--no-draco", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const NodeRun v = Node("validate.mjs", {glb});
  EXPECT_EQ(v.code, 0) << v.output;
}

}  // namespace
}  // namespace st
