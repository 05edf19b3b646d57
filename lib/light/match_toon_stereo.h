#pragma once
// The stereo-matcher depth model of a toon shading (issue 23; lib/depth/stereo_matcher.h) on a
// keyframe's two EYE evaluators: the left- and right-eye G-buffers of the keyframe's off-axis
// rig, each turned into a ToonEvaluator (lib/toon/toon_evaluator.h) without segments, so that
// any (light, offsets, aggressiveness) is shaded by the one toon rule, shown in the ToonParams
// colours × the albedo (texture edges included, issue 21) as the baked file and the GL
// renderer show it, without lines, and matched by OpenCV's semi-global matcher against the
// rig's true disparity.
//
// Who uses it: the view stage renders the eyes once per keyframe (GL, lib/pipeline
// render_stereo_eyes.h) and hands this plain record forward; the depth objective's acceptance
// rule (optimize_light_depth.h) and the depth stage's report (`depth_matcher*`) both measure
// their shadings with MatchToonStereo on it, so their numbers agree by construction. The
// eyes do not depend on the light. CPU only (no GL). Deterministic for any thread count
// (stereo_matcher.h; the shadings are matched in parallel, one serial match per thread).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "depth/stereo_matcher.h"
#include "gbuffer/gbuffer.h"
#include "mesh/mesh.h"
#include "toon/albedo_image.h"
#include "toon/toon_evaluator.h"
#include "view/camera.h"

namespace st {

// A keyframe's two eyes at one resolution. Shared pointers: the record is handed forward
// (and subsampled) without copying the evaluators.
struct StereoEyes {
  StereoRig rig;
  std::shared_ptr<const ToonEvaluator> left, right;
  int width() const { return left ? left->width() : 0; }
  int height() const { return left ? left->height() : 0; }
  bool empty() const { return !left || !right; }
};

// An eye's evaluator: its G-buffer with no segment (every sample unlabeled), `albedo` the
// albedo image of that G-buffer or null.
ToonEvaluator EyeToonEvaluator(const Mesh& mesh, const GBuffer& g, const ToonParams& toon,
                               const AlbedoImage* albedo = nullptr);

// Both eyes at every `stride`-th pixel (ToonEvaluator::Subsampled: the same samples as a
// render at width/stride × height/stride up to half a full pixel, identical in both eyes, so
// the disparity of a sample is unchanged in world terms and halves in pixels with the image).
StereoEyes SubsampleEyes(const StereoEyes& eyes, int stride);

// Drawn lines of both eyes (issue 23 "with lines"; masks of lines/draw_lines.h, 1 = a line
// pixel, row 0 at the top, the eyes' size), painted in `color` over each eye's toon image.
// The depths (true disparity, scored pixels) stay the surface's.
struct EyeLineMasks {
  std::vector<std::uint8_t> left, right;
  Eigen::Vector3d color = Eigen::Vector3d::Zero();
};

// One shading to measure: a light, optional per-vertex offsets (a = 1 scale) × aggressiveness,
// and optionally its own drawn lines (the acceptance rule tests each candidate with the lines
// its bake would draw; null: the call's `lines`, if any).
struct MatcherShading {
  Eigen::Vector3d light = Eigen::Vector3d::Zero();
  std::span<const double> offsets;
  double aggressiveness = 0;
  const EyeLineMasks* lines = nullptr;
  // MatchToonStereoGrids only: false when the caller has the full-resolution score already
  // (MatchToonStereo on the same shading): its polyphase grids alone are matched.
  bool full_grid = true;
};

// Whether two shadings give the same eye images: the same light, the same offsets ×
// aggressiveness (or none), the same lines (a shading's own, else `lines`; equal masks).
bool SameToonImages(const MatcherShading& a, const MatcherShading& b,
                    const EyeLineMasks* lines = nullptr);

// Scores of each shading, in order (the stereo matcher on the two eyes' toon images; with
// `lines` or the shading's own lines, on the images with the lines drawn over them; a
// shading's own lines take precedence). Shadings that give the same images (the same light,
// offsets × aggressiveness and lines, e.g. the report's initial and solved light when the
// solver kept the initial one) are shaded and matched once. Precondition: !eyes.empty().
std::vector<StereoMatchScore> MatchToonStereo(const StereoEyes& eyes,
                                              std::span<const MatcherShading> shadings,
                                              const StereoMatcherOptions& options = {},
                                              const EyeLineMasks* lines = nullptr);

// The matcher on several pixel grids of each shading (the acceptance rule's pooled verdict,
// optimize_light_depth.h): the full-resolution eye images, then their stride² polyphase
// components — the images made of every stride-th pixel starting at (px, py), for py, px in
// [0, stride) in row-major order, each width/stride × height/stride — so that every pixel of
// the full image is matched once more at the lower resolution, on `stride²` grids offset by a
// full pixel from each other. Disparities of a component are the full ones / stride (the same
// columns of both eyes are kept). Returns, per shading, 1 + stride² scores (full first);
// stride <= 1: the full score only; a shading with `full_grid` false: its stride² polyphase
// scores only (the full one is not matched). Each shading is shaded once, at full resolution,
// with its own lines (MatcherShading::lines) drawn over it when it has them.
std::vector<std::vector<StereoMatchScore>> MatchToonStereoGrids(
    const StereoEyes& eyes, std::span<const MatcherShading> shadings, int stride,
    const StereoMatcherOptions& options = {});

}  // namespace st
