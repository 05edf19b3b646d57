#pragma once
// The center-eye two-tone toon image of a G-buffer, without lines (thesis §3.3 toon rule,
// Eq. 4.3 with offsets): a covered pixel is bright when L·N + a·O > t, L the unit vector from
// the pixel's world position to the point light, N the G-buffer normal, O the per-vertex
// offset interpolated barycentrically over the pixel's triangle, a the aggressiveness.
// This is the image whose feature pixels define the perceived depth (depth_error.h).
// CPU only: reads the plain GBuffer struct (gbuffer.h), no GL.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>

#include "gbuffer/gbuffer.h"
#include "image/image.h"
#include "mesh/mesh.h"

namespace st {

struct ToonImageOptions {
  double threshold = 0.5;       // t
  double aggressiveness = 0.0;  // a; 0: no offsets
  std::array<std::uint8_t, 3> bright = {236, 196, 120};
  std::array<std::uint8_t, 3> dark = {120, 84, 52};
  std::array<std::uint8_t, 3> background = {255, 255, 255};
};

// `offsets`: one per mesh vertex, or empty. Preconditions: `gbuffer` rendered from `mesh`.
Image8 RenderToonImage(const GBuffer& gbuffer, const Mesh& mesh, const Eigen::Vector3d& light,
                       std::span<const double> offsets, const ToonImageOptions& options = {});

// Object mask of a G-buffer (1 where covered).
std::vector<std::uint8_t> ObjectMask(const GBuffer& gbuffer);

}  // namespace st
