// The thin command line (issue 18, CLI side; docs/cli.md): the commands share one set of
// analysis options and defaults and run the same pipeline, so `light`, `lines` and `bake`
// agree; the cache key is the serialized settings, so every option that can change an
// output changes the key; one size syntax everywhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

using test::WriteObj;

// A small shape with concave and convex parts, so that there are several segments and the
// light has something to optimize.
Mesh DentedBall() {
  return test::DentedSphere(1.0, 3,
                            {{Eigen::Vector3d(0, 0, 1), 0.5, 0.25},
                             {Eigen::Vector3d(0.7, 0.5, 0.5).normalized(), 0.4, 0.2},
                             {Eigen::Vector3d(-0.6, -0.4, 0.7).normalized(), 0.35, 0.2}});
}

class ThinCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::MakeTempDir("thincli");
    mesh_ = dir_ / "ball.obj";
    WriteObj(DentedBall(), mesh_);
  }
  fs::path dir_, mesh_;
};

// The long option names of a command, from its --help.
std::set<std::string> OptionNames(const std::string& command) {
  const test::CliResult r = test::RunCli({command, "--help"});
  // Every "--name" at the start of the text or after a space or a comma.
  std::set<std::string> names;
  const std::string& t = r.out;
  const auto name_char = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-';
  };
  for (std::size_t i = t.find("--"); i != std::string::npos; i = t.find("--", i + 2)) {
    if (i > 0 && t[i - 1] != ' ' && t[i - 1] != ',') continue;
    std::size_t j = i + 2;
    if (j >= t.size() || t[j] < 'a' || t[j] > 'z') continue;
    while (j < t.size() && name_char(t[j])) ++j;
    names.insert(t.substr(i + 2, j - i - 2));
  }
  names.erase("help");
  names.erase("version");
  return names;
}

TEST_F(ThinCli, EveryOptionThatCanChangeTheOutputChangesTheCacheKey) {
  // Another valid value for every option of `bake`. An option missing from both tables fails
  // the test: whoever adds one says here whether it can change the output.
  const std::map<std::string, std::vector<std::string>> changes = {
      {"size", {"--size", "96x64"}},
      {"ratio", {"--ratio", "0.3,0.7"}},
      {"weight", {"--weight", "area"}},
      {"solver", {"--solver", "thesis"}},
      {"objective", {"--objective", "ratio"}},
      {"objective-weight", {"--objective-weight", "0.25"}},
      {"objective-size", {"--objective-size", "128"}},
      {"objective-evaluations", {"--objective-evaluations", "12"}},
      {"objective-line-features", {"--objective-line-features", "on"}},
      {"objective-offsets-test", {"--objective-offsets-test", "on"}},
      {"objective-front-bound", {"--objective-front-bound", "off"}},
      {"threshold", {"--threshold", "0.45"}},
      {"aggressiveness", {"--aggressiveness", "0.7"}},
      {"subdivide", {"--subdivide", "1"}},
      {"areas", {"--areas", "meyer"}},
      {"smooth-iterations", {"--smooth-iterations", "2"}},
      {"strict", {"--strict"}},
      {"no-weld", {"--no-weld"}},
      {"weld-tolerance", {"--weld-tolerance", "0.001"}},
      {"coherent", {"--coherent", "0.5"}},
      {"seed", {"--seed", "7"}},
      {"prior-weight", {"--prior-weight", "0.2"}},
      {"last", {"--last"}},
      {"depth-threshold", {"--depth-threshold", "0.02"}},
      {"min-segment-pixels", {"--min-segment-pixels", "32"}},
      {"depth-only", {"--depth-only"}},
      {"no-offsets", {"--no-offsets"}},
      {"offset-target", {"--offset-target", "mid"}},
      {"offset-method", {"--offset-method", "bleed"}},
      {"offset-smoothing", {"--offset-smoothing", "2"}},
      {"offset-borders", {"--offset-borders", "smooth"}},
      {"offset-cut-band", {"--offset-cut-band", "0"}},
      {"ridge-threshold", {"--ridge-threshold", "0.2"}},
      {"feature-size", {"--feature-size", "0.05"}},
      {"adaptive-strength", {"--adaptive-strength", "5"}},
      {"min-stroke-vertices", {"--min-stroke-vertices", "5"}},
      {"join-px", {"--join-px", "3"}},
      {"stroke-smooth", {"--stroke-smooth", "2"}},
      {"no-draco", {"--no-draco"}},
      {"lossless", {"--lossless"}},
      {"draco-speed", {"--draco-speed", "5"}},
  };
  // Options that cannot change the bytes of an output (where, how fast, what is said).
  const std::map<std::string, std::vector<std::string>> same = {
      {"output", {"-o", (dir_ / "elsewhere.glb").string()}},
      {"drc", {"--drc", (dir_ / "x.drc").string()}},
      {"report", {"--report", (dir_ / "r.json").string()}},
      {"depfile", {"--depfile", (dir_ / "x.d").string()}},
      {"cache", {"--cache", (dir_ / "other_cache").string()}},
      {"cache-max-bytes", {"--cache", (dir_ / "c2").string(), "--cache-max-bytes", "1000000"}},
      {"jobs", {"-j", "2"}},
      {"fail-fast", {"--fail-fast"}},
      {"threads", {"--threads", "1"}},
      {"verbose", {"-v"}},
      {"quiet", {"-q"}},
      {"max-triangles", {"--max-triangles", "1000000"}},
      {"no-timings", {"--no-timings"}},
      {"views", {}},        // its bytes are in the key, not its name (below)
      {"out-dir", {}},      // several inputs: the key is per input
      {"write-drc", {}},    // with --out-dir
      {"keep-tree", {}},    // with --out-dir
      {"cache-key", {}},    // this very query
  };
  for (const std::string& name : OptionNames("bake"))
    EXPECT_TRUE(changes.count(name) || same.count(name))
        << "--" << name << ": add it to one of the tables of this test";

  auto key = [&](std::vector<std::string> extra, const fs::path& mesh) {
    std::vector<std::string> a = {"bake", mesh.string(), "--cache-key"};
    if (std::find(extra.begin(), extra.end(), "-o") == extra.end())
      a.insert(a.end(), {"-o", (dir_ / "x.glb").string()});
    a.insert(a.end(), extra.begin(), extra.end());
    const test::CliResult r = test::RunCli(a);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.out.substr(0, 64);
  };
  const std::string base = key({}, mesh_);
  ASSERT_EQ(base.size(), 64u);
  EXPECT_EQ(key({}, mesh_), base);
  std::set<std::string> seen = {base};
  for (const auto& [name, args] : changes) {
    const std::string k = key(args, mesh_);
    EXPECT_NE(k, base) << "--" << name;
    EXPECT_TRUE(seen.insert(k).second) << "--" << name << " gives another option's key";
  }
  for (const auto& [name, args] : same) {
    if (!args.empty()) {
      EXPECT_EQ(key(args, mesh_), base) << "--" << name;
    }
  }

  // Content, not names: a copy of the mesh has the same key, one changed byte another.
  fs::copy_file(mesh_, dir_ / "copy.obj");
  EXPECT_EQ(key({}, dir_ / "copy.obj"), base);
  std::ofstream(dir_ / "copy.obj", std::ios::app) << "# a comment\n";
  EXPECT_NE(key({}, dir_ / "copy.obj"), base);
  // The views file's bytes.
  std::ofstream(dir_ / "v1.json") << R"({ "keyframes": [ { "eye": [0, 0, 3], "target": [0, 0, 0] } ] })";
  std::ofstream(dir_ / "v2.json") << R"({ "keyframes": [ { "eye": [0, 1, 3], "target": [0, 0, 0] } ] })";
  fs::copy_file(dir_ / "v1.json", dir_ / "v1_copy.json");
  const std::string v1 = key({"--views", (dir_ / "v1.json").string()}, mesh_);
  EXPECT_NE(v1, base);
  EXPECT_EQ(key({"--views", (dir_ / "v1_copy.json").string()}, mesh_), v1);
  EXPECT_NE(key({"--views", (dir_ / "v2.json").string()}, mesh_), v1);
}

TEST_F(ThinCli, ChangingAnAnalysisOptionMissesTheCache) {
  const fs::path cache = dir_ / "cache";
  auto bake = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = {"bake", mesh_.string(), "-o", (dir_ / "x.glb").string(),
                                  "--size", "64x64", "--cache", cache.string(),
                                  "--report", (dir_ / "r.json").string(), "-q"};
    a.insert(a.end(), extra.begin(), extra.end());
    const test::CliResult r = test::RunCli(a);
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(test::ReadAll(dir_ / "r.json"))["inputs"][0]["cache"];
  };
  EXPECT_EQ(bake({}), "miss");
  EXPECT_EQ(bake({}), "hit");
  for (const std::vector<std::string>& change :
       std::vector<std::vector<std::string>>{{"--threshold", "0.45"},
                                             {"--min-segment-pixels", "16"},
                                             {"--ridge-threshold", "0.2"},
                                             {"--objective", "ratio"},
                                             {"--stroke-smooth", "0"},
                                             {"--lossless"}})
    EXPECT_EQ(bake(change), "miss") << change[0];
  EXPECT_EQ(bake({}), "hit");
}

// "x,y,z" of a line "light: x,y,z" (lines) or "light a,b,c -> x,y,z" (light).
Eigen::Vector3d ParseLight(const std::string& text, const std::string& prefix) {
  const std::size_t at = text.find(prefix);
  EXPECT_NE(at, std::string::npos) << text;
  std::string rest = text.substr(at + prefix.size());
  rest = rest.substr(0, rest.find('\n'));
  if (const std::size_t arrow = rest.find("-> "); arrow != std::string::npos)
    rest = rest.substr(arrow + 3);
  Eigen::Vector3d v(0, 0, 0);
  char c1 = 0, c2 = 0;
  std::istringstream(rest) >> v.x() >> c1 >> v.y() >> c2 >> v.z();
  return v;
}

TEST_F(ThinCli, LinesLightAndBakeReportTheSameLight) {
  // The thesis' ratio objective: its light always leaves the start, so agreeing is not
  // trivial (the depth objective keeps the start light on this ball at 96², where its
  // acceptance rule's grid noise is large — docs/depth.md).
  const std::vector<std::string> options = {"--size", "96x96", "--min-segment-pixels", "16",
                                            "--objective", "ratio"};
  auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), options.begin(), options.end());
    return a;
  };
  const fs::path report = dir_ / "bake.json", light_report = dir_ / "light.json";
  test::CliResult b = test::RunCli(
      with({"bake", mesh_.string(), "-o", (dir_ / "x.glb").string(), "--report", report.string(), "-q"}));
  ASSERT_EQ(b.code, 0) << b.err;
  test::CliResult l = test::RunCli(
      with({"light", mesh_.string(), "--report", light_report.string(), "-q"}));
  ASSERT_EQ(l.code, 0) << l.err;
  test::CliResult n = test::RunCli(with({"lines", mesh_.string(), "--out-dir", (dir_ / "lines").string(), "-q"}));
  ASSERT_EQ(n.code, 0) << n.err;

  const auto kb = nlohmann::json::parse(test::ReadAll(report))["inputs"][0]["keyframes"][0];
  const auto kl = nlohmann::json::parse(test::ReadAll(light_report))["inputs"][0]["keyframes"][0];
  const Eigen::Vector3d baked(kb["light"][0], kb["light"][1], kb["light"][2]);
  const Eigen::Vector3d lit(kl["light"][0], kl["light"][1], kl["light"][2]);
  const Eigen::Vector3d initial(kb["light_initial"][0], kb["light_initial"][1], kb["light_initial"][2]);
  EXPECT_GT((baked - initial).norm(), 1e-6) << "the light moved, so agreeing is not trivial";
  EXPECT_EQ(baked, lit);
  EXPECT_LT((ParseLight(n.out, "light: ") - baked).norm(), 1e-6 * baked.norm()) << n.out;
  EXPECT_LT((ParseLight(l.out, "light ") - baked).norm(), 1e-3 * baked.norm()) << l.out;
}

TEST_F(ThinCli, SegmentsRunsTheBakePipelineWithItsOptions) {
  const std::vector<std::string> options = {"--size", "96x96", "--min-segment-pixels", "16",
                                            "--subdivide", "1"};
  std::vector<std::string> a = {"segments", mesh_.string(), "--out-dir", (dir_ / "seg").string(), "-q"};
  a.insert(a.end(), options.begin(), options.end());
  const test::CliResult s = test::RunCli(a);
  ASSERT_EQ(s.code, 0) << s.err;
  a = {"bake", mesh_.string(), "-o", (dir_ / "x.glb").string(), "--report",
       (dir_ / "r.json").string(), "-q", "--objective", "ratio"};
  a.insert(a.end(), options.begin(), options.end());
  ASSERT_EQ(test::RunCli(a).code, 0);
  const auto k = nlohmann::json::parse(test::ReadAll(dir_ / "r.json"))["inputs"][0];
  EXPECT_EQ(s.out, "segments: " + std::to_string(k["keyframes"][0]["segments"].size()) + "\n");
}

TEST_F(ThinCli, OneSizeSyntaxEverywhere) {
  const fs::path glb = dir_ / "x.glb";
  ASSERT_EQ(test::RunCli({"bake", mesh_.string(), "-o", glb.string(), "--size", "64x64", "-q"}).code, 0);
  const std::string m = mesh_.string(), out = (dir_ / "o").string();
  const std::vector<std::vector<std::string>> commands = {
      {"bake", m, "-o", (dir_ / "y.glb").string()},
      {"light", m},
      {"lines", m, "--out-dir", out},
      {"segments", m, "--out-dir", out},
      {"compare", m, "-o", (dir_ / "c.png").string()},
      {"render", glb.string(), "-o", (dir_ / "r.png").string()},
      {"verify", glb.string()}};
  for (const char* bad_size : {"12x12", "64", "64x", "x64", "64*64", "64x64x2", "9000x64"}) {
    const std::string bad = bad_size;
    for (const std::vector<std::string>& command : commands) {
      std::vector<std::string> c = command;
      c.insert(c.end(), {"--size", bad});
      const test::CliResult r = test::RunCli(c);
      EXPECT_EQ(r.code, 1) << c[0] << " --size " << bad;
      EXPECT_NE(r.err.find("--size '" + bad + "': expected WxH with 16 <= W, H <= 8192"),
                std::string::npos)
          << c[0] << ": " << r.err;
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "y.glb"));
}

TEST_F(ThinCli, AnOptionNameMeansOneThingEverywhere) {
  // --threshold is the toon threshold in bake, light, lines, segments and compare; the ridge
  // threshold is --ridge-threshold (ridges keeps --threshold as its interfaces.md name).
  for (const char* command : {"bake", "light", "lines", "segments", "compare"}) {
    const std::set<std::string> names = OptionNames(command);
    EXPECT_TRUE(names.count("threshold")) << command;
    EXPECT_TRUE(names.count("ridge-threshold")) << command;
    EXPECT_TRUE(names.count("subdivide")) << command;
  }
  // The toon threshold changes the toon image of `lines`; the ridge threshold its ridges.
  auto lines = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> a = {"lines", mesh_.string(), "--out-dir", (dir_ / name).string(),
                                  "--size", "96x96", "--objective", "ratio", "-q"};
    a.insert(a.end(), extra.begin(), extra.end());
    const test::CliResult r = test::RunCli(a);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.out;
  };
  const std::string base = lines("a", {});
  const std::string toon = lines("b", {"--threshold", "0.2"});
  const std::string ridge = lines("c", {"--ridge-threshold", "0.01"});
  EXPECT_NE(test::ReadAll(dir_ / "a" / "toon.png"), test::ReadAll(dir_ / "b" / "toon.png"));
  EXPECT_EQ(test::ReadAll(dir_ / "a" / "toon.png"), test::ReadAll(dir_ / "c" / "toon.png"));
  auto ridges = [](const std::string& out) {
    const std::size_t at = out.find("ridge_segments: ");
    return out.substr(at, out.find('\n', at) - at);
  };
  EXPECT_NE(ridges(base), ridges(ridge)) << base << ridge;
}

}  // namespace
}  // namespace st
