#pragma once
// Plain data of glTF 2.0 animation, node hierarchy, skins and morph targets (glTF 2.0 §3.7
// "Concepts: Animations", §3.7.3 skins, §3.7.2.2 morph targets), independent of any glTF
// parser: a reader fills these structs, lib/anim poses them.
//
// Conventions, as in glTF: right-handed, metres (whatever the asset uses), column vectors,
// quaternions (x, y, z, w) stored here as Eigen::Quaterniond; a node's local transform is
// T · R · S unless it gives a matrix; a node's global transform is parent_global · local.
// Times are seconds of the animation clock, ≥ 0, strictly increasing per sampler.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace st::anim {

enum class Interpolation { kLinear, kStep, kCubicSpline };
enum class Path { kTranslation, kRotation, kScale, kWeights };

// One sampler: `times` (n keys) and `values`, `width` floats per key (3 translation/scale,
// 4 rotation as x,y,z,w, the morph-target count for weights). CUBICSPLINE stores three
// elements per key — in-tangent a_k, value v_k, out-tangent b_k — so values has 3·n·width
// floats; the others n·width.
struct Sampler {
  std::vector<float> times;
  std::vector<float> values;
  Interpolation interpolation = Interpolation::kLinear;
  int width = 3;
};

struct Channel {
  int sampler = 0;
  int node = 0;
  Path path = Path::kTranslation;
};

struct Animation {
  std::string name;
  std::vector<Sampler> samplers;
  std::vector<Channel> channels;
};

// A scene node. `matrix` set means the node is not animatable by TRS (the spec forbids
// animating such nodes; PoseNodes ignores TRS channels on them).
struct Node {
  std::string name;
  std::vector<int> children;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  std::optional<Eigen::Matrix4d> matrix;
  std::vector<double> weights;  // morph weights of the node's mesh instance (may be empty)
  int mesh = -1;
  int skin = -1;
};

struct Skin {
  std::vector<int> joints;                     // node indices
  std::vector<Eigen::Matrix4d> inverse_bind;   // one per joint (identity when absent)
};

// Morph targets of one primitive: per target, per vertex deltas (empty = target has none).
struct MorphTargets {
  std::vector<std::vector<Eigen::Vector3f>> position;
  std::vector<std::vector<Eigen::Vector3f>> normal;
};

// Skin influences of one primitive, all JOINTS_n/WEIGHTS_n sets flattened: vertex v has
// `per_vertex` (joint, weight) pairs at [v·per_vertex, (v+1)·per_vertex).
struct SkinInfluences {
  int per_vertex = 0;
  std::vector<int> joints;  // index into Skin::joints
  std::vector<float> weights;
};

}  // namespace st::anim
