// The stereo-matcher model of a toon shading on a keyframe's eye evaluators (issue 23). See
// match_toon_stereo.h.
#include "light/match_toon_stereo.h"

#include <algorithm>
#include <cassert>
#include <cmath>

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

namespace {

// Line pixels of a grey image (StereoGreyImage) in the line colour's grey: the grey of the
// colour the GL line pass writes (u_color to an 8-bit target) over an RGB image.
Image8 WithLines(Image8 image, const std::vector<std::uint8_t>& mask, const Eigen::Vector3d& c) {
  assert(image.channels == 1 && mask.size() == image.pixels.size());
  std::uint8_t rgb[3];
  for (int k = 0; k < 3; ++k)
    rgb[k] = static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0));
  const std::uint8_t grey = StereoLuma(rgb[0], rgb[1], rgb[2]);
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) image.pixels[i] = grey;
  return image;
}

// Left and right toon images of each shading at full resolution, interleaved, as the matcher
// sees them (StereoGreyImage: the same scores in a third of the memory; a batch holds 2 per
// shading, issue 20); with the shading's own lines or else `lines`, the lines drawn over them.
// A shading that differs from an earlier one without lines only in its lines is not shaded
// again: its images are that one's, copied before its lines are drawn. The eyes are shaded in
// parallel, one image per thread (each serial; issue 20), then copied, then lined in parallel.
std::vector<Image8> ShadeEyes(const StereoEyes& eyes, std::span<const MatcherShading> shadings,
                              const EyeLineMasks* lines = nullptr) {
  const std::size_t n = shadings.size();
  auto lines_of = [&](const MatcherShading& s) { return s.lines != nullptr ? s.lines : lines; };
  // Each shading's images: its own (source[k] == k) or an earlier unlined one's.
  std::vector<std::size_t> source(n), shaded;
  for (std::size_t k = 0; k < n; ++k) {
    const MatcherShading& s = shadings[k];
    const MatcherShading unlined{s.light, s.offsets, s.aggressiveness, nullptr};
    std::size_t j = 0;
    while (j < k && (lines_of(shadings[j]) != nullptr || !SameToonImages(shadings[j], unlined)))
      ++j;
    source[k] = j;
    if (j == k) shaded.push_back(k);
  }
  std::vector<Image8> images(2 * n);
  const int units = static_cast<int>(2 * shaded.size());
#pragma omp parallel for schedule(dynamic, 1) if (units > 1)
  for (int u = 0; u < units; ++u) {
    const MatcherShading& s = shadings[shaded[static_cast<std::size_t>(u / 2)]];
    const ToonEvaluator& eye = u % 2 == 0 ? *eyes.left : *eyes.right;
    const double a = s.offsets.empty() ? 0.0 : s.aggressiveness;
    images[2 * shaded[static_cast<std::size_t>(u / 2)] + u % 2] =
        StereoGreyImage(eye.ToonImage(eye.Shade(s.light, s.offsets, a)));
  }
  for (std::size_t k = 0; k < n; ++k)
    if (source[k] != k)
      images[2 * k] = images[2 * source[k]], images[2 * k + 1] = images[2 * source[k] + 1];
  const int lined = static_cast<int>(2 * n);
#pragma omp parallel for schedule(dynamic, 1) if (lined > 1)
  for (int u = 0; u < lined; ++u)
    if (const EyeLineMasks* l = lines_of(shadings[static_cast<std::size_t>(u / 2)]); l != nullptr)
      images[static_cast<std::size_t>(u)] =
          WithLines(std::move(images[static_cast<std::size_t>(u)]), u % 2 == 0 ? l->left : l->right,
                    l->color);
  return images;
}

}  // namespace

bool SameToonImages(const MatcherShading& a, const MatcherShading& b, const EyeLineMasks* lines) {
  const EyeLineMasks* la = a.lines != nullptr ? a.lines : lines;
  const EyeLineMasks* lb = b.lines != nullptr ? b.lines : lines;
  const bool same_lines = la == lb || (la != nullptr && lb != nullptr && la->color == lb->color &&
                                       la->left == lb->left && la->right == lb->right);
  const bool same_offsets =
      (a.offsets.empty() && b.offsets.empty()) ||
      (a.aggressiveness == b.aggressiveness &&
       std::equal(a.offsets.begin(), a.offsets.end(), b.offsets.begin(), b.offsets.end()));
  return a.light == b.light && same_offsets && same_lines;
}

std::vector<StereoMatchScore> MatchToonStereo(const StereoEyes& eyes,
                                              std::span<const MatcherShading> shadings,
                                              const StereoMatcherOptions& options,
                                              const EyeLineMasks* lines) {
  // Each distinct shading shaded and matched once (a match depends on its images only).
  std::vector<MatcherShading> distinct;
  std::vector<std::size_t> of(shadings.size());
  for (std::size_t k = 0; k < shadings.size(); ++k) {
    std::size_t d = 0;
    while (d < distinct.size() && !SameToonImages(distinct[d], shadings[k], lines)) ++d;
    if (d == distinct.size()) distinct.push_back(shadings[k]);
    of[k] = d;
  }
  const std::vector<Image8> images = ShadeEyes(eyes, distinct, lines);
  std::vector<StereoPair> pairs;
  pairs.reserve(distinct.size());
  for (std::size_t k = 0; k < distinct.size(); ++k)
    pairs.push_back({&images[2 * k], &images[2 * k + 1], eyes.left->depth(), eyes.right->depth()});
  const std::vector<StereoMatchScore> scores = MatchStereoBatch(pairs, eyes.rig, options);
  std::vector<StereoMatchScore> out;
  out.reserve(shadings.size());
  for (std::size_t d : of) out.push_back(scores[d]);
  return out;
}

std::vector<std::vector<StereoMatchScore>> MatchToonStereoGrids(
    const StereoEyes& eyes, std::span<const MatcherShading> shadings, int stride,
    const StereoMatcherOptions& options) {
  const int w = eyes.width(), h = eyes.height();
  if (stride < 1 || w / stride < 1 || h / stride < 1) stride = 1;
  const int phases = stride > 1 ? stride * stride : 0, grids = 1 + phases;
  const std::vector<Image8> full = ShadeEyes(eyes, shadings);
  // The polyphase components are read in place by the matcher (StereoPair::stride), not
  // copied out: the full images and depths are all a batch holds (issue 20, memory).
  std::vector<StereoPair> pairs;
  pairs.reserve(shadings.size() * grids);
  std::vector<std::size_t> first(shadings.size() + 1, 0);  // each shading's first pair
  for (std::size_t k = 0; k < shadings.size(); ++k) {
    first[k] = pairs.size();
    const StereoPair whole{&full[2 * k], &full[2 * k + 1], eyes.left->depth(), eyes.right->depth()};
    if (shadings[k].full_grid || phases == 0) pairs.push_back(whole);
    for (int p = 0; p < phases; ++p) {
      StereoPair component = whole;
      component.stride = stride;
      component.phase_x = p % stride;
      component.phase_y = p / stride;
      pairs.push_back(component);
    }
  }
  first.back() = pairs.size();
  const std::vector<StereoMatchScore> all = MatchStereoBatch(pairs, eyes.rig, options);
  std::vector<std::vector<StereoMatchScore>> out(shadings.size());
  for (std::size_t k = 0; k < shadings.size(); ++k)
    out[k].assign(all.begin() + first[k], all.begin() + first[k + 1]);
  return out;
}

}  // namespace st
