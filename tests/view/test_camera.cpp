// Off-axis stereo rig against the closed form (thesis §3.1): pure projection math. The
// rendered version of the same check is in tests/gbuffer.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "view/camera.h"
#include "view/views_file.h"

namespace st {
namespace {

// Pixel x of a world point through an eye's matrices for an image `w` × `h`.
Eigen::Vector2d ToPixel(const EyeView& e, const Eigen::Vector3d& p, int w, int h) {
  const Eigen::Vector4d c = e.projection * e.view * p.homogeneous();
  const Eigen::Vector2d ndc = c.head<2>() / c.w();
  return {(ndc.x() + 1) * 0.5 * w, (1 - ndc.y()) * 0.5 * h};
}

TEST(Camera, ViewMatrixMapsEyeToOriginAndTargetDownMinusZ) {
  Keyframe k;
  k.eye = {1, 2, 3};
  k.target = {1, 2, -7};
  Bounds b;
  b.min = {-1, -1, -8};
  b.max = {3, 5, -6};
  const Camera c = MakeCamera(k, b);
  const Eigen::Matrix4d v = c.ViewMatrix();
  EXPECT_NEAR((v * k.eye.homogeneous()).head<3>().norm(), 0, 1e-12);
  const Eigen::Vector3d t = (v * k.target.homogeneous()).head<3>();
  EXPECT_NEAR(t.x(), 0, 1e-12);
  EXPECT_NEAR(t.y(), 0, 1e-12);
  EXPECT_NEAR(t.z(), -10, 1e-12);
  EXPECT_NEAR(c.Depth(k.target), 10, 1e-12);
  // near/far bracket the bounding sphere (center depth 10, radius b.radius()).
  EXPECT_NEAR(c.far, 10 + 1.05 * b.radius(), 1e-9);
  EXPECT_NEAR(c.near, std::max(10 - 1.05 * b.radius(), 1e-4 * c.far), 1e-9);
}

TEST(Camera, ProjectionMapsNearAndFarToMinusOneAndOne) {
  Keyframe k;
  k.eye = {0, 0, 5};
  Bounds b;
  b.min = {-1, -1, -1};
  b.max = {1, 1, 1};
  const Camera c = MakeCamera(k, b);
  const Eigen::Matrix4d p = c.ProjectionMatrix(1.5);
  const Eigen::Vector4d n = p * Eigen::Vector4d(0, 0, -c.near, 1);
  const Eigen::Vector4d f = p * Eigen::Vector4d(0, 0, -c.far, 1);
  EXPECT_NEAR(n.z() / n.w(), -1, 1e-12);
  EXPECT_NEAR(f.z() / f.w(), 1, 1e-12);
  // The top edge of the frustum at depth 1 is tan(fov/2).
  const double t = std::tan(20 * std::numbers::pi / 180);
  const Eigen::Vector4d top = p * Eigen::Vector4d(0, t, -1, 1);
  EXPECT_NEAR(top.y() / top.w(), 1, 1e-12);
  const Eigen::Vector4d right = p * Eigen::Vector4d(1.5 * t, 0, -1, 1);
  EXPECT_NEAR(right.x() / right.w(), 1, 1e-12);
}

// disparity_px = (h/2) · ipd · (1/C − 1/z) / tan(fov/2), independent of x and y; no vertical
// disparity; zero on the convergence plane.
TEST(StereoRig, DisparityMatchesClosedForm) {
  Bounds b;
  b.min = {-2, -2, -2};
  b.max = {2, 2, 2};
  Keyframe k;
  k.eye = {0.3, -0.2, 8};
  k.target = {0.3, -0.2, 0};
  k.fov_y_deg = 35;
  StereoRig rig;
  rig.center = MakeCamera(k, b);
  rig.ipd = 0.4;
  rig.convergence = 7;
  const int w = 640, h = 480;
  const EyeView L = rig.View(Eye::kLeft, double(w) / h), R = rig.View(Eye::kRight, double(w) / h);
  const EyeView C = rig.View(Eye::kCenter, double(w) / h);
  EXPECT_NEAR((L.position - C.position).norm(), 0.2, 1e-12);
  EXPECT_NEAR((R.position - L.position).dot(rig.center.right), 0.4, 1e-12);
  const double tan_half = std::tan(0.5 * 35 * std::numbers::pi / 180);
  for (double z : {5.5, 6.0, 7.0, 8.5, 12.0}) {
    for (double x : {-1.0, 0.0, 1.3}) {
      for (double y : {-0.7, 0.4}) {
        const Eigen::Vector3d p = k.eye + Eigen::Vector3d(x, y, -z);
        const Eigen::Vector2d pl = ToPixel(L, p, w, h), pr = ToPixel(R, p, w, h);
        const double expected = 0.5 * h * rig.ipd * (1 / rig.convergence - 1 / z) / tan_half;
        EXPECT_NEAR(pr.x() - pl.x(), expected, 1e-9) << "z " << z << " x " << x;
        EXPECT_NEAR(pr.y() - pl.y(), 0, 1e-9);
        // The center eye sees the point halfway between the two eyes' images.
        const Eigen::Vector2d pc = ToPixel(C, p, w, h);
        EXPECT_NEAR(pc.x(), 0.5 * (pl.x() + pr.x()), 1e-9);
      }
    }
  }
  // Sign convention: crossed (negative) in front of the convergence plane.
  const Eigen::Vector3d front = k.eye + Eigen::Vector3d(0, 0, -5.5);
  EXPECT_LT(ToPixel(R, front, w, h).x() - ToPixel(L, front, w, h).x(), -1.0);
}

TEST(StereoRig, DefaultsFromBounds) {
  Bounds b;
  b.min = {1, 1, 1};
  b.max = {3, 5, 2};
  const Views v = DefaultViews(b);
  ASSERT_EQ(v.keyframes.size(), 1u);
  const double r = b.radius();
  EXPECT_NEAR(v.ipd, 0.06 * r, 1e-12);
  const Keyframe& k = v.keyframes[0];
  EXPECT_NEAR((k.target - b.center()).norm(), 0, 1e-12);
  EXPECT_NEAR(k.eye.z() - b.center().z(), r / std::sin(20 * std::numbers::pi / 180), 1e-12);
  EXPECT_NEAR((k.light - k.eye).norm(), 0, 0);
  const StereoRig rig = MakeStereoRig(v, 0, b);
  EXPECT_NEAR(rig.convergence, (k.eye - k.target).norm(), 1e-12);
  // The bounding sphere fills the vertical fov: its tangent ray makes 20° with the axis.
  EXPECT_NEAR(std::asin(r / rig.convergence), 20 * std::numbers::pi / 180, 1e-12);
}

}  // namespace
}  // namespace st
