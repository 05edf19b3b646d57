// `stereotoon ridges` (interfaces.md "Ridges CSV"): header, rows equal to the library's
// segments, exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "curvature/curvature.h"
#include "lines/apparent_ridges.h"
#include "mesh/load_mesh.h"
#include "support/test_util.h"

namespace st {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(CliRidges, WritesTheSegmentsOfTheLibrary) {
  const auto dir = test::MakeTempDir("cli_ridges");
  const std::string mesh = test::SharedMeshPath("spot.obj").string();
  const std::string csv = (dir / "r.csv").string();
  const test::CliResult r =
      test::RunCli({"ridges", mesh, "--eye", "2,0.5,2.5", "--csv", csv, "--threshold", "0.05"});
  ASSERT_EQ(r.code, 0) << r.err;
  Result<std::string> text = ReadFileBytes(csv);
  ASSERT_TRUE(text.ok());
  const std::vector<std::string> lines = Lines(*text);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "x0,y0,z0,x1,y1,z1,s0,s1");

  Result<LoadedMesh> loaded = LoadMesh(mesh);
  ASSERT_TRUE(loaded.ok());
  RidgeOptions o;
  o.threshold = 0.05;
  const ApparentRidges ar = FindApparentRidges(loaded->mesh, ComputeCurvature(loaded->mesh),
                                               Eigen::Vector3d(2, 0.5, 2.5), o);
  ASSERT_GT(ar.segments.size(), 10u);
  ASSERT_EQ(lines.size(), ar.segments.size() + 1);
  // First row, parsed back: %.9g keeps 9 significant digits.
  double v[8];
  std::istringstream row(lines[1]);
  for (double& x : v) {
    std::string cell;
    std::getline(row, cell, ',');
    x = std::stod(cell);
  }
  const RidgeSegment& s = ar.segments[0];
  const double expect[8] = {s.p0.x(), s.p0.y(), s.p0.z(), s.p1.x(), s.p1.y(), s.p1.z(), s.s0, s.s1};
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(v[i], expect[i], 1e-8 * (1 + std::abs(expect[i]))) << i;

  // Same bytes again with another thread count.
  const std::string csv2 = (dir / "r2.csv").string();
  ASSERT_EQ(test::RunCli({"ridges", mesh, "--eye", "2,0.5,2.5", "--csv", csv2, "--threshold",
                          "0.05", "--threads", "1"})
                .code,
            0);
  EXPECT_EQ(*ReadFileBytes(csv2), *text);
}

TEST(CliRidges, ExitCodes) {
  const auto dir = test::MakeTempDir("cli_ridges_codes");
  const std::string mesh = test::SharedMeshPath("spot.obj").string();
  EXPECT_EQ(test::RunCli({"ridges", mesh, "--eye", "1,2", "--csv", (dir / "a.csv").string()}).code,
            1);
  EXPECT_EQ(test::RunCli({"ridges", (dir / "missing.obj").string(), "--eye", "0,0,3", "--csv",
                          (dir / "a.csv").string()})
                .code,
            2);
  EXPECT_EQ(test::RunCli({"ridges", mesh, "--eye", "0,0,3", "--csv",
                          (dir / "no" / "such" / "a.csv").string()})
                .code,
            4);
}

// `stereotoon lines` (needs the OSMesa G-buffer): writes the four debug images and reports
// counts consistent with the library.
TEST(CliLines, WritesDebugImagesAndCounts) {
  const auto dir = test::MakeTempDir("cli_lines");
  const std::string mesh = test::SharedMeshPath("spot.obj").string();
  const test::CliResult r =
      test::RunCli({"lines", mesh, "--out-dir", (dir / "out").string(), "--size", "320x320"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"toon.png", "features.png", "depth_error.png", "strokes.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  auto value = [&](const std::string& key) {
    const auto p = r.out.find(key + ": ");
    EXPECT_NE(p, std::string::npos) << key << " missing in\n" << r.out;
    return p == std::string::npos ? -1.0 : std::stod(r.out.substr(p + key.size() + 2));
  };
  const double objects = value("object_pixels"), features = value("feature_pixels");
  EXPECT_GT(objects, 1000);
  EXPECT_GT(features, 100);
  EXPECT_LT(features, objects);
  const double mse = value("depth_mse");
  EXPECT_GT(mse, 0);
  EXPECT_LT(mse, 1);
  EXPECT_GE(value("ridge_segments"), value("ridge_segments_uniform"));
  EXPECT_GT(value("contour_segments"), 100);
  EXPECT_EQ(value("border_segments"), 0);  // spot is closed
  EXPECT_EQ(
      test::RunCli({"lines", mesh, "--out-dir", (dir / "o2").string(), "--join-px", "-1"}).code, 1);
}

}  // namespace
}  // namespace st
