#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <numbers>

#include "gbuffer/probe_scene.h"
#include "gbuffer/render_gbuffer.h"
#include "gbuffer/surface_fields.h"
#include "support/shapes.h"
#include "view/views_file.h"

namespace st {
namespace {

using test::Icosphere;

StereoRig LookDownMinusZ(const Eigen::Vector3d& eye, const Bounds& b, double fov = 40) {
  Keyframe k;
  k.eye = eye;
  k.target = eye - Eigen::Vector3d(0, 0, 1);
  k.fov_y_deg = fov;
  StereoRig rig;
  rig.center = MakeCamera(k, b);
  rig.ipd = 0;
  rig.convergence = 1;
  return rig;
}

TEST(RenderGBuffer, SphereSamplesMatchTheSurface) {
  const Mesh m = test::Translated(Icosphere(1.0, 5), Eigen::Vector3d(0, 0.8, 0));
  const test::SurfaceFields f = test::SphereFields(m, Eigen::Vector3d(0, 0.8, 0), 1.0);
  const Bounds b = ComputeBounds(m);
  const StereoRig rig = LookDownMinusZ(Eigen::Vector3d(0, 0, 5), b);
  const int w = 256, h = 192;
  Result<GBuffer> gr = RenderGBuffer(m, f.normal, f.k, rig.View(Eye::kCenter, double(w) / h), w, h);
  ASSERT_TRUE(gr.ok()) << gr.status().message();
  const GBuffer& g = *gr;
  ASSERT_EQ(g.width, w);
  ASSERT_EQ(g.height, h);
  std::size_t covered = 0;
  double row_sum = 0;
  for (std::size_t i = 0; i < g.pixel_count(); ++i) {
    if (!g.covered(i)) {
      ASSERT_EQ(g.depth[i], 0.f);
      ASSERT_EQ(g.normal[i], Eigen::Vector3f::Zero());
      continue;
    }
    ++covered;
    row_sum += double(i / w);
    const Eigen::Vector3d p = g.position[i].cast<double>();
    ASSERT_LT(g.triangle[i], std::int32_t(m.triangle_count()));
    // The sample lies on its triangle's plane, near the sphere, at the depth of its position.
    const Tri& t = m.triangles[g.triangle[i]];
    const Eigen::Vector3d a = m.positions[t[0]],
                          n = (m.positions[t[1]] - a).cross(m.positions[t[2]] - a).normalized();
    EXPECT_NEAR(n.dot(p - a), 0, 1e-5);
    EXPECT_NEAR((p - Eigen::Vector3d(0, 0.8, 0)).norm(), 1.0, 2e-3);
    EXPECT_NEAR(g.depth[i], rig.center.Depth(p), 1e-5 * g.depth[i]);  // float rounding
    EXPECT_NEAR(g.normal[i].norm(), 1.0, 1e-5);
    EXPECT_GT(g.normal[i].cast<double>().dot((p - Eigen::Vector3d(0, 0.8, 0)).normalized()), 0.999);
    EXPECT_NEAR(g.k_smooth[i], 1.0, 1e-6);
    EXPECT_EQ(g.back_facing[i], 0);
  }
  // Coverage and placement against exact ray casting of the sphere through pixel centres
  // (row 0 = top: the sphere sits above the axis, so it must appear in the upper half).
  const EyeView e = rig.View(Eye::kCenter, double(w) / h);
  const Eigen::Matrix4d inv = (e.projection * e.view).inverse();
  std::size_t expected = 0;
  double expected_rows = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector4d ndc(2 * (x + 0.5) / w - 1, 1 - 2 * (y + 0.5) / h, 0, 1);
      const Eigen::Vector4d q = inv * ndc;
      const Eigen::Vector3d dir = (q.head<3>() / q.w() - e.position).normalized();
      const Eigen::Vector3d oc = e.position - Eigen::Vector3d(0, 0.8, 0);
      const double bq = oc.dot(dir), disc = bq * bq - (oc.squaredNorm() - 1);
      if (disc > 0) ++expected, expected_rows += y;
    }
  // The inscribed icosphere covers slightly less than the sphere.
  EXPECT_LE(double(covered), double(expected));
  EXPECT_GT(double(covered), 0.99 * double(expected));
  EXPECT_NEAR(row_sum / covered, expected_rows / expected, 0.2);
  EXPECT_LT(row_sum / covered, 0.5 * h - 20);
}

TEST(RenderGBuffer, InsideOfAnOpenCylinderIsMarkedBackFacing) {
  // Looking down the axis of an open tube: beyond the near rim, all one sees is the inside.
  const Mesh m = test::Cylinder(1.0, 2.0, 64, 8);
  const test::SurfaceFields f = test::EstimateFields(m);
  const Bounds b = ComputeBounds(m);
  const StereoRig rig = LookDownMinusZ(Eigen::Vector3d(0, 0, 4), b, 30);
  Result<GBuffer> g = RenderGBuffer(m, f.normal, f.k, rig.View(Eye::kCenter, 1.0), 128, 128);
  ASSERT_TRUE(g.ok()) << g.status().message();
  std::size_t covered = 0, back = 0;
  for (std::size_t i = 0; i < g->pixel_count(); ++i) {
    if (!g->covered(i)) continue;
    ++covered;
    if (!g->back_facing[i]) continue;
    ++back;
    // Flipped to face the eye: it points toward the axis, like the eye direction does.
    const Eigen::Vector3d p = g->position[i].cast<double>();
    const Eigen::Vector3d inward = -Eigen::Vector3d(p.x(), p.y(), 0).normalized();
    EXPECT_GT(g->normal[i].cast<double>().dot(inward), 0.99);
  }
  ASSERT_GT(covered, 1000u);
  EXPECT_EQ(back, covered);  // an outward-facing wall is never visible from on the axis
}

// Thesis §3.1 closed form, rendered: a fronto-parallel square at known depth z seen by the
// left and the right eye. A pixel of the left image sees world x = X_L; the right image sees
// the same point where its own X_R (linear in the column on this plane) equals X_L, which
// gives the disparity to a small fraction of a pixel. It must equal
// (h/2)·ipd·(1/C − 1/z)/tan(fov/2): zero on the convergence plane, crossed in front of it.
TEST(RenderGBuffer, RenderedDisparityMatchesClosedForm) {
  const double C = 3.0, ipd = 0.2, fov = 40;
  const int w = 320, h = 240;
  for (double z : {2.0, 2.5, 3.0, 4.0, 6.0}) {
    const Mesh m = test::Translated(test::Grid(0.6 * z, 4), Eigen::Vector3d(0.05 * z, 0.1 * z, -z));
    const std::vector<Eigen::Vector3d> normals(m.vertex_count(), Eigen::Vector3d::UnitZ());
    const std::vector<double> k(m.vertex_count(), 0.0);
    Bounds b;
    b.min = {-3, -3, -8};
    b.max = {3, 3, -1};
    StereoRig rig = LookDownMinusZ(Eigen::Vector3d::Zero(), b, fov);
    rig.ipd = ipd;
    rig.convergence = C;
    Result<std::unique_ptr<GBufferRenderer>> r = GBufferRenderer::Create(m, normals, k);
    ASSERT_TRUE(r.ok()) << r.status().message();
    Result<GBuffer> L = (*r)->Render(rig.View(Eye::kLeft, double(w) / h), w, h);
    Result<GBuffer> R = (*r)->Render(rig.View(Eye::kRight, double(w) / h), w, h);
    ASSERT_TRUE(L.ok() && R.ok());
    const double expected =
        0.5 * h * ipd * (1 / C - 1 / z) / std::tan(0.5 * fov * std::numbers::pi / 180);
    int checked = 0;
    for (int y = 20; y < h - 20; y += 37)
      for (int x = 20; x < w - 20; x += 23) {
        const std::size_t i = std::size_t(y) * w + x;
        if (!L->covered(i) || !R->covered(i) || !R->covered(i + 1)) continue;
        const double dxdu = R->position[i + 1].x() - R->position[i].x();
        const double disparity = (L->position[i].x() - R->position[i].x()) / dxdu;
        EXPECT_NEAR(disparity, expected, 0.01) << "depth " << z << " pixel " << x << "," << y;
        // No vertical disparity: both eyes see the same world y in the same row.
        EXPECT_NEAR(L->position[i].y(), R->position[i].y(), 1e-4 * z);
        EXPECT_NEAR(L->depth[i], z, 1e-5 * z);
        ++checked;
      }
    EXPECT_GT(checked, 20) << "depth " << z;
  }
}

// The renderer draws large meshes in chunks of triangles (render_gbuffer.cpp, llvmpipe's
// scene memory): the triangle id of every covered pixel must still be the mesh's triangle
// whose projection contains the pixel centre, in every chunk (327,680 triangles: 5 chunks of
// 2^16, counted below in thirds of 2^17).
TEST(RenderGBuffer, TriangleIdsAreTheMeshsAcrossDrawChunks) {
  const Mesh m = Icosphere(1.0, 7);
  ASSERT_GT(m.triangle_count(), 2u << 17);
  const test::SurfaceFields f = test::SphereFields(m, Eigen::Vector3d::Zero(), 1.0);
  const Bounds b = ComputeBounds(m);
  const StereoRig rig = LookDownMinusZ(Eigen::Vector3d(0, 0, 3), b);
  const int w = 256, h = 256;
  const EyeView e = rig.View(Eye::kCenter, 1.0);
  Result<GBuffer> gr = RenderGBuffer(m, f.normal, f.k, e, w, h);
  ASSERT_TRUE(gr.ok()) << gr.status().message();
  const Eigen::Matrix4d vp = e.projection * e.view;
  auto pixel = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector4d c = vp * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    return Eigen::Vector2d((c.x() / c.w() + 1) * 0.5 * w, (1 - c.y() / c.w()) * 0.5 * h);
  };
  std::size_t covered = 0, per_chunk[3] = {0, 0, 0};
  for (std::size_t i = 0; i < gr->pixel_count(); ++i) {
    if (!gr->covered(i)) continue;
    ++covered;
    const std::int32_t id = gr->triangle[i];
    ASSERT_GE(id, 0);
    ASSERT_LT(id, std::int32_t(m.triangle_count()));
    ++per_chunk[std::min<std::size_t>(2, std::size_t(id) >> 17)];
    const Tri& t = m.triangles[id];
    const Eigen::Vector2d a = pixel(m.positions[t[0]]), bb = pixel(m.positions[t[1]]),
                          c = pixel(m.positions[t[2]]);
    const Eigen::Vector2d q(double(i % w) + 0.5, double(i / w) + 0.5);
    auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
      return u.x() * v.y() - u.y() * v.x();
    };
    const double area = cross(bb - a, c - a);
    ASSERT_NE(area, 0);
    const double l0 = cross(bb - q, c - q) / area, l1 = cross(c - q, a - q) / area,
                 l2 = 1 - l0 - l1;
    // Inside, up to rasterization's fixed-point rounding on the triangle's edges.
    EXPECT_GT(std::min({l0, l1, l2}), -0.05) << "pixel " << i << " triangle " << id;
  }
  EXPECT_GT(covered, std::size_t(0.3 * w * h));
  for (std::size_t n : per_chunk) EXPECT_GT(n, 0u);
}

TEST(RenderGBuffer, RendererIsReusableAcrossSizesAndViews) {
  const Mesh m = Icosphere(1.0, 3);
  const test::SurfaceFields f = test::SphereFields(m, Eigen::Vector3d::Zero(), 1.0);
  const Bounds b = ComputeBounds(m);
  const StereoRig rig = MakeStereoRig(DefaultViews(b), 0, b);
  Result<std::unique_ptr<GBufferRenderer>> r = GBufferRenderer::Create(m, f.normal, f.k);
  ASSERT_TRUE(r.ok()) << r.status().message();
  Result<GBuffer> a = (*r)->Render(rig.View(Eye::kCenter, 1.0), 64, 64);
  Result<GBuffer> big = (*r)->Render(rig.View(Eye::kCenter, 2.0), 128, 64);
  Result<GBuffer> again = (*r)->Render(rig.View(Eye::kCenter, 1.0), 64, 64);
  ASSERT_TRUE(a.ok() && big.ok() && again.ok());
  EXPECT_EQ(big->width, 128);
  EXPECT_EQ(a->depth, again->depth);
  EXPECT_EQ(a->triangle, again->triangle);
  // The default view: the bounding sphere just fills the vertical fov (touches top and bottom).
  int top = -1, bottom = -1;
  for (int y = 0; y < 64; ++y)
    if (a->covered(std::size_t(y) * 64 + 32)) {
      if (top < 0) top = y;
      bottom = y;
    }
  // The sphere is inscribed in its box: it spans tan(asin(1/d))/tan(20°) of the height, with
  // d = sqrt(3)/sin(20°) the default distance from the box's bounding sphere.
  const double d = std::sqrt(3.0) / std::sin(20 * std::numbers::pi / 180);
  const double span = 64 * std::tan(std::asin(1 / d)) / std::tan(20 * std::numbers::pi / 180);
  EXPECT_NEAR(bottom - top + 1, span, 2.0);
  EXPECT_NEAR(0.5 * (top + bottom + 1), 32, 1.0);
}

TEST(RenderGBuffer, ByteIdenticalAcrossRunsAndThreadCounts) {
  Result<GBuffer> a = test::RenderProbeScene(), b = test::RenderProbeScene();
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(test::HashGBuffer(*a), test::HashGBuffer(*b));
  char expected[32];
  std::snprintf(expected, sizeof expected, "%016llx\n",
                static_cast<unsigned long long>(test::HashGBuffer(*a)));
  // llvmpipe reads LP_NUM_THREADS once per process: run the probe in subprocesses. With
  // --warm-up the context, program and JIT are made on the warm-up thread and the scene is
  // rendered on the main thread after it (the pipeline's stage overlap): the same bytes.
  for (const char* warm_up : {"", " --warm-up"}) {
    for (int threads : {1, 2, 3}) {
      const std::string cmd =
          "LP_NUM_THREADS=" + std::to_string(threads) + " '" GBUFFER_PROBE "'" + warm_up;
      FILE* p = popen(cmd.c_str(), "r");
      ASSERT_NE(p, nullptr);
      char line[64] = {0};
      const bool got = std::fgets(line, sizeof line, p) != nullptr;
      const int rc = pclose(p);
      ASSERT_TRUE(got && rc == 0) << cmd;
      EXPECT_STREQ(line, expected) << cmd;
    }
  }
}

TEST(RenderGBuffer, WarmUpIsReadyAtOnceWhenARendererExists) {
  // A renderer made on this thread (the shared context is current here): the warm-up must not
  // take the context to another thread, and has nothing left to do.
  Result<GBuffer> a = test::RenderProbeScene();
  ASSERT_TRUE(a.ok()) << a.status().message();
  std::future<Status> w = WarmUpGBufferRenderer();
  EXPECT_EQ(w.wait_for(std::chrono::seconds(0)), std::future_status::ready);
  EXPECT_TRUE(w.get().ok());
  Result<GBuffer> b = test::RenderProbeScene();
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(test::HashGBuffer(*a), test::HashGBuffer(*b));
}

}  // namespace
}  // namespace st
