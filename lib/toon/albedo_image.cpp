// The per-pixel albedo of a G-buffer and its texture edges (issue 21). See albedo_image.h.
#include "toon/albedo_image.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "toon/toon_rule.h"

namespace st {
namespace {

// Texel index along one axis after wrapping (glTF sampler modes, as GL applies them).
int WrapIndex(int i, int n, TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::kClampToEdge:
      return i < 0 ? 0 : (i >= n ? n - 1 : i);
    case TextureWrap::kMirroredRepeat: {
      const int period = 2 * n;
      int m = i % period;
      if (m < 0) m += period;
      return m < n ? m : period - 1 - m;
    }
    case TextureWrap::kRepeat:
    default: {
      int m = i % n;
      return m < 0 ? m + n : m;
    }
  }
}

float Luma(const float* c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

}  // namespace

Eigen::Vector3f SampleAlbedoTexture(const AlbedoTexture& tex, float u, float v) {
  const Image8& im = tex.rgba;
  assert(im.channels == 4 && im.width > 0 && im.height > 0);
  // Texel space: texel i covers [i, i + 1), its centre at i + ½.
  const float x = u * static_cast<float>(im.width) - 0.5f;
  const float y = v * static_cast<float>(im.height) - 0.5f;
  if (!std::isfinite(x) || !std::isfinite(y)) return Eigen::Vector3f::Ones();
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float ax = x - fx0, ay = y - fy0;
  // Far outside the texture: clamp or wrap in float first so the int conversion cannot
  // overflow (the result is the same texel).
  auto index = [](float f, int n, TextureWrap wrap) {
    if (wrap == TextureWrap::kClampToEdge)
      return static_cast<int>(std::clamp(f, -1.f, static_cast<float>(n)));
    return static_cast<int>(std::fmod(static_cast<double>(f), 2.0 * n));
  };
  const int x0 = index(fx0, im.width, tex.wrap_s), y0 = index(fy0, im.height, tex.wrap_t);
  const int xs[2] = {WrapIndex(x0, im.width, tex.wrap_s), WrapIndex(x0 + 1, im.width, tex.wrap_s)};
  const int ys[2] = {WrapIndex(y0, im.height, tex.wrap_t),
                     WrapIndex(y0 + 1, im.height, tex.wrap_t)};
  Eigen::Vector3f out = Eigen::Vector3f::Zero();
  const float wx[2] = {1.f - ax, ax}, wy[2] = {1.f - ay, ay};
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const std::uint8_t* p = im.at(xs[i], ys[j]);
      const float w = wx[i] * wy[j];
      for (int c = 0; c < 3; ++c) out[c] += w * (static_cast<float>(p[c]) / 255.f);
    }
  return out;
}

std::vector<std::uint8_t> FindTextureEdges(int width, int height, const std::vector<float>& rgb,
                                           const std::vector<std::uint8_t>& object,
                                           double edge_contrast) {
  std::vector<std::uint8_t> edge(object.size(), 0);
  const float tau = static_cast<float>(edge_contrast);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x) {
      const std::size_t i = base + x;
      if (!object[i]) continue;
      const float l = Luma(&rgb[3 * i]);
      auto differs = [&](std::size_t j) {
        return object[j] && std::fabs(Luma(&rgb[3 * j]) - l) >= tau;
      };
      edge[i] = (x > 0 && differs(i - 1)) || (x + 1 < width && differs(i + 1));
    }
  }
  return edge;
}

AlbedoImage ComputeAlbedoImage(const Mesh& mesh, const GBuffer& g, const SurfaceAlbedo& albedo,
                               const AlbedoImageOptions& options) {
  assert(albedo.triangle_count() == mesh.triangle_count());
  AlbedoImage out;
  out.width = g.width;
  out.height = g.height;
  out.edge_contrast = options.edge_contrast;
  const std::size_t n = g.pixel_count();
  out.rgb.assign(3 * n, 1.f);
  std::vector<std::uint8_t> object(n, 0);
  const std::int64_t count = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < count; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    if (!g.covered(i)) continue;
    const std::size_t t = static_cast<std::size_t>(g.triangle[i]);
    if (t >= mesh.triangles.size()) continue;
    object[i] = 1;
    const Tri& tr = mesh.triangles[t];
    const Eigen::Vector3d w =
        BarycentricInTriangle(g.position[i].cast<double>(), mesh.positions[tr[0]],
                              mesh.positions[tr[1]], mesh.positions[tr[2]]);
    const float w0 = static_cast<float>(w[0]), w1 = static_cast<float>(w[1]),
                w2 = static_cast<float>(w[2]);
    Eigen::Vector3f a = w0 * albedo.colour[3 * t] + w1 * albedo.colour[3 * t + 1] +
                        w2 * albedo.colour[3 * t + 2];
    const std::int32_t tex = albedo.texture[t];
    if (tex >= 0 && !albedo.uv.empty()) {
      const Eigen::Vector2f uv =
          w0 * albedo.uv[3 * t] + w1 * albedo.uv[3 * t + 1] + w2 * albedo.uv[3 * t + 2];
      a = a.cwiseProduct(SampleAlbedoTexture(albedo.textures[tex], uv.x(), uv.y()));
    }
    for (int c = 0; c < 3; ++c) out.rgb[3 * i + c] = a[c];
  }
  out.texture_edge = FindTextureEdges(g.width, g.height, out.rgb, object, options.edge_contrast);
  return out;
}

}  // namespace st
