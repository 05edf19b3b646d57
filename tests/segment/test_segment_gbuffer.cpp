// Segment counts on rendered analytic scenes (thesis §4.1.3, Figs. 4.4–4.6).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "curvature/curvature.h"
#include "gbuffer/render_gbuffer.h"
#include "gbuffer/surface_fields.h"
#include "image/png_io.h"
#include "segment/debug_images.h"
#include "segment/segment_gbuffer.h"
#include "support/shapes.h"
#include "view/views_file.h"

namespace st {
namespace {

struct Scene {
  Mesh mesh;
  test::SurfaceFields fields;
};

GBuffer Render(const Scene& s, const Keyframe& k, int size) {
  const Bounds b = ComputeBounds(s.mesh);
  StereoRig rig;
  rig.center = MakeCamera(k, b);
  Result<GBuffer> g =
      RenderGBuffer(s.mesh, s.fields.normal, s.fields.k, rig.View(Eye::kCenter, 1.0), size, size);
  EXPECT_TRUE(g.ok()) << g.status().message();
  return g.ok() ? *g : GBuffer();
}

Keyframe FrontView(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double fov = 40) {
  Keyframe k;
  k.eye = eye;
  k.target = target;
  k.fov_y_deg = fov;
  return k;
}

// Fig. 4.6: three spheres, all K > 0, overlapping in the image at different depths.
TEST(SegmentGBuffer, ThreeSpheresTouchingInImageSpaceGiveThreeSegments) {
  const std::vector<Eigen::Vector3d> centers = {{-1.7, 0, 0}, {0, 0.3, -2.0}, {1.7, 0, 0.5}};
  Scene s;
  std::vector<Mesh> parts;
  for (const auto& c : centers) parts.push_back(test::Translated(test::Icosphere(1.0, 4), c));
  s.mesh = test::Merge(parts);
  for (const auto& c : centers) {
    const std::size_t first = s.fields.normal.size();
    for (std::size_t v = first; v < first + parts[0].vertex_count(); ++v) {
      s.fields.normal.push_back((s.mesh.positions[v] - c).normalized());
      s.fields.k.push_back(1.0);
    }
  }
  for (int size : {256, 512}) {
    const GBuffer g = Render(s, FrontView({0, 0, 10}, {0, 0, 0}, 40), size);
    const Segmentation with_mesh = SegmentGBuffer(g, {}, s.mesh.triangles);
    const Segmentation depth_only = SegmentGBuffer(g, {});
    EXPECT_EQ(with_mesh.count(), 3u) << size;
    // Each segment is one sphere: every pixel's triangle belongs to that segment's sphere.
    const std::size_t per_sphere = parts[0].triangle_count();
    std::set<std::pair<int, std::size_t>> pairs;
    for (std::size_t i = 0; i < g.pixel_count(); ++i)
      if (with_mesh.label[i] >= 0) pairs.insert({with_mesh.label[i], g.triangle[i] / per_sphere});
    EXPECT_EQ(pairs.size(), 3u);
    // Without the mesh-adjacency test the rims still split at these resolutions (documented).
    EXPECT_GE(depth_only.count(), 3u);
    // A threshold larger than the depth gaps merges them: the depth test is what separates.
    SegmentOptions loose;
    loose.depth_threshold = 1.0;
    EXPECT_EQ(SegmentGBuffer(g, loose, s.mesh.triangles).count(), 1u) << size;
  }
}

TEST(SegmentGBuffer, SingleSphereIsOneSegment) {
  Scene s{test::Icosphere(1.0, 5), {}};
  s.fields = test::SphereFields(s.mesh, Eigen::Vector3d::Zero(), 1.0);
  const Bounds b = ComputeBounds(s.mesh);
  const Keyframe k = DefaultViews(b).keyframes[0];
  const GBuffer g = Render(s, k, 512);
  const Segmentation seg = SegmentGBuffer(g, {}, s.mesh.triangles);
  ASSERT_EQ(seg.count(), 1u);
  std::int64_t covered = 0;
  for (std::size_t i = 0; i < g.pixel_count(); ++i) covered += g.covered(i);
  // A few rim pixels, whose neighbours lie on triangles two rings away and a large depth
  // step apart, may form fragments below 64 pixels and be dropped.
  EXPECT_LE(seg.sizes[0], covered);
  EXPECT_GT(seg.sizes[0], 0.995 * covered);
  EXPECT_GT(seg.depth_threshold, 0.0);
}

// Figs. 4.4/4.5/5.6: a sphere with one concave dent facing the camera. The dent's floor is
// concave (K > 0 again), ringed by saddles (K < 0): sphere, ring and floor are three segments.
void CheckDentedSphere(bool use_curvature_stage) {
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, 0.2, 1).normalized();
  Scene s{test::DentedSphere(1.0, 6, {{dir, 0.55, 0.15}}), {}};
  if (use_curvature_stage) {
    const CurvatureField c = ComputeCurvature(s.mesh);
    s.fields.normal = c.normal;
    s.fields.k = c.K_smooth;
  } else {
    s.fields = test::EstimateFields(s.mesh);
  }
  const GBuffer g = Render(s, FrontView({0, 0, 4.5}, {0, 0, 0}), 512);
  const Segmentation seg = SegmentGBuffer(g, {}, s.mesh.triangles);
  if (std::getenv("ST_DEBUG_DIR")) {
    const std::filesystem::path d = std::getenv("ST_DEBUG_DIR");
    const std::string tag = use_curvature_stage ? "curvature" : "local";
    (void)WritePng(d / ("dent_sign_" + tag + ".png"), CurvatureSignImage(g));
    (void)WritePng(d / ("dent_segments_" + tag + ".png"), SegmentLabelImage(g, seg));
  }
  ASSERT_GE(seg.count(), 2u);
  // Labels at three known surface points: the dent floor, the saddle ring and the far sphere.
  auto label_near = [&](const Eigen::Vector3d& p) {
    std::size_t best = 0;
    double bd = 1e9;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
      if (!g.covered(i)) continue;
      const double d = (g.position[i].cast<double>() - p).norm();
      if (d < bd) bd = d, best = i;
    }
    EXPECT_LT(bd, 0.05);
    return std::make_pair(seg.label[best], g.k_smooth[best]);
  };
  // A point at angle a from the dent axis, on the side toward the view axis.
  const Eigen::Vector3d side = (Eigen::Vector3d::UnitZ() - dir * dir.z()).normalized();
  auto at_angle = [&](double a) -> Eigen::Vector3d {
    const Eigen::Vector3d u = std::cos(a) * dir + std::sin(a) * side;
    const double t = a / 0.55, depth = t < 1 ? 0.15 * (1 - t * t) * (1 - t * t) : 0;
    return u * (1 - depth);
  };
  const auto floor = label_near(at_angle(0.0));
  const auto ring = label_near(at_angle(0.3));
  const auto sphere = label_near(at_angle(0.85));
  EXPECT_GT(floor.second, 0);
  EXPECT_LT(ring.second, 0);
  EXPECT_GT(sphere.second, 0);
  EXPECT_GE(ring.first, 0);
  EXPECT_GE(sphere.first, 0);
  EXPECT_NE(ring.first, sphere.first);
  EXPECT_NE(floor.first, ring.first);
  EXPECT_NE(floor.first, sphere.first);
  EXPECT_EQ(seg.count(), 3u);
}

// K from a simple local estimate (test-only) and from the curvature stage.
TEST(SegmentGBuffer, DentAndSphereAreSeparateSegments) {
  CheckDentedSphere(false);
}
TEST(SegmentGBuffer, DentAndSphereAreSeparateSegmentsWithComputeCurvature) {
  CheckDentedSphere(true);
}

// A flat-ish surface: a shallow paraboloid (K > 0 everywhere, tiny) seen obliquely is one
// segment; an exactly flat grid, whose estimated K is rounding noise around 0, is one too.
TEST(SegmentGBuffer, FlatishPlaneIsOneSegment) {
  const double a = 0.03;
  Scene bowl{test::Grid(2.0, 96, [a](double x, double y) { return a * (x * x + y * y); }), {}};
  for (const auto& p : bowl.mesh.positions) {
    bowl.fields.normal.push_back(Eigen::Vector3d(-2 * a * p.x(), -2 * a * p.y(), 1).normalized());
    const double q = 1 + 4 * a * a * (p.x() * p.x() + p.y() * p.y());
    bowl.fields.k.push_back(4 * a * a / (q * q));
  }
  const Keyframe oblique = FrontView({0.4, -2.2, 2.0}, {0, 0, 0}, 50);
  const GBuffer g = Render(bowl, oblique, 384);
  const Segmentation seg = SegmentGBuffer(g, {}, bowl.mesh.triangles);
  EXPECT_EQ(seg.count(), 1u);

  Scene flat{test::Grid(2.0, 64), {}};
  flat.fields = test::EstimateFields(flat.mesh);
  const GBuffer gf = Render(flat, oblique, 384);
  EXPECT_EQ(SegmentGBuffer(gf, {}, flat.mesh.triangles).count(), 1u);
}

TEST(SegmentGBuffer, MinSegmentPixelsRemovesSmallSegments) {
  GBuffer g;
  g.Resize(20, 10);
  // Two flat patches of K > 0: 10×10 at depth 1 and 3×3 at depth 5 (not touching in depth).
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      const std::size_t i = std::size_t(y) * 20 + x;
      g.triangle[i] = 0;
      g.depth[i] = 1;
      g.k_smooth[i] = 1;
    }
  for (int y = 0; y < 3; ++y)
    for (int x = 15; x < 18; ++x) {
      const std::size_t i = std::size_t(y) * 20 + x;
      g.triangle[i] = 0;
      g.depth[i] = 5;
      g.k_smooth[i] = 1;
    }
  SegmentOptions o;
  o.min_segment_pixels = 9;
  Segmentation s = SegmentGBuffer(g, o);
  ASSERT_EQ(s.count(), 2u);
  EXPECT_EQ(s.sizes, (std::vector<std::int64_t>{100, 9}));
  EXPECT_EQ(s.label[15], 1);  // first appearance: the small patch starts in row 0 at x = 15
  o.min_segment_pixels = 10;
  s = SegmentGBuffer(g, o);
  ASSERT_EQ(s.count(), 1u);
  EXPECT_EQ(s.label[15], -1);
}

}  // namespace
}  // namespace st
