// Both perceived-depth metrics of one toon render (thesis §4.4, issue 13). See measure_depth.h.
#include "pipeline/measure_depth.h"

#include <cassert>

namespace st {

DepthMetrics MeasureDepth(const GBuffer& g, const Mesh& mesh, std::span<const std::uint8_t> object,
                          const Eigen::Vector3d& light, std::span<const double> offsets,
                          const MeasureDepthOptions& o, DepthErrorField* field,
                          std::vector<float>* perceived, HarmonicWorkspace* workspace) {
  // The toon evaluator (lib/toon) is the one implementation of the toon image, its feature
  // pixels and both metrics; its object mask is the G-buffer's coverage, as `object`.
  assert(object.size() == g.pixel_count());
  (void)object;
  Segmentation none;  // depth only: no segment ratios are asked for
  none.width = g.width;
  none.height = g.height;
  none.label.assign(g.pixel_count(), -1);
  ToonParams toon;
  toon.threshold = o.threshold;
  const ToonEvaluator ev(mesh, g, none, toon);
  DepthScratch scratch;
  scratch.perceived = perceived;
  scratch.workspace = workspace;
  scratch.field = field;
  return ev.Depth(light, offsets, o.aggressiveness, scratch);
}

}  // namespace st
