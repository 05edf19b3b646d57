#pragma once
// The toon model's parameters (thesis §3.3 toon rule, §4.1 acceptable range, §4.3 Eq. 4.3
// aggressiveness), defined once: every stage option struct that needs them holds a
// ToonParams (light solvers, offsets, depth objective, toon images, the baked keyframe), so a
// threshold or a ratio range is never repeated or defaulted twice.
//
//   bright ⇔ L·N + a·O > t        (toon_rule.h, the one function that decides it)
//
// t = threshold on L·N (dimensionless, in (−1, 1)); [ratio_lo, ratio_hi] the acceptable
// bright fraction of a segment; a = aggressiveness, the stored default strength of the
// per-vertex offsets O (0..1); colours linear RGB in [0, 1] (the reference renderer writes
// them as they are into its 8-bit buffer: value·255 rounded).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>

namespace st {

struct ToonParams {
  double threshold = 0.5;        // t (--threshold)
  double ratio_lo = 0.375;       // acceptable bright fraction (--ratio LO,HI)
  double ratio_hi = 0.625;
  double aggressiveness = 0.5;   // a (--aggressiveness): stored default for the offsets
  Eigen::Vector3d bright = Eigen::Vector3d(1.0, 1.0, 1.0);
  Eigen::Vector3d dark = Eigen::Vector3d(0.35, 0.35, 0.35);
};

// Empty when valid, else what is wrong (naming the command-line option).
std::string ValidateToonParams(const ToonParams& p);

// True when `ratio` lies in [lo, hi] (both ends included).
inline bool RatioInRange(double ratio, const ToonParams& p) {
  return ratio >= p.ratio_lo && ratio <= p.ratio_hi;
}

// Distance of a ratio from [lo, hi]; zero inside.
inline double RatioRangeDistance(double ratio, const ToonParams& p) {
  return ratio < p.ratio_lo ? p.ratio_lo - ratio : (ratio > p.ratio_hi ? ratio - p.ratio_hi : 0.0);
}

// The "in range" share of the bake report (interfaces.md `in_range*`): the fraction of the
// segments that cover at least one pixel (pixels[s] > 0) whose ratio lies in the range.
// Convention for no such segment: 0 (nothing was put in range; the report never claims a
// success it did not measure). `pixels` and `ratio` have one entry per segment.
double InRangeShare(std::span<const double> ratio, std::span<const std::int64_t> pixels,
                    const ToonParams& p);

}  // namespace st
