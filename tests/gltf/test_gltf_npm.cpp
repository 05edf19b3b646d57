// Third-party readers accept our enriched glTF output (issue 21): the Khronos validator finds
// no error and no warning the input did not have; glTF-Transform (every Khronos extension,
// Draco through draco3dgltf) reads every original and custom attribute. Needs tests/npm's
// packages (scripts/install-npm.sh); skipped without them unless CI=true.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "gltf/read_gltf.h"
#include "gltf_test_util.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;
const fs::path kNpmDir = fs::path(STEREOTOON_SOURCE_DIR) / "tests/npm";

struct NodeRun {
  int code = -1;
  std::string output;
};

NodeRun Node(const std::string& script, const std::vector<fs::path>& args, const fs::path& dir) {
  std::string cmd = "cd '" + kNpmDir.string() + "' && node " + script;
  for (const auto& a : args) cmd += " '" + a.string() + "'";
  cmd += " >'" + (dir / "node.log").string() + "' 2>&1 </dev/null";
  const int status = std::system(cmd.c_str());
  NodeRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  r.output = test::ReadAll(dir / "node.log");
  return r;
}

bool NpmReady() {
  if (fs::exists(kNpmDir / "node_modules/gltf-validator")) return true;
  const char* ci = std::getenv("CI");
  if (ci && std::string(ci) == "true") ADD_FAILURE() << "tests/npm/node_modules missing";
  return false;
}

// What check_gltf_enriched.mjs must find: every analysed primitive with its input attributes
// and ours.
nlohmann::json Expected(const GltfAsset& in, const GltfAsset& out) {
  nlohmann::json e = {{"primitives", nlohmann::json::array()}};
  const auto& rec = out.json["scenes"][out.scene < 0 ? 0 : out.scene]["extras"]["stereotoon"];
  e["keyframes"] = rec["keyframes"].size();
  e["textures"] = in.json.contains("textures") ? in.json["textures"].size() : 0;
  for (const auto& p : rec["primitives"]) {
    const int m = p["mesh"], q = p["primitive"];
    nlohmann::json names = nlohmann::json::array();
    for (const auto& [name, a] : in.meshes[m][q].attributes) names.push_back(name);
    for (const char* ours : {"_CURVATURE", "_PRINCIPAL_DIR", "_CURVATURE_DERIV", "_GAUSS_SMOOTH",
                             "_SHADING_OFFSET_0", "_RIDGE_THRESHOLD_0"})
      names.push_back(ours);
    e["primitives"].push_back({{"mesh", m}, {"primitive", q}, {"attributes", names}});
  }
  return e;
}

TEST(GltfNpm, ValidatorAndGltfTransformAcceptTheEnrichedOutput) {
  if (!NpmReady()) GTEST_SKIP() << "npm packages not installed (scripts/install-npm.sh)";
  std::vector<fs::path> inputs = {fs::path(STEREOTOON_SOURCE_DIR) /
                                  "../shared/assets/textured/spot_textured.glb"};
  for (const char* rel : {"BoxTextured-glTF/BoxTextured.gltf", "simple_skin/simple_skin.gltf"})
    if (fs::path p = test::AssimpModel(rel); !p.empty()) inputs.push_back(p);
  const fs::path dir = test::MakeTempDir("gltf_npm");
  for (const fs::path& in : inputs)
    for (bool draco : {true, false}) {
      const fs::path out = dir / (in.stem().string() + (draco ? "_draco.glb" : "_plain.glb"));
      std::vector<std::string> args = {"bake", in.string(), "-o", out.string(), "--size",
                                       "128x128", "--objective", "ratio", "-q"};
      if (!draco) args.push_back("--no-draco");
      auto r = test::RunCli(args);
      ASSERT_EQ(r.code, 0) << in << ": " << r.err;
      NodeRun v = Node("validate_compare.mjs", {in, out}, dir);
      EXPECT_EQ(v.code, 0) << in << (draco ? " (Draco)" : " (plain)") << "\n" << v.output;
      Result<GltfAsset> src = ReadGltfFile(in), res = ReadGltfFile(out);
      ASSERT_TRUE(src.ok() && res.ok());
      const fs::path exp = dir / "expected.json";
      std::ofstream(exp) << Expected(*src, *res).dump();
      NodeRun t = Node("check_gltf_enriched.mjs", {out, exp}, dir);
      EXPECT_EQ(t.code, 0) << in << (draco ? " (Draco)" : " (plain)") << "\n" << t.output;
    }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
