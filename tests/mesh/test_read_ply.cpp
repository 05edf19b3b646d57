// PLY reader: hand-written good files (tests/data/good, made by make_mesh_files.py), files
// built here for every scalar type and byte order, and one bad file per failure mode.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <limits>
#include <vector>

#include "core/parallel.h"
#include "mesh/read_mesh.h"
#include "read_test_util.h"
#include "support/shapes.h"

namespace st::test {
namespace {

TEST(ReadPly, AsciiCubeWithExtraElementsAndProperties) {
  ReadInfo info;
  Mesh m = ReadGood("cube.ply", &info);
  ExpectReferenceCube(m);
  EXPECT_EQ(info.format, MeshFormat::kPly);
  EXPECT_EQ(info.polygons_triangulated, 6u);
  EXPECT_FALSE(m.has_normals());
  // Ascii: the source of a triangle is its line (header 20 lines, material 1, 8 vertices).
  EXPECT_EQ(m.triangle_source[0], 30u);
  EXPECT_EQ(m.triangle_source[1], 30u);
  EXPECT_EQ(m.triangle_source[11], 35u);
}

TEST(ReadPly, BinaryLittleEndianCube) {
  Mesh m = ReadGood("cube_le.ply");
  ExpectReferenceCube(m);
  // Binary: the source is the face element index.
  EXPECT_EQ(m.triangle_source[0], 0u);
  EXPECT_EQ(m.triangle_source[11], 5u);
}

TEST(ReadPly, BinaryBigEndianDoubleCubeWithVertexIndexName) {
  ExpectReferenceCube(ReadGood("cube_be.ply"));
}

TEST(ReadPly, NormalsAreKeptAndNormalized) {
  ReadInfo info;
  Mesh m = ReadGood("cube_normals.ply", &info);
  ExpectReferenceCube(m);
  ASSERT_TRUE(m.has_normals());
  EXPECT_TRUE(info.normals_from_file);
  EXPECT_EQ(info.polygons_triangulated, 0u);
  for (const auto& n : m.normals) EXPECT_EQ(n, Eigen::Vector3d(0, 0, 1));
}

// ---- Files built in memory.

std::string Header(const std::string& format, const std::string& xyz_type,
                   const std::string& count_type, const std::string& index_type, int nv = 3,
                   int nf = 1) {
  return "ply\r\nformat " + format + " 1.0\r\nelement vertex " + std::to_string(nv) +
         "\r\nproperty " + xyz_type + " x\r\nproperty " + xyz_type + " y\r\nproperty " + xyz_type +
         " z\r\nelement face " + std::to_string(nf) + "\r\nproperty list " + count_type + " " +
         index_type + " vertex_indices\r\nend_header\r\n";
}

template <class T>
void Put(std::string& s, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

// One triangle (0,0,0) (3,0,0) (0,5,0) - small integers, exact in every type - written with
// coordinate type C, count type N and index type I.
template <class C, class N, class I>
std::string Triangle(const std::string& cn, const std::string& nn, const std::string& in,
                     bool big) {
  std::string s = Header(big ? "binary_big_endian" : "binary_little_endian", cn, nn, in);
  const int xyz[9] = {0, 0, 0, 3, 0, 0, 0, 5, 0};
  for (int v : xyz) Put<C>(s, static_cast<C>(v), big);
  Put<N>(s, static_cast<N>(3), big);
  for (int i : {0, 1, 2}) Put<I>(s, static_cast<I>(i), big);
  return s;
}

void ExpectTriangle(const std::string& bytes, const std::string& what) {
  Result<Mesh> r = ReadMeshFromMemory(bytes, MeshFormat::kPly, "mem.ply");
  ASSERT_TRUE(r.ok()) << what << ": " << r.status().message();
  ASSERT_EQ(r->vertex_count(), 3u) << what;
  ASSERT_EQ(r->triangle_count(), 1u) << what;
  EXPECT_EQ(r->positions[1], Eigen::Vector3d(3, 0, 0)) << what;
  EXPECT_EQ(r->positions[2], Eigen::Vector3d(0, 5, 0)) << what;
  EXPECT_EQ(r->triangles[0], (Tri{0, 1, 2})) << what;
}

TEST(ReadPly, EveryScalarTypeAndByteOrder) {
  for (bool big : {false, true}) {
    const std::string o = big ? " big" : " little";
    ExpectTriangle(Triangle<std::int8_t, std::uint8_t, std::int32_t>("char", "uchar", "int", big),
                   "char" + o);
    ExpectTriangle(Triangle<std::uint8_t, std::int8_t, std::uint8_t>("uint8", "int8", "uint8", big),
                   "uint8" + o);
    ExpectTriangle(
        Triangle<std::int16_t, std::uint16_t, std::int16_t>("short", "ushort", "short", big),
        "short" + o);
    ExpectTriangle(
        Triangle<std::uint16_t, std::int16_t, std::uint16_t>("uint16", "int16", "uint16", big),
        "uint16" + o);
    ExpectTriangle(Triangle<std::int32_t, std::int32_t, std::uint32_t>("int32", "int", "uint", big),
                   "int32" + o);
    ExpectTriangle(
        Triangle<std::uint32_t, std::uint32_t, std::int32_t>("uint", "uint32", "int32", big),
        "uint" + o);
    ExpectTriangle(Triangle<float, std::uint8_t, std::uint32_t>("float32", "uchar", "uint32", big),
                   "float32" + o);
    ExpectTriangle(Triangle<double, std::uint8_t, std::int32_t>("float64", "uint8", "int", big),
                   "float64" + o);
    ExpectTriangle(Triangle<double, std::uint8_t, std::int32_t>("double", "uint8", "int", big),
                   "double" + o);
  }
  ExpectTriangle(Header("ascii", "short", "int", "ushort") + "0 0 0\n3 0 0\n0 5 0\n3 0 1 2\n",
                 "ascii short");
}

// The binary reader's fast loops (float vertices, uchar/int triangles in the machine's
// order) hand over to the general loop at the first element they do not take: a quad in
// the middle, then triangles again; the same mesh as the ascii file of the same values (the
// ascii reader is separate code), and the general loop's message for a bad element after
// the hand-over.
TEST(ReadPly, BinaryFastLoopsHandOverMidFile) {
  const float xyz[5][3] = {{0, 0, 0}, {1.5f, 0, 0}, {0, 2.25f, 0}, {0, 0, 3.125f}, {1, 1, 1}};
  const std::vector<std::vector<int>> faces = {{0, 1, 2}, {0, 2, 3}, {1, 2, 3, 4}, {0, 3, 4}, {4, 3, 2}};
  auto header = [&](const std::string& format) {
    return "ply\nformat " + format + " 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
           "property float z\nelement face 5\nproperty list uchar int vertex_indices\nend_header\n";
  };
  std::string ascii = header("ascii"), binary = header("binary_little_endian");
  for (const auto& p : xyz) {
    ascii += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    for (float c : p) Put<float>(binary, c, false);
  }
  for (const auto& f : faces) {
    ascii += std::to_string(f.size());
    Put<std::uint8_t>(binary, static_cast<std::uint8_t>(f.size()), false);
    for (int v : f) {
      ascii += ' ';
      ascii += std::to_string(v);
      Put<std::int32_t>(binary, v, false);
    }
    ascii += "\n";
  }
  ReadInfo ai, bi;
  Result<Mesh> a = ReadMeshFromMemory(ascii, MeshFormat::kPly, "a.ply", {}, &ai);
  Result<Mesh> b = ReadMeshFromMemory(binary, MeshFormat::kPly, "b.ply", {}, &bi);
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_TRUE(b.ok()) << b.status().message();
  ASSERT_EQ(b->triangle_count(), 6u);
  EXPECT_EQ(b->positions, a->positions);
  EXPECT_EQ(b->triangles, a->triangles);
  EXPECT_EQ(b->triangle_source, (std::vector<std::uint32_t>{0, 1, 2, 2, 3, 4}));
  EXPECT_EQ(bi.polygons_triangulated, 1u);
  // A negative index in the first face, and a non-finite vertex: the general loop's messages.
  const std::size_t body = header("binary_little_endian").size();
  std::string bad = binary;
  const std::int32_t minus_one = -1;
  std::memcpy(&bad[body + 5 * 12 + 1 + 4], &minus_one, 4);
  Result<Mesh> r = ReadMeshFromMemory(bad, MeshFormat::kPly, "b.ply");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("face 0 uses vertex -1"), std::string::npos)
      << r.status().message();
  bad = binary;
  const float inf = std::numeric_limits<float>::infinity();
  std::memcpy(&bad[body + 3 * 12 + 4], &inf, 4);
  r = ReadMeshFromMemory(bad, MeshFormat::kPly, "b.ply");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("vertex 3 has a non-finite coordinate y"), std::string::npos)
      << r.status().message();
}

// Above 20000 elements the fast loops split their elements over the threads: the same mesh
// as the ascii reader's (separate code) at 1, 2 and 3 threads, with quads in the second and
// third thirds (handed over at the first one); with bad elements in several blocks, the
// lowest one is reported, as the serial loop would.
TEST(ReadPly, LargeBinarySplitOverThreadsHandsOverAtTheFirstRefusal) {
  const Mesh sphere = Icosphere(1.0, 6);  // 40962 vertices, 81920 triangles
  std::vector<std::vector<std::uint32_t>> faces;
  for (const Tri& t : sphere.triangles) faces.push_back({t[0], t[1], t[2]});
  faces.insert(faces.begin() + 60000, {3, 1, 4, 1});
  faces.insert(faces.begin() + 30000, {5, 9, 2, 6});
  auto header = [&](const std::string& format) {
    return "ply\nformat " + format + " 1.0\nelement vertex " +
           std::to_string(sphere.vertex_count()) +
           "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
           std::to_string(faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  };
  std::string ascii = header("ascii"), binary = header("binary_little_endian");
  const std::size_t body = binary.size();
  char num[32];
  for (const Eigen::Vector3d& p : sphere.positions) {
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k]);
      Put<float>(binary, f, false);
      std::snprintf(num, sizeof num, "%.17g%c", static_cast<double>(f), k < 2 ? ' ' : '\n');
      ascii += num;
    }
  }
  std::vector<std::size_t> face_at;  // byte offset of each face record in `binary`
  for (const auto& f : faces) {
    face_at.push_back(binary.size());
    Put<std::uint8_t>(binary, static_cast<std::uint8_t>(f.size()), false);
    ascii += std::to_string(f.size());
    for (std::uint32_t v : f) {
      Put<std::int32_t>(binary, static_cast<std::int32_t>(v), false);
      ascii += ' ';
      ascii += std::to_string(v);
    }
    ascii += "\n";
  }
  Result<Mesh> a = ReadMeshFromMemory(ascii, MeshFormat::kPly, "a.ply");
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->triangle_count(), 81924u);
  std::string bad_vertex = binary, bad_face = binary;
  const float inf = std::numeric_limits<float>::infinity(), nan = std::nanf("");
  std::memcpy(&bad_vertex[body + 12 * 30000 + 4], &nan, 4);  // in the second half
  std::memcpy(&bad_vertex[body + 12 * 10000 + 8], &inf, 4);  // the lowest, in the first half
  const std::int32_t out_of_range = 40962, negative = -7;
  std::memcpy(&bad_face[face_at[70000] + 5], &out_of_range, 4);
  std::memcpy(&bad_face[face_at[50000] + 9], &negative, 4);
  for (int threads : {1, 2, 3}) {
    SetThreadCount(threads);
    ReadInfo info;
    Result<Mesh> b = ReadMeshFromMemory(binary, MeshFormat::kPly, "b.ply", {}, &info);
    Result<Mesh> v = ReadMeshFromMemory(bad_vertex, MeshFormat::kPly, "v.ply");
    Result<Mesh> f = ReadMeshFromMemory(bad_face, MeshFormat::kPly, "f.ply");
    SetThreadCount(0);
    ASSERT_TRUE(b.ok()) << b.status().message();
    EXPECT_EQ(b->positions, a->positions) << threads << " threads";
    EXPECT_EQ(b->triangles, a->triangles) << threads << " threads";
    EXPECT_EQ(info.polygons_triangulated, 2u);
    ASSERT_EQ(b->triangle_source.size(), 81924u);
    EXPECT_EQ(b->triangle_source[29999], 29999u);
    EXPECT_EQ(b->triangle_source[30001], 30000u);  // the quad's two triangles
    EXPECT_EQ(b->triangle_source[81923], 81921u);
    ASSERT_FALSE(v.ok());
    EXPECT_NE(v.status().message().find("vertex 10000 has a non-finite coordinate z"),
              std::string::npos)
        << threads << " threads: " << v.status().message();
    ASSERT_FALSE(f.ok());
    EXPECT_NE(f.status().message().find("face 50000 uses vertex -7"), std::string::npos)
        << threads << " threads: " << f.status().message();
  }
}

TEST(ReadPly, DoubleKeepsAllDigits) {
  std::string s = Header("binary_little_endian", "double", "uchar", "int");
  const double v[9] = {0.1, 1e-300, -123456.78901234568, 1, 2, 3, 4, 5, 6.000000000000001};
  for (double d : v) Put<double>(s, d, false);
  Put<std::uint8_t>(s, 3, false);
  for (int i : {0, 1, 2}) Put<std::int32_t>(s, i, false);
  Result<Mesh> r = ReadMeshFromMemory(s, MeshFormat::kPly, "mem.ply");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->positions[0], Eigen::Vector3d(v[0], v[1], v[2]));
  EXPECT_EQ(r->positions[2], Eigen::Vector3d(v[6], v[7], v[8]));
  // Ascii, shortest round-trip digits.
  Result<Mesh> a = ReadMeshFromMemory(
      Header("ascii", "double", "uchar", "int") +
          "0.1 1e-300 -123456.78901234568 1 2 3\n4 5 6.000000000000001\n3 0 1 2\n",
      MeshFormat::kPly, "mem.ply");
  ASSERT_FALSE(a.ok());  // first vertex line has 6 values: one element per line
  EXPECT_NE(a.status().message().find("mem.ply:10: vertex 0 has more values"), std::string::npos)
      << a.status().message();
  a = ReadMeshFromMemory(Header("ascii", "double", "uchar", "int") +
                             "0.1 1e-300 -123456.78901234568\n1 2 3\n4 5 6.000000000000001\n3 0 "
                             "1 2\n",
                         MeshFormat::kPly, "mem.ply");
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->positions[0], r->positions[0]);
  EXPECT_EQ(a->positions[2], r->positions[2]);
}

TEST(ReadPly, PolygonsAreFanTriangulated) {
  std::string s = Header("ascii", "float", "uchar", "int", 5, 2) +
                  "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 2 0\n5 0 1 2 4 3\n3 0 1 2\n";
  ReadInfo info;
  Result<Mesh> r = ReadMeshFromMemory(s, MeshFormat::kPly, "mem.ply", {}, &info);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->triangle_count(), 4u);
  EXPECT_EQ(r->triangles[0], (Tri{0, 1, 2}));
  EXPECT_EQ(r->triangles[1], (Tri{0, 2, 4}));
  EXPECT_EQ(r->triangles[2], (Tri{0, 4, 3}));
  EXPECT_EQ(r->triangles[3], (Tri{0, 1, 2}));
  EXPECT_EQ(info.polygons_triangulated, 1u);
}

TEST(ReadPly, FacesBeforeVerticesAndListsEverywhere) {
  // Element order is free; other lists (texture coordinates on faces) are skipped.
  std::string s =
      "ply\nformat ascii 1.0\ncomment faces first\nelement face 1\n"
      "property list uchar float texcoord\nproperty list int int vertex_indices\n"
      "property uchar flags\nelement vertex 3\nproperty list uchar uchar tags\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n"
      "6 0 0 1 0 0 1 3 2 1 0 7\n0 0 0 0\n1 9 1 0 0\n2 9 9 0 1 0\n";
  Result<Mesh> r = ReadMeshFromMemory(s, MeshFormat::kPly, "mem.ply");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->triangles[0], (Tri{2, 1, 0}));
  EXPECT_EQ(r->positions[2], Eigen::Vector3d(0, 1, 0));
}

TEST(ReadPly, ZeroLengthNormalDropsNormalsWithNote) {
  std::string s =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 0 0 1\n1 0 0 0 0 0\n0 1 0 0 0 1\n3 0 1 2\n";
  ReadInfo info;
  Result<Mesh> r = ReadMeshFromMemory(s, MeshFormat::kPly, "mem.ply", {}, &info);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->has_normals());
  EXPECT_FALSE(info.normals_from_file);
  ASSERT_EQ(info.notes.size(), 1u);
  EXPECT_NE(info.notes[0].find("vertex 1"), std::string::npos) << info.notes[0];
}

TEST(ReadPly, PartialNormalsIgnoredWithNote) {
  std::string s =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float nx\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n";
  ReadInfo info;
  Result<Mesh> r = ReadMeshFromMemory(s, MeshFormat::kPly, "mem.ply", {}, &info);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->has_normals());
  EXPECT_EQ(info.notes.size(), 1u);
}

TEST(ReadPly, BudgetRefusedBeforeReading) {
  ReadOptions small;
  small.max_vertices = 7;
  Result<Mesh> r = ReadMesh(DataPath("good/cube_le.ply"), small);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("8 vertices, above the reader's budget of 7"),
            std::string::npos)
      << r.status().message();
  small = {};
  small.max_faces = 11;  // 6 faces pass the header check, the 12 triangles do not
  r = ReadMesh(DataPath("good/cube_le.ply"), small);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("more than 11 triangles"), std::string::npos)
      << r.status().message();
}

TEST(ReadPly, BinaryTrailingBytesAreNoted) {
  std::string s = Triangle<float, std::uint8_t, std::int32_t>("float", "uchar", "int", false);
  s += "\n";
  ReadInfo info;
  Result<Mesh> r = ReadMeshFromMemory(s, MeshFormat::kPly, "mem.ply", {}, &info);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(info.notes.size(), 1u);
  EXPECT_NE(info.notes[0].find("1 byte(s)"), std::string::npos);
}

// ---- One bad file per failure mode.

class ReadPlyBad : public ::testing::TestWithParam<BadFile> {};
TEST_P(ReadPlyBad, RefusedWithLocation) {
  ExpectBadFile(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Files, ReadPlyBad, ::testing::ValuesIn(kBadPlyFiles),
                         [](const auto& p) { return BadFileTestName(p); });

}  // namespace
}  // namespace st::test
