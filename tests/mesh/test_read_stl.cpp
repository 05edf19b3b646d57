// STL reader: ascii and binary cubes (tests/data/good, make_mesh_files.py), welding rules,
// binary/ascii detection, and one bad file per failure mode.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <map>
#include <random>

#include "core/parallel.h"
#include "mesh/load_mesh.h"
#include "mesh/read_mesh.h"
#include "mesh/weld_vertices.h"
#include "read_test_util.h"
#include "support/shapes.h"

namespace st::test {
namespace {

TEST(ReadStl, AsciiCubeIsWeldedInOrderOfFirstAppearance) {
  ReadInfo info;
  Mesh m = ReadGood("cube_ascii.stl", &info);
  ExpectReferenceCube(m);
  EXPECT_EQ(info.format, MeshFormat::kStl);
  EXPECT_FALSE(m.has_normals());
  // Source of a triangle: the line of its "facet" keyword (7 lines per facet after "solid").
  EXPECT_EQ(m.triangle_source[0], 2u);
  EXPECT_EQ(m.triangle_source[1], 9u);
}

TEST(ReadStl, BinaryCubeWhoseHeaderStartsWithSolid) {
  Mesh m = ReadGood("cube_binary.stl");
  ExpectReferenceCube(m);
  EXPECT_EQ(m.triangle_source[0], 0u);
  EXPECT_EQ(m.triangle_source[11], 11u);
}

struct Facet {
  float n[3];
  float v[9];
};

std::string Binary(const std::vector<Facet>& facets, const std::string& header = "x") {
  std::string s = header;
  s.resize(80, ' ');
  std::uint32_t n = static_cast<std::uint32_t>(facets.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const Facet& f : facets) {
    s.append(reinterpret_cast<const char*>(f.n), 12);
    s.append(reinterpret_cast<const char*>(f.v), 36);
    s.append(2, '\0');
  }
  return s;
}

TEST(ReadStl, WeldsExactlyEqualCoordinatesOnlyAndMinusZeroIsZero) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Facet> f = {
      // File normals are ignored (nan here) and never checked.
      {{nan, nan, nan}, {0, 0, 0, 1, 0, 0, 0, 1, 0}},
      // -0.0 welds with 0.0; 1.0000001f is a different point from 1.
      {{0, 0, 1}, {-0.0f, 1, -0.0f, 1, 0, 0, 1.0000001f, 1, 0}},
  };
  Result<Mesh> r = ReadMeshFromMemory(Binary(f), MeshFormat::kStl, "mem.stl");
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->vertex_count(), 4u);
  EXPECT_EQ(r->triangles[0], (Tri{0, 1, 2}));
  EXPECT_EQ(r->triangles[1], (Tri{2, 1, 3}));
  EXPECT_FALSE(std::signbit(r->positions[2][0]));
  EXPECT_EQ(r->positions[3], Eigen::Vector3d(static_cast<double>(1.0000001f), 1, 0));
  EXPECT_FALSE(r->has_normals());
}

// The reader says its vertices are distinct (ReadInfo::positions_distinct), and LoadMesh's
// exact weld then skips its search: the identity it takes must be what WeldVertices finds on
// the same mesh (nothing to join: -0.0 and 0.0 are one vertex already); a tolerance weld still
// searches and joins the two points 1e-7 apart.
TEST(ReadStl, VerticesAreDistinctSoTheExactWeldOfLoadJoinsNone) {
  std::vector<Facet> f = {
      {{0, 0, 0}, {0, 0, 0, 1, 0, 0, 0, 1, 0}},
      {{0, 0, 0}, {-0.0f, 1, -0.0f, 1, 0, 0, 1.0000001f, 1, 0}},
      {{0, 0, 0}, {1.0000001f, 1, 0, 1, 0, 0, 1, 1, 0}},
  };
  for (const std::string& bytes : {Binary(f), Binary(f, "solid x")}) {
    ReadInfo info;
    Result<Mesh> r = ReadMeshFromMemory(bytes, MeshFormat::kStl, "mem.stl", {}, &info);
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_TRUE(info.positions_distinct);
    Mesh copy = *r;
    const WeldResult searched = WeldVertices(copy, WeldOptions{});
    EXPECT_EQ(searched.copies_joined, 0u);
    Result<LoadedMesh> exact = PrepareLoadedMesh(*r, info, "mem.stl", LoadOptions{});
    ASSERT_TRUE(exact.ok()) << exact.status().message();
    EXPECT_EQ(exact->weld.representative, searched.representative);
    EXPECT_EQ(exact->weld.copies_joined, 0u);
    LoadOptions near;
    near.weld.tolerance = 1e-5;
    Result<LoadedMesh> joined = PrepareLoadedMesh(*r, info, "mem.stl", near);
    ASSERT_TRUE(joined.ok()) << joined.status().message();
    EXPECT_EQ(joined->weld.copies_joined, 1u);
  }
  ReadInfo obj;
  ASSERT_TRUE(ReadMeshFromMemory("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", MeshFormat::kObj, "m.obj",
                                 {}, &obj)
                  .ok());
  EXPECT_FALSE(obj.positions_distinct);  // only the STL reader says so
}

// The binary reader's parallel path (20000 facets and more: corners hashed, welded per
// hash partition and numbered per thread block, read from the file's bytes where needed)
// against a reference weld written here (a std::map over the float corners, vertices
// numbered in order of first appearance), at 1, 2 and 3 threads; and the lowest non-finite
// facet is the one reported when two are in different threads' blocks.
TEST(ReadStl, LargeBinaryWeldsInOrderOfFirstAppearanceAtAnyThreadCount) {
  const Mesh sphere = Icosphere(1.0, 5);  // 20480 triangles
  std::vector<Tri> order = sphere.triangles;
  std::shuffle(order.begin(), order.end(), std::mt19937(20));
  std::vector<Facet> facets;
  std::map<std::array<float, 3>, std::uint32_t> index;
  std::vector<std::array<float, 3>> want_pos;
  std::vector<Tri> want_tri;
  for (const Tri& t : order) {
    Facet f{{0, 0, 0}, {}};
    Tri w;
    for (int c = 0; c < 3; ++c) {
      std::array<float, 3> p;
      for (int k = 0; k < 3; ++k)
        p[k] = f.v[3 * c + k] = static_cast<float>(sphere.positions[t[c]][k]);
      auto [it, added] = index.emplace(p, static_cast<std::uint32_t>(want_pos.size()));
      if (added) want_pos.push_back(p);
      w[c] = it->second;
    }
    facets.push_back(f);
    want_tri.push_back(w);
  }
  const std::string good = Binary(facets);
  std::vector<Facet> bad_facets = facets;
  bad_facets[17001].v[4] = std::numeric_limits<float>::infinity();
  bad_facets[12345].v[8] = std::numeric_limits<float>::quiet_NaN();
  const std::string bad = Binary(bad_facets);
  for (int threads : {1, 2, 3}) {
    SetThreadCount(threads);
    Result<Mesh> r = ReadMeshFromMemory(good, MeshFormat::kStl, "big.stl");
    Result<Mesh> b = ReadMeshFromMemory(bad, MeshFormat::kStl, "bad.stl");
    SetThreadCount(0);
    ASSERT_TRUE(r.ok()) << r.status().message();
    ASSERT_EQ(r->vertex_count(), want_pos.size()) << threads << " threads";
    ASSERT_EQ(r->triangles, want_tri) << threads << " threads";
    for (std::size_t v = 0; v < want_pos.size(); ++v)
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(r->positions[v][k], static_cast<double>(want_pos[v][k])) << v << " " << threads;
    EXPECT_EQ(r->triangle_source[20479], 20479u);
    ASSERT_FALSE(b.ok());
    EXPECT_NE(b.status().message().find("bad.stl: facet 12345 (byte offset " +
                                        std::to_string(84 + 50 * 12345) + ") corner 2"),
              std::string::npos)
        << b.status().message();
  }
}

TEST(ReadStl, AsciiDetailsMultipleSolidsCaseAndNanNormals) {
  const std::string a =
      "solid first part\n"
      "facet normal nan nan nan\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid first part\n"
      "SOLID second\n  FACET NORMAL 0 0 1 OUTER LOOP VERTEX 1 0 0 VERTEX 1 1 0 VERTEX 0 1 0\n"
      "  ENDLOOP ENDFACET\nENDSOLID";
  Result<Mesh> r = ReadMeshFromMemory(a, MeshFormat::kStl, "mem.stl");
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->vertex_count(), 4u);
  ASSERT_EQ(r->triangle_count(), 2u);
  EXPECT_EQ(r->triangles[1], (Tri{1, 3, 2}));
  EXPECT_EQ(r->triangle_source[1], 11u);
}

TEST(ReadStl, AsciiThatLooksLikeNothingElse) {
  // Exactly 84 + 50 n bytes decides binary even for ascii-looking text; otherwise ascii wins
  // only when "facet" or "endsolid" follows the solid line.
  std::string a = "solid s\nendsolid s\n";
  Result<Mesh> r = ReadMeshFromMemory(a, MeshFormat::kStl, "mem.stl");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("no facets"), std::string::npos) << r.status().message();
}

TEST(ReadStl, BudgetOnFacetCount) {
  ReadOptions small;
  small.max_faces = 11;
  Result<Mesh> r = ReadMesh(DataPath("good/cube_binary.stl"), small);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("12 facets, above the reader's budget of 11"),
            std::string::npos)
      << r.status().message();
  r = ReadMesh(DataPath("good/cube_ascii.stl"), small);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("more than 11 facets"), std::string::npos)
      << r.status().message();
}

class ReadStlBad : public ::testing::TestWithParam<BadFile> {};
TEST_P(ReadStlBad, RefusedWithLocation) {
  ExpectBadFile(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Files, ReadStlBad, ::testing::ValuesIn(kBadStlFiles),
                         [](const auto& p) { return BadFileTestName(p); });

}  // namespace
}  // namespace st::test
