#pragma once
// The stereo-matcher depth model of a keyframe's shading (issue 23; lib/depth/stereo_matcher.h):
// the left- and right-eye G-buffers of the keyframe's off-axis rig, toon-shaded without lines
// by the one toon model (lib/toon/toon_evaluator.h: the rule of toon_rule.h, bright where
// L·N + a·O > t, and the ToonParams colours the baked file and the GL renderer use), matched by
// OpenCV's semi-global matcher and scored against the rig's true disparity. The pipeline's
// depth stage reports it (`depth_matcher*`, interfaces.md) and the depth objective's
// acceptance rule may read it (light/optimize_light_depth.h).
//
// The eyes' G-buffers do not depend on the light: render them once per keyframe and measure
// any number of shadings on them (in parallel over the shadings). Deterministic for any
// thread count (stereo_matcher.h).

#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/status.h"
#include "depth/stereo_matcher.h"
#include "gbuffer/gbuffer.h"
#include "gbuffer/render_gbuffer.h"
#include "mesh/mesh.h"
#include "toon/toon_params.h"
#include "view/camera.h"

namespace st {

struct StereoGBuffers {
  StereoRig rig;
  GBuffer left, right;
};

// Renders both eyes at width × height with `renderer` (reusing `out`'s storage).
Status RenderStereoGBuffers(GBufferRenderer& renderer, const StereoRig& rig, int width, int height,
                            StereoGBuffers* out);

// One shading to measure: a light, optional per-vertex offsets (a = 1 scale) × aggressiveness.
struct MatcherShading {
  Eigen::Vector3d light = Eigen::Vector3d::Zero();
  std::span<const double> offsets;
  double aggressiveness = 0;
};

// Scores of each shading, in order. `toon`: the toon threshold and colours (the pipeline's
// one ToonParams).
std::vector<StereoMatchScore> MeasureMatcher(const StereoGBuffers& eyes, const Mesh& mesh,
                                             std::span<const MatcherShading> shadings,
                                             const ToonParams& toon,
                                             const StereoMatcherOptions& options = {});

}  // namespace st
