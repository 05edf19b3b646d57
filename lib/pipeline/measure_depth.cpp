// Both perceived-depth metrics of one toon render (thesis §4.4, issue 13). See measure_depth.h.
#include "pipeline/measure_depth.h"

#include "depth/harmonic_depth.h"
#include "depth/toon_image.h"

namespace st {

DepthMetrics MeasureDepth(const GBuffer& g, const Mesh& mesh, std::span<const std::uint8_t> object,
                          const Eigen::Vector3d& light, std::span<const double> offsets,
                          const MeasureDepthOptions& o, DepthErrorField* field,
                          std::vector<float>* perceived, HarmonicWorkspace* workspace) {
  ToonImageOptions to;
  to.threshold = o.threshold;
  to.aggressiveness = o.aggressiveness;
  const Image8 img = RenderToonImage(g, mesh, light, offsets, to);
  const std::vector<std::uint8_t> feat = FindFeaturePixels(img, object);
  DepthErrorField f = ComputeDepthError(g.width, g.height, g.depth, object, feat);
  std::span<const float> warm;
  if (perceived != nullptr && perceived->size() == g.pixel_count()) warm = *perceived;
  HarmonicWorkspace local;
  HarmonicDepth h;
  ComputeHarmonicDepth(g.width, g.height, g.depth, object, feat, f, {}, warm,
                       workspace != nullptr ? *workspace : local, h);
  DepthMetrics m;
  m.mse = f.normalized_mse;
  m.mse_harmonic = h.normalized_mse;
  m.feature_fraction = f.object_pixels ? double(f.feature_pixels) / double(f.object_pixels) : 0.0;
  m.harmonic_iterations = h.iterations;
  if (perceived != nullptr) *perceived = std::move(h.perceived);
  if (field != nullptr) *field = std::move(f);
  return m;
}

}  // namespace st
