// Stereo-matcher model of a keyframe's shading (issue 23). See measure_matcher.h.
#include "pipeline/measure_matcher.h"

#include "depth/toon_image.h"

namespace st {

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
                                             double threshold,
                                             const StereoMatcherOptions& options) {
  std::vector<Image8> images;
  images.reserve(2 * shadings.size());
  for (const MatcherShading& s : shadings) {
    ToonImageOptions to;
    to.threshold = threshold;
    to.aggressiveness = s.offsets.empty() ? 0.0 : s.aggressiveness;
    images.push_back(RenderToonImage(eyes.left, mesh, s.light, s.offsets, to));
    images.push_back(RenderToonImage(eyes.right, mesh, s.light, s.offsets, to));
  }
  std::vector<StereoPair> pairs;
  for (std::size_t k = 0; k < shadings.size(); ++k)
    pairs.push_back({&images[2 * k], &images[2 * k + 1], eyes.left.depth, eyes.right.depth});
  return MatchStereoBatch(pairs, eyes.rig, options);
}

}  // namespace st
