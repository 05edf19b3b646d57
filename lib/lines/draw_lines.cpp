// The CPU twin of the GL line pass. See draw_lines.h.
#include "lines/draw_lines.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace st {
namespace {

struct ScreenPoint {
  Eigen::Vector2d s;  // pixels from the image centre, y up
  double z = 0;       // NDC z with the bias
};

bool Project(const Eigen::Matrix4d& vp, const Eigen::Vector3f& p, const Eigen::Vector2d& half,
             double bias, ScreenPoint& out) {
  const Eigen::Vector4d c = vp * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  if (!(c.w() > 0)) return false;
  out.s = Eigen::Vector2d(c.x() / c.w() * half.x(), c.y() / c.w() * half.y());
  out.z = c.z() / c.w() - bias;
  return std::isfinite(out.s.x()) && std::isfinite(out.s.y()) && std::isfinite(out.z);
}

// The surface's NDC z at a pixel of linear depth d (> 0), from the projection's z row.
double SurfaceNdcZ(const Eigen::Matrix4d& proj, double d) {
  return (-proj(2, 2) * d + proj(2, 3)) / d;
}

struct Target {
  int width, height;
  const Eigen::Matrix4d& projection;
  std::span<const float> depth;
  std::span<std::uint8_t> mask;
};

// One segment's rectangle (draw_lines.h), depth-tested pixel by pixel.
void DrawSegment(const ScreenPoint& a, const ScreenPoint& b, double h, const Target& t) {
  Eigen::Vector2d dir = b.s - a.s;
  const double len = dir.norm();
  dir = len > 1e-6 ? Eigen::Vector2d(dir / len) : Eigen::Vector2d(1, 0);
  const Eigen::Vector2d nrm(-dir.y(), dir.x());
  // Bounding box of the rectangle: its corners lie within h·√2 of an end on each axis.
  const double r = 1.5 * h;
  const Eigen::Vector2d lo = a.s.cwiseMin(b.s).array() - r, hi = a.s.cwiseMax(b.s).array() + r;
  // Screen s ↔ pixel centre: s.x = x + 0.5 − width/2, s.y = height/2 − (y + 0.5).
  const double cx = 0.5 * t.width, cy = 0.5 * t.height;
  auto clamp = [](double v, int n) { return static_cast<int>(std::clamp(v, -1.0, double(n))); };
  const int x0 = std::max(0, clamp(std::floor(lo.x() + cx - 0.5), t.width));
  const int x1 = std::min(t.width - 1, clamp(std::ceil(hi.x() + cx - 0.5), t.width));
  const int y0 = std::max(0, clamp(std::floor(cy - hi.y() - 0.5), t.height));
  const int y1 = std::min(t.height - 1, clamp(std::ceil(cy - lo.y() - 0.5), t.height));
  const double span = len + 2 * h;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d rel = Eigen::Vector2d(x + 0.5 - cx, cy - (y + 0.5)) - a.s;
      const double along = rel.dot(dir), across = rel.dot(nrm);
      if (along < -h || along >= len + h || across < -h || across >= h) continue;
      const std::size_t i = static_cast<std::size_t>(y) * t.width + x;
      const double z = a.z + (b.z - a.z) * (along + h) / span;
      const float d = t.depth[i];
      if (d > 0 && std::isfinite(d) && !(z < SurfaceNdcZ(t.projection, d))) continue;
      t.mask[i] = 1;
    }
  }
}

}  // namespace

void DrawLines(const PolylineView& lines, const EyeView& eye, int width, int height,
               std::span<const float> depth, const LineStyle& style, std::span<std::uint8_t> mask) {
  const std::size_t n = static_cast<std::size_t>(width) * height;
  assert(depth.size() == n && mask.size() == n);
  (void)n;
  const Eigen::Matrix4d vp = eye.projection * eye.view;
  const Eigen::Vector2d half(0.5 * width, 0.5 * height);
  const Target t{width, height, eye.projection, depth, mask};
  for (std::size_t k = 0; k + 1 < lines.offsets.size(); ++k) {
    for (std::uint32_t e = lines.offsets[k]; e + 1 < lines.offsets[k + 1]; ++e) {
      ScreenPoint a, b;
      if (!Project(vp, lines.points[e], half, style.depth_bias, a) ||
          !Project(vp, lines.points[e + 1], half, style.depth_bias, b))
        continue;
      DrawSegment(a, b, 0.5 * style.width_px, t);
    }
  }
}

}  // namespace st
