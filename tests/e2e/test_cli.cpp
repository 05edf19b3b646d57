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
