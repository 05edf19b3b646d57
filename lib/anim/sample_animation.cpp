#include "anim/sample_animation.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace st::anim {
namespace {

int ExpectedWidth(Path path) {
  switch (path) {
    case Path::kTranslation:
    case Path::kScale:
      return 3;
    case Path::kRotation:
      return 4;
    case Path::kWeights:
      return 0;  // any positive width
  }
  return 0;
}

size_t ElementsPerKey(const Sampler& s) { return s.interpolation == Interpolation::kCubicSpline ? 3 : 1; }

// Index k of the interval [times[k], times[k+1]] holding t, and the fraction u in [0, 1].
// Precondition: times[0] < t < times.back().
void FindInterval(const std::vector<float>& times, double t, size_t* k, double* u) {
  auto it = std::upper_bound(times.begin(), times.end(), static_cast<float>(t));
  size_t hi = static_cast<size_t>(it - times.begin());
  hi = std::clamp<size_t>(hi, 1, times.size() - 1);
  *k = hi - 1;
  const double t0 = times[*k], t1 = times[hi];
  *u = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
}

// Value element `e` (0 in-tangent, 1 value, 2 out-tangent for CUBICSPLINE; 0 otherwise) of
// key k, as doubles.
std::vector<double> Element(const Sampler& s, size_t k, size_t e) {
  const size_t w = static_cast<size_t>(s.width);
  const size_t base = (k * ElementsPerKey(s) + e) * w;
  return std::vector<double>(s.values.begin() + base, s.values.begin() + base + w);
}

size_t ValueElement(const Sampler& s) { return s.interpolation == Interpolation::kCubicSpline ? 1 : 0; }

void NormalizeQuaternion(std::vector<double>* q) {
  double n = 0;
  for (double c : *q) n += c * c;
  n = std::sqrt(n);
  if (n > 0) {
    for (double& c : *q) c /= n;
  } else {
    *q = {0, 0, 0, 1};
  }
}

std::vector<double> Slerp(std::vector<double> a, std::vector<double> b, double u) {
  Eigen::Quaterniond qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
  qa.normalize();
  qb.normalize();
  // Eigen's slerp takes the shorter arc and falls back to lerp for nearly equal rotations.
  const Eigen::Quaterniond q = qa.slerp(u, qb).normalized();
  return {q.x(), q.y(), q.z(), q.w()};
}

std::vector<double> Hermite(const Sampler& s, size_t k, double u, double dt) {
  const std::vector<double> v0 = Element(s, k, 1), b0 = Element(s, k, 2);
  const std::vector<double> a1 = Element(s, k + 1, 0), v1 = Element(s, k + 1, 1);
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
  const double h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  std::vector<double> out(v0.size());
  for (size_t i = 0; i < out.size(); ++i) {
    out[i] = h00 * v0[i] + h10 * dt * b0[i] + h01 * v1[i] + h11 * dt * a1[i];
  }
  return out;
}

}  // namespace

Status ValidateSampler(const Sampler& s, Path path, const std::string& where) {
  const size_t n = s.times.size();
  if (n == 0) return InvalidInput(where + ": the sampler has no keyframes");
  if (s.interpolation == Interpolation::kCubicSpline && n < 2) {
    return InvalidInput(where + ": CUBICSPLINE needs at least 2 keyframes, it has 1");
  }
  const int want = ExpectedWidth(path);
  if (s.width <= 0 || (want != 0 && s.width != want)) {
    return InvalidInput(where + ": output has " + std::to_string(s.width) +
                        " components per key, the target path needs " +
                        (want ? std::to_string(want) : std::string("at least 1")));
  }
  const size_t expected = n * ElementsPerKey(s) * static_cast<size_t>(s.width);
  if (s.values.size() != expected) {
    return InvalidInput(where + ": output has " + std::to_string(s.values.size()) +
                        " floats, " + std::to_string(n) + " keys need " +
                        std::to_string(expected));
  }
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(s.times[k]) || s.times[k] < 0 || (k > 0 && !(s.times[k] > s.times[k - 1]))) {
      return InvalidInput(where + ": key time " + std::to_string(k) +
                          " is negative, not finite or not after the previous one "
                          "(times must be >= 0 and strictly increasing)");
    }
  }
  for (float v : s.values) {
    if (!std::isfinite(v)) return InvalidInput(where + ": output holds a non-finite value");
  }
  return Status::Ok();
}

Status ValidateAnimation(const Animation& a, int node_count, const std::string& where) {
  for (size_t i = 0; i < a.channels.size(); ++i) {
    const Channel& c = a.channels[i];
    const std::string at = where + ".channels[" + std::to_string(i) + "]";
    if (c.node < 0 || c.node >= node_count) {
      return InvalidInput(at + ": target node " + std::to_string(c.node) + " does not exist");
    }
    if (c.sampler < 0 || c.sampler >= static_cast<int>(a.samplers.size())) {
      return InvalidInput(at + ": sampler " + std::to_string(c.sampler) + " does not exist");
    }
    Status st = ValidateSampler(a.samplers[static_cast<size_t>(c.sampler)], c.path,
                                where + ".samplers[" + std::to_string(c.sampler) + "]");
    if (!st.ok()) return st;
  }
  return Status::Ok();
}

std::vector<double> SampleAt(const Sampler& s, Path path, double t) {
  assert(!s.times.empty());
  const bool rotation = path == Path::kRotation;
  std::vector<double> out;
  if (s.times.size() == 1 || t <= s.times.front()) {
    out = Element(s, 0, ValueElement(s));
  } else if (t >= s.times.back()) {
    out = Element(s, s.times.size() - 1, ValueElement(s));
  } else {
    size_t k = 0;
    double u = 0;
    FindInterval(s.times, t, &k, &u);
    switch (s.interpolation) {
      case Interpolation::kStep:
        out = Element(s, u >= 1.0 ? k + 1 : k, 0);
        break;
      case Interpolation::kLinear:
        if (rotation) return Slerp(Element(s, k, 0), Element(s, k + 1, 0), u);
        out = Element(s, k, 0);
        {
          const std::vector<double> b = Element(s, k + 1, 0);
          for (size_t i = 0; i < out.size(); ++i) out[i] += u * (b[i] - out[i]);
        }
        break;
      case Interpolation::kCubicSpline:
        out = Hermite(s, k, u, static_cast<double>(s.times[k + 1]) - s.times[k]);
        break;
    }
  }
  if (rotation) NormalizeQuaternion(&out);
  return out;
}

double AnimationStart(const Animation& a) {
  double t = 0;
  bool any = false;
  for (const Sampler& s : a.samplers) {
    if (s.times.empty()) continue;
    t = any ? std::min<double>(t, s.times.front()) : s.times.front();
    any = true;
  }
  return t;
}

double AnimationEnd(const Animation& a) {
  double t = 0;
  for (const Sampler& s : a.samplers) {
    if (!s.times.empty()) t = std::max<double>(t, s.times.back());
  }
  return t;
}

}  // namespace st::anim
