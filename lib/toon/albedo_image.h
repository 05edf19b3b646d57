#pragma once
// The per-pixel albedo of a center-eye G-buffer (issue 21; thesis §4.5.2: the model colour is
// part of the G-buffer), and its texture edges, the disparity cues a texture gives.
//
// ComputeAlbedoImage: for every covered pixel, its triangle t (g.triangle) and the barycentric
// weights of its position in t (toon_rule.h BarycentricInTriangle, the evaluator's own
// weights) interpolate the corners' uv and colour of `albedo` (surface_albedo.h), and the
// texture is sampled there (SampleAlbedoTexture). Background pixels hold (1, 1, 1).
// Precondition: albedo.triangle_count() == mesh.triangle_count() (the same triangle list the
// G-buffer's ids index).
//
// Texture edges (what the perceived-depth models count as features, depth_error.h): an object
// pixel is a texture edge when its left or right neighbour is an object pixel whose albedo
// differs from its own by at least `edge_contrast` in luma (Rec. 709 weights on the stored
// values, range 0..1). Row neighbours, like the shading features: the eyes are displaced
// horizontally, so only horizontal changes are disparity cues. A smooth gradient of the
// texture is not an edge (neighbours differ by little); a painted spot's outline is.
// Units: albedo dimensionless in [0, 1]; pixels row-major, row 0 top (gbuffer.h).

#include <cstdint>
#include <vector>

#include "gbuffer/gbuffer.h"
#include "mesh/mesh.h"
#include "toon/surface_albedo.h"

namespace st {

struct AlbedoImageOptions {
  double edge_contrast = 0.1;  // luma difference of row neighbours that makes a texture edge
};

struct AlbedoImage {
  int width = 0, height = 0;
  std::vector<float> rgb;                 // 3 per pixel
  std::vector<std::uint8_t> texture_edge;  // 1 per pixel (0/1)
  double edge_contrast = 0.1;

  bool empty() const { return rgb.empty(); }
};

AlbedoImage ComputeAlbedoImage(const Mesh& mesh, const GBuffer& g, const SurfaceAlbedo& albedo,
                               const AlbedoImageOptions& options = {});

// The texture edges of an albedo image (rgb, 3 per pixel) over an object mask, by the rule
// above. Used by ComputeAlbedoImage and for subsampled images (ToonEvaluator::Subsampled).
std::vector<std::uint8_t> FindTextureEdges(int width, int height, const std::vector<float>& rgb,
                                           const std::vector<std::uint8_t>& object,
                                           double edge_contrast);

}  // namespace st
