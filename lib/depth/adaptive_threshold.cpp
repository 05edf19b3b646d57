// Depth-adaptive ridge threshold (thesis §4.4). See adaptive_threshold.h for the function.
#include "depth/adaptive_threshold.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

#include "view/camera.h"

namespace st {

AdaptiveThreshold ComputeAdaptiveThreshold(const Mesh& mesh, const DepthErrorField& field,
                                           std::span<const float> depth,
                                           std::span<const std::uint8_t> object,
                                           const Eigen::Matrix4d& view,
                                           const Eigen::Matrix4d& projection,
                                           const AdaptiveThresholdOptions& o) {
  assert(o.strength >= 0 && o.radius_px >= 0);
  const int w = field.width, h = field.height;
  assert(depth.size() == static_cast<std::size_t>(w) * h && object.size() == depth.size());
  AdaptiveThreshold out;
  const std::int64_t nv = static_cast<std::int64_t>(mesh.vertex_count());
  out.vertex_threshold.assign(nv, o.threshold);
  const double range = field.depth_max - field.depth_min;
  if (!(range > 0) || w == 0 || h == 0) return out;
  const Eigen::Matrix4d vp = projection * view;
  std::vector<std::uint8_t> visible(nv, 0), lowered(nv, 0);
#pragma omp parallel for schedule(static)
  for (std::int64_t v = 0; v < nv; ++v) {
    const Eigen::Vector4d p(mesh.positions[v].x(), mesh.positions[v].y(), mesh.positions[v].z(),
                            1.0);
    Eigen::Vector2d f;
    if (!ProjectToPixels(vp, w, h, mesh.positions[v], f)) continue;
    const double fx = f.x(), fy = f.y();
    if (!(fx >= 0 && fx < w && fy >= 0 && fy < h)) continue;
    const int x = static_cast<int>(fx), y = static_cast<int>(fy);
    const std::size_t i = static_cast<std::size_t>(y) * w + x;
    if (!object[i]) continue;
    const double vdepth = -(view * p).z();
    if (vdepth > depth[i] + o.visibility_tolerance * range) continue;  // hidden
    visible[v] = 1;
    double sum = 0;
    int count = 0;
    for (int yy = std::max(0, y - o.radius_px); yy <= std::min(h - 1, y + o.radius_px); ++yy)
      for (int xx = std::max(0, x - o.radius_px); xx <= std::min(w - 1, x + o.radius_px); ++xx) {
        const std::size_t j = static_cast<std::size_t>(yy) * w + xx;
        if (!object[j]) continue;
        sum += std::abs(field.error[j]);
        ++count;
      }
    const double e = count > 0 ? sum / count / range : 0.0;
    out.vertex_threshold[v] = o.threshold / (1.0 + o.strength * e);
    lowered[v] = out.vertex_threshold[v] < o.threshold;
  }
  for (std::int64_t v = 0; v < nv; ++v) {
    out.vertices_visible += visible[v];
    out.vertices_lowered += lowered[v];
  }
  return out;
}

}  // namespace st
