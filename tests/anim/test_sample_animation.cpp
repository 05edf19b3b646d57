// Sampling against closed forms: lerp, step, Hermite (smoothstep), slerp about one axis.
#include <gtest/gtest.h>

#include <cmath>

#include "anim/sample_animation.h"

namespace st::anim {
namespace {

Sampler Make(std::vector<float> times, std::vector<float> values, Interpolation i, int width) {
  Sampler s;
  s.times = std::move(times);
  s.values = std::move(values);
  s.interpolation = i;
  s.width = width;
  return s;
}

TEST(SampleAnimation, LinearTranslationIsTheMidpointAndClamps) {
  const Sampler s = Make({1, 3}, {0, 0, 0, 2, 4, -6}, Interpolation::kLinear, 3);
  ASSERT_TRUE(ValidateSampler(s, Path::kTranslation, "s").ok());
  std::vector<double> v = SampleAt(s, Path::kTranslation, 2.0);
  EXPECT_DOUBLE_EQ(v[0], 1.0);
  EXPECT_DOUBLE_EQ(v[1], 2.0);
  EXPECT_DOUBLE_EQ(v[2], -3.0);
  EXPECT_DOUBLE_EQ(SampleAt(s, Path::kTranslation, 0.0)[0], 0.0);   // before the first key
  EXPECT_DOUBLE_EQ(SampleAt(s, Path::kTranslation, 10.0)[1], 4.0);  // after the last
}

TEST(SampleAnimation, StepHoldsThePreviousKey) {
  const Sampler s = Make({0, 1, 2}, {0, 0, 0, 5, 5, 5, 9, 9, 9}, Interpolation::kStep, 3);
  EXPECT_DOUBLE_EQ(SampleAt(s, Path::kScale, 0.999)[0], 0.0);
  EXPECT_DOUBLE_EQ(SampleAt(s, Path::kScale, 1.0)[0], 5.0);
  EXPECT_DOUBLE_EQ(SampleAt(s, Path::kScale, 1.5)[0], 5.0);
}

TEST(SampleAnimation, CubicSplineWithZeroTangentsIsSmoothstep) {
  // Keys (in-tangent, value, out-tangent) per key; one weight.
  const Sampler s = Make({0, 2}, {0, 0, 0, 0, 1, 0}, Interpolation::kCubicSpline, 1);
  ASSERT_TRUE(ValidateSampler(s, Path::kWeights, "s").ok());
  for (double t : {0.25, 0.5, 1.0, 1.7}) {
    const double u = t / 2.0;
    EXPECT_NEAR(SampleAt(s, Path::kWeights, t)[0], 3 * u * u - 2 * u * u * u, 1e-12) << t;
  }
}

TEST(SampleAnimation, CubicSplineTangentsScaleWithTheKeyInterval) {
  // Value 0 → 0 with out-tangent 1 (per second) over an interval of 4 s: at u, h10·dt·1.
  const Sampler s = Make({0, 4}, {0, 0, 1, 0, 0, 0}, Interpolation::kCubicSpline, 1);
  const double u = 0.25;
  EXPECT_NEAR(SampleAt(s, Path::kWeights, 1.0)[0], (u * u * u - 2 * u * u + u) * 4.0, 1e-12);
}

TEST(SampleAnimation, SlerpTakesTheShorterArc) {
  const double h = std::sqrt(0.5);
  // Identity to 90° about Y, the second key given as −q (same rotation).
  const Sampler s = Make({0, 1}, {0, 0, 0, 1, 0, static_cast<float>(-h), 0, static_cast<float>(-h)},
                         Interpolation::kLinear, 4);
  const std::vector<double> q = SampleAt(s, Path::kRotation, 0.5);
  const Eigen::Quaterniond r(q[3], q[0], q[1], q[2]);
  const Eigen::AngleAxisd aa(r);
  EXPECT_NEAR(aa.angle(), M_PI / 4, 1e-6);
  EXPECT_NEAR(std::abs(aa.axis().y()), 1.0, 1e-6);
}

TEST(SampleAnimation, RejectsBadSamplers) {
  EXPECT_FALSE(ValidateSampler(Make({0, 0}, {0, 0, 0, 1, 1, 1}, Interpolation::kLinear, 3),
                               Path::kTranslation, "s").ok());  // not increasing
  EXPECT_FALSE(ValidateSampler(Make({0, 1}, {0, 0, 0}, Interpolation::kLinear, 3),
                               Path::kTranslation, "s").ok());  // too few values
  EXPECT_FALSE(ValidateSampler(Make({0}, {0, 1, 0}, Interpolation::kCubicSpline, 1),
                               Path::kWeights, "s").ok());  // cubic needs 2 keys
  EXPECT_FALSE(ValidateSampler(Make({0, 1}, {0, 0, 0, 1, 0, 0, 0, 1}, Interpolation::kLinear, 4),
                               Path::kTranslation, "s").ok());  // width 4 for translation
  const Status st = ValidateSampler(Make({-1, 1}, {0, 0, 0, 1, 1, 1}, Interpolation::kLinear, 3),
                                    Path::kTranslation, "animations[0].samplers[1]");
  EXPECT_NE(st.message().find("animations[0].samplers[1]"), std::string::npos);
}

}  // namespace
}  // namespace st::anim
