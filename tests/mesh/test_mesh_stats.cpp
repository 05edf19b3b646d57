// Mesh statistics of hand-made topologies and the shared Spot (`inspect`'s numbers through the
// command line against ../shared/assets/meshes/SOURCES.md: tests/mesh/cli/test_mesh_cli.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/parallel.h"
#include "mesh/mesh_stats.h"
#include "mesh/read_mesh.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

// (The shared meshes' `inspect --json` against SOURCES.md: tests/mesh/cli/test_mesh_cli.cpp.)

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
  m.triangles.push_back({0, 0, 1});  // repeated corner
  m.positions.push_back({2, 0, 0});
  m.positions.push_back({3, 0, 0});
  m.positions.push_back({4, 0, 0});
  const auto n = static_cast<std::uint32_t>(m.positions.size());
  m.triangles.push_back({n - 3, n - 2, n - 1});  // collinear: zero area
  m.triangles.push_back(m.triangles[5]);         // duplicate
  Tri rot = {m.triangles[6][1], m.triangles[6][2], m.triangles[6][0]};
  m.triangles.push_back(rot);  // duplicate, rotated
  MeshStats s = ComputeMeshStats(m);
  EXPECT_EQ(s.degenerate_triangles, 2u);
  EXPECT_EQ(s.duplicate_triangles, 2u);
}

// The closed-manifold pass (ClosedManifoldStats) and the general passes must agree. Each mesh
// below is measured at 1 and 2 threads (the pass splits its counting sort over the threads)
// and checked against hand-derived values.
MeshStats StatsAt(const Mesh& m, int threads) {
  SetThreadCount(threads);
  MeshStats s = ComputeMeshStats(m);
  SetThreadCount(0);
  return s;
}

Mesh Concat(const Mesh& a, const Mesh& b) {
  Mesh m = a;
  const auto off = static_cast<std::uint32_t>(a.positions.size());
  m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
  for (Tri t : b.triangles) m.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  return m;
}

// A closed cone: apex 0 with `n` triangles (more than the 32 of the stack-array walk),
// ring 1..n, bottom centre n+1; outward.
Mesh ClosedCone(std::uint32_t n) {
  Mesh m;
  m.positions.push_back({0, 0, 1});
  for (std::uint32_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    m.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  m.positions.push_back({0, 0, 0});
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t a = 1 + i, b = 1 + (i + 1) % n;
    m.triangles.push_back({0, a, b});
    m.triangles.push_back({n + 1, b, a});
  }
  return m;
}

TEST(MeshStats, LargeClosedMeshesAtOneAndTwoThreads) {
  // Icosphere level 6: 81920 triangles (the parallel split), 40962 vertices, genus 0.
  const Mesh sphere = test::Icosphere(1, 6);
  for (int threads : {1, 2, 16}) {  // 16: more threads than the 8 count arrays
    const MeshStats s = StatsAt(sphere, threads);
    EXPECT_EQ(s.vertices_used, 40962u);
    EXPECT_TRUE(s.closed);
    EXPECT_TRUE(s.oriented);
    EXPECT_EQ(s.components, 1u);
    EXPECT_EQ(s.boundary_edges + s.nonmanifold_edges + s.nonmanifold_vertices +
                  s.duplicate_triangles + s.degenerate_triangles,
              0u);
    ASSERT_TRUE(s.genus.has_value());
    EXPECT_EQ(*s.genus, 0);
  }
  // Two spheres, a torus and an unused vertex: 3 components, genus 0 + 0 + 1.
  Mesh parts =
      Concat(Concat(test::Icosphere(1, 5), test::Torus(3, 0.5, 96, 48)), test::Icosphere(0.5, 4));
  parts.positions.push_back({9, 9, 9});
  for (int threads : {1, 2}) {
    const MeshStats s = StatsAt(parts, threads);
    EXPECT_EQ(s.components, 3u);
    EXPECT_EQ(s.unreferenced_vertices, 1u);
    ASSERT_TRUE(s.genus.has_value());
    EXPECT_EQ(*s.genus, 1);
    EXPECT_EQ(s.bbox.max.x(), 3.5);  // the unused vertex is not in the bounds
  }
}

TEST(MeshStats, ManyInterleavedComponentsAtAnyThreadCount) {
  // 300 spheres and 100 tori (genus 1 each), placed apart, with vertices and triangles in a
  // seeded random order: the components interleave in index space, so the parallel
  // union-find's threads link into each other's sets in every order.
  Mesh m;
  for (int i = 0; i < 400; ++i) {
    Mesh part = i % 4 == 3 ? test::Torus(1, 0.3, 8, 6) : test::Icosphere(1, 1);
    for (auto& p : part.positions) p.x() += 3.0 * i;
    m = Concat(m, part);
  }
  ASSERT_GE(m.triangles.size(), 20000u);  // the parallel split
  std::mt19937 rng(8);
  std::vector<std::uint32_t> perm(m.positions.size());
  std::iota(perm.begin(), perm.end(), 0u);
  std::shuffle(perm.begin(), perm.end(), rng);
  Mesh shuffled;
  shuffled.positions.resize(m.positions.size());
  for (std::size_t v = 0; v < perm.size(); ++v) shuffled.positions[perm[v]] = m.positions[v];
  for (const Tri& t : m.triangles)
    shuffled.triangles.push_back({perm[t[0]], perm[t[1]], perm[t[2]]});
  std::shuffle(shuffled.triangles.begin(), shuffled.triangles.end(), rng);
  for (int threads : {1, 2, 3, 16}) {
    const MeshStats s = StatsAt(shuffled, threads);
    EXPECT_TRUE(s.closed && s.oriented) << threads;
    EXPECT_EQ(s.components, 400u) << threads;
    ASSERT_TRUE(s.genus.has_value()) << threads;
    EXPECT_EQ(*s.genus, 100) << threads;
  }
  // The same through the general passes (one open triangle elsewhere sends it there).
  Mesh open = shuffled;
  open.positions.push_back({-5, 0, 0});
  open.positions.push_back({-5, 1, 0});
  open.positions.push_back({-5, 0, 1});
  const auto n = static_cast<std::uint32_t>(open.positions.size());
  open.triangles.push_back({n - 3, n - 2, n - 1});
  const MeshStats g = StatsAt(open, 2);
  EXPECT_FALSE(g.closed);
  EXPECT_EQ(g.components, 401u);
}

TEST(MeshStats, WideFanApexTakesTheSortedWalk) {
  const Mesh cone = ClosedCone(40);
  MeshStats s = ComputeMeshStats(cone);
  EXPECT_TRUE(s.closed);
  EXPECT_TRUE(s.oriented);
  EXPECT_EQ(s.nonmanifold_vertices, 0u);
  ASSERT_TRUE(s.genus.has_value());
  EXPECT_EQ(*s.genus, 0);
  // One apex triangle flipped: still closed, no longer oriented.
  Mesh flipped = cone;
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  s = ComputeMeshStats(flipped);
  EXPECT_TRUE(s.closed);
  EXPECT_FALSE(s.oriented);
  // The apex's 40 triangles in two closed fans of 20 (ring vertices 1..20 and 21..40 each a
  // cone of its own, sharing the apex and the bottom centre): two non-manifold vertices.
  Mesh pinched;
  pinched.positions = cone.positions;
  for (std::uint32_t half = 0; half < 2; ++half)
    for (std::uint32_t i = 0; i < 20; ++i) {
      const std::uint32_t a = 1 + 20 * half + i, b = 1 + 20 * half + (i + 1) % 20;
      pinched.triangles.push_back({0, a, b});
      pinched.triangles.push_back({41, b, a});
    }
  s = ComputeMeshStats(pinched);
  EXPECT_EQ(s.nonmanifold_vertices, 2u);
  EXPECT_FALSE(s.genus.has_value());
}

TEST(MeshStats, PillowOfTwoTrianglesIsADuplicate) {
  // Closed, oriented, every edge in two triangles, yet one triangle repeats the other's
  // corner set: a fan of two, which the closed-manifold pass leaves to the general passes.
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 1}};
  const MeshStats s = ComputeMeshStats(m);
  EXPECT_TRUE(s.closed);
  EXPECT_TRUE(s.oriented);
  EXPECT_EQ(s.duplicate_triangles, 1u);
  EXPECT_EQ(s.degenerate_triangles, 0u);
}

TEST(MeshStats, BoundsKeepTheFirstSignedZeroAtAnyThreadCount) {
  // The sphere's x < 0 half flattened onto x = ±0 (alternating signs, first -0.0): the
  // minimum x is a zero, and which zero `inspect` prints must be the one a single pass in
  // index order keeps (ComputeBounds merges per-thread blocks in order).
  Mesh m = test::Icosphere(1, 6);
  bool neg = true;
  for (auto& p : m.positions)
    if (p.x() <= 0) {
      p.x() = neg ? -0.0 : 0.0;
      neg = !neg;
    }
  Bounds ref;
  ref.min = ref.max = m.positions[0];
  for (const auto& p : m.positions) {
    ref.min = ref.min.cwiseMin(p);
    ref.max = ref.max.cwiseMax(p);
  }
  for (int threads : {1, 2, 3}) {
    const MeshStats s = StatsAt(m, threads);
    EXPECT_EQ(std::signbit(s.bbox.min.x()), std::signbit(ref.min.x())) << threads;
    EXPECT_EQ(s.bbox.min, ref.min);
    EXPECT_EQ(s.bbox.max, ref.max);
    SetThreadCount(threads);
    const Bounds b = ComputeBounds(m);
    SetThreadCount(0);
    EXPECT_EQ(std::signbit(b.min.x()), std::signbit(ref.min.x())) << threads;
  }
}

// The closed-manifold pass (its 8-corner fan walk, session 14) against the general passes, on
// meshes whose vertices have 3 to 12 corners: closed cones (apex and bottom centre of n
// corners), two cones pinched at a shared apex (one vertex of a + b corners in two fans), and
// seeded random edits of them and of an icosphere (a triangle flipped, removed or repeated, a
// corner renamed to another vertex or to the triangle's next corner). The reference is the same
// mesh with a separate open triangle added (inside its bounds), which sends it through the general
// passes: every count but those the triangle adds must agree.
MeshStats WithOpenTriangle(const Mesh& m) {
  Mesh open = m;
  const auto n = static_cast<std::uint32_t>(open.positions.size());
  const Eigen::Vector3d c = ComputeBounds(m).center();  // inside the bounds, which stay
  open.positions.push_back(c);
  open.positions.push_back(c + Eigen::Vector3d(1e-3, 0, 0));
  open.positions.push_back(c + Eigen::Vector3d(0, 1e-3, 0));
  open.triangles.push_back({n, n + 1, n + 2});
  MeshStats s = ComputeMeshStats(open);
  EXPECT_FALSE(s.closed);
  s.vertices -= 3;
  s.vertices_used -= 3;
  s.triangles -= 1;
  s.components -= 1;
  s.boundary_edges -= 3;
  s.boundary_loops -= 1;
  s.closed = s.boundary_edges == 0;
  return s;
}

void ExpectSameStats(const MeshStats& a, const MeshStats& b, const std::string& what) {
  EXPECT_EQ(a.vertices_used, b.vertices_used) << what;
  EXPECT_EQ(a.components, b.components) << what;
  EXPECT_EQ(a.boundary_edges, b.boundary_edges) << what;
  EXPECT_EQ(a.boundary_loops, b.boundary_loops) << what;
  EXPECT_EQ(a.nonmanifold_edges, b.nonmanifold_edges) << what;
  EXPECT_EQ(a.nonmanifold_vertices, b.nonmanifold_vertices) << what;
  EXPECT_EQ(a.degenerate_triangles, b.degenerate_triangles) << what;
  EXPECT_EQ(a.duplicate_triangles, b.duplicate_triangles) << what;
  EXPECT_EQ(a.closed, b.closed) << what;
  EXPECT_EQ(a.oriented, b.oriented) << what;
  EXPECT_EQ(a.bbox.min, b.bbox.min) << what;
  EXPECT_EQ(a.bbox.max, b.bbox.max) << what;
}

TEST(MeshStats, FansOfThreeToTwelveCornersAgreeWithTheGeneralPasses) {
  std::vector<std::pair<std::string, Mesh>> meshes;
  for (std::uint32_t n = 3; n <= 12; ++n) {
    meshes.emplace_back("cone " + std::to_string(n), ClosedCone(n));
    for (std::uint32_t b = 3; b + n <= 12; ++b) {
      // Two cones sharing the apex: the second's apex is renumbered to vertex 0.
      const Mesh up = ClosedCone(n);
      Mesh down = ClosedCone(b);
      for (auto& p : down.positions) p.z() = 2 - p.z();  // mirrored: apex on the first's
      Mesh pinched = Concat(up, down);
      const auto off = static_cast<std::uint32_t>(up.positions.size());
      for (Tri& t : pinched.triangles)
        for (auto& v : t)
          if (v == off) v = 0;
      for (std::size_t t = up.triangles.size(); t < pinched.triangles.size(); ++t)
        std::swap(pinched.triangles[t][1], pinched.triangles[t][2]);  // outward after the mirror
      meshes.emplace_back("pinched " + std::to_string(n) + "+" + std::to_string(b), pinched);
    }
  }
  std::mt19937 rng(14);
  const std::size_t plain = meshes.size();
  for (std::size_t i = 0; i < plain + 1; ++i) {
    const Mesh base = i < plain ? meshes[i].second : test::Icosphere(1, 2);
    for (int edit = 0; edit < 10; ++edit) {
      Mesh m = base;
      const auto nt = static_cast<std::uint32_t>(m.triangles.size());
      const std::uint32_t t = std::uniform_int_distribution<std::uint32_t>(0, nt - 1)(rng);
      switch (edit % 5) {
        case 0:
          std::swap(m.triangles[t][0], m.triangles[t][1]);
          break;
        case 1:
          m.triangles.erase(m.triangles.begin() + t);
          break;
        case 2:
          m.triangles.push_back(m.triangles[t]);
          break;
        case 3: {  // one corner of t renamed to another vertex of the mesh
          const auto nv = static_cast<std::uint32_t>(m.positions.size());
          m.triangles[t][edit % 3] = std::uniform_int_distribution<std::uint32_t>(0, nv - 1)(rng);
          break;
        }
        default:  // a repeated corner: (v, v, a)
          m.triangles[t][edit % 3] = m.triangles[t][(edit + 1) % 3];
          break;
      }
      meshes.emplace_back("edit " + std::to_string(edit) + " of mesh " + std::to_string(i), m);
    }
  }
  for (const auto& [what, m] : meshes) {
    const MeshStats s = ComputeMeshStats(m);
    ExpectSameStats(s, WithOpenTriangle(m), what);
    if (what.rfind("cone", 0) == 0) {
      EXPECT_TRUE(s.closed && s.oriented && s.nonmanifold_vertices == 0) << what;
      EXPECT_EQ(s.genus, 0) << what;
    }
    if (what.rfind("pinched", 0) == 0) {
      EXPECT_EQ(s.nonmanifold_vertices, 1u) << what;
      EXPECT_TRUE(s.closed && s.oriented) << what;
    }
  }
}

}  // namespace
}  // namespace st
