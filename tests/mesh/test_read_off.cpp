// OFF reader: good files in tests/data/good (make_mesh_files.py), variants built here, and one
// bad file per failure mode.
#include <gtest/gtest.h>

#include "mesh/read_mesh.h"
#include "read_test_util.h"

namespace st::test {
namespace {

TEST(ReadOff, CubeWithCommentsAndBlankLines) {
  ReadInfo info;
  Mesh m = ReadGood("cube.off", &info);
  ExpectReferenceCube(m);
  EXPECT_EQ(info.format, MeshFormat::kOff);
  EXPECT_EQ(info.polygons_triangulated, 6u);
  EXPECT_FALSE(m.has_normals());
  // Lines: OFF, comment, blank, counts, 8 vertices -> faces on lines 13..18.
  EXPECT_EQ(m.triangle_source[0], 13u);
  EXPECT_EQ(m.triangle_source[11], 18u);
}

TEST(ReadOff, NoffKeepsNormalsAndIgnoresFaceColours) {
  ReadInfo info;
  Mesh m = ReadGood("cube_noff.off", &info);
  ExpectReferenceCube(m);
  ASSERT_TRUE(m.has_normals());
  EXPECT_TRUE(info.normals_from_file);
  for (const auto& n : m.normals) EXPECT_EQ(n, Eigen::Vector3d(0, 1, 0));
}

TEST(ReadOff, CoffIgnoresVertexColoursAndTrailingComments) {
  Mesh m = ReadGood("cube_coff.off");
  ExpectReferenceCube(m);
  EXPECT_FALSE(m.has_normals());
}

Result<Mesh> Off(const std::string& s, ReadInfo* info = nullptr) {
  return ReadMeshFromMemory(s, MeshFormat::kOff, "mem.off", {}, info);
}

TEST(ReadOff, VariantsAndLayouts) {
  // Counts without the edge count, CRLF line ends, a polygon.
  Result<Mesh> r = Off("OFF\r\n4 1\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n4 0 1 2 3\r\n");
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->triangle_count(), 2u);
  EXPECT_EQ(r->triangles[1], (Tri{0, 2, 3}));
  // STCNOFF: texture coordinates, colours and normals; only the normal is used.
  r =
      Off("STCNOFF\n3 1 0\n0 0 0 0 0 3 1 0 0 1 0.5 0.5\n1 0 0 0 0 3 1 0 0 1 1 0\n"
          "0 1 0 0 0 3 1 0 0 1 0 1\n3 0 1 2\n");
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_TRUE(r->has_normals());
  EXPECT_EQ(r->normals[2], Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(r->positions[1], Eigen::Vector3d(1, 0, 0));
  // A face colour given as one index.
  r = Off("OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 2 1 0 5\n");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->triangles[0], (Tri{2, 1, 0}));
}

TEST(ReadOff, ZeroLengthNormalDropsNormalsWithNote) {
  ReadInfo info;
  Result<Mesh> r = Off("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 0\n3 0 1 2\n", &info);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->has_normals());
  ASSERT_EQ(info.notes.size(), 1u);
  EXPECT_NE(info.notes[0].find("vertex 2"), std::string::npos);
}

TEST(ReadOff, WrongValueCountsNameTheLine) {
  // A plain OFF vertex with a colour is refused (the keyword says COFF would be needed).
  Result<Mesh> r = Off("OFF\n3 1 0\n0 0 0\n1 0 0 1 1 1\n0 1 0\n3 0 1 2\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("mem.off:4: vertex 1 has 6 values, expected 'x y z'", 0), 0u)
      << r.status().message();
  r = Off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message().rfind("mem.off:6: face 0 declares 4 corners but lists 3", 0), 0u)
      << r.status().message();
  r = Off("4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("mem.off:1: "), std::string::npos);
}

TEST(ReadOff, UnderflowIsZeroOverflowIsRefused) {
  Result<Mesh> r = Off("OFF\n3 1 0\n1e-400 0 0\n1 -1e-400 0\n0 1 4.9e-324\n3 0 1 2\n");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->positions[0].x(), 0.0);
  EXPECT_EQ(r->positions[1].y(), 0.0);
  EXPECT_GT(r->positions[2].z(), 0.0);  // the smallest subnormal is kept
  r = Off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 -1e400 0\n3 0 1 2\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(
      r.status().message().rfind("mem.off:5: vertex 2 has a non-finite coordinate y = -inf", 0), 0u)
      << r.status().message();
}

class ReadOffBad : public ::testing::TestWithParam<BadFile> {};
TEST_P(ReadOffBad, RefusedWithLocation) {
  ExpectBadFile(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Files, ReadOffBad, ::testing::ValuesIn(kBadOffFiles),
                         [](const auto& p) { return BadFileTestName(p); });

}  // namespace
}  // namespace st::test
