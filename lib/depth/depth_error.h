#pragma once
// Perceived-depth error of a toon render (thesis §4.4, Fig. 4.17). Only horizontal colour
// changes give the two eyes something to match, so a FEATURE PIXEL is an object pixel whose
// colour differs from its left or its right neighbour. Feature pixels are perceived at their
// true depth; every other object pixel is perceived at the depth of its nearest feature pixel
// (Euclidean, distance_transform.h). The depth error is
//     error = depth(nearest feature) − depth(pixel)      (perceived − actual)
// and its mean square over the object pixels, divided by the squared depth range of the
// object (max − min depth over object pixels), is `depth_mse` of the bake report
// (interfaces.md). Depth = the G-buffer's linear view-space depth (gbuffer.h), world units.
//
// Plain arrays, row-major, row 0 at the top (gbuffer.h). Sums are per row, then added in row
// order: identical for any thread count.

#include <cstdint>
#include <span>
#include <vector>

#include "image/image.h"

namespace st {

struct FeatureOptions {
  // An object pixel next to a background pixel (horizontally) is a feature whatever the
  // colours: the silhouette always separates the object from what is behind it.
  bool background_is_feature = true;
};

// Feature mask (0/1) of `toon` (RGB or RGBA; all channels compared) restricted to `object`
// (non-zero = object pixel). Pixels on the image's left/right border compare with their one
// neighbour only. Preconditions: object.size() == width·height of `toon`.
std::vector<std::uint8_t> FindFeaturePixels(const Image8& toon,
                                            std::span<const std::uint8_t> object,
                                            const FeatureOptions& options = {});

struct DepthErrorField {
  int width = 0;
  int height = 0;
  std::vector<float> error;           // perceived − actual; 0 outside the object
  std::vector<std::int32_t> nearest;  // nearest feature pixel, -1 outside the object / none
                                      // (empty: not kept, DepthScratch::field_without_nearest)
  std::size_t object_pixels = 0;
  std::size_t feature_pixels = 0;
  double depth_min = 0, depth_max = 0;  // over object pixels
  double mse = 0;                       // mean error² over object pixels, world units²
  double normalized_mse = 0;            // mse / (depth_max − depth_min)²; 0 if the range is 0
  double max_abs_error = 0;
};

// Preconditions: depth, object, feature all width·height; feature pixels are object pixels.
// Without any feature pixel every error is 0 (nothing to perceive from; reported as
// feature_pixels == 0).
DepthErrorField ComputeDepthError(int width, int height, std::span<const float> depth,
                                  std::span<const std::uint8_t> object,
                                  std::span<const std::uint8_t> feature);

// Debug images. Depth error in a diverging map as thesis Fig. 4.17: blue where the perceived
// depth is larger than the actual one (error > 0), orange where smaller, white at 0, full
// colour at |error| >= scale (scale <= 0: the field's max_abs_error); background dark grey.
Image8 DepthErrorImage(const DepthErrorField& field, std::span<const std::uint8_t> object,
                       double scale = 0);
// Feature pixels black on white object pixels, background dark grey.
Image8 FeatureImage(int width, int height, std::span<const std::uint8_t> object,
                    std::span<const std::uint8_t> feature);

}  // namespace st
