#pragma once
// Exact Euclidean distance transform with the nearest feature pixel (thesis §4.4; Meijster,
// Roerdink, Hesselink, "A General Algorithm for Computing Distance Transforms in Linear
// Time", 2000/2002). Replaces the thesis' quadratic search. Two separable phases, both
// linear: (1) per column, the nearest feature row above/below each pixel; (2) per row, the
// lower envelope of the parabolas (x − x')² + g(x')² (Meijster's scan with integer Sep).
// Phase 1 runs in parallel over strips of columns, phase 2 over rows; integer arithmetic
// only, so results are exact and identical for any thread count.
//
// Tie-breaking (deterministic and documented, so a brute-force reference can match it):
// among all feature pixels at the minimal squared distance, the one with the smallest
// column x', and among those the smallest row y'.
//
// Layout: row-major, pixel i = y·width + x (gbuffer.h). Sizes up to 32767² (int32 squares).

#include <cstdint>
#include <span>
#include <vector>

namespace st {

struct DistanceTransform {
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> nearest;  // pixel index of the nearest feature, -1: none at all
  std::vector<std::int32_t> squared;  // squared Euclidean distance in pixels², -1: none
  // Phase-1 result, kept so that repeated calls reuse its storage: the nearest feature row
  // in the pixel's own column (-1: none in that column).
  std::vector<std::int32_t> column_row;
};

// `feature[i]` != 0 marks feature pixels. Preconditions: feature.size() == width·height.
DistanceTransform ComputeDistanceTransform(int width, int height,
                                           std::span<const std::uint8_t> feature);
// The same into `out`, reusing its vectors' storage: at 2048² a fresh 3 × 16 MB allocation
// costs more page faults than the transform itself (docs/benchmarks.md "Depth error"), so
// callers that transform many images (an optimizer) should keep one DistanceTransform.
void ComputeDistanceTransform(int width, int height, std::span<const std::uint8_t> feature,
                              DistanceTransform& out);

}  // namespace st
