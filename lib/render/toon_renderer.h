#pragma once
// The reference renderer's GL part: draws a baked asset toon-shaded, with its lines, for
// one eye (thesis §3.1 off-axis stereo, §3.3 toon shading, §4.2 thick lines with a depth
// offset, §4.3 offsets × aggressiveness). Headless OSMesa (lib/gl). The only GL on the
// consumer side; everything it is told comes in a FrameState (frame_state.h) and an EyeView
// (lib/view), so interpolation, stereo and verification stay GL-free.
//
// One sample per pixel (no anti-aliasing) by default: the analysis needs exact feature
// pixels; `msaa` is for presentation renders only.
// Lines: the baked strokes, contours and borders of the frame, or (`runtime_lines`) apparent
// ridges and contours computed on the GPU for the frame's view from the baked curvature
// attributes and the frame's (interpolated) per-vertex ridge threshold, plus the baked
// borders (shaders/ridges.*, runtime_lines.h, docs/rendering.md "Runtime apparent ridges").
// Output: RGB image (row 0 = top), linear view-space depth per pixel (0 = background), and
// a mask of line pixels. Byte-identical across runs and llvmpipe thread counts.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "anim/scene_skinning.h"
#include "bake/baked_asset.h"
#include "core/status.h"
#include "image/image.h"
#include "lines/line_style.h"
#include "render/frame_state.h"
#include "toon/surface_albedo.h"
#include "view/camera.h"

namespace st {

struct RenderOptions {
  int width = 1024;
  int height = 1024;
  bool lines = true;           // draw strokes, contours and borders of the frame
  bool offsets = true;         // apply the shading offsets (× aggressiveness)
  double aggressiveness = -1;  // < 0: the frame's (baked) default
  // Line width, colour and depth bias: lines/line_style.h, the one copy the CPU line drawer
  // of the matcher's eye images (lines/draw_lines.h) uses too.
  double line_width_px = kLineWidthPx;
  Eigen::Vector3d line_color = LineColor();
  Eigen::Vector3d background = Eigen::Vector3d::Ones();
  // Depth bias of lines, in NDC z: pulls them toward the eye so the surface they lie on
  // does not hide them (thesis §4.2).
  double line_depth_bias = kLineDepthBias;
  // With `lines`: ridges and contours computed for this frame's view instead of the baked
  // strokes and contours (the path a game runtime uses between keyframes). The view point
  // is the frame's CENTER eye for both eyes, as in the bake, so both eyes draw the same 3D
  // lines. Needs the baked curvature attributes (HasRuntimeCurvature).
  bool runtime_lines = false;
  // rtsc threshold (unitless) for frames without a baked per-vertex threshold; divided by
  // the squared feature size (UniformRidgeT).
  double runtime_uniform_threshold = 0.1;
  // Samples per pixel for presentation images; <= 1: none (the analysis default). With
  // MSAA, edge pixels blend with the background, `object` marks partly covered pixels,
  // `depth` is the sample average and `lines` where the line pass changed the colour.
  int msaa = 0;
};

struct RenderedEye {
  Image8 image;                      // RGB
  std::vector<float> depth;          // linear depth, 0 = background
  std::vector<std::uint8_t> lines;   // 1 where a line was drawn
  std::vector<std::uint8_t> object;  // 1 where the mesh covers the pixel (before lines)
};

class ToonRenderer {
 public:
  // Creates a context, compiles the programs, uploads positions, normals and indices.
  // Code::kProcessing when GL fails. `albedo` (issue 21; surface_albedo.h), when given and not
  // empty: per triangle of `asset`; the toon pass then shows tone × albedo. Its corner values
  // are uploaded per vertex of the asset (an enriched glTF has one vertex record per
  // position-and-uv, so the corners of a vertex agree); its textures bilinear, no mipmaps.
  static Result<std::unique_ptr<ToonRenderer>> Create(const BakedAsset& asset,
                                                      const SurfaceAlbedo* albedo = nullptr);
  ~ToonRenderer();

  // GPU posing (issue 22, gpu_skinning.h, docs/animation.md "GPU posing"): uploads the
  // scene's posing data (its vertices in the asset's order; Code::kInvalidInput when the
  // count differs). SetPose(&pose) then poses the surface of the following Render calls on
  // the GPU (toon pass and runtime lines; baked lines are their keyframe's polylines),
  // SetPose(nullptr) returns to the asset's own positions. Both return the bounds of the
  // surface drawn (FrameRig's near/far).
  Status EnableGpuPose(const anim::SceneSkinning& skinning);
  Result<Bounds> SetPose(const anim::SkinningPose* pose);

  // Renders `frame` seen from `eye`. `light` overrides frame.light.
  Result<RenderedEye> Render(const FrameState& frame, const EyeView& eye,
                             const Eigen::Vector3d& light, const RenderOptions& options);

 private:
  ToonRenderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The stereo rig of a frame: the center camera from frame.camera (near/far from `bounds`),
// ipd and convergence from the frame unless overridden (> 0).
StereoRig FrameRig(const FrameState& frame, const Bounds& bounds, double ipd_override = -1,
                   double convergence_override = -1);

// Bounds of the asset's positions.
Bounds AssetBounds(const BakedAsset& asset);

// Red from the left eye, green and blue from the right (thesis §4.5.2: left × (1,0,0),
// right × (0,1,1)). Both images RGB of the same size.
Image8 ComposeAnaglyph(const Image8& left, const Image8& right);
// Left image on the left.
Image8 ComposeSideBySide(const Image8& left, const Image8& right);

}  // namespace st
