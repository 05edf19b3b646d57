#pragma once
// The glTF stage's manual, part 5: animations, skins and morph targets as lib/anim's plain
// records (issue 22; docs/animation.md). Called by the reader (read_gltf.h) after the
// geometry is decoded; every accessor goes through DecodeGltfAccessor (counts checked
// against the bytes before anything is allocated).
//
// - animations[i] → anim::Animation (name, samplers with their input times and output values
//   as floats, normalized integer outputs mapped as the spec says; channels without a
//   target node are skipped, as glTF 2.0 §3.11 allows). The width of a `weights` sampler is
//   the morph-target count of the target node's mesh. Every animation is validated
//   (anim::ValidateAnimation): key times, value counts, node indices;
// - skins[i] → anim::Skin (joints, inverseBindMatrices as column-major MAT4, identity when
//   absent); joint and skeleton indices must exist;
// - per analysed primitive: JOINTS_n/WEIGHTS_n (n = 0, 1, ... flattened in set order) as
//   anim::SkinInfluences, checked and normalised against the skin of every node that
//   instances the mesh (anim::NormalizeInfluences; vertices off by more than 1e-3 give a
//   note); morph targets' POSITION/NORMAL deltas as anim::MorphTargets; the mesh's default
//   morph weights.
// Every problem: Code::kInvalidInput naming the file and element (exit 2).

#include <string>

#include "core/status.h"
#include "gltf/gltf_asset.h"
#include "mesh/read_mesh.h"

namespace st {

// Fills asset->animations, skins, mesh_weights, each analysed primitive's influences and
// morph, and adds notes (weights normalised) to asset->notes. Needs asset->model, meshes
// and nodes filled.
Status ReadGltfAnimation(const st_tinygltf::Model& model, GltfAsset* asset,
                         const ReadOptions& limits);

// The index of the animation a keyframe names (views file "animation": name or index,
// docs/views.md). `where` names the keyframe ("v.json: keyframes[2].animation").
// Code::kInvalidInput naming the missing animation and listing the asset's.
Result<int> ResolveAnimation(const GltfAsset& asset, const std::string& name, int index,
                             const std::string& where);

}  // namespace st
