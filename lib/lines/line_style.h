#pragma once
// How the product draws its lines (thesis §4.2: "thick lines ... with a depth offset in the
// z-buffer"): the one copy of the width, colour and depth bias that the GL reference renderer
// (lib/render RenderOptions' defaults, shaders/lines.geom) and the CPU line drawer of the
// matcher's eye images (draw_lines.h) both use. No GL.

#include <Eigen/Core>

namespace st {

inline constexpr double kLineWidthPx = 2.0;     // on screen, constant: each segment a quad
inline constexpr double kLineDepthBias = 2e-4;  // NDC z pulled toward the eye
inline Eigen::Vector3d LineColor() {
  return Eigen::Vector3d::Zero();
}  // linear RGB: black

struct LineStyle {
  double width_px = kLineWidthPx;
  Eigen::Vector3d color = LineColor();  // linear RGB in [0, 1]
  // The line wins the depth test against the surface it lies on, not against surface in
  // front of it.
  double depth_bias = kLineDepthBias;
};

}  // namespace st
