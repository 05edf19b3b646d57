#pragma once
// The model colour (albedo) of a surface and THE albedo rule (issue 21; thesis §4.5.2 puts the
// model colour in the G-buffer). Written once on the CPU; shaders/toon.frag and
// web/src/materials.js are its only ports (toonShown, held equal by tests/web), and
// tests/toon/test_albedo_gl.cpp holds the CPU toon image equal to the GL render.
//
//   shown colour = tone × albedo,   albedo = colour × texel(uv)
//
// tone: the toon rule's bright or dark colour (toon_rule.h; which one is decided on shading
// alone, so bright/dark ratios never see the albedo); colour = baseColorFactor × COLOR_0
// interpolated over the triangle; texel = the baseColorTexture sampled bilinearly at the
// interpolated uv (the TEXCOORD_n the material names, KHR_texture_transform already applied
// per corner: the transform is affine, so applying it before interpolation is exact). Alpha
// is not used (the toon image is opaque).
//
// Colour space: every factor is multiplied as stored (texels as 8-bit values / 255, no sRGB
// decode), and the product is written as it is, exactly as the toon colours always were
// (toon_params.h): a bright pixel of an untinted textured model shows the texture as painted.
//
// Sampling (one rule for every renderer): bilinear between the four nearest texel centres,
// texel (i, j) centred at ((i + ½)/W, (j + ½)/H), uv (0, 0) the image's top-left corner (glTF),
// no mipmaps; wrap per axis as the glTF sampler says (REPEAT default, CLAMP_TO_EDGE,
// MIRRORED_REPEAT). The GPU's filter weights are fixed point (8 bits on llvmpipe), so the CPU
// and GL values may differ by a unit of the 8-bit output (docs/rendering.md "Albedo").

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "image/image.h"

namespace st {

// glTF sampler wrap modes (glTF 2.0 §5.26), also the GL enums.
enum class TextureWrap : std::uint16_t {
  kRepeat = 10497,
  kClampToEdge = 33071,
  kMirroredRepeat = 33648
};

struct AlbedoTexture {
  Image8 rgba;  // decoded texels, 4 channels, row 0 = top (v = 0)
  TextureWrap wrap_s = TextureWrap::kRepeat, wrap_t = TextureWrap::kRepeat;
};

// Albedo of a triangle list, per triangle corner (so a UV seam, where one vertex position has
// two uvs, is exact whatever the vertex numbering): corner c of triangle t is index 3t + c.
// `uv` empty when no triangle is textured; `texture[t]` the index into `textures` or −1.
struct SurfaceAlbedo {
  std::vector<Eigen::Vector2f> uv;      // 3 per triangle, transformed (see above), or empty
  std::vector<Eigen::Vector3f> colour;  // 3 per triangle: baseColorFactor × COLOR_0 (rgb)
  std::vector<std::int32_t> texture;    // 1 per triangle, −1 = untextured
  std::vector<AlbedoTexture> textures;

  std::size_t triangle_count() const { return texture.size(); }
  bool empty() const { return texture.empty(); }
};

// The texel colour (rgb in [0, 1]) of `tex` at (u, v) by the sampling rule above.
Eigen::Vector3f SampleAlbedoTexture(const AlbedoTexture& tex, float u, float v);

// The albedo rule's product: shown colour = tone × albedo (per channel, float as the GPU).
inline Eigen::Vector3f ToonShown(const Eigen::Vector3f& tone, const Eigen::Vector3f& albedo) {
  return tone.cwiseProduct(albedo);
}

}  // namespace st
