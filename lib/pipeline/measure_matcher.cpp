// Stereo-matcher model of a keyframe's shading (issue 23). See measure_matcher.h.
#include "pipeline/measure_matcher.h"

#include "toon/toon_evaluator.h"

namespace st {
namespace {

// An eye's evaluator: its toon images only, so no segments (every sample unlabeled).
ToonEvaluator EyeEvaluator(const Mesh& mesh, const GBuffer& g, const ToonParams& toon) {
  Segmentation none;
  none.width = g.width;
  none.height = g.height;
  none.label.assign(g.pixel_count(), -1);
  return ToonEvaluator(mesh, g, none, toon);
}

}  // namespace

Status RenderStereoGBuffers(GBufferRenderer& renderer, const StereoRig& rig, int width, int height,
                            StereoGBuffers* out) {
  out->rig = rig;
  const double aspect = static_cast<double>(width) / height;
  if (Status s = renderer.Render(rig.View(Eye::kLeft, aspect), width, height, &out->left); !s.ok())
    return s;
  return renderer.Render(rig.View(Eye::kRight, aspect), width, height, &out->right);
}

std::vector<StereoMatchScore> MeasureMatcher(const StereoGBuffers& eyes, const Mesh& mesh,
                                             std::span<const MatcherShading> shadings,
                                             const ToonParams& toon,
                                             const StereoMatcherOptions& options) {
  const ToonEvaluator left = EyeEvaluator(mesh, eyes.left, toon);
  const ToonEvaluator right = EyeEvaluator(mesh, eyes.right, toon);
  std::vector<Image8> images;
  images.reserve(2 * shadings.size());
  for (const MatcherShading& s : shadings) {
    const double a = s.offsets.empty() ? 0.0 : s.aggressiveness;
    images.push_back(left.ToonImage(left.Shade(s.light, s.offsets, a)));
    images.push_back(right.ToonImage(right.Shade(s.light, s.offsets, a)));
  }
  std::vector<StereoPair> pairs;
  for (std::size_t k = 0; k < shadings.size(); ++k)
    pairs.push_back({&images[2 * k], &images[2 * k + 1], eyes.left.depth, eyes.right.depth});
  return MatchStereoBatch(pairs, eyes.rig, options);
}

}  // namespace st
