#pragma once
// The glTF stage's manual, part 6: the scene mesh at an animation time (issue 22;
// docs/animation.md). Same vertices, triangles and ranges as BuildSceneMesh
// (gltf_scene_mesh.h) — so results computed on a pose belong to the rest vertices ("they
// ride on the skin") — with every analysed primitive posed by lib/anim at `time` of
// `animation` (glTF 2.0 §3.7.2.2, §3.7.3):
// - node TRS channels and animated morph weights at `time` (anim::PoseNodes; t outside the
//   clip is clamped to its first/last key by the samplers);
// - morph deltas with the node's (animated) weights, else the mesh's default weights;
// - skinned primitives (the instancing node has a skin and the primitive JOINTS_0/WEIGHTS_0):
//   linear-blend skinning in world space with the skin's joint matrices (the node's own
//   transform is ignored, as the spec says); other primitives: the node's posed global matrix;
// - normals (when the rest scene mesh has them) by the inverse transpose, renormalised.
// The triangles keep the rest pose's winding (a mirroring rest transform flips them in
// BuildSceneMesh; posing never changes the topology). Positions are float-rounded by
// anim::PoseVertices. Deterministic for any thread count.

#include "core/status.h"
#include "gltf/gltf_asset.h"
#include "gltf/gltf_scene_mesh.h"

namespace st {

// Precondition: 0 <= animation < asset.animations.size().
Result<SceneMesh> BuildPosedSceneMesh(const GltfAsset& asset, int animation, double time,
                                      const ReadOptions& limits = {});

}  // namespace st
