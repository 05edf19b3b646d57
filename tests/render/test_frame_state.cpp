// Keyframe interpolation (docs/rendering.md): exact at keyframes, continuous in between,
// clamped outside, light carried in the camera frame.
#include <gtest/gtest.h>

#include <cmath>

#include "render/frame_state.h"

namespace st {
namespace {

BakedAsset TwoKeyframes() {
  BakedAsset a;
  a.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  a.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  a.triangles = {{0, 1, 2}};
  BakedKeyframe k0, k1;
  k0.time = 0;
  k0.camera.eye = {0, 0, 3};
  k0.light = {1, 1, 3};
  k0.shading_offset = {0.1f, 0.2f, 0.3f};
  k0.ridge_threshold = {1, 1, 1};
  k1.time = 2;
  k1.camera.eye = {3, 0, 0};
  k1.camera.fov_y_deg = 50;
  // The same light relative to the camera: right/up/back offsets (1, 1, 0) from the eye.
  k1.light = {3, 1, -1};
  k1.shading_offset = {0.3f, 0.0f, -0.3f};
  k1.ridge_threshold = {3, 3, 3};
  k1.strokes.Add({{0, 0, 0}, {1, 0, 0}});
  a.keyframes = {k0, k1};
  return a;
}

TEST(FrameState, ExactAtKeyframes) {
  BakedAsset a = TwoKeyframes();
  for (std::size_t k = 0; k < 2; ++k) {
    FrameState f = FrameAtTime(a, a.keyframes[k].time);
    EXPECT_EQ(f.camera.eye, a.keyframes[k].camera.eye);
    EXPECT_EQ(f.light, a.keyframes[k].light);
    EXPECT_EQ(f.shading_offset, a.keyframes[k].shading_offset);
    EXPECT_EQ(f.camera.fov_y_deg, a.keyframes[k].camera.fov_y_deg);
    EXPECT_EQ(f.nearest_keyframe, static_cast<int>(k));
  }
}

TEST(FrameState, ClampedOutsideTheRange) {
  BakedAsset a = TwoKeyframes();
  EXPECT_EQ(FrameAtTime(a, -5).camera.eye, a.keyframes[0].camera.eye);
  EXPECT_EQ(FrameAtTime(a, 99).camera.eye, a.keyframes[1].camera.eye);
}

TEST(FrameState, ContinuousInBetween) {
  BakedAsset a = TwoKeyframes();
  FrameState prev = FrameAtTime(a, 0);
  double max_eye_step = 0, max_light_step = 0, max_offset_step = 0;
  for (int i = 1; i <= 200; ++i) {
    FrameState f = FrameAtTime(a, 2.0 * i / 200);
    max_eye_step = std::max(max_eye_step, (f.camera.eye - prev.camera.eye).norm());
    max_light_step = std::max(max_light_step, (f.light - prev.light).norm());
    for (int v = 0; v < 3; ++v)
      max_offset_step =
          std::max(max_offset_step, double(std::abs(f.shading_offset[v] - prev.shading_offset[v])));
    // The camera keeps looking at the target's distance and stays orthonormal.
    const Eigen::Vector3d fw = (f.camera.target - f.camera.eye).normalized();
    EXPECT_NEAR(fw.dot(f.camera.up), 0.0, 1e-9);
    prev = f;
  }
  // 200 steps over a path of length ~4.2: no jumps.
  EXPECT_LT(max_eye_step, 0.03);
  EXPECT_LT(max_light_step, 0.05);
  EXPECT_LT(max_offset_step, 0.004);
}

TEST(FrameState, OrbitsTheSharedTarget) {
  // Both keyframes look at the origin from distance 3: every frame in between does too (an eye
  // lerp would cut the chord and come to 2.12 at the midpoint), and the light, kept in the
  // camera frame, stays at its distance from the target.
  BakedAsset a = TwoKeyframes();
  for (int i = 0; i <= 20; ++i) {
    FrameState f = FrameAtTime(a, 2.0 * i / 20);
    EXPECT_NEAR(f.camera.target.norm(), 0.0, 1e-12) << i;
    EXPECT_NEAR(f.camera.eye.norm(), 3.0, 1e-9) << i;
    EXPECT_NEAR(f.light.norm(), std::sqrt(11.0), 1e-9) << i;
  }
}

TEST(FrameState, LightFollowsTheCameraFrame) {
  BakedAsset a = TwoKeyframes();
  // Both keyframes have the light at (+1 right, +1 up, 0) from the eye; at the midpoint the
  // interpolated light keeps that relation to the interpolated camera.
  FrameState f = FrameAtTime(a, 1.0);
  const Eigen::Matrix3d R = LookAtRotation(f.camera.eye, f.camera.target, f.camera.up);
  const Eigen::Vector3d c = R * (f.light - f.camera.eye);
  EXPECT_NEAR(c.x(), 1.0, 1e-9);
  EXPECT_NEAR(c.y(), 1.0, 1e-9);
  EXPECT_NEAR(c.z(), 0.0, 1e-9);
}

TEST(FrameState, OffsetsBlendLinearlyLinesFromNearerKeyframe) {
  BakedAsset a = TwoKeyframes();
  FrameState f = FrameAtTime(a, 0.5);  // w = 0.25
  EXPECT_NEAR(f.shading_offset[0], 0.15, 1e-6);
  EXPECT_NEAR(f.shading_offset[2], 0.15, 1e-6);
  EXPECT_NEAR(f.ridge_threshold[1], 1.5, 1e-6);
  EXPECT_TRUE(f.strokes->empty());
  EXPECT_FALSE(FrameAtTime(a, 1.5).strokes->empty());
}

}  // namespace
}  // namespace st
