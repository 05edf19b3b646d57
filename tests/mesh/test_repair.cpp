// Repair: what it fixes, that it never moves geometry or renumbers input vertices.
#include <gtest/gtest.h>

#include "mesh/load_mesh.h"
#include "mesh/mesh_stats.h"
#include "mesh/repair_mesh.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

void ExpectClean(const Mesh& m) {
  MeshStats s = ComputeMeshStats(m);
  EXPECT_EQ(s.nonmanifold_edges, 0u);
  EXPECT_EQ(s.nonmanifold_vertices, 0u);
  EXPECT_EQ(s.degenerate_triangles, 0u);
  EXPECT_EQ(s.duplicate_triangles, 0u);
  EXPECT_TRUE(s.oriented);
}

void ExpectGeometryKept(const Mesh& before, const Mesh& after, const RepairReport& r) {
  ASSERT_GE(after.positions.size(), before.positions.size());
  ASSERT_EQ(r.source_vertex.size(), after.positions.size());
  for (std::size_t i = 0; i < before.positions.size(); ++i) {
    ASSERT_EQ(after.positions[i], before.positions[i]) << "input vertex " << i << " moved";
    ASSERT_EQ(r.source_vertex[i], i);
  }
  for (std::size_t i = before.positions.size(); i < after.positions.size(); ++i)
    ASSERT_EQ(after.positions[i], before.positions[r.source_vertex[i]]);
}

TEST(Repair, CleanMeshIsUntouched) {
  Mesh m = test::Icosphere(1, 2);
  const Mesh before = m;
  RepairReport r;
  ASSERT_TRUE(RepairMesh(m, "sphere", {}, &r).ok());
  EXPECT_TRUE(r.repairs.empty());
  EXPECT_EQ(m.triangles, before.triangles);
  EXPECT_EQ(m.positions, before.positions);
}

TEST(Repair, FlippedTriangleIsReoriented) {
  Mesh m = test::Icosphere(1, 2);
  std::swap(m.triangles[7][1], m.triangles[7][2]);
  RepairReport r;
  ASSERT_TRUE(RepairMesh(m, "sphere", {}, &r).ok());
  EXPECT_EQ(r.triangles_flipped, 1u);
  ExpectClean(m);
  EXPECT_EQ(m.triangles, test::Icosphere(1, 2).triangles);
}

// The clean-mesh shortcut (stats given, as LoadMesh does) must give what the full repair
// gives: two spheres, one inside out, and a clean one.
TEST(Repair, StatsShortcutEqualsFullRepair) {
  Mesh m = test::Icosphere(1, 2);
  Mesh other = test::Icosphere(0.5, 1);
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  for (const auto& p : other.positions) m.positions.push_back(p + Eigen::Vector3d(3, 0, 0));
  for (Tri t : other.triangles) {
    std::swap(t[1], t[2]);
    for (auto& c : t) c += base;
    m.triangles.push_back(t);
    m.triangle_source.push_back(0);
  }
  m.triangle_source.resize(m.triangles.size(), 0);
  for (const Mesh& input : {m, test::Icosphere(1, 3)}) {
    Mesh full = input, quick = input;
    RepairReport rf, rq;
    const MeshStats stats = ComputeMeshStats(input);
    ASSERT_TRUE(stats.closed && stats.oriented);
    ASSERT_TRUE(RepairMesh(full, "full", {}, &rf).ok());
    ASSERT_TRUE(RepairMesh(quick, "quick", {}, &rq, &stats).ok());
    EXPECT_EQ(quick.triangles, full.triangles);
    EXPECT_EQ(rq.repairs, rf.repairs);
    EXPECT_EQ(rq.triangles_flipped, rf.triangles_flipped);
    EXPECT_EQ(rq.source_vertex, rf.source_vertex);
  }
  EXPECT_GT(ComputeMeshStats(m).triangles, 0u);
}

TEST(Repair, InsideOutClosedMeshIsTurnedOutward) {
  Mesh m = test::Icosphere(1, 1);
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  RepairReport r;
  ASSERT_TRUE(RepairMesh(m, "sphere", {}, &r).ok());
  EXPECT_EQ(r.triangles_flipped, m.triangles.size());
  EXPECT_EQ(m.triangles, test::Icosphere(1, 1).triangles);
}

// The clean shortcut decides a closed component's outward side from chunked parallel sums
// when their sign is certain, else from the serial sum: both against the full repair's
// serial sum, on a sphere large enough for several chunks and threads (20,480 triangles),
// outward and inside out, and on a thin far-away slab whose volume is lost in the terms'
// rounding (the serial sum decides; whichever sign it has, both paths must agree).
TEST(Repair, OutwardCheckOfACleanMeshEqualsTheSerialSum) {
  Mesh big = test::Icosphere(1, 5);
  Mesh inverted = big;
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  Mesh slab = big;
  for (auto& p : slab.positions)
    p = Eigen::Vector3d(p.x(), p.y(), 1e-13 * p.z()) + Eigen::Vector3d::Constant(1e7);
  Mesh slab_inverted = slab;
  for (auto& t : slab_inverted.triangles) std::swap(t[1], t[2]);
  for (const Mesh* input : {&big, &inverted, &slab, &slab_inverted}) {
    Mesh full = *input, quick = *input;
    RepairReport rf, rq;
    const MeshStats stats = ComputeMeshStats(*input);
    ASSERT_TRUE(stats.closed && stats.oriented && stats.components == 1);
    ASSERT_TRUE(RepairMesh(full, "full", {}, &rf).ok());
    ASSERT_TRUE(RepairMesh(quick, "quick", {}, &rq, &stats).ok());
    EXPECT_EQ(rq.triangles_flipped, rf.triangles_flipped);
    EXPECT_EQ(quick.triangles, full.triangles);
  }
  RepairReport r;
  const MeshStats stats = ComputeMeshStats(inverted);
  ASSERT_TRUE(RepairMesh(inverted, "inverted", {}, &r, &stats).ok());
  EXPECT_EQ(r.triangles_flipped, big.triangles.size());
  EXPECT_EQ(inverted.triangles, big.triangles);
}

TEST(Repair, PinchedVertexIsSplit) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                 {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
  const Mesh before = m;
  RepairReport r;
  ASSERT_TRUE(RepairMesh(m, "pinch", {}, &r).ok());
  EXPECT_EQ(r.vertices_split, 1u);
  EXPECT_EQ(m.positions.size(), 8u);
  ExpectClean(m);
  ExpectGeometryKept(before, m, r);
  EXPECT_EQ(ComputeMeshStats(m).genus, 0);  // two spheres
}

TEST(Repair, DegenerateAndDuplicateTrianglesDropped) {
  Mesh m = test::Icosphere(1, 1);
  const std::size_t n = m.triangles.size();
  m.triangles.push_back(m.triangles[2]);
  m.triangles.push_back({0, 0, 5});
  RepairReport r;
  ASSERT_TRUE(RepairMesh(m, "s", {}, &r).ok());
  EXPECT_EQ(r.duplicates_removed, 1u);
  EXPECT_EQ(r.degenerate_removed, 1u);
  EXPECT_EQ(m.triangles.size(), n);
  ExpectClean(m);
}

TEST(Repair, StrictRefusesAndNamesTheProblem) {
  Mesh m = test::Icosphere(1, 1);
  m.triangles.push_back(m.triangles[0]);
  RepairOptions o;
  o.strict = true;
  Status s = RepairMesh(m, "dup.obj", o, nullptr);
  EXPECT_EQ(s.code(), Code::kInvalidInput);
  EXPECT_NE(s.message().find("dup.obj"), std::string::npos);
  EXPECT_NE(s.message().find("1 duplicate triangles"), std::string::npos);
}

TEST(Repair, ThreeSheetsOnOneEdgeBecomeManifold) {
  // Three triangles on edge (0,1), a "book" with three pages.
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const Mesh before = m;
  RepairReport r;
  ASSERT_TRUE(RepairMesh(m, "book", {}, &r).ok());
  ExpectClean(m);
  ExpectGeometryKept(before, m, r);
}

TEST(Repair, DragonBecomesManifold) {
  ST_REQUIRE_SHARED_MESH("stanford-dragon-res2.obj");
  ST_REQUIRE_SHARED_MESH("stanford-dragon-res2.obj");
  Result<LoadedMesh> lm = LoadMesh(test::SharedMeshPath("stanford-dragon-res2.obj"));
  ASSERT_TRUE(lm.ok()) << lm.status().message();
  EXPECT_EQ(lm->input_stats.nonmanifold_edges, 2534u);
  EXPECT_EQ(lm->repair.duplicates_removed, 1489u);
  // Manifold after repair. One of its parts is not orientable once its sheets are
  // separated: the repair says so and leaves that part's winding mixed (docs/input.md).
  MeshStats s = ComputeMeshStats(lm->mesh);
  EXPECT_EQ(s.nonmanifold_edges, 0u);
  EXPECT_EQ(s.nonmanifold_vertices, 0u);
  EXPECT_EQ(s.duplicate_triangles, 0u);
  EXPECT_EQ(s.degenerate_triangles, 0u);
  Result<Mesh> raw = ReadMesh(test::SharedMeshPath("stanford-dragon-res2.obj"));
  ASSERT_TRUE(raw.ok());
  ExpectGeometryKept(*raw, lm->mesh, lm->repair);
  EXPECT_FALSE(lm->repair.repairs.empty());
}

TEST(Repair, KukaPinchesSplitOpenPartsKept) {
  ST_REQUIRE_SHARED_MESH("kuka-kr16-robot.obj");
  // The file's own pinches, so without seam welding (which joins 58 coinciding vertices of
  // touching parts first: docs/input.md "Seams").
  LoadOptions o;
  o.weld.enabled = false;
  Result<LoadedMesh> lm = LoadMesh(test::SharedMeshPath("kuka-kr16-robot.obj"), o);
  ASSERT_TRUE(lm.ok());
  ExpectClean(lm->mesh);
  EXPECT_GE(lm->repair.vertices_split, 8u);  // a vertex with three fans gets two copies
  EXPECT_EQ(ComputeMeshStats(lm->mesh).boundary_edges, 367u);
}

TEST(Repair, StrictThroughLoadMeshOnCleanMeshIsFine) {
  LoadOptions o;
  o.repair.strict = true;
  Result<LoadedMesh> lm = LoadMesh(test::SharedMeshPath("spot.obj"), o);
  ASSERT_TRUE(lm.ok());
  EXPECT_TRUE(lm->repair.repairs.empty());
}

}  // namespace
}  // namespace st
