// The stereo-matcher model of a toon shading on a keyframe's eye evaluators (issue 23). See
// match_toon_stereo.h.
#include "light/match_toon_stereo.h"

namespace st {

ToonEvaluator EyeToonEvaluator(const Mesh& mesh, const GBuffer& g, const ToonParams& toon,
                               const AlbedoImage* albedo) {
  Segmentation none;
  none.width = g.width;
  none.height = g.height;
  none.label.assign(g.pixel_count(), -1);
  return ToonEvaluator(mesh, g, none, toon, albedo);
}

StereoEyes SubsampleEyes(const StereoEyes& eyes, int stride) {
  if (stride <= 1) return eyes;
  StereoEyes out;
  out.rig = eyes.rig;
  out.left = std::make_shared<const ToonEvaluator>(eyes.left->Subsampled(stride));
  out.right = std::make_shared<const ToonEvaluator>(eyes.right->Subsampled(stride));
  return out;
}

std::vector<StereoMatchScore> MatchToonStereo(const StereoEyes& eyes,
                                              std::span<const MatcherShading> shadings,
                                              const StereoMatcherOptions& options) {
  const ToonEvaluator& left = *eyes.left;
  const ToonEvaluator& right = *eyes.right;
  std::vector<Image8> images;
  images.reserve(2 * shadings.size());
  for (const MatcherShading& s : shadings) {
    const double a = s.offsets.empty() ? 0.0 : s.aggressiveness;
    images.push_back(left.ToonImage(left.Shade(s.light, s.offsets, a)));
    images.push_back(right.ToonImage(right.Shade(s.light, s.offsets, a)));
  }
  std::vector<StereoPair> pairs;
  pairs.reserve(shadings.size());
  for (std::size_t k = 0; k < shadings.size(); ++k)
    pairs.push_back({&images[2 * k], &images[2 * k + 1], left.depth(), right.depth()});
  return MatchStereoBatch(pairs, eyes.rig, options);
}

}  // namespace st
