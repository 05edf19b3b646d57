#include "anim/pose_nodes.h"

#include <cassert>

#include "anim/sample_animation.h"

namespace st::anim {
namespace {

Eigen::Matrix4d Compose(const Eigen::Vector3d& t, const Eigen::Quaterniond& r,
                        const Eigen::Vector3d& s) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = r.normalized().toRotationMatrix() * s.asDiagonal();
  m.topRightCorner<3, 1>() = t;
  return m;
}

// The node's TRS and weights after the animation's channels at t.
struct AnimatedNode {
  Eigen::Vector3d t;
  Eigen::Quaterniond r;
  Eigen::Vector3d s;
  std::vector<double> weights;
};

std::vector<AnimatedNode> ApplyChannels(const std::vector<Node>& nodes,
                                        const Animation* animation, double time) {
  std::vector<AnimatedNode> out(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    out[i] = {nodes[i].translation, nodes[i].rotation, nodes[i].scale, nodes[i].weights};
  }
  if (animation == nullptr) return out;
  for (const Channel& c : animation->channels) {
    const Sampler& s = animation->samplers[static_cast<size_t>(c.sampler)];
    AnimatedNode& n = out[static_cast<size_t>(c.node)];
    const std::vector<double> v = SampleAt(s, c.path, time);
    switch (c.path) {
      case Path::kTranslation:
        n.t = Eigen::Vector3d(v[0], v[1], v[2]);
        break;
      case Path::kRotation:
        n.r = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
        break;
      case Path::kScale:
        n.s = Eigen::Vector3d(v[0], v[1], v[2]);
        break;
      case Path::kWeights:
        n.weights = v;
        break;
    }
  }
  return out;
}

}  // namespace

Eigen::Matrix4d LocalMatrix(const Node& node) {
  if (node.matrix) return *node.matrix;
  return Compose(node.translation, node.rotation, node.scale);
}

Result<std::vector<int>> NodeParents(const std::vector<Node>& nodes, const std::string& where) {
  const int n = static_cast<int>(nodes.size());
  std::vector<int> parent(nodes.size(), -1);
  for (int i = 0; i < n; ++i) {
    for (int c : nodes[static_cast<size_t>(i)].children) {
      const std::string at = where + ": nodes[" + std::to_string(i) + "].children";
      if (c < 0 || c >= n) {
        return InvalidInput(at + " names node " + std::to_string(c) + ", which does not exist");
      }
      if (c == i) return InvalidInput(at + " contains the node itself (a cycle)");
      if (parent[static_cast<size_t>(c)] != -1) {
        return InvalidInput(at + " names node " + std::to_string(c) + ", already a child of node " +
                            std::to_string(parent[static_cast<size_t>(c)]) +
                            " (a node has at most one parent)");
      }
      parent[static_cast<size_t>(c)] = i;
    }
  }
  // With single parents, a cycle is a chain that never reaches a root.
  for (int i = 0; i < n; ++i) {
    int p = parent[static_cast<size_t>(i)];
    for (int steps = 0; p != -1; ++steps) {
      if (steps > n || p == i) {
        return InvalidInput(where + ": node " + std::to_string(i) +
                            " is its own ancestor (the node hierarchy has a cycle); a glTF node "
                            "hierarchy must be a forest");
      }
      p = parent[static_cast<size_t>(p)];
    }
  }
  return parent;
}

NodePose PoseNodes(const std::vector<Node>& nodes, const std::vector<int>& parents,
                   const Animation* animation, double t) {
  assert(parents.size() == nodes.size());
  const std::vector<AnimatedNode> animated = ApplyChannels(nodes, animation, t);
  NodePose pose;
  pose.local.resize(nodes.size());
  pose.global.resize(nodes.size());
  pose.weights.resize(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    const AnimatedNode& a = animated[i];
    pose.local[i] = nodes[i].matrix ? *nodes[i].matrix : Compose(a.t, a.r, a.s);
    pose.weights[i] = a.weights;
  }
  // Globals in an order where every parent comes first (depth by walking up; n is small).
  std::vector<char> done(nodes.size(), 0);
  for (size_t i = 0; i < nodes.size(); ++i) {
    std::vector<size_t> chain;
    for (int p = static_cast<int>(i); p != -1 && !done[static_cast<size_t>(p)];
         p = parents[static_cast<size_t>(p)]) {
      chain.push_back(static_cast<size_t>(p));
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const int p = parents[*it];
      pose.global[*it] = p == -1 ? pose.local[*it] : pose.global[static_cast<size_t>(p)] * pose.local[*it];
      done[*it] = 1;
    }
  }
  return pose;
}

std::vector<Eigen::Matrix4d> JointMatrices(const Skin& skin, const NodePose& pose) {
  std::vector<Eigen::Matrix4d> m(skin.joints.size());
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const Eigen::Matrix4d ibm =
        j < skin.inverse_bind.size() ? skin.inverse_bind[j] : Eigen::Matrix4d::Identity();
    m[j] = pose.global[static_cast<size_t>(skin.joints[j])] * ibm;
  }
  return m;
}

}  // namespace st::anim
