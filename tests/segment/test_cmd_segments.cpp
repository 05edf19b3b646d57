// `stereotoon segments` end to end, in process (tests/support RunCli).
#include <gtest/gtest.h>

#include <fstream>

#include "image/png_io.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

std::filesystem::path WriteObj(const Mesh& m, const std::filesystem::path& path) {
  std::ofstream out(path);
  for (const auto& p : m.positions) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& t : m.triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return path;
}

TEST(CmdSegments, WritesImagesAndPrintsTheCount) {
  const auto dir = test::MakeTempDir("segments");
  const auto obj = WriteObj(test::Icosphere(1.0, 4), dir / "sphere.obj");
  const test::CliResult r = test::RunCli(
      {"segments", obj.string(), "--out-dir", (dir / "out").string(), "--size", "128x96"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "segments: 1\n");
  for (const char* name : {"curvature_sign.png", "segments.png", "depth.png"}) {
    Result<Image8> img = ReadPng(dir / "out" / name);
    ASSERT_TRUE(img.ok()) << name << ": " << img.status().message();
    EXPECT_EQ(img->width, 128);
    EXPECT_EQ(img->height, 96);
    // The center pixel is on the sphere, the corner is background (white in the first two).
    const std::uint8_t* c = img->at(64, 48);
    const std::uint8_t* corner = img->at(0, 0);
    EXPECT_FALSE(c[0] == corner[0] && c[1] == corner[1] && c[2] == corner[2]) << name;
  }
  // Orange for K > 0 on a sphere: red channel above blue.
  Result<Image8> sign = ReadPng(dir / "out" / "curvature_sign.png");
  EXPECT_GT(sign->at(64, 48)[0], sign->at(64, 48)[2] + 100);
  std::filesystem::remove_all(dir);
}

TEST(CmdSegments, BadViewsFileIsExit2AndBadOptionsExit1) {
  const auto dir = test::MakeTempDir("segments");
  const auto obj = WriteObj(test::Icosphere(1.0, 2), dir / "sphere.obj");
  std::ofstream(dir / "v.json") << R"({ "keyframes": [ { "eye": [0,0,3], "target": [0,0,3] } ] })";
  test::CliResult r = test::RunCli({"segments", obj.string(), "--views", (dir / "v.json").string(),
                                    "--out-dir", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("keyframes[0]"), std::string::npos) << r.err;
  std::ofstream(dir / "ok.json") << R"({ "keyframes": [ { "eye": [0,0,3], "target": [0,0,0] } ] })";
  r = test::RunCli({"segments", obj.string(), "--views", (dir / "ok.json").string(), "--keyframe",
                    "1", "--out-dir", (dir / "out").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--keyframe"), std::string::npos) << r.err;
  r = test::RunCli({"segments", obj.string(), "--size", "12", "--out-dir", (dir / "out").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace st
