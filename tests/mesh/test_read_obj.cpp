// OBJ reader (read_obj.cpp): good files in tests/data/good (make_mesh_files.py), one bad file
// per failure mode, and the same cube in every format giving the same mesh.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "mesh/read_mesh.h"
#include "read_test_util.h"

namespace st::test {
namespace {

TEST(ReadObj, CubeOfQuads) {
  ReadInfo info;
  Mesh m = ReadGood("cube.obj", &info);
  ExpectReferenceCube(m);
  EXPECT_EQ(info.format, MeshFormat::kObj);
  EXPECT_EQ(info.polygons_triangulated, 6u);
  EXPECT_EQ(m.triangle_source[0], 10u);  // comment + 8 vertices, first face on line 10
  EXPECT_EQ(m.triangle_source[11], 15u);
}

TEST(ReadObj, FeaturesPolygonsNegativeIndicesSlashFormsContinuationsGroups) {
  ReadInfo info;
  Mesh m = ReadGood("features.obj", &info);
  ASSERT_EQ(m.vertex_count(), 5u);
  EXPECT_EQ(m.positions[4], Eigen::Vector3d(0.5, 0.5, 1));  // the CRLF line
  const std::vector<Tri> want = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  const std::vector<std::uint32_t> lines = {16, 16, 17, 18, 21, 23};
  ASSERT_EQ(m.triangles, want);
  EXPECT_EQ(m.triangle_source, lines);
  EXPECT_EQ(info.polygons_triangulated, 1u);
  // Only some corners name a normal: dropped, and said so.
  EXPECT_FALSE(m.has_normals());
  ASSERT_EQ(info.notes.size(), 1u);
}

TEST(ReadObj, OneNormalPerVertexIsKept) {
  ReadInfo info;
  Result<Mesh> r = ReadMeshFromMemory("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nf 1//1 2//1 3//1\n",
                                      MeshFormat::kObj, "mem.obj", {}, &info);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_TRUE(r->has_normals());
  EXPECT_TRUE(info.normals_from_file);
  EXPECT_EQ(r->normals[1], Eigen::Vector3d(0, 0, 1));
}

class ReadObjBad : public ::testing::TestWithParam<BadFile> {};
TEST_P(ReadObjBad, RefusedWithLocation) {
  ExpectBadFile(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Files, ReadObjBad, ::testing::ValuesIn(kBadObjFiles),
                         [](const auto& p) { return BadFileTestName(p); });

// The same cube written in every format reads as the same mesh: same vertex order, bit-equal
// coordinates, same triangles (STL by welding, PLY/OFF/OBJ by their vertex records).
TEST(ReadAllFormats, SameCubeSameMesh) {
  for (const char* f :
       {"cube.obj", "cube.ply", "cube_le.ply", "cube_be.ply", "cube_normals.ply", "cube.off",
        "cube_noff.off", "cube_coff.off", "cube_ascii.stl", "cube_binary.stl"}) {
    SCOPED_TRACE(f);
    ExpectReferenceCube(ReadGood(f));
  }
}

TEST(ReadAllFormats, PerFormatEntryPointsWithoutInfo) {
  const ReadOptions o;
  const std::string tri = "3 0 1 2\n";
  Result<Mesh> r =
      ReadOff("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", "m.off", o, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->triangle_count(), 2u);
  r = ReadPly(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n" +
          tri,
      "m.ply", o, nullptr);
  ASSERT_TRUE(r.ok()) << r.status().message();
  r = ReadStl("", "m.stl", o, nullptr);
  EXPECT_FALSE(r.ok());
}

TEST(ReadAllFormats, FormatFromExtension) {
  EXPECT_EQ(MeshFormatFromPath("a/b.PLY"), MeshFormat::kPly);
  EXPECT_EQ(MeshFormatFromPath("x.Off"), MeshFormat::kOff);
  EXPECT_EQ(MeshFormatFromPath("x.stl"), MeshFormat::kStl);
  EXPECT_EQ(MeshFormatFromPath("x.obj"), MeshFormat::kObj);
  EXPECT_EQ(MeshFormatFromPath("x.glb"), MeshFormat::kUnknown);
}

// ---- A real mesh (Spot, 5856 triangles) written here in every format and read back.

std::string G17(double d) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", d);
  return b;
}

std::string AsPly(const Mesh& m, bool binary) {
  std::string s = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                  " 1.0\nelement vertex " + std::to_string(m.vertex_count()) +
                  "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                  std::to_string(m.triangle_count()) +
                  "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const auto& p : m.positions) {
    if (binary) {
      s.append(reinterpret_cast<const char*>(p.data()), 24);
    } else {
      s += G17(p.x()) + " " + G17(p.y()) + " " + G17(p.z()) + "\n";
    }
  }
  for (const Tri& t : m.triangles) {
    if (binary) {
      s += '\x03';
      s.append(reinterpret_cast<const char*>(t.data()), 12);
    } else {
      s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
           "\n";
    }
  }
  return s;
}

std::string AsOff(const Mesh& m) {
  std::string s = "OFF\n" + std::to_string(m.vertex_count()) + " " +
                  std::to_string(m.triangle_count()) + " 0\n";
  for (const auto& p : m.positions) s += G17(p.x()) + " " + G17(p.y()) + " " + G17(p.z()) + "\n";
  for (const Tri& t : m.triangles) {
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
         "\n";
  }
  return s;
}

std::string AsStl(const Mesh& m, bool binary) {
  std::string s;
  if (binary) {
    s = "solid spot";
    s.resize(80, ' ');
    std::uint32_t n = static_cast<std::uint32_t>(m.triangle_count());
    s.append(reinterpret_cast<const char*>(&n), 4);
    for (const Tri& t : m.triangles) {
      float r[12] = {0, 0, 1};
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) r[3 + 3 * c + k] = static_cast<float>(m.positions[t[c]][k]);
      s.append(reinterpret_cast<const char*>(r), 48);
      s.append(2, '\0');
    }
    return s;
  }
  s = "solid spot\n";
  for (const Tri& t : m.triangles) {
    s += "facet normal 0 0 1\n outer loop\n";
    for (int c = 0; c < 3; ++c) {
      const auto& p = m.positions[t[c]];
      s += "  vertex " + G17(p.x()) + " " + G17(p.y()) + " " + G17(p.z()) + "\n";
    }
    s += " endloop\nendfacet\n";
  }
  return s + "endsolid spot\n";
}

TEST(ReadAllFormats, SharedMeshRoundTrip) {
  const auto path = SharedMeshPath("spot.obj");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared meshes not found: " << path;
  Result<Mesh> obj = ReadMesh(path);
  ASSERT_TRUE(obj.ok()) << obj.status().message();
  const Mesh& ref = *obj;
  ASSERT_GT(ref.triangle_count(), 5000u);

  auto same = [&](const std::string& bytes, MeshFormat f, const char* what) {
    Result<Mesh> r = ReadMeshFromMemory(bytes, f, what);
    ASSERT_TRUE(r.ok()) << what << ": " << r.status().message();
    EXPECT_EQ(r->positions, ref.positions) << what;
    EXPECT_EQ(r->triangles, ref.triangles) << what;
  };
  same(AsPly(ref, false), MeshFormat::kPly, "ascii ply");
  same(AsPly(ref, true), MeshFormat::kPly, "binary ply");
  same(AsOff(ref), MeshFormat::kOff, "off");

  // STL: welded on exact coordinates. Spot's vertices are all distinct, so the welded mesh
  // has one vertex per used vertex, numbered in order of first appearance; corners match.
  std::set<std::array<double, 3>> distinct;
  for (const auto& p : ref.positions) distinct.insert({p.x(), p.y(), p.z()});
  ASSERT_EQ(distinct.size(), ref.vertex_count());
  for (bool binary : {false, true}) {
    Result<Mesh> r =
        ReadMeshFromMemory(AsStl(ref, binary), MeshFormat::kStl, binary ? "bin" : "ascii");
    ASSERT_TRUE(r.ok()) << r.status().message();
    ASSERT_EQ(r->vertex_count(), ref.vertex_count());
    ASSERT_EQ(r->triangle_count(), ref.triangle_count());
    std::vector<std::int64_t> first(ref.vertex_count(), -1);
    std::uint32_t next = 0;
    for (size_t t = 0; t < ref.triangle_count(); ++t) {
      for (int c = 0; c < 3; ++c) {
        const auto v = ref.triangles[t][c];
        if (first[v] < 0) first[v] = next++;
        ASSERT_EQ(r->triangles[t][c], static_cast<std::uint32_t>(first[v]));
        Eigen::Vector3d want = ref.positions[v];
        if (binary) {
          // Through a volatile float: GCC 12.2's SLP vectorizer at -O3 drops a plain
          // double -> float -> double round trip (measured here).
          for (int k = 0; k < 3; ++k) {
            volatile float f = static_cast<float>(want[k]);
            want[k] = f;
          }
        }
        ASSERT_EQ(r->positions[first[v]], want)
            << (binary ? "binary" : "ascii") << " triangle " << t;
      }
    }
  }
}


// The OBJ number parser (FastDecimal's 8-digits-at-a-time scan, std::from_chars beyond it)
// against strtod, bit for bit, on tokens built to be hard: every length from 1 to 20 digits
// with the point anywhere, leading zeros, signed zeros, mantissas around 2^53, ties of the
// binary grid, exponents, and tokens placed at every offset of an 8-byte word (so the scans
// cross line, chunk and file ends). Read once as a plain file (parallel chunks) and once
// through the general reader (a `vn` line sends the whole file there).
TEST(ReadObj, NumbersMatchStrtodOnHardTokens) {
  std::vector<std::string> tok = {"0", "-0", "-0.0", "0.", "-.5", ".5", "5.", "00000000000000001.5",
                                  "9007199254740992", "9007199254740993", "900719925474099.3",
                                  "-9007199254740991", "0.1", "0.3", "2.5", "1e-4", "-1.25E+3",
                                  "123456789012345678", "1234567890123456789", "0.000000000000000001",
                                  "4.35", "0.999999999999999944488848768742172978818416595458984375",
                                  "1.00000000000000011102230246251565404236316680908203125",
                                  "179769313486231570000000000000000000000", "2.2250738585072011e-308",
                                  "12345678", "-87654321", "1.2345678", "12345678.9"};
  std::uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return state >> 33;
  };
  for (int i = 0; i < 30000; ++i) {
    const int digits = 1 + static_cast<int>(next() % 20);
    std::string t = next() % 2 ? "-" : "";
    const int point = static_cast<int>(next() % (digits + 2));  // digits + 1: no point
    for (int d = 0; d < digits; ++d) {
      if (d == point) t += '.';
      t += static_cast<char>('0' + next() % 10);
    }
    tok.push_back(t);
  }
  std::string obj;
  std::vector<double> want;
  for (std::size_t i = 0; i + 2 < tok.size(); i += 3) {
    obj += "v" + std::string(1 + i % 9, ' ');  // shifts every token through all alignments
    for (std::size_t k = 0; k < 3; ++k) {
      obj += tok[i + k] + (k < 2 ? " " : "");
      want.push_back(std::strtod(tok[i + k].c_str(), nullptr));
    }
    obj += i % 7 ? "\n" : " \r\n";
  }
  const std::size_t nv = want.size() / 3;
  for (std::size_t v = 1; v + 2 <= nv; v += 3)
    obj += "f " + std::to_string(v) + " " + std::to_string(v + 1) + " " + std::to_string(v + 2) + "\n";
  obj += "v 1 2 3.25";  // the last line without '\n': the file's end
  want.insert(want.end(), {1, 2, 3.25});
  for (const std::string& text : {obj, "vn 0 0 1\n" + obj}) {
    Result<Mesh> m = ReadMeshFromMemory(text, MeshFormat::kObj, "numbers.obj");
    ASSERT_TRUE(m.ok()) << m.status().message();
    ASSERT_EQ(m->positions.size() * 3, want.size());
    std::size_t bad = 0;
    for (std::size_t i = 0; i < want.size(); ++i) {
      const double got = m->positions[i / 3][i % 3];
      if (std::memcmp(&got, &want[i], sizeof got) != 0 && bad++ < 5)
        ADD_FAILURE() << "token " << tok[std::min(i, tok.size() - 1)] << ": " << got << " vs strtod "
                      << want[i];
    }
    EXPECT_EQ(bad, 0u);
  }
}

}  // namespace
}  // namespace st::test
