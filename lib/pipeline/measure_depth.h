#pragma once
// Both perceived-depth metrics of one center-eye toon render without lines, computed by the
// toon evaluator (lib/toon/toon_evaluator.h, the one toon rule; thesis §4.4; docs/depth.md):
// the toon image of a light (and optional per-vertex offsets × aggressiveness, Eq. 4.3) on a
// G-buffer, its feature pixels, the nearest-feature error (the thesis' model)
// and the harmonic fill-in (issue 13). The pipeline's depth stage, the depth objective's
// evaluations (refine_light_depth.h) and `stereotoon compare` all call this one function,
// so the numbers they print agree by construction.
//
// Works at any G-buffer size (the depth objective evaluates at a reduced resolution).
// Deterministic for any thread count (the stages it calls are).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "depth/depth_error.h"
#include "depth/harmonic_depth.h"
#include "gbuffer/gbuffer.h"
#include "mesh/mesh.h"
#include "toon/toon_evaluator.h"

namespace st {

// DepthMetrics: lib/toon/toon_evaluator.h (one definition).

struct MeasureDepthOptions {
  double threshold = 0.5;       // toon threshold t on L·N + a·O
  double aggressiveness = 0.0;  // a; 0 (or empty offsets): no offsets
};

// `object`: ObjectMask(gbuffer) (passed in so callers compute it once). `offsets`: one per
// mesh vertex (a = 1 scale) or empty. `field`: when non-null, receives the nearest-feature
// field (the lines stage's depth-adaptive threshold reads it). `perceived`: when non-null
// and of the image's size on entry, the harmonic solve starts from it (warm start, e.g. the
// previous candidate of an optimizer); on return it holds this image's harmonic perceived
// depth. `workspace`: the harmonic solver's scratch memory to reuse (null: a fresh one).
DepthMetrics MeasureDepth(const GBuffer& gbuffer, const Mesh& mesh,
                          std::span<const std::uint8_t> object, const Eigen::Vector3d& light,
                          std::span<const double> offsets, const MeasureDepthOptions& options,
                          DepthErrorField* field = nullptr, std::vector<float>* perceived = nullptr,
                          HarmonicWorkspace* workspace = nullptr);

}  // namespace st
