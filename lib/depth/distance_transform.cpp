// Exact EDT with labels, Meijster et al. 2002 (thesis §4.4). See distance_transform.h.
#include "depth/distance_transform.h"

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace st {
namespace {

// floor(a / b) for b > 0 (C++ division truncates towards zero).
inline std::int64_t FloorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

}  // namespace

DistanceTransform ComputeDistanceTransform(int width, int height,
                                           std::span<const std::uint8_t> feature) {
  DistanceTransform out;
  ComputeDistanceTransform(width, height, feature, out);
  return out;
}

void ComputeDistanceTransform(int width, int height, std::span<const std::uint8_t> feature,
                              DistanceTransform& out) {
  assert(width >= 0 && height >= 0 && width < 32768 && height < 32768);
  const std::size_t n = static_cast<std::size_t>(width) * height;
  assert(feature.size() == n);
  out.width = width;
  out.height = height;
  out.nearest.assign(n, -1);
  out.squared.assign(n, -1);
  if (n == 0) return;

  // Phase 1: nearest feature row in the same column (ties: the one above). One wide strip of
  // columns per thread, walked row by row: long contiguous runs (narrow strips walked down
  // a power-of-two row stride thrash the cache). Columns are independent, so the split does
  // not change the result.
  out.column_row.resize(n);
  std::vector<std::int32_t>& row = out.column_row;
  const int strips = std::max(1, std::min(omp_get_max_threads(), (width + 63) / 64));
  const int strip_w = (width + strips - 1) / strips;
#pragma omp parallel for schedule(static)
  for (int sidx = 0; sidx < strips; ++sidx) {
    const int x0 = sidx * strip_w, x1 = std::min(width, x0 + strip_w);
    if (x0 >= x1) continue;
    std::vector<std::int32_t> last(x1 - x0, -1);
    for (int y = 0; y < height; ++y) {
      const std::size_t base = static_cast<std::size_t>(y) * width;
      for (int x = x0; x < x1; ++x) {
        if (feature[base + x]) last[x - x0] = y;
        row[base + x] = last[x - x0];
      }
    }
    std::fill(last.begin(), last.end(), -1);
    for (int y = height - 1; y >= 0; --y) {
      const std::size_t base = static_cast<std::size_t>(y) * width;
      for (int x = x0; x < x1; ++x) {
        if (feature[base + x]) last[x - x0] = y;
        const std::int32_t above = row[base + x], below = last[x - x0];
        if (above < 0 || (below >= 0 && below - y < y - above)) row[base + x] = below;
      }
    }
  }

  // Phase 2: per row, the lower envelope of f_i(x) = (x − i)² + g(i)². Columns without any
  // feature get g = width + height, larger than any real distance, so they never win over
  // a real one; a row whose winner has that g has no feature anywhere.
  const std::int64_t kInf = static_cast<std::int64_t>(width) + height;
#pragma omp parallel
  {
    std::vector<std::int64_t> g2(width);
    std::vector<int> s(width), t(width);
#pragma omp for schedule(static)
    for (int y = 0; y < height; ++y) {
      const std::size_t base = static_cast<std::size_t>(y) * width;
      for (int x = 0; x < width; ++x) {
        const std::int32_t r = row[base + x];
        const std::int64_t g = r < 0 ? kInf : (y - r);
        g2[x] = g * g;
      }
      auto f = [&](std::int64_t x, std::int64_t i) { return (x - i) * (x - i) + g2[i]; };
      // Sep(i, u): the last x where i is at least as good as u (i < u), so ties go to the
      // smaller column.
      // The quotient in double: the numerator is an integer below 2^53 and the divisor below
      // 2^17, so the rounded quotient is never within rounding of the next integer when the
      // exact one is not an integer: its floor is FloorDiv's, at a fraction of a 64-bit idiv.
      auto sep = [&](std::int64_t i, std::int64_t u) {
        const std::int64_t a = u * u - i * i + g2[u] - g2[i], b = 2 * (u - i);
        assert(FloorDiv(a, b) == static_cast<std::int64_t>(std::floor(double(a) / double(b))));
        return static_cast<std::int64_t>(std::floor(double(a) / double(b)));
      };
      int q = 0;
      s[0] = 0;
      t[0] = 0;
      for (int u = 1; u < width; ++u) {
        while (q >= 0 && f(t[q], s[q]) > f(t[q], u)) --q;
        if (q < 0) {
          q = 0;
          s[0] = u;
        } else {
          const std::int64_t w = 1 + sep(s[q], u);
          if (w < width) {
            ++q;
            s[q] = u;
            t[q] = static_cast<int>(w);
          }
        }
      }
      for (int u = width - 1; u >= 0; --u) {
        const int xs = s[q];
        const std::int32_t r = row[base + xs];
        if (r >= 0) {
          out.nearest[base + u] = r * width + xs;
          out.squared[base + u] = static_cast<std::int32_t>(f(u, xs));
        }
        if (u == t[q]) --q;
      }
    }
  }
}

}  // namespace st
