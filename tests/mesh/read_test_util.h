#pragma once
// Shared by tests/mesh/test_read_*.cpp: the reference cube of tests/data/good/ (written by
// tests/data/make_mesh_files.py) and the check every bad file (bad_mesh_files.h) must pass in
// the library; the command line's is tests/mesh/cli/test_mesh_cli.cpp (test_mesh links no CLI).

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <string>

#include "mesh/bad_mesh_files.h"
#include "mesh/read_mesh.h"
#include "support/test_util.h"

namespace st::test {

// The cube of make_mesh_files.py: vertex i at kCubeV[i], 6 quads fan-triangulated.
inline const std::array<Eigen::Vector3d, 8>& CubeVertices() {
  static const std::array<Eigen::Vector3d, 8> v = {
      Eigen::Vector3d(-0.5, -0.25, 0.125), Eigen::Vector3d(-0.5, 1.75, 0.125),
      Eigen::Vector3d(1.5, 1.75, 0.125),   Eigen::Vector3d(1.5, -0.25, 0.125),
      Eigen::Vector3d(-0.5, -0.25, 2.125), Eigen::Vector3d(1.5, -0.25, 2.125),
      Eigen::Vector3d(1.5, 1.75, 2.125),   Eigen::Vector3d(-0.5, 1.75, 2.125)};
  return v;
}
inline const std::array<Tri, 12>& CubeTriangles() {
  static const std::array<Tri, 12> t = {Tri{0, 1, 2}, Tri{0, 2, 3}, Tri{4, 5, 6}, Tri{4, 6, 7},
                                        Tri{0, 3, 5}, Tri{0, 5, 4}, Tri{3, 2, 6}, Tri{3, 6, 5},
                                        Tri{2, 1, 7}, Tri{2, 7, 6}, Tri{1, 0, 4}, Tri{1, 4, 7}};
  return t;
}

// Exactly the reference cube: same vertex order, bit-equal coordinates, same triangles.
inline void ExpectReferenceCube(const Mesh& m) {
  ASSERT_EQ(m.vertex_count(), 8u);
  ASSERT_EQ(m.triangle_count(), 12u);
  ASSERT_EQ(m.triangle_source.size(), 12u);
  for (size_t i = 0; i < 8; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m.positions[i][k], CubeVertices()[i][k]) << "vertex " << i << " axis " << k;
    }
  }
  for (size_t t = 0; t < 12; ++t) EXPECT_EQ(m.triangles[t], CubeTriangles()[t]) << "triangle " << t;
}

inline Mesh ReadGood(const std::string& file, ReadInfo* info = nullptr) {
  auto path = DataPath("good/" + file);
  Result<Mesh> r = ReadMesh(path, {}, info);
  EXPECT_TRUE(r.ok()) << r.status().message();
  if (!r.ok()) return {};
  return std::move(r).value();
}

inline void ExpectBadFile(const BadFile& b) {
  const auto path = DataPath(std::string("bad/") + b.file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  Result<Mesh> r = ReadMesh(path);
  ASSERT_FALSE(r.ok()) << b.file << " was accepted";
  EXPECT_EQ(r.status().code(), Code::kInvalidInput);
  const std::string& msg = r.status().message();
  const std::string where = path.string() + b.location;
  EXPECT_EQ(msg.rfind(where, 0), 0u) << "message does not start with '" << where << "': " << msg;
  EXPECT_NE(msg.find(b.what), std::string::npos) << "no '" << b.what << "' in: " << msg;
  // (The same through the command line: tests/mesh/cli/test_mesh_cli.cpp.)
}

}  // namespace st::test
