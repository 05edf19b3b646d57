#pragma once
// The light stage's cached evaluation (thesis §4.1, §4.5.2) on the keyframe's toon evaluator
// (lib/toon/toon_evaluator.h): the covered pixels of every segment of the center-eye
// G-buffer, packed once there into contiguous float arrays (structure of arrays, segment
// after segment), so that evaluating a light position never re-renders and the per-pixel
// loop vectorizes.
//
// Toon rule: lib/toon/toon_rule.h, the one function (bright when L·N > t here: the light
// stage works without offsets), L the unit vector from the pixel's world position to the
// point light. Per segment the stage needs the bright
// fraction and the sum over its pixels of the brightness gradient with respect to the
// light position, Eq. 4.2 / Listing 4.5:  ∂(L·N)/∂light = (−(l·n)/(l·l)·l + n)/|l|,
// l = light − position.
//
// Determinism: pixels are processed in fixed chunks (never crossing a segment), each chunk
// sums into its own double partial, partials are combined per segment in chunk order, so
// every result is bit-identical for any thread count (lib/core/parallel.h).
// Units: world units of the G-buffer (light positions, gradients in 1/length).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include <memory>

#include "gbuffer/gbuffer.h"
#include "segment/segmentation.h"
#include "toon/toon_evaluator.h"

namespace st {

// Result of one hard (toon-rule) evaluation, indexed by segment.
struct LightEvaluation {
  std::vector<std::int64_t> bright;       // pixels with L·N > t
  std::vector<double> ratio;              // bright / pixels
  std::vector<Eigen::Vector3d> gradient;  // Σ Eq. 4.2 over the segment's pixels
};

// Result of one smooth evaluation: fraction_s = mean over the segment of
// S((L·N − t)/width) with the algebraic sigmoid S(x) = ½ + ½·x/√(1+x²), and its exact
// derivative with respect to the light position (chain rule through Eq. 4.2).
struct SmoothLightEvaluation {
  std::vector<std::int64_t> bright;  // the hard toon rule's count, from the same pass
  std::vector<double> ratio;         // bright / pixels
  std::vector<double> fraction;
  std::vector<Eigen::Vector3d> d_fraction;  // ∂fraction_s/∂light
};

class LightProblem {
 public:
  // The segment samples of `evaluator` (which must outlive this problem): the toon params
  // (threshold, ratio range) are the evaluator's.
  explicit LightProblem(const ToonEvaluator& evaluator);
  // Convenience for callers without a mesh (tests, benchmarks): owns an evaluator of
  // (gbuffer, seg) without triangles, i.e. without offsets.
  LightProblem(const GBuffer& gbuffer, const Segmentation& seg, const ToonParams& toon = {});
  LightProblem(LightProblem&&) = default;

  const ToonEvaluator& evaluator() const { return *ev_; }
  const ToonParams& toon() const { return ev_->toon(); }
  int segment_count() const { return ev_->segment_count(); }
  std::int64_t pixels(int s) const { return ev_->pixels(s); }
  std::int64_t total_pixels() const { return ev_->segment_samples(); }
  const Eigen::Vector3d& eye() const { return ev_->eye(); }
  // Bounding box center and half diagonal of the packed positions (the scene scale the
  // solvers use when the options give none). Radius 1 for an empty problem.
  const Eigen::Vector3d& center() const { return ev_->center(); }
  double radius() const { return ev_->radius(); }

  // Hard toon rule at `light` (no offsets); `gradient` is filled only when `with_gradient`.
  void Evaluate(const Eigen::Vector3d& light, LightEvaluation* out,
                bool with_gradient = true) const;
  // Smooth surrogate (width > 0); `d_fraction` is filled only when `with_derivative`.
  void EvaluateSmooth(const Eigen::Vector3d& light, double width, SmoothLightEvaluation* out,
                      bool with_derivative = true) const;

 private:
  std::unique_ptr<ToonEvaluator> owned_;
  const ToonEvaluator* ev_ = nullptr;
};

}  // namespace st
