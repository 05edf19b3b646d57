#pragma once
// Result of the curvature-sign segmentation of a G-buffer (thesis §4.1.3, §4.5.3).
// label[i] in 0..count()-1 for pixels of a kept segment, -1 for background and for pixels
// of segments removed as too small. Labels are numbered in order of first appearance in
// the row-major scan (row 0 = top). sizes[s] = pixels of segment s.

#include <cstdint>
#include <vector>

namespace st {

struct Segmentation {
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> label;
  std::vector<std::int64_t> sizes;
  double depth_threshold = 0.0;  // the depth-jump threshold used, world units
  std::size_t count() const { return sizes.size(); }
};

}  // namespace st
