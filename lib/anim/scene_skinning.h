#pragma once
// A scene mesh's posing data in the flat form a GPU consumes (issue 22, docs/animation.md
// "GPU posing"): the same rule as PoseVertices (pose_vertices.h) — morph deltas first, then
// a blend of world matrices Σ_i w_i · M_i applied to the morphed point, normals by
// skinNormal (the cofactor rule, det·A^{-T}, sign of det kept), renormalised — with every
// primitive of the scene in one list:
// - a skinned primitive's vertex blends its skin's joint matrices (JointMatrices) with its
//   weights; an unskinned primitive's vertex "blends" one matrix, its node's global, with
//   weight 1 — so one code path poses both;
// - matrix and morph-weight *slots*: each scene primitive range owns a run of matrix slots
//   (its skin's joints, or one for the node) and of weight slots (its mesh's targets), filled
//   per frame in a SkinningPose.
// Plain data, no GL and no glTF: lib/gltf/scene_skinning.h fills it from a document,
// lib/render/gpu_skinning.h uploads and runs it (shaders/skin.vert).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace st::anim {

struct SceneSkinning {
  // Per scene vertex, in its primitive's own space (before morphs and skinning).
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  // Vertex v blends matrix slots influence_matrix[i] with influence_weight[i] for i in
  // [influence_first[v], influence_first[v + 1]) (vertex count + 1 entries). Weights sum to 1.
  std::vector<std::uint32_t> influence_first;
  std::vector<std::int32_t> influence_matrix;
  std::vector<float> influence_weight;
  // Vertex v has morph_count[v] targets: deltas morph_position/morph_normal[morph_first[v] + k]
  // with the weight of slot morph_weight_first[v] + k (k < morph_count[v]).
  std::vector<std::uint32_t> morph_first, morph_count, morph_weight_first;
  std::vector<Eigen::Vector3f> morph_position, morph_normal;
  int matrix_slots = 0;
  int weight_slots = 0;
  // No normals to pose (the scene lacks NORMAL): the posed normals are area-weighted over
  // these triangles (scene vertex indices), as the CPU pose recomputes them; `normals` zero.
  bool recompute_normals = false;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::size_t vertex_count() const { return positions.size(); }
};

// One frame: the world matrix of every matrix slot and the weight of every weight slot.
struct SkinningPose {
  std::vector<Eigen::Matrix4d> matrices;
  std::vector<double> morph_weights;
};

}  // namespace st::anim
