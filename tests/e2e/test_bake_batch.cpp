// Pipeline integration (issue 10): several inputs, -j, failures that do not stop the others,
// --fail-fast, --depfile, --cache, and byte-identical outputs for threads and jobs. Spot (in
// the repository) where one real mesh is enough; every shared mesh for determinism. The
// file-safety cases (collisions, corrupt cache entries...) are tests/robustness.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

class BakeBatch : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::MakeTempDir("batch"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Every shared mesh (issue 10's determinism test), including the open, non-manifold and
// repaired ones.
const char* kMeshes[] = {"spot.obj",
                         "homer.obj",
                         "knot1.obj",
                         "fandisk.obj",
                         "kuka-kr16-robot.obj",
                         "stanford-bunny.obj",
                         "steins-asteroid.obj",
                         "stanford-dragon-res2.obj"};

TEST_F(BakeBatch, DeterministicAcrossThreadsAndJobs) {
  std::vector<std::string> args_base = {"bake"};
  for (const char* m : kMeshes) ST_REQUIRE_SHARED_MESH(m);
  for (const char* m : kMeshes) args_base.push_back(test::SharedMeshPath(m).string());
  auto run = [&](const std::string& out, const std::vector<std::string>& extra) {
    std::vector<std::string> a = args_base;
    a.insert(a.end(), {"--out-dir", (dir_ / out).string(), "--size", "192x192", "--write-drc",
                       "--report", (dir_ / (out + ".json")).string(), "-q"});
    a.insert(a.end(), extra.begin(), extra.end());
    return test::RunBinary(a);
  };
  ASSERT_EQ(run("a", {"--threads", "1", "-j", "1"}).code, 0);
  ASSERT_EQ(run("b", {"--threads", "2", "-j", "1"}).code, 0);
  auto c = run("c", {"--threads", "2", "-j", "2"});
  ASSERT_EQ(c.code, 0) << c.err;
  ASSERT_EQ(run("d", {"--threads", "2", "-j", "2"}).code, 0);
  for (const char* m : kMeshes) {
    const std::string stem = fs::path(m).stem().string();
    for (const char* ext : {".glb", ".drc"}) {
      const std::string a = test::ReadAll(dir_ / "a" / (stem + ext));
      ASSERT_GT(a.size(), 1000u) << stem << ext;
      EXPECT_EQ(a, test::ReadAll(dir_ / "b" / (stem + ext))) << stem << ext << ": 1 vs 2 threads";
      EXPECT_EQ(a, test::ReadAll(dir_ / "c" / (stem + ext))) << stem << ext << ": -j 1 vs -j 2";
      EXPECT_EQ(a, test::ReadAll(dir_ / "d" / (stem + ext))) << stem << ext << ": two runs";
    }
  }
  // One report covering all inputs, in input order.
  auto r = nlohmann::json::parse(test::ReadAll(dir_ / "c.json"));
  ASSERT_EQ(r["inputs"].size(), 8u);
  EXPECT_EQ(r["inputs"][2]["path"], test::SharedMeshPath("knot1.obj").string());
  EXPECT_EQ(r["inputs"][2]["keyframes"].size(), 1u);
}

TEST_F(BakeBatch, AFailureIsReportedAndDoesNotStopTheOthers) {
  const fs::path bad = dir_ / "broken.obj";
  std::ofstream(bad) << "v 0 0 0\nv 1 0 0\nf 1 2 3\n";
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = dir_ / (std::string("out") + jobs);
    auto r = test::RunBinary({"bake", bad.string(), test::SharedMeshPath("spot.obj").string(),
                              "--out-dir", out.string(), "--size", "128x128", "-j", jobs,
                              "--report", (out.string() + ".json")});
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("broken.obj:3"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(out / "spot.glb"));
    EXPECT_FALSE(fs::exists(out / "broken.glb"));
    auto rep = nlohmann::json::parse(test::ReadAll(out.string() + ".json"));
    ASSERT_EQ(rep["inputs"].size(), 2u);
    EXPECT_TRUE(rep["inputs"][0].contains("error"));
    EXPECT_FALSE(rep["inputs"][1].contains("error"));
  }
  // --fail-fast stops at the first failure.
  auto r =
      test::RunBinary({"bake", bad.string(), test::SharedMeshPath("spot.obj").string(),
                       "--out-dir", (dir_ / "ff").string(), "--size", "128x128", "--fail-fast"});
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "ff" / "spot.glb"));
}

TEST_F(BakeBatch, DepfileAndCache) {
  const fs::path glb = dir_ / "k.glb", dep = dir_ / "k.glb.d", cache = dir_ / "cache";
  const std::string mesh = test::SharedMeshPath("spot.obj").string();
  auto r = test::RunBinary({"bake", mesh, "-o", glb.string(), "--size", "128x128", "--depfile",
                            dep.string(), "--cache", cache.string(), "--report",
                            (dir_ / "r1.json").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string d = test::ReadAll(dep);
  EXPECT_EQ(d.rfind(glb.string() + ":", 0), 0u) << d;
  EXPECT_NE(d.find(fs::absolute(mesh).string()), std::string::npos);
  EXPECT_NE(d.find("stereotoon"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(test::ReadAll(dir_ / "r1.json"))["inputs"][0]["cache"], "miss");
  const std::string first = test::ReadAll(glb);
  fs::remove(glb);
  r = test::RunBinary({"bake", mesh, "-o", glb.string(), "--size", "128x128", "--cache",
                       cache.string(), "--report", (dir_ / "r2.json").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("cache hit"), std::string::npos);
  EXPECT_EQ(test::ReadAll(glb), first);
  EXPECT_EQ(nlohmann::json::parse(test::ReadAll(dir_ / "r2.json"))["inputs"][0]["cache"], "hit");
  // Another option is another key: a miss.
  r = test::RunBinary({"bake", mesh, "-o", (dir_ / "k2.glb").string(), "--size", "128x128",
                       "--threshold", "0.4", "--cache", cache.string()});
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(r.err.find("cache hit"), std::string::npos);
}

TEST_F(BakeBatch, UsageErrors) {
  const std::string mesh = test::SharedMeshPath("spot.obj").string();
  EXPECT_EQ(test::RunBinary({"bake", mesh, mesh}).code, 1);  // several inputs need --out-dir
  EXPECT_EQ(test::RunBinary({"bake", mesh}).code, 1);        // no output
  EXPECT_EQ(
      test::RunBinary({"bake", mesh, "-o", (dir_ / "x.glb").string(), "--objective", "shape"}).code,
      1);
  EXPECT_EQ(test::RunBinary({"bake", mesh, "-o", (dir_ / "x.glb").string(), "--size", "3x3"}).code,
            1);
  EXPECT_FALSE(fs::exists(dir_ / "x.glb"));
}

}  // namespace
}  // namespace st
