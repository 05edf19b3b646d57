#pragma once
// The node hierarchy at one animation time (glTF 2.0 §3.5.2 "Transformations", §3.7.3
// "Skins"): animated local transforms, global transforms, morph weights and skin joint
// matrices. Without an animation the result is the rest pose (the nodes' own TRS/matrix).

#include <vector>

#include "anim/animation.h"
#include "core/status.h"

namespace st::anim {

// The parent of every node (-1 for roots), checked: child indices exist, no node has two
// parents, no cycles (a node among its own ancestors). `where` names the document.
Result<std::vector<int>> NodeParents(const std::vector<Node>& nodes, const std::string& where);

struct NodePose {
  std::vector<Eigen::Matrix4d> local;
  std::vector<Eigen::Matrix4d> global;
  std::vector<std::vector<double>> weights;  // per node: its (animated) morph weights
};

// Poses `nodes` (parents from NodeParents) with `animation` at time t, or the rest pose when
// animation is null. Channels replace the node's T, R, S or weights; TRS channels on nodes
// with a matrix are ignored (the spec forbids them). Precondition: ValidateAnimation passed.
NodePose PoseNodes(const std::vector<Node>& nodes, const std::vector<int>& parents,
                   const Animation* animation, double t);

// World-space joint matrices of `skin` in `pose`: global(joint_j) · inverse_bind_j. A
// skinned vertex in world space is Σ_j w_j · joint_matrix_j · p (the skinned mesh node's own
// transform is ignored, as the spec requires).
std::vector<Eigen::Matrix4d> JointMatrices(const Skin& skin, const NodePose& pose);

// T · R · S of a node's own fields (or its matrix).
Eigen::Matrix4d LocalMatrix(const Node& node);

}  // namespace st::anim
