#include "segment/debug_images.h"

#include <algorithm>
#include <cmath>

namespace st {
namespace {

void Put(Image8& img, std::size_t i, double r, double g, double b) {
  auto c = [](double v) { return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  img.pixels[3 * i] = c(r);
  img.pixels[3 * i + 1] = c(g);
  img.pixels[3 * i + 2] = c(b);
}

// Facing ratio |n · v| from the stored normal and the view ray.
double Facing(const GBuffer& g, std::size_t i) {
  const Eigen::Vector3f v = (g.eye.cast<float>() - g.position[i]).normalized();
  return std::fabs(double(g.normal[i].dot(v)));
}

void Hsv(double h, double s, double v, double* r, double* g, double* b) {
  const double k[3] = {5, 3, 1};
  double* out[3] = {r, g, b};
  for (int c = 0; c < 3; ++c) {
    const double kk = std::fmod(k[c] + h * 6, 6.0);
    *out[c] = v - v * s * std::max(0.0, std::min({kk, 4 - kk, 1.0}));
  }
}

}  // namespace

Image8 CurvatureSignImage(const GBuffer& g) {
  Image8 img(g.width, g.height, 3);
  std::fill(img.pixels.begin(), img.pixels.end(), 255);
  for (std::size_t i = 0; i < g.pixel_count(); ++i) {
    if (!g.covered(i)) continue;
    const double shade = 0.45 + 0.55 * Facing(g, i);
    const float k = g.k_smooth[i];
    if (k > 0)
      Put(img, i, 1.0 * shade, 0.55 * shade, 0.1 * shade);  // orange
    else if (k < 0)
      Put(img, i, 0.15 * shade, 0.4 * shade, 1.0 * shade);  // blue
    else
      Put(img, i, 0.6 * shade, 0.6 * shade, 0.6 * shade);
  }
  return img;
}

Image8 SegmentLabelImage(const GBuffer& g, const Segmentation& s) {
  Image8 img(g.width, g.height, 3);
  std::fill(img.pixels.begin(), img.pixels.end(), 255);
  for (std::size_t i = 0; i < g.pixel_count(); ++i) {
    if (!g.covered(i)) continue;
    const std::int32_t l = s.label[i];
    if (l < 0) {
      Put(img, i, 0.25, 0.25, 0.25);
      continue;
    }
    double r, gg, b;
    // Golden-ratio hue steps keep consecutive labels far apart; value alternates too.
    const double hue = std::fmod(0.11 + 0.61803398875 * l, 1.0);
    Hsv(hue, l % 3 == 2 ? 0.45 : 0.85, l % 2 ? 0.75 : 0.95, &r, &gg, &b);
    const double shade = 0.6 + 0.4 * Facing(g, i);
    Put(img, i, r * shade, gg * shade, b * shade);
  }
  return img;
}

Image8 DepthImage(const GBuffer& g) {
  Image8 img(g.width, g.height, 3);
  std::fill(img.pixels.begin(), img.pixels.end(), 255);
  float lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < g.pixel_count(); ++i)
    if (g.covered(i)) lo = std::min(lo, g.depth[i]), hi = std::max(hi, g.depth[i]);
  const double span = hi > lo ? hi - lo : 1;
  for (std::size_t i = 0; i < g.pixel_count(); ++i) {
    if (!g.covered(i)) continue;
    const double v = 0.9 - 0.8 * (g.depth[i] - lo) / span;
    Put(img, i, v, v, v);
  }
  // Background white would read as "nearest": make it mid-blue-grey instead.
  for (std::size_t i = 0; i < g.pixel_count(); ++i)
    if (!g.covered(i)) Put(img, i, 0.55, 0.6, 0.7);
  return img;
}

}  // namespace st
