// Feature pixels, perceived-depth error and its normalized MSE (thesis §4.4, Fig. 4.17).
#include "depth/depth_error.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "depth/distance_transform.h"

namespace st {

std::vector<std::uint8_t> FindFeaturePixels(const Image8& toon,
                                            std::span<const std::uint8_t> object,
                                            const FeatureOptions& options) {
  const int w = toon.width, h = toon.height, c = toon.channels;
  assert(object.size() == static_cast<std::size_t>(w) * h);
  std::vector<std::uint8_t> feature(object.size(), 0);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < h; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * w;
    auto differs = [&](int xa, int xb) {
      if (options.background_is_feature && !object[base + xb]) return true;
      const std::uint8_t* a = toon.at(xa, y);
      const std::uint8_t* b = toon.at(xb, y);
      return !std::equal(a, a + c, b);
    };
    for (int x = 0; x < w; ++x) {
      if (!object[base + x]) continue;
      feature[base + x] = (x > 0 && differs(x, x - 1)) || (x + 1 < w && differs(x, x + 1));
    }
  }
  return feature;
}

DepthErrorField ComputeDepthError(int width, int height, std::span<const float> depth,
                                  std::span<const std::uint8_t> object,
                                  std::span<const std::uint8_t> feature) {
  const std::size_t n = static_cast<std::size_t>(width) * height;
  assert(depth.size() == n && object.size() == n && feature.size() == n);
  DepthErrorField f;
  f.width = width;
  f.height = height;
  f.error.assign(n, 0.f);
  f.nearest.assign(n, -1);
  const DistanceTransform dt = ComputeDistanceTransform(width, height, feature);

  // Per-row partials, combined in row order (no cross-thread floating-point reduction).
  std::vector<double> row_sum(height, 0.0), row_max(height, 0.0);
  std::vector<double> row_min_d(height, std::numeric_limits<double>::infinity());
  std::vector<double> row_max_d(height, -std::numeric_limits<double>::infinity());
  std::vector<std::size_t> row_obj(height, 0), row_feat(height, 0);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x) {
      const std::size_t i = base + x;
      if (!object[i]) continue;
      ++row_obj[y];
      row_feat[y] += feature[i] != 0;
      row_min_d[y] = std::min<double>(row_min_d[y], depth[i]);
      row_max_d[y] = std::max<double>(row_max_d[y], depth[i]);
      const std::int32_t q = dt.nearest[i];
      if (q < 0) continue;
      f.nearest[i] = q;
      const float e = depth[q] - depth[i];
      f.error[i] = e;
      row_sum[y] += static_cast<double>(e) * e;
      row_max[y] = std::max(row_max[y], std::abs(static_cast<double>(e)));
    }
  }
  double sum = 0, dmin = std::numeric_limits<double>::infinity(),
         dmax = -std::numeric_limits<double>::infinity();
  for (int y = 0; y < height; ++y) {
    sum += row_sum[y];
    f.object_pixels += row_obj[y];
    f.feature_pixels += row_feat[y];
    f.max_abs_error = std::max(f.max_abs_error, row_max[y]);
    dmin = std::min(dmin, row_min_d[y]);
    dmax = std::max(dmax, row_max_d[y]);
  }
  if (f.object_pixels > 0) {
    f.depth_min = dmin;
    f.depth_max = dmax;
    f.mse = sum / static_cast<double>(f.object_pixels);
    const double range = dmax - dmin;
    f.normalized_mse = range > 0 ? f.mse / (range * range) : 0.0;
  }
  return f;
}

Image8 DepthErrorImage(const DepthErrorField& field, std::span<const std::uint8_t> object,
                       double scale) {
  if (!(scale > 0)) scale = field.max_abs_error;
  Image8 img(field.width, field.height, 3);
  // Diverging blue-white-orange (thesis Fig. 4.17): endpoints roughly ColorBrewer PuOr-like.
  const double blue[3] = {33, 102, 172}, orange[3] = {230, 97, 1};
  for (int y = 0; y < field.height; ++y)
    for (int x = 0; x < field.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * field.width + x;
      std::uint8_t* px = img.at(x, y);
      if (!object[i]) {
        px[0] = px[1] = px[2] = 40;
        continue;
      }
      const double e = field.error[i];
      const double a = scale > 0 ? std::min(1.0, std::abs(e) / scale) : 0.0;
      const double* end = e > 0 ? blue : orange;
      for (int k = 0; k < 3; ++k)
        px[k] = static_cast<std::uint8_t>(std::lround(255.0 + a * (end[k] - 255.0)));
    }
  return img;
}

Image8 FeatureImage(int width, int height, std::span<const std::uint8_t> object,
                    std::span<const std::uint8_t> feature) {
  Image8 img(width, height, 1);
  for (std::size_t i = 0; i < object.size(); ++i)
    img.pixels[i] = !object[i] ? 40 : (feature[i] ? 0 : 255);
  return img;
}

}  // namespace st
