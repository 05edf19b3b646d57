#include <gtest/gtest.h>

#include <cmath>

#include "support/test_util.h"
#include "view/views_file.h"

namespace st {
namespace {

Bounds UnitBounds() {
  Bounds b;
  b.min = {-1, -1, -1};
  b.max = {1, 1, 1};
  return b;
}

Result<Views> Parse(const std::string& text) {
  return ParseViews(text, "v.json", UnitBounds());
}

// The error must be kInvalidInput and mention every fragment.
void ExpectError(const std::string& text, const std::vector<std::string>& fragments) {
  Result<Views> v = Parse(text);
  ASSERT_FALSE(v.ok()) << text;
  EXPECT_EQ(v.status().code(), Code::kInvalidInput);
  for (const auto& f : fragments)
    EXPECT_NE(v.status().message().find(f), std::string::npos)
        << "'" << f << "' not in: " << v.status().message();
}

TEST(ViewsFile, ParsesTheInterfacesExample) {
  Result<Views> v = Parse(R"({ "ipd": 0.065, "convergence": 3.0,
    "keyframes": [ { "time": 0.0, "eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0],
                     "fov_y_deg": 40, "light": [0, 0, 3] } ] })");
  ASSERT_TRUE(v.ok()) << v.status().message();
  EXPECT_EQ(v->ipd, 0.065);
  ASSERT_TRUE(v->convergence.has_value());
  EXPECT_EQ(*v->convergence, 3.0);
  ASSERT_EQ(v->keyframes.size(), 1u);
  EXPECT_EQ(v->keyframes[0].eye, Eigen::Vector3d(0, 0, 3));
  EXPECT_TRUE(v->warnings.empty());
}

TEST(ViewsFile, AppliesDefaults) {
  Result<Views> v = Parse(R"({ "keyframes": [ { "eye": [1, 2, 5], "target": [0, 0, 0] } ] })");
  ASSERT_TRUE(v.ok()) << v.status().message();
  EXPECT_NEAR(v->ipd, 0.06 * std::sqrt(3.0), 1e-12);
  EXPECT_FALSE(v->convergence.has_value());
  const Keyframe& k = v->keyframes[0];
  EXPECT_EQ(k.up, Eigen::Vector3d::UnitY());
  EXPECT_EQ(k.fov_y_deg, 40);
  EXPECT_EQ(k.light, k.eye);
  EXPECT_EQ(k.time, 0);
  const StereoRig rig = MakeStereoRig(*v, 0, UnitBounds());
  EXPECT_NEAR(rig.convergence, std::sqrt(30.0), 1e-12);
}

TEST(ViewsFile, SeveralKeyframesInIncreasingTime) {
  Result<Views> v = Parse(R"({ "keyframes": [
      { "time": 0, "eye": [0, 0, 3], "target": [0, 0, 0] },
      { "time": 1.5, "eye": [3, 0, 0], "target": [0, 0, 0], "light": [0, 3, 0] } ] })");
  ASSERT_TRUE(v.ok()) << v.status().message();
  ASSERT_EQ(v->keyframes.size(), 2u);
  EXPECT_EQ(v->keyframes[1].time, 1.5);
  EXPECT_EQ(v->keyframes[1].light, Eigen::Vector3d(0, 3, 0));
}

TEST(ViewsFile, RejectsBadFiles) {
  ExpectError("{", {"v.json:1:", "not valid JSON"});
  ExpectError("[1]", {"v.json", "top level", "object"});
  ExpectError(R"({ "ipd": 1 })", {"missing field \"keyframes\""});
  ExpectError(R"({ "keyframes": [] })", {"keyframes", "empty"});
  ExpectError(R"({ "keyframes": [ { "target": [0,0,0] } ] })",
              {"keyframes[0]", "missing field \"eye\""});
  ExpectError(R"({ "keyframes": [ { "eye": [0,0,3] } ] })",
              {"keyframes[0]", "missing field \"target\""});
  ExpectError(R"({ "keyframes": [ { "eye": "front", "target": [0,0,0] } ] })",
              {"keyframes[0].eye", "array of 3 numbers", "string"});
  ExpectError(R"({ "keyframes": [ { "eye": [0,0], "target": [0,0,0] } ] })",
              {"keyframes[0].eye", "array of 2"});
  ExpectError(R"({ "keyframes": [ { "eye": [0,"a",3], "target": [0,0,0] } ] })",
              {"keyframes[0].eye[1]", "number"});
  ExpectError(R"({ "keyframes": [ { "eye": [0,0,3], "target": [0,0,0], "fov_y_deg": "40" } ] })",
              {"keyframes[0].fov_y_deg", "number"});
  ExpectError(R"({ "keyframes": [ { "eye": [0,0,3], "target": [0,0,3] } ] })",
              {"keyframes[0]", "same point"});
  ExpectError(R"({ "keyframes": [ { "eye": [0,0,3], "target": [0,0,0], "up": [0,0,2] } ] })",
              {"keyframes[0].up", "parallel"});
  ExpectError(R"({ "keyframes": [ { "eye": [0,0,3], "target": [0,0,0], "up": [0,0,0] } ] })",
              {"keyframes[0].up", "zero"});
  ExpectError(R"({ "keyframes": [ { "eye": [0,0,3], "target": [0,0,0], "fov_y_deg": 180 } ] })",
              {"keyframes[0].fov_y_deg", "(0, 180)"});
  ExpectError(R"({ "keyframes": [ { "eye": [0,0,3], "target": [0,0,0], "fov_y_deg": 0 } ] })",
              {"keyframes[0].fov_y_deg"});
  // 1e999 overflows a double: nlohmann gives infinity.
  ExpectError(R"({ "keyframes": [ { "eye": [0,0,1e999], "target": [0,0,0] } ] })",
              {"v.json", "1e999", "finite"});
  ExpectError(R"({ "ipd": -1, "keyframes": [ { "eye": [0,0,3], "target": [0,0,0] } ] })",
              {"ipd", "negative"});
  ExpectError(R"({ "convergence": 0, "keyframes": [ { "eye": [0,0,3], "target": [0,0,0] } ] })",
              {"convergence", "> 0"});
  ExpectError(R"({ "keyframes": [ { "time": 0, "eye": [0,0,3], "target": [0,0,0] },
                                  { "eye": [0,0,4], "target": [0,0,0] } ] })",
              {"keyframes[1]", "missing field \"time\""});
  ExpectError(R"({ "keyframes": [ { "time": 1, "eye": [0,0,3], "target": [0,0,0] },
                                  { "time": 1, "eye": [0,0,4], "target": [0,0,0] } ] })",
              {"keyframes[1].time", "increasing"});
}

TEST(ViewsFile, WarnsAboutUnknownKeys) {
  Result<Views> v =
      Parse(R"({ "ipdd": 1, "keyframes": [ { "eye": [0,0,3], "target": [0,0,0], "fov": 30 } ] })");
  ASSERT_TRUE(v.ok());
  ASSERT_EQ(v->warnings.size(), 2u);
  EXPECT_NE(v->warnings[0].find("ipdd"), std::string::npos);
  EXPECT_NE(v->warnings[1].find("keyframes[0]"), std::string::npos);
  EXPECT_EQ(v->keyframes[0].fov_y_deg, 40);
}

TEST(ViewsFile, TopLevelCameraFillsKeyframesFieldByField) {
  Result<Views> v = Parse(R"({
    "camera": { "eye": [0, 0, 4], "target": [0, 1, 0], "fov_y_deg": 30 },
    "keyframes": [ { "time": 0, "animation": "Walk" },
                   { "time": 0.5, "animation": 1, "eye": [4, 0, 0], "light": [0, 5, 0] } ] })");
  ASSERT_TRUE(v.ok()) << v.status().message();
  EXPECT_TRUE(v->warnings.empty());
  const Keyframe& a = v->keyframes[0];
  EXPECT_EQ(a.eye, Eigen::Vector3d(0, 0, 4));
  EXPECT_EQ(a.target, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(a.fov_y_deg, 30);
  EXPECT_EQ(a.light, a.eye);  // front light of the camera it took
  ASSERT_TRUE(a.animation.has_value());
  EXPECT_EQ(a.animation->name, "Walk");
  const Keyframe& b = v->keyframes[1];
  EXPECT_EQ(b.eye, Eigen::Vector3d(4, 0, 0));     // its own
  EXPECT_EQ(b.target, Eigen::Vector3d(0, 1, 0));  // the camera's
  EXPECT_EQ(b.light, Eigen::Vector3d(0, 5, 0));
  ASSERT_TRUE(b.animation.has_value());
  EXPECT_TRUE(b.animation->name.empty());
  EXPECT_EQ(b.animation->index, 1);
}

TEST(ViewsFile, KeyframesWithoutAnimationAreTheRestPose) {
  Result<Views> v = Parse(R"({ "keyframes": [ { "eye": [0,0,3], "target": [0,0,0] } ] })");
  ASSERT_TRUE(v.ok());
  EXPECT_FALSE(v->keyframes[0].animation.has_value());
}

TEST(ViewsFile, RejectsBadCamerasAndAnimations) {
  ExpectError(R"({ "camera": [0, 0, 3], "keyframes": [ { "eye": [0,0,3], "target": [0,0,0] } ] })",
              {"camera", "expected an object"});
  ExpectError(R"({ "camera": { "eye": [0, 0] }, "keyframes": [ { "target": [0,0,0] } ] })",
              {"camera.eye", "3 numbers"});
  ExpectError(R"({ "camera": { "eye": [0, 0, 3] }, "keyframes": [ { "time": 0 } ] })",
              {"keyframes[0]", "target"});
  const std::string kf = R"("eye": [0,0,3], "target": [0,0,0])";
  ExpectError("{ \"keyframes\": [ { " + kf + ", \"animation\": -1 } ] }",
              {"keyframes[0].animation", "non-negative"});
  ExpectError("{ \"keyframes\": [ { " + kf + ", \"animation\": 1.5 } ] }",
              {"keyframes[0].animation"});
  ExpectError("{ \"keyframes\": [ { " + kf + ", \"animation\": true } ] }",
              {"keyframes[0].animation"});
  ExpectError("{ \"keyframes\": [ { " + kf + ", \"animation\": \"\" } ] }",
              {"keyframes[0].animation", "empty"});
}

TEST(ViewsFile, LoadNamesTheMissingFile) {
  Result<Views> v = LoadViews("/nonexistent/views.json", UnitBounds());
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.status().code(), Code::kInvalidInput);
  EXPECT_NE(v.status().message().find("/nonexistent/views.json"), std::string::npos);
}

}  // namespace
}  // namespace st
