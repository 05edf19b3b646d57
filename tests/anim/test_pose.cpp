// Node hierarchy, skinning and morphs against hand-computed poses.
#include <gtest/gtest.h>

#include <cmath>

#include "anim/pose_nodes.h"
#include "anim/pose_vertices.h"
#include "anim/sample_animation.h"

namespace st::anim {
namespace {

// Root translated by (1,0,0); child rotated 90° about Z and translated by (0,2,0).
std::vector<Node> TwoNodes() {
  std::vector<Node> n(2);
  n[0].translation = {1, 0, 0};
  n[0].children = {1};
  n[1].translation = {0, 2, 0};
  n[1].rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  return n;
}

Eigen::Vector3d Apply(const Eigen::Matrix4d& m, const Eigen::Vector3d& p) {
  return m.topLeftCorner<3, 3>() * p + m.topRightCorner<3, 1>();
}

TEST(PoseNodes, GlobalIsParentTimesLocal) {
  const std::vector<Node> nodes = TwoNodes();
  const auto parents = NodeParents(nodes, "doc");
  ASSERT_TRUE(parents.ok());
  EXPECT_EQ((*parents)[1], 0);
  const NodePose pose = PoseNodes(nodes, *parents, nullptr, 0.0);
  // (1,0,0) in the child's frame: rotated to (0,1,0), then + (0,2,0) + (1,0,0).
  EXPECT_TRUE(Apply(pose.global[1], {1, 0, 0}).isApprox(Eigen::Vector3d(1, 3, 0), 1e-12));
}

TEST(PoseNodes, AnimationReplacesTheChannelsPath) {
  const std::vector<Node> nodes = TwoNodes();
  Animation a;
  a.samplers.push_back({{0, 2}, {0, 0, 0, 0, 4, 0}, Interpolation::kLinear, 3});
  a.channels.push_back({0, 0, Path::kTranslation});
  ASSERT_TRUE(ValidateAnimation(a, 2, "animations[0]").ok());
  const NodePose pose = PoseNodes(nodes, *NodeParents(nodes, "doc"), &a, 1.0);
  EXPECT_TRUE(Apply(pose.global[0], Eigen::Vector3d::Zero()).isApprox(Eigen::Vector3d(0, 2, 0)));
  EXPECT_TRUE(Apply(pose.global[1], {1, 0, 0}).isApprox(Eigen::Vector3d(0, 5, 0), 1e-12));
}

TEST(PoseNodes, RejectsCyclesAndSharedChildren) {
  std::vector<Node> cycle(3);
  cycle[0].children = {1};
  cycle[1].children = {2};
  cycle[2].children = {0};
  const auto r = NodeParents(cycle, "walk.glb");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("cycle"), std::string::npos) << r.status().message();
  std::vector<Node> shared(3);
  shared[0].children = {2};
  shared[1].children = {2};
  EXPECT_FALSE(NodeParents(shared, "x").ok());
  std::vector<Node> self(1);
  self[0].children = {0};
  EXPECT_FALSE(NodeParents(self, "x").ok());
}

TEST(PoseVertices, BindPoseGivesTheRestMesh) {
  const std::vector<Node> nodes = TwoNodes();
  const auto parents = *NodeParents(nodes, "doc");
  const NodePose rest = PoseNodes(nodes, parents, nullptr, 0.0);
  Skin skin;
  skin.joints = {0, 1};
  skin.inverse_bind = {rest.global[0].inverse(), rest.global[1].inverse()};
  SkinInfluences inf;
  inf.per_vertex = 2;
  inf.joints = {0, 1, 0, 1};
  inf.weights = {0.3f, 0.7f, 1.0f, 0.0f};
  const std::vector<Eigen::Vector3f> p = {{0.5f, 1, 2}, {-1, 0, 3}};
  const std::vector<Eigen::Vector3f> n = {{0, 0, 1}, {1, 0, 0}};
  const auto jm = JointMatrices(skin, rest);
  const PosedVertices out = PoseVertices(p, n, {}, {}, &inf, &jm, Eigen::Matrix4d::Identity());
  for (size_t v = 0; v < p.size(); ++v) {
    EXPECT_TRUE(out.positions[v].isApprox(p[v], 1e-5f)) << v;
    EXPECT_TRUE(out.normals[v].isApprox(n[v], 1e-5f)) << v;
  }
}

TEST(PoseVertices, LinearBlendOfTwoJoints) {
  // Joint 0 still, joint 1 rotated 90° about Z around the origin; IBMs identity.
  std::vector<Node> nodes(2);
  nodes[1].rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const NodePose pose = PoseNodes(nodes, *NodeParents(nodes, "doc"), nullptr, 0.0);
  Skin skin;
  skin.joints = {0, 1};
  SkinInfluences inf{2, {0, 1}, {0.5f, 0.5f}};
  const auto jm = JointMatrices(skin, pose);
  const PosedVertices out =
      PoseVertices({{2, 0, 0}}, {{1, 0, 0}}, {}, {}, &inf, &jm, Eigen::Matrix4d::Identity());
  // ½(2,0,0) + ½(0,2,0).
  EXPECT_TRUE(out.positions[0].isApprox(Eigen::Vector3f(1, 1, 0), 1e-6f));
  // Blended matrix [[½,−½],[½,½]]: its inverse transpose maps (1,0) to (1,1)/√2 after norm.
  EXPECT_NEAR(out.normals[0].x(), std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(out.normals[0].y(), std::sqrt(0.5f), 1e-6f);
}

TEST(PoseVertices, MorphThenNodeMatrixAndMirroredNormals) {
  MorphTargets m;
  m.position = {{{0, 1, 0}}, {{0, 0, 2}}};
  m.normal = {{}, {}};
  Eigen::Matrix4d mirror = Eigen::Matrix4d::Identity();
  mirror(0, 0) = -1;  // mirrors x: det < 0
  const PosedVertices out = PoseVertices({{1, 0, 0}}, {{1, 0, 0}}, m, {0.5, 0.25}, nullptr,
                                         nullptr, mirror);
  EXPECT_TRUE(out.positions[0].isApprox(Eigen::Vector3f(-1, 0.5f, 0.5f), 1e-6f));
  // An outward +x normal at x=1 becomes outward −x at x=−1.
  EXPECT_TRUE(out.normals[0].isApprox(Eigen::Vector3f(-1, 0, 0), 1e-6f));
}

TEST(PoseVertices, NormalizesWeightsAndRejectsBadOnes) {
  SkinInfluences inf{2, {0, 1, 0, 1}, {0.5f, 0.6f, 1.0f, 0.0f}};
  const auto r = NormalizeInfluences(&inf, 2, 2, "skin");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r, 1);
  EXPECT_NEAR(inf.weights[0] + inf.weights[1], 1.0f, 1e-6f);
  SkinInfluences zero{1, {0}, {0.0f}};
  EXPECT_FALSE(NormalizeInfluences(&zero, 1, 1, "skin").ok());
  SkinInfluences out_of_range{1, {3}, {1.0f}};
  EXPECT_FALSE(NormalizeInfluences(&out_of_range, 2, 1, "skin").ok());
  SkinInfluences wrong_size{2, {0}, {1.0f}};
  EXPECT_FALSE(NormalizeInfluences(&wrong_size, 2, 1, "skin").ok());
}

}  // namespace
}  // namespace st::anim
