// Two-tone toon image from a G-buffer (thesis §3.3, Eq. 4.3). See toon_image.h.
#include "depth/toon_image.h"

#include <algorithm>

namespace st {

Image8 RenderToonImage(const GBuffer& g, const Mesh& mesh, const Eigen::Vector3d& light,
                       std::span<const double> offsets, const ToonImageOptions& o) {
  Image8 img(g.width, g.height, 3);
  const bool use_offsets = !offsets.empty() && o.aggressiveness != 0;
#pragma omp parallel for schedule(static)
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
      const std::int32_t t = g.triangle[i];
      const std::array<std::uint8_t, 3>* c = &o.background;
      if (t >= 0) {
        const Eigen::Vector3d p = g.position[i].cast<double>();
        double v = (light - p).normalized().dot(g.normal[i].cast<double>());
        if (use_offsets && static_cast<std::size_t>(t) < mesh.triangles.size()) {
          // Barycentrics of p in its triangle's plane, clamped against rounding at edges.
          const Tri& tr = mesh.triangles[t];
          const Eigen::Vector3d a = mesh.positions[tr[0]];
          const Eigen::Vector3d e0 = mesh.positions[tr[1]] - a, e1 = mesh.positions[tr[2]] - a;
          const Eigen::Vector3d e2 = p - a;
          const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1);
          const double den = d00 * d11 - d01 * d01;
          double w1 = 1.0 / 3, w2 = 1.0 / 3;
          if (den > 0) {
            w1 = (d11 * e2.dot(e0) - d01 * e2.dot(e1)) / den;
            w2 = (d00 * e2.dot(e1) - d01 * e2.dot(e0)) / den;
          }
          w1 = std::clamp(w1, 0.0, 1.0);
          w2 = std::clamp(w2, 0.0, 1.0 - w1);
          const double off =
              (1 - w1 - w2) * offsets[tr[0]] + w1 * offsets[tr[1]] + w2 * offsets[tr[2]];
          v += o.aggressiveness * off;
        }
        c = v > o.threshold ? &o.bright : &o.dark;
      }
      std::copy(c->begin(), c->end(), img.at(x, y));
    }
  return img;
}

std::vector<std::uint8_t> ObjectMask(const GBuffer& g) {
  std::vector<std::uint8_t> m(g.pixel_count());
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = g.triangle[i] >= 0;
  return m;
}

}  // namespace st
