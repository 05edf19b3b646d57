#pragma once
// One stereo frame of a baked file as the reference renderer shows it (issue 9, issue 22;
// docs/rendering.md, docs/animation.md "Rendering"): the frame's pose (an animated frame is
// posed at its time — on the GPU through the scene's skinning, gltf/scene_skinning.h, or on
// the CPU through gltf/pose_baked_file.h, the reference the analysis posed with), the
// frame's rig (FrameRig, near/far from the posed bounds), the chosen light, both eyes
// rendered by the one toon renderer and composed (anaglyph, side by side) or one eye alone.
// `render` on the command line is this plus its file outputs; other consumers (tests,
// tools) get the same pictures from the same code.
//
// FrameRenderer is a class because its work is reused across frames: one GL renderer for
// the rest asset, the skinning data uploaded to it once, at the first animated frame.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "core/status.h"
#include "gltf/pose_baked_file.h"
#include "gltf/scene_skinning.h"
#include "image/image.h"
#include "render/frame_state.h"
#include "render/toon_renderer.h"

namespace st {

enum class FrameMode { kAnaglyph, kSideBySide, kLeft, kRight };
enum class FrameLight { kBaked, kInitial, kFixed };
enum class FramePose { kGpu, kCpu };

struct FrameSettings {
  RenderOptions render;  // size, lines, offsets, aggressiveness, msaa, width
  FrameMode mode = FrameMode::kAnaglyph;
  FrameLight light = FrameLight::kBaked;  // the frame's optimized light, its start, or fixed
  Eigen::Vector3d fixed_light = Eigen::Vector3d::Zero();  // world units (kFixed)
  double ipd = -1, convergence = -1;                      // > 0 overrides the frame's
  FramePose pose = FramePose::kGpu;                       // animated frames only
};

struct RenderedFrame {
  Image8 image;
  // The left eye's linear depth (the right eye's in kRight), row-major, background 0 —
  // what `render --depth-out` writes.
  std::vector<float> depth;
};

class FrameRenderer {
 public:
  // Errors: the toon renderer's (GL). `bake` must outlive the FrameRenderer.
  static Result<std::unique_ptr<FrameRenderer>> Create(const AnimatedBake& bake,
                                                       const FrameSettings& settings);
  // The frame `f` of the bake (FrameAtKeyframe / FrameAtTime). Errors: posing (a bad
  // skin or morph in the document: Code::kInvalidInput) and GL (Code::kProcessing).
  Result<RenderedFrame> Render(const FrameState& f);

 private:
  FrameRenderer(const AnimatedBake& bake, const FrameSettings& settings);
  Result<Bounds> PoseOnGpu(const FrameState& f);
  Result<Bounds> Pose(const FrameState& f, std::unique_ptr<ToonRenderer>* cpu_posed);
  Eigen::Vector3d Light(const FrameState& f) const;

  const AnimatedBake& bake_;
  FrameSettings s_;
  std::unique_ptr<ToonRenderer> renderer_;  // the rest asset (and its GPU poses)
  Bounds rest_bounds_;
  std::optional<GltfSceneSkinning> skinning_;  // uploaded at the first GPU-posed frame
  bool gpu_posed_ = false;                     // renderer_ currently draws a GPU pose
};

// The times of an N-frame sequence over the keyframe range: N evenly spaced from the first
// keyframe's time to the last's (N = 1: the first).
std::vector<double> SequenceTimes(const BakedAsset& asset, int frames);

}  // namespace st
