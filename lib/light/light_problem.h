#pragma once
// The light stage's cached evaluation (thesis §4.1, §4.5.2): the covered pixels of every
// segment of one keyframe's center-eye G-buffer, packed once into contiguous float arrays
// (structure of arrays, segment after segment), so that evaluating a light position never
// re-renders and the per-pixel loop vectorizes.
//
// Toon rule (thesis §3.3, §4.1): a pixel is bright when L·N > t, L the unit vector from
// the pixel's world position to the point light. Per segment the stage needs the bright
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

#include "gbuffer/gbuffer.h"
#include "segment/segmentation.h"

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
  // Packs the pixels with label ≥ 0 of `seg` (same size as `gbuffer`; labels < seg.count()).
  // Segments with zero covered pixels keep an entry with 0 pixels (ratio 0).
  LightProblem(const GBuffer& gbuffer, const Segmentation& seg);

  int segment_count() const { return static_cast<int>(pixels_.size()); }
  std::int64_t pixels(int s) const { return pixels_[s]; }
  std::int64_t total_pixels() const { return static_cast<std::int64_t>(px_.size()); }
  const Eigen::Vector3d& eye() const { return eye_; }
  // Bounding box center and half diagonal of the packed positions (the scene scale the
  // solvers use when the options give none). Radius 1 for an empty problem.
  const Eigen::Vector3d& center() const { return center_; }
  double radius() const { return radius_; }

  // Hard toon rule at `light`; `gradient` is filled only when `with_gradient`.
  void Evaluate(const Eigen::Vector3d& light, double threshold, LightEvaluation* out,
                bool with_gradient = true) const;
  // Smooth surrogate (width > 0); `d_fraction` is filled only when `with_derivative`.
  void EvaluateSmooth(const Eigen::Vector3d& light, double threshold, double width,
                      SmoothLightEvaluation* out, bool with_derivative = true) const;

 private:
  struct Chunk {
    std::int64_t begin, end;
    int segment;
  };
  std::vector<float> px_, py_, pz_, nx_, ny_, nz_;  // SoA, segment after segment
  std::vector<std::int64_t> pixels_;
  std::vector<Chunk> chunks_;
  Eigen::Vector3d eye_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  double radius_ = 1.0;
};

}  // namespace st
