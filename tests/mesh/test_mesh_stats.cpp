// inspect statistics against ../shared/assets/meshes/SOURCES.md, and hand-made topologies.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mesh/mesh_stats.h"
#include "mesh/read_mesh.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

struct Expected {
  const char* file;
  std::size_t vertices, used, triangles;
  bool closed;
  std::size_t loops, boundary_edges, nm_edges, nm_verts;
  bool oriented;
  std::size_t components;
  int genus;  // -1: null
  std::size_t duplicates, unreferenced;
};

// Copied from the table in SOURCES.md (the source of truth for these files).
const Expected kTable[] = {
    {"fandisk.obj", 6475, 6475, 12946, true, 0, 0, 0, 0, true, 1, 0, 0, 0},
    {"homer.obj", 6002, 6002, 12000, true, 0, 0, 0, 0, true, 1, 0, 0, 0},
    {"knot1.obj", 3200, 3200, 6400, true, 0, 0, 0, 0, true, 1, 1, 0, 0},
    {"kuka-kr16-robot.obj", 12193, 12193, 24027, false, 31, 367, 0, 8, true, 25, -1, 0, 0},
    {"spot.obj", 11533, 11533, 23062, true, 0, 0, 0, 0, true, 1, 0, 0, 0},
    {"stanford-bunny.obj", 35947, 34834, 69451, false, 5, 223, 0, 0, true, 1, -1, 0, 1113},
    {"stanford-dragon-res2.obj", 100250, 100207, 202520, true, 0, 0, 2534, 16, true, 7, -1, 1489,
     43},
    {"steins-asteroid.obj", 29074, 29074, 58144, true, 0, 0, 0, 0, true, 1, 0, 0, 0},
};

class SharedMeshStats : public ::testing::TestWithParam<Expected> {};

TEST_P(SharedMeshStats, MatchesSourcesTable) {
  const Expected& e = GetParam();
  ST_REQUIRE_SHARED_MESH(e.file);
  auto r = test::RunCli({"inspect", "--json", test::SharedMeshPath(e.file).string()});
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], e.vertices);
  EXPECT_EQ(j["vertices_used"], e.used);
  EXPECT_EQ(j["unreferenced_vertices"], e.unreferenced);
  EXPECT_EQ(j["triangles"], e.triangles);
  EXPECT_EQ(j["closed"], e.closed);
  EXPECT_EQ(j["boundary_loops"], e.loops);
  EXPECT_EQ(j["boundary_edges"], e.boundary_edges);
  EXPECT_EQ(j["nonmanifold_edges"], e.nm_edges);
  EXPECT_EQ(j["nonmanifold_vertices"], e.nm_verts);
  EXPECT_EQ(j["oriented"], e.oriented);
  EXPECT_EQ(j["components"], e.components);
  EXPECT_EQ(j["duplicate_triangles"], e.duplicates);
  EXPECT_EQ(j["degenerate_triangles"], 0);
  if (e.genus < 0)
    EXPECT_TRUE(j["genus"].is_null());
  else
    EXPECT_EQ(j["genus"], e.genus);
}

INSTANTIATE_TEST_SUITE_P(All, SharedMeshStats, ::testing::ValuesIn(kTable),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(MeshStats, SpotBoundingBoxMatchesSources) {
  Result<Mesh> m = ReadMesh(test::SharedMeshPath("spot.obj"));
  ASSERT_TRUE(m.ok());
  MeshStats s = ComputeMeshStats(*m);
  EXPECT_NEAR(s.bbox.min.x(), -0.4634, 1e-4);
  EXPECT_NEAR(s.bbox.max.z(), 1.078, 1e-3);
}

TEST(MeshStats, TorusGenusOneSphereGenusZero) {
  EXPECT_EQ(ComputeMeshStats(test::Torus(1, 0.3, 24, 12)).genus, 1);
  EXPECT_EQ(ComputeMeshStats(test::Icosphere(1, 2)).genus, 0);
}

TEST(MeshStats, OpenCylinderHasTwoLoops) {
  MeshStats s = ComputeMeshStats(test::Cylinder(1, 2, 16, 4));
  EXPECT_FALSE(s.closed);
  EXPECT_EQ(s.boundary_loops, 2u);
  EXPECT_EQ(s.boundary_edges, 32u);
  EXPECT_FALSE(s.genus.has_value());
}

Mesh TwoTetrahedraTouchingAtAVertex() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  // Tetra A on vertices 0,1,2,3 and B on 0,4,5,6, both outward.
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                 {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
  return m;
}

TEST(MeshStats, PinchedVertexIsNonManifoldOneComponent) {
  MeshStats s = ComputeMeshStats(TwoTetrahedraTouchingAtAVertex());
  EXPECT_EQ(s.nonmanifold_vertices, 1u);
  EXPECT_EQ(s.nonmanifold_edges, 0u);
  EXPECT_EQ(s.components, 1u);
  EXPECT_TRUE(s.closed);
  EXPECT_FALSE(s.genus.has_value());
}

TEST(MeshStats, FlippedTriangleIsNotOriented) {
  Mesh m = test::Icosphere(1, 1);
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  MeshStats s = ComputeMeshStats(m);
  EXPECT_FALSE(s.oriented);
  EXPECT_TRUE(s.closed);
}

TEST(MeshStats, DegenerateAndDuplicateCounted) {
  Mesh m = test::Icosphere(1, 1);
  m.triangles.push_back({0, 0, 1});            // repeated corner
  m.positions.push_back({2, 0, 0});
  m.positions.push_back({3, 0, 0});
  m.positions.push_back({4, 0, 0});
  const auto n = static_cast<std::uint32_t>(m.positions.size());
  m.triangles.push_back({n - 3, n - 2, n - 1});  // collinear: zero area
  m.triangles.push_back(m.triangles[5]);         // duplicate
  Tri rot = {m.triangles[6][1], m.triangles[6][2], m.triangles[6][0]};
  m.triangles.push_back(rot);                    // duplicate, rotated
  MeshStats s = ComputeMeshStats(m);
  EXPECT_EQ(s.degenerate_triangles, 2u);
  EXPECT_EQ(s.duplicate_triangles, 2u);
}

}  // namespace
}  // namespace st
