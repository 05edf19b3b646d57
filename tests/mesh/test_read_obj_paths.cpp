// The OBJ reader's two paths (read_obj.cpp, issue 20): the parallel plain path must give the
// general reader's mesh on every file it takes, for any chunk count; its number parser must
// give std::from_chars' doubles; and anything it does not take goes to the general reader.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "mesh/read_detail.h"
#include "mesh/read_mesh.h"
#include "support/test_util.h"

namespace st {
namespace {

void ExpectSameMesh(const Mesh& a, const Mesh& b, const std::string& what) {
  ASSERT_EQ(a.positions.size(), b.positions.size()) << what;
  ASSERT_EQ(a.triangles.size(), b.triangles.size()) << what;
  ASSERT_EQ(a.triangle_source.size(), b.triangle_source.size()) << what;
  EXPECT_EQ(a.normals.size(), b.normals.size()) << what;
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(std::memcmp(&a.positions[i][k], &b.positions[i][k], sizeof(double)), 0)
          << what << ": vertex " << i << " axis " << k;
  for (std::size_t t = 0; t < a.triangles.size(); ++t) {
    ASSERT_EQ(a.triangles[t], b.triangles[t]) << what << ": triangle " << t;
    ASSERT_EQ(a.triangle_source[t], b.triangle_source[t]) << what << ": triangle " << t;
  }
}

// The general reader's mesh and info, and the plain path's for 1, 2, 3 and 7 chunks when it
// takes the file (it must take it when `plain`).
void CheckPaths(const std::string& bytes, const std::string& name, bool plain) {
  ReadInfo gi;
  Result<Mesh> general = read_detail::ReadObjGeneral(bytes, name, {}, &gi);
  for (std::size_t chunks : {1, 2, 3, 7}) {
    Mesh m;
    ReadInfo pi;
    const bool took = read_detail::ReadObjPlain(bytes, {}, chunks, &m, &pi);
    if (plain) {
      ASSERT_TRUE(took) << name << " (" << chunks << " chunks) should be plain";
    }
    if (!took) continue;
    ASSERT_TRUE(general.ok()) << name << ": plain path took a file the general reader refuses: "
                              << general.status().message();
    ExpectSameMesh(*general, m, name + " (" + std::to_string(chunks) + " chunks)");
    EXPECT_EQ(gi.polygons_triangulated, pi.polygons_triangulated) << name;
    EXPECT_EQ(gi.notes, pi.notes) << name;
    EXPECT_EQ(gi.normals_from_file, pi.normals_from_file) << name;
  }
  // And the public entry point agrees with the general reader (same message when it refuses).
  ReadInfo ri;
  Result<Mesh> r = ReadObj(bytes, name, {}, &ri);
  ASSERT_EQ(r.ok(), general.ok()) << name;
  if (!r.ok()) {
    EXPECT_EQ(r.status().message(), general.status().message()) << name;
    return;
  }
  ExpectSameMesh(*general, *r, name + " (ReadObj)");
}

TEST(ReadObjPaths, SharedMeshesSameMeshOnBothPaths) {
  int seen = 0;
  for (const char* name : {"spot.obj", "fandisk.obj", "homer.obj", "knot1.obj",
                           "kuka-kr16-robot.obj", "stanford-bunny.obj",
                           "stanford-dragon-res2.obj", "steins-asteroid.obj"}) {
    const auto path = test::SharedMeshPath(name);
    if (!std::filesystem::exists(path)) continue;
    ++seen;
    CheckPaths(test::ReadAll(path), name, true);
  }
  if (seen == 0) GTEST_SKIP() << "no shared meshes found";
}

TEST(ReadObjPaths, AssimpTestModelsSameResultOnBothPaths) {
  const std::filesystem::path dir = "/usr/share/assimp/models/OBJ";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "assimp-testmodels not installed";
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".obj") continue;
    ++files;
    CheckPaths(test::ReadAll(e.path()), e.path().filename().string(), false);
  }
  EXPECT_GT(files, 10);
  for (const char* bad : {"empty.obj", "malformed.obj", "malformed2.obj"}) {
    const auto p = std::filesystem::path("/usr/share/assimp/models/invalid") / bad;
    if (std::filesystem::exists(p)) CheckPaths(test::ReadAll(p), bad, false);
  }
}

// Lines the plain path must leave to the general reader, each inside an otherwise plain file
// (so the chunk that meets it decides), and what the general reader then does.
TEST(ReadObjPaths, LargePolygonsSameFanOnBothPaths) {
  // The plain path keeps up to 8 corners in a small array and continues in a vector past
  // that: faces of 3, 8, 9 and 12 corners (and a 9-gon where an index is out of range, which
  // sends the file to the general reader).
  std::string obj;
  for (int k = 0; k < 12; ++k) {
    const double a = 0.5235987755982988 * k;
    obj += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  obj += "f 1 2 3\nf 1 2 3 4 5 6 7 8\nf 3 4 5 6 7 8 9 10 11\nf 12 11 10 9 8 7 6 5 4 3 2 1\n";
  CheckPaths(obj, "polygons.obj", true);
  Mesh m;
  ReadInfo info;
  ASSERT_TRUE(read_detail::ReadObjPlain(obj, {}, 1, &m, &info));
  EXPECT_EQ(m.triangle_count(), 1u + 6u + 7u + 10u);
  EXPECT_EQ(info.polygons_triangulated, 3u);
  EXPECT_EQ(m.triangles[1 + 6 + 6], (Tri{2, 9, 10}));  // the 9-gon's last: 3 10 11 (1-based)
  EXPECT_EQ(m.triangles.back(), (Tri{11, 1, 0}));      // the 12-gon's last: 12 2 1
  EXPECT_FALSE(read_detail::ReadObjPlain(obj + "f 1 2 3 4 5 6 7 8 13\n", {}, 1, &m, &info));
}

TEST(ReadObjPaths, AnythingButPlainGoesToTheGeneralReader) {
  const std::string head = "# cube corner\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  const std::string tail = "f 1 2 3\nf 1 3 4\n";
  for (const char* line :
       {"vn 0 0 1\n", "f 1/1 2/2 3/3\n", "f -1 -2 -3\n", "f 1 2 \\\n3\n", "# note \\\nf 1 2 4\n",
        "v 1 2\n", "v +1 2 3\n", "v 1e999 0 0\n", "v nan 0 0\n", "f 1 2 9\n", "f 0 1 2\n",
        "f 1 2\n", "l 1 2\n", "vp 0.5\n", "bogus 1 2 3\n", "v 1.0e-3 2 3\n", "\\\n",
        // Continuations after a complete statement, and the 4th coordinate (w) that the
        // plain path takes (through the per-line code) and ignores like the general reader.
        "v 0 0 1 \\\n\n", "v 0 0 1\\\n\n", "f 1 2 3 \\\n\n", "f 1 2 3\\\r\n\n", "v 0 0 1 0.5\n",
        "f 1 2 3 # c\n"}) {
    const std::string bytes = head + line + tail;
    Mesh m;
    ReadInfo info;
    // An exponent (from_chars) or a w: plain.
    const bool exp =
        std::strncmp(line, "v 1.0e-3", 8) == 0 || std::strcmp(line, "v 0 0 1 0.5\n") == 0;
    EXPECT_EQ(read_detail::ReadObjPlain(bytes, {}, 2, &m, &info), exp) << line;
    CheckPaths(bytes, std::string("with '") + line + "'", false);
  }
  // A face that uses a vertex defined only later is refused by the general reader with its
  // message, also when the vertex is in a later chunk.
  const std::string late = "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n";
  Mesh m;
  ReadInfo info;
  for (std::size_t chunks : {1, 2, 4}) EXPECT_FALSE(read_detail::ReadObjPlain(late, {}, chunks, &m, &info));
  Result<Mesh> r = ReadObj(late, "late.obj", {}, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("late.obj:3: face uses vertex 3 but only 2 vertices"),
            std::string::npos)
      << r.status().message();
  // Budgets are the general reader's too.
  ReadOptions small;
  small.max_vertices = 3;
  EXPECT_FALSE(read_detail::ReadObjPlain(head + tail, small, 1, &m, &info));
}

// Every coordinate the plain path reads is std::from_chars' double of the token, bit for bit:
// random decimals of 1–19 digits with 0–25 decimals, signs, leading zeros, "5." and ".5".
TEST(ReadObjPaths, NumbersAreThoseOfFromChars) {
  std::mt19937_64 rng(20);
  std::vector<std::string> tokens = {"0", "-0", "0.0", "-0.000000", "5.", ".5", "-.5",
                                     "9007199254740993", "9007199254740992.0", "0.1", "0.3",
                                     "123456789012345678", "1234567890123456789",
                                     "0.0000000000000000000001", "0.00000000000000000000001",
                                     "2.2250738585072014", "1.7976931348623157", "4.35"};
  for (int i = 0; i < 3000; ++i) {
    const int digits = 1 + static_cast<int>(rng() % 19);
    const int decimals = static_cast<int>(rng() % 26) % (digits + 1);
    std::string t = rng() % 2 ? "-" : "";
    for (int d = 0; d < digits; ++d) {
      if (d == digits - decimals) t += d == 0 ? "0." : ".";
      t += static_cast<char>('0' + rng() % 10);
    }
    tokens.push_back(t);
  }
  std::string bytes;
  for (std::size_t i = 0; i + 2 < tokens.size(); i += 3)
    bytes += "v " + tokens[i] + " " + tokens[i + 1] + "\t" + tokens[i + 2] + "\r\n";
  bytes += "f 1 2 3\n";
  Mesh m;
  ReadInfo info;
  ASSERT_TRUE(read_detail::ReadObjPlain(bytes, {}, 3, &m, &info));
  ASSERT_EQ(m.positions.size(), tokens.size() / 3);
  for (std::size_t i = 0; i + 2 < tokens.size(); i += 3)
    for (int k = 0; k < 3; ++k) {
      const std::string& tok = tokens[i + k];
      double want = 0;
      auto res = std::from_chars(tok.data(), tok.data() + tok.size(), want);
      ASSERT_EQ(res.ec, std::errc()) << tok;
      const double got = m.positions[i / 3][k];
      EXPECT_EQ(std::memcmp(&got, &want, sizeof(double)), 0)
          << tok << ": " << got << " vs from_chars " << want;
    }
}

// The texture coordinates and material names gathered by the same parse (ObjTexCoords, for
// gltf/gltf_from_obj.h; issue 20: the OBJ is read once). Expected values written by hand.
TEST(ReadObjTexCoords, PairsEveryVertexRecordWithItsVt) {
  const std::string bytes =
      "mtllib a.mtl b.mtl\n"
      "mtllib c.mtl\n"
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 5 5 5\n"
      "vt 0.25 0.5\n"
      "vt 0.75\n"               // v missing: 0
      "vt 0.125 0.375 0.3\n"    // w ignored
      "vt 0.25 0.5\n"           // the same (u, v) as vt 1 under another index
      "usemtl first\n"
      "f 1/1 2/2 3/3\n"
      "usemtl second\n"
      "f 1/4/ 3/-2 \\\n"        // relative vt index, continuation line
      "  4/3\n";
  ObjTexCoords uv;
  ReadInfo info;
  Result<Mesh> m = ReadMeshFromMemory(bytes, MeshFormat::kObj, "uv.obj", {}, &info, &uv);
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_EQ(uv.vt, (std::vector<float>{0.25f, 0.5f, 0.75f, 0.f, 0.125f, 0.375f, 0.25f, 0.5f}));
  EXPECT_EQ(uv.vertex_vt, (std::vector<long long>{0, 1, 2, 2, -1}));
  EXPECT_TRUE(uv.consistent);  // vertex 1 meets vt 1 and vt 4, which are equal
  EXPECT_TRUE(uv.all_corners_have_vt);
  EXPECT_EQ(uv.mtllibs, (std::vector<std::string>{"a.mtl", "b.mtl", "c.mtl"}));
  EXPECT_EQ(uv.usemtl, "first");
}

TEST(ReadObjTexCoords, SeamsCornersWithoutVtPlainFilesAndRefusedFiles) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";
  ObjTexCoords uv;
  // Vertex 1 with two vt of different values: not one vt per vertex.
  ASSERT_TRUE(ReadMeshFromMemory(head + "f 1/1 2/2 3/3\nf 1/2 3/3 2/2\n", MeshFormat::kObj, "a.obj",
                                 {}, nullptr, &uv).ok());
  EXPECT_FALSE(uv.consistent);
  EXPECT_TRUE(uv.all_corners_have_vt);
  // A corner without vt.
  ASSERT_TRUE(ReadMeshFromMemory(head + "f 1/1 2 3/3\n", MeshFormat::kObj, "b.obj", {}, nullptr,
                                 &uv).ok());
  EXPECT_FALSE(uv.all_corners_have_vt);
  EXPECT_EQ(uv.vertex_vt, (std::vector<long long>{0, -1, 2}));
  // A plain file (the parallel path): no corner names a vt.
  ASSERT_TRUE(ReadMeshFromMemory(head + "usemtl m\nf 1 2 3\n", MeshFormat::kObj, "c.obj", {},
                                 nullptr, &uv).ok());
  EXPECT_FALSE(uv.all_corners_have_vt);
  // A refused file leaves it as it was.
  uv = ObjTexCoords{};
  uv.usemtl = "kept";
  ASSERT_FALSE(ReadMeshFromMemory(head + "usemtl m\nf 1/1 2/2 4/3\n", MeshFormat::kObj, "d.obj", {},
                                  nullptr, &uv).ok());
  EXPECT_EQ(uv.usemtl, "kept");
  EXPECT_TRUE(uv.vt.empty());
}

}  // namespace
}  // namespace st
