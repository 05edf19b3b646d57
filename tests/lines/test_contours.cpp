// Contours and border lines (lib/lines/contours.h, thesis §4.2.2): sphere silhouette circle,
// torus from above, open cylinder borders.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "lines/cluster_strokes.h"
#include "lines/contours.h"
#include "mesh/mesh_topology.h"
#include "support/shapes.h"
#include "view/camera.h"

namespace st {
namespace {

struct LoopStats {
  std::size_t components = 0;
  bool all_degree_two = true;
};

// Connected components of the edge graph of the segments, and whether it is a union of
// simple closed curves.
LoopStats Loops(const std::vector<EdgeSegment>& segs, std::size_t nv) {
  detail::UnionFind uf(nv);
  std::map<std::uint32_t, int> degree;
  for (const auto& s : segs) {
    uf.Union(s.v0, s.v1);
    ++degree[s.v0];
    ++degree[s.v1];
  }
  LoopStats r;
  std::map<std::uint32_t, int> roots;
  for (const auto& [v, d] : degree) {
    roots[uf.Find(v)] = 1;
    r.all_degree_two = r.all_degree_two && d == 2;
  }
  r.components = roots.size();
  return r;
}

TEST(Contours, SphereIsTheSilhouetteCircle) {
  const double R = 1.0, D = 4.0;
  const Mesh m = test::Icosphere(R, 5);
  Camera cam;
  cam.eye = Eigen::Vector3d(0, 0, D);
  cam.near = 1;
  cam.far = 10;
  const int W = 800, H = 800;
  const Eigen::Matrix4d vp = cam.ProjectionMatrix(1.0) * cam.ViewMatrix();
  const ContourLines c = FindContours(m, BuildMeshEdges(m), cam.eye);
  EXPECT_TRUE(c.borders.empty());
  ASSERT_GT(c.contours.size(), 100u);
  const LoopStats loops = Loops(c.contours, m.vertex_count());
  EXPECT_EQ(loops.components, 1u);
  EXPECT_TRUE(loops.all_degree_two);
  // Screen radius of the silhouette: tan(asin(R/D)) / tan(fov/2) · H/2 pixels.
  const double alpha = std::asin(R / D);
  const double expect = std::tan(alpha) / std::tan(cam.fov_y_deg * M_PI / 360.0) * H / 2.0;
  for (const auto& s : c.contours)
    for (std::uint32_t v : {s.v0, s.v1}) {
      Eigen::Vector2d px;
      ASSERT_TRUE(ProjectToPixels(vp, W, H, m.positions[v], px));
      EXPECT_NEAR((px - Eigen::Vector2d(W / 2.0, H / 2.0)).norm(), expect, 0.01 * expect);
    }
}

TEST(Contours, TorusFromAboveHasTwoLoops) {
  const Mesh m = test::Torus(1.0, 0.3, 120, 48);
  const Eigen::Vector3d eye(0, 0, 6);
  const ContourLines c = FindContours(m, BuildMeshEdges(m), eye);
  const LoopStats loops = Loops(c.contours, m.vertex_count());
  EXPECT_EQ(loops.components, 2u);
  EXPECT_TRUE(loops.all_degree_two);
  // One loop near the outer equator (radius R + r), one near the inner (R − r).
  int outer = 0, inner = 0;
  for (const auto& s : c.contours) {
    const double rho = m.positions[s.v0].head<2>().norm();
    outer += rho > 1.2;
    inner += rho < 0.8;
  }
  EXPECT_GT(outer, 100);
  EXPECT_GT(inner, 100);
  EXPECT_EQ(outer + inner, static_cast<int>(c.contours.size()));
}

TEST(Contours, OpenCylinderBordersAreSeparate) {
  const int nu = 32;
  const Mesh m = test::Cylinder(0.5, 2.0, nu, 8);
  const MeshEdges e = BuildMeshEdges(m);
  const ContourLines c = FindContours(m, e, Eigen::Vector3d(5, 0, 0));
  EXPECT_EQ(c.borders.size(), static_cast<std::size_t>(2 * nu));
  // Seen from the side: two vertical contour lines of 8 edges each, not loops.
  EXPECT_EQ(c.contours.size(), 16u);
  for (const auto& s : c.contours)
    EXPECT_NEAR(std::abs(m.positions[s.v0].y()), 0.5, 0.05) << m.positions[s.v0].transpose();
}

}  // namespace
}  // namespace st
