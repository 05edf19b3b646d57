// Loop subdivision (lib/mesh/subdivide_loop.h): numbering contract, counts, limit surface.
#include <gtest/gtest.h>

#include <cmath>

#include "curvature/curvature.h"
#include "mesh/mesh_stats.h"
#include "mesh/subdivide_loop.h"
#include "support/shapes.h"

namespace st {
namespace {

TEST(SubdivideLoop, CountsAndNumbering) {
  Mesh m = test::Icosphere(1.0, 1);  // 42 vertices, 80 faces, 120 edges
  Mesh s = SubdivideLoop(m, 1);
  ASSERT_EQ(s.vertex_count(), 42u + 120u);
  ASSERT_EQ(s.triangle_count(), 320u);
  // Input triangle 0 = (a, b, c) becomes 0..3; the first new vertex is the midpoint of its
  // edge (a, b), pulled by the 3/8-1/8 rule.
  const Tri& t = m.triangles[0];
  EXPECT_EQ(s.triangles[0][0], t[0]);
  EXPECT_EQ(s.triangles[0][1], 42u);
  EXPECT_EQ(s.triangles[1][0], t[1]);
  EXPECT_EQ(s.triangles[2][0], t[2]);
  // Closed, manifold, oriented, same genus.
  MeshStats st = ComputeMeshStats(s);
  EXPECT_TRUE(st.closed);
  EXPECT_TRUE(st.oriented);
  EXPECT_EQ(st.nonmanifold_edges, 0u);
  ASSERT_TRUE(st.genus.has_value());
  EXPECT_EQ(*st.genus, 0);
  EXPECT_EQ(SubdivideLoop(m, 0).positions, m.positions);
}

TEST(SubdivideLoop, ShrinksASphereSlightlyAndStaysSmooth) {
  // Loop's limit surface of an icosphere lies inside it; after 2 steps every vertex is
  // within a few percent of a sphere and curvature is nearly constant.
  Mesh s = SubdivideLoop(test::Icosphere(1.0, 2), 2);
  ASSERT_EQ(s.triangle_count(), 320u * 16u);
  double rmin = 1e9, rmax = 0;
  for (const auto& p : s.positions) {
    rmin = std::min(rmin, p.norm());
    rmax = std::max(rmax, p.norm());
  }
  EXPECT_GT(rmin, 0.97);
  EXPECT_LE(rmax, 1.0 + 1e-12);
  EXPECT_LT(rmax - rmin, 0.01);
  CurvatureField c = ComputeCurvature(s);
  double mean_H = 0, mean_r = 0, max_err = 0;
  for (std::size_t v = 0; v < s.vertex_count(); ++v) {
    const double H = 0.5 * (c.k1[v] + c.k2[v]), r = s.positions[v].norm();
    mean_H += H / s.vertex_count();
    mean_r += r / s.vertex_count();
    max_err = std::max(max_err, std::abs(H * r - 1));
  }
  // Measured: mean H · mean r = 1.002; worst |H r - 1| = 0.105, next to the 12 valence-5
  // vertices, where Loop surfaces are least regular.
  EXPECT_NEAR(mean_H * mean_r, 1, 0.01);
  EXPECT_LT(max_err, 0.12);
}

TEST(SubdivideLoop, BoundaryFollowsTheCubicSplineRuleAndIsolatedVerticesStay) {
  // Flat grid with an extra unreferenced vertex: stays flat, stays inside the square, the
  // unreferenced vertex does not move.
  Mesh m = test::Grid(2.0, 4);
  m.positions.push_back({7, 8, 9});
  const std::size_t iso = m.vertex_count() - 1;
  Mesh s = SubdivideLoop(m, 2);
  EXPECT_EQ(s.positions[iso], Eigen::Vector3d(7, 8, 9));
  for (std::size_t v = 0; v < s.vertex_count(); ++v) {
    if (v == iso) continue;
    ASSERT_EQ(s.positions[v].z(), 0);
    ASSERT_LE(std::abs(s.positions[v].x()), 1 + 1e-12);
    ASSERT_LE(std::abs(s.positions[v].y()), 1 + 1e-12);
  }
  // A boundary vertex in the middle of an edge (x = 0, y = -1) has neighbours at x = ±0.5:
  // 3/4·0 + 1/8·(0.5 - 0.5) = 0, and stays on y = -1.
  EXPECT_NEAR(s.positions[2].x(), 0, 1e-15);
  EXPECT_EQ(s.positions[2].y(), -1);
  MeshStats st = ComputeMeshStats(s);
  EXPECT_EQ(st.boundary_loops, 1u);
  EXPECT_EQ(st.boundary_edges, 4u * 4u * 4u);
}

}  // namespace
}  // namespace st
