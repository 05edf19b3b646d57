// The command line's contract (interfaces.md): --help, --version, exit codes, stderr.
#include <gtest/gtest.h>

#include "support/test_util.h"

namespace st {
namespace {

TEST(Cli, VersionAndHelp) {
  auto r = test::RunBinary({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("stereotoon "), std::string::npos);
  r = test::RunBinary({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("inspect"), std::string::npos);
  r = test::RunBinary({"inspect", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--json"), std::string::npos);
  r = test::RunBinary({"inspect", "--version"});
  EXPECT_EQ(r.code, 0);
}

TEST(Cli, BadCommandLineIsExit1) {
  EXPECT_EQ(test::RunBinary({}).code, 1);
  EXPECT_EQ(test::RunBinary({"no-such-command"}).code, 1);
  auto r = test::RunBinary({"inspect"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("error:"), std::string::npos);
  EXPECT_TRUE(r.out.empty());
  r = test::RunBinary({"inspect", "--no-such-flag", "x.obj"});
  EXPECT_EQ(r.code, 1);
  r = test::RunBinary({"inspect", "-v", "-q", test::SharedMeshPath("spot.obj").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("-v and -q"), std::string::npos);
}

// inspect computes (statistics, weld) and takes --threads like every computing command: the
// same bytes at any count, on a clean closed mesh (the one-pass check) and on a mesh of many
// open components (the general passes), both above the statistics' parallel threshold.
TEST(Cli, InspectTakesThreadsAndPrintsTheSameAtAnyCount) {
  for (const char* name : {"spot.obj", "kuka-kr16-robot.obj"}) {
    const std::string mesh = test::SharedMeshPath(name).string();
    const auto one = test::RunBinary({"inspect", "--json", "--threads", "1", mesh});
    ASSERT_EQ(one.code, 0) << name << ": " << one.err;
    EXPECT_NE(one.out.find("\"triangles\""), std::string::npos);
    for (const char* n : {"2", "3", "0"}) {
      const auto r = test::RunBinary({"inspect", "--json", "--threads", n, mesh});
      EXPECT_EQ(r.code, 0) << name << " --threads " << n << ": " << r.err;
      EXPECT_EQ(r.out, one.out) << name << " --threads " << n;
    }
  }
  const auto bad = test::RunBinary(
      {"inspect", "--threads", "-1", test::SharedMeshPath("spot.obj").string()});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("--threads"), std::string::npos);
}

TEST(Cli, MissingOrUnknownInputIsExit2) {
  auto r = test::RunBinary({"inspect", "/nonexistent/mesh.obj"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/mesh.obj"), std::string::npos);
  EXPECT_NE(r.err.find("no such file"), std::string::npos);
  r = test::RunBinary({"inspect", (std::filesystem::path(STEREOTOON_SOURCE_DIR) / "README.md").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown mesh format"), std::string::npos);
}

}  // namespace
}  // namespace st
