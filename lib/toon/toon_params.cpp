// The toon model's parameters. See toon_params.h.
#include "toon/toon_params.h"

#include <cmath>
#include <sstream>

namespace st {

std::string ValidateToonParams(const ToonParams& p) {
  std::ostringstream m;
  if (!(p.threshold > -1 && p.threshold < 1))
    m << "--threshold " << p.threshold << " must lie in (-1, 1)";
  else if (!(p.ratio_lo >= 0 && p.ratio_lo < p.ratio_hi && p.ratio_hi <= 1))
    m << "--ratio " << p.ratio_lo << "," << p.ratio_hi << " must satisfy 0 <= LO < HI <= 1";
  else if (!(p.aggressiveness >= 0 && p.aggressiveness <= 1))
    m << "--aggressiveness must be in [0, 1]";
  else
    for (const Eigen::Vector3d* c : {&p.bright, &p.dark})
      if (!(c->minCoeff() >= 0 && c->maxCoeff() <= 1)) {
        m << "toon colours must be linear RGB in [0, 1]";
        break;
      }
  return m.str();
}

double InRangeShare(std::span<const double> ratio, std::span<const std::int64_t> pixels,
                    const ToonParams& p) {
  std::size_t used = 0, in = 0;
  for (std::size_t s = 0; s < ratio.size() && s < pixels.size(); ++s) {
    if (pixels[s] <= 0) continue;
    ++used;
    in += RatioInRange(ratio[s], p) ? 1 : 0;
  }
  return used > 0 ? static_cast<double>(in) / static_cast<double>(used) : 0.0;
}

}  // namespace st
