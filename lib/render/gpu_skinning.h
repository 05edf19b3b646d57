#pragma once
// GPU posing for the reference renderer (issue 22, docs/animation.md "GPU posing"): uploads
// a scene's anim::SceneSkinning once (per-vertex primitive-space positions and normals,
// influence and morph ranges as vertex attributes; influences and morph deltas as shader
// storage buffers) and poses it per frame with shaders/skin.vert under transform feedback:
// the frame's matrices (world, with −origin folded in, so outputs are relative to the
// renderer's origin) and morph weights go into storage buffers, the posed position and normal
// of every vertex into `out_vbo` (6 floats per vertex, the toon pass's layout); without
// document normals a second pass (shaders/skin_normals.vert) gives area-weighted ones. The CPU pose
// (anim::PoseVertices through gltf/pose_gltf_scene.h) is the reference; tests/anim holds the
// two renders equal. Needs the GL context it was created in to be current.

#include <Eigen/Core>
#include <memory>

#include "anim/scene_skinning.h"
#include "core/status.h"
#include "gl/gl.h"
#include "mesh/mesh.h"

namespace st {

class GpuSkinning {
 public:
  static Result<std::unique_ptr<GpuSkinning>> Create(const anim::SceneSkinning& skinning);
  ~GpuSkinning();
  std::size_t vertex_count() const { return vertex_count_; }

  // Poses into `out_vbo` (at least vertex_count · 6 floats). Returns the posed positions'
  // bounds in world space (read back: near/far of the frame come from them, as from the
  // CPU pose's AssetBounds). Code::kInvalidInput when the pose's slot counts do not match.
  Result<Bounds> Run(const anim::SkinningPose& pose, const Eigen::Vector3d& origin,
                     GLuint out_vbo);

 private:
  GpuSkinning() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t vertex_count_ = 0;
};

}  // namespace st
