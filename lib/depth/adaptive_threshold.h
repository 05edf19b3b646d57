#pragma once
// Depth-adaptive apparent-ridge threshold (thesis §4.4 last paragraph, §4.2: "areas of the
// model with low stereo correspondence from lighting can have a lower apparent ridge
// threshold"). Per vertex:
//     threshold_v = threshold / (1 + strength · ê_v)
// ê_v = mean |depth error| over the object pixels in the (2·radius_px + 1)² window around
// the vertex's pixel, divided by the object's depth range (so ê is unitless, in [0, 1]).
// Monotone: more error, lower threshold; ê = 0 or strength = 0 gives the uniform threshold.
// With the default strength 10 an error of 10% of the depth range halves the threshold.
// Vertices that are off-screen, behind the eye, or hidden (their depth more than
// visibility_tolerance · depth range behind the G-buffer depth at their pixel) keep the
// uniform threshold: the image says nothing about them.
// The result feeds RidgeOptions::vertex_threshold (lines/apparent_ridges.h).

#include <Eigen/Core>
#include <span>
#include <vector>

#include "depth/depth_error.h"
#include "mesh/mesh.h"

namespace st {

struct AdaptiveThresholdOptions {
  double threshold = 0.1;  // the uniform ridge threshold (RidgeOptions::threshold)
  double strength = 10.0;  // >= 0; 0 disables the adaptation
  int radius_px = 2;       // window half-size around the vertex's pixel
  double visibility_tolerance = 0.01;
};

struct AdaptiveThreshold {
  std::vector<double> vertex_threshold;  // one per mesh vertex
  std::size_t vertices_visible = 0;
  std::size_t vertices_lowered = 0;  // threshold_v < threshold
};

// `depth` is the G-buffer depth the field was computed from (same size); `view` and
// `projection` the matrices it was rendered with (camera.h conventions).
AdaptiveThreshold ComputeAdaptiveThreshold(const Mesh& mesh, const DepthErrorField& field,
                                           std::span<const float> depth,
                                           std::span<const std::uint8_t> object,
                                           const Eigen::Matrix4d& view,
                                           const Eigen::Matrix4d& projection,
                                           const AdaptiveThresholdOptions& options = {});

}  // namespace st
