#pragma once
// The glTF stage's manual, part 7: a document's posing data for the GPU (issue 22;
// docs/animation.md "GPU posing"). BuildSceneSkinning flattens every analysed primitive of
// the scene mesh (BuildSceneMesh's vertices, in its order) into anim::SceneSkinning once;
// SceneSkinningPose fills its matrix and weight slots at an animation time. Both take each
// primitive's inputs from PrimitivePoseInputs, the rule BuildPosedSceneMesh (the CPU
// reference, pose_gltf_scene.h) poses with: the GPU and the CPU pose the same thing.

#include "anim/pose_nodes.h"
#include "anim/scene_skinning.h"
#include "core/status.h"
#include "gltf/gltf_asset.h"
#include "gltf/gltf_scene_mesh.h"

namespace st {

// What posing one scene primitive range needs in `pose`: the morph weights (the node's
// animated ones, else the mesh's defaults; may be shorter than the target count: missing
// ones are 0), and either the skin's joint matrices (skinned: the instancing node has a skin
// and the primitive JOINTS_n/WEIGHTS_n) or the node's global matrix.
struct PrimitivePoseInputs {
  const GltfPrimitive* primitive = nullptr;
  std::vector<double> weights;
  bool skinned = false;
  std::vector<Eigen::Matrix4d> joints;  // skinned
  Eigen::Matrix4d node_global = Eigen::Matrix4d::Identity();
};
PrimitivePoseInputs PoseInputsOf(const GltfAsset& asset, const anim::NodePose& pose,
                                 const ScenePrimitiveRange& range);

struct GltfSceneSkinning {
  anim::SceneSkinning data;
  std::vector<ScenePrimitiveRange> ranges;  // the scene mesh's, for SceneSkinningPose
};

// Code::kInvalidInput as BuildSceneMesh. Without NORMAL on every analysed primitive the
// posed normals are recomputed (area-weighted, SceneSkinning::recompute_normals), as the CPU
// pose does.
Result<GltfSceneSkinning> BuildSceneSkinning(const GltfAsset& asset, const ReadOptions& limits = {});

// Precondition: 0 <= animation < asset.animations.size(); `skinning` built from `asset`.
anim::SkinningPose SceneSkinningPose(const GltfAsset& asset, const GltfSceneSkinning& skinning,
                                     int animation, double time);

}  // namespace st
