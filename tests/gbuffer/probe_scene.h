#pragma once
// The fixed scene of the determinism test: a torus in front of a sphere (occlusion, back
// faces through nothing, many triangles per pixel at the rim), 200 × 160.
#include <cstdint>
#include <cstring>

#include "gbuffer/render_gbuffer.h"
#include "gbuffer/surface_fields.h"
#include "support/shapes.h"
#include "view/views_file.h"

namespace st::test {

inline std::uint64_t Fnv1a(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

inline std::uint64_t HashGBuffer(const GBuffer& g) {
  std::uint64_t h = 1469598103934665603ull;
  h = Fnv1a(h, g.position.data(), g.position.size() * sizeof(g.position[0]));
  h = Fnv1a(h, g.normal.data(), g.normal.size() * sizeof(g.normal[0]));
  h = Fnv1a(h, g.k_smooth.data(), g.k_smooth.size() * sizeof(float));
  h = Fnv1a(h, g.depth.data(), g.depth.size() * sizeof(float));
  h = Fnv1a(h, g.triangle.data(), g.triangle.size() * sizeof(std::int32_t));
  h = Fnv1a(h, g.back_facing.data(), g.back_facing.size());
  return h;
}

inline Result<GBuffer> RenderProbeScene() {
  Mesh sphere = Icosphere(1.0, 4);
  Mesh torus = Translated(Torus(0.9, 0.3, 96, 48), Eigen::Vector3d(0.3, 0.1, 1.2));
  Jitter(torus, 0.01, 7);
  const Mesh m = Merge({sphere, torus});
  const SurfaceFields f = EstimateFields(m);
  const Bounds b = ComputeBounds(m);
  Views v = DefaultViews(b);
  v.keyframes[0].eye += Eigen::Vector3d(0.5, 0.7, 0);
  const StereoRig rig = MakeStereoRig(v, 0, b);
  return RenderGBuffer(m, f.normal, f.k, rig.View(Eye::kCenter, 200.0 / 160.0), 200, 160);
}

}  // namespace st::test
