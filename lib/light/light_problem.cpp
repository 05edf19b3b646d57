// Packing and evaluation of the light stage's cached G-buffer pixels (thesis §4.1.2, §4.5.2).
#include "light/light_problem.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace st {
namespace {

// Fixed chunk length: large enough to amortize the per-chunk bookkeeping, small enough to
// give two cores many chunks on a 1024² buffer. Chunks never depend on the thread count.
constexpr std::int64_t kChunk = 8192;
constexpr std::int64_t kBlock = 256;

// The toon rule L·N > t with L = l/|l|, written without sqrt or division (ln = l·n,
// ll = l·l): for t ≥ 0, ln > 0 and ln² > t²·ll; for t < 0, ln ≥ 0 or ln² < t²·ll. Every
// loop uses this one predicate, so hard counts agree bit for bit between passes.
inline int Bright(float ln, float ll, float t) {
  const float a = ln * ln, b = t * t * ll;
  return t >= 0 ? (ln > 0 && a > b ? 1 : 0) : (ln >= 0 || a < b ? 1 : 0);
}

struct Partial {
  std::int64_t bright = 0;
  double gx = 0, gy = 0, gz = 0;
};

}  // namespace

LightProblem::LightProblem(const GBuffer& g, const Segmentation& seg) {
  assert(seg.width == g.width && seg.height == g.height);
  assert(seg.label.size() == g.pixel_count());
  eye_ = g.eye;
  const int n_seg = static_cast<int>(seg.count());
  pixels_.assign(n_seg, 0);
  for (std::size_t i = 0; i < seg.label.size(); ++i) {
    const int s = seg.label[i];
    if (s < 0 || !g.covered(i)) continue;
    assert(s < n_seg);
    ++pixels_[s];
  }
  // Counting sort into segment order, pixels of one segment in row-major order.
  std::vector<std::int64_t> offset(n_seg + 1, 0);
  for (int s = 0; s < n_seg; ++s) offset[s + 1] = offset[s] + pixels_[s];
  const std::int64_t total = offset[n_seg];
  for (auto* v : {&px_, &py_, &pz_, &nx_, &ny_, &nz_}) v->resize(total);
  std::vector<std::int64_t> cursor(offset.begin(), offset.end() - 1);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (std::size_t i = 0; i < seg.label.size(); ++i) {
    const int s = seg.label[i];
    if (s < 0 || !g.covered(i)) continue;
    const std::int64_t k = cursor[s]++;
    const Eigen::Vector3f& p = g.position[i];
    const Eigen::Vector3f& n = g.normal[i];
    px_[k] = p.x(), py_[k] = p.y(), pz_[k] = p.z();
    nx_[k] = n.x(), ny_[k] = n.y(), nz_[k] = n.z();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (total > 0) {
    center_ = (0.5f * (lo + hi)).cast<double>();
    radius_ = std::max(0.5 * static_cast<double>((hi - lo).norm()), 1e-12);
  }
  for (int s = 0; s < n_seg; ++s)
    for (std::int64_t b = offset[s]; b < offset[s + 1]; b += kChunk)
      chunks_.push_back({b, std::min(b + kChunk, offset[s + 1]), s});
}

void LightProblem::Evaluate(const Eigen::Vector3d& light, double threshold, LightEvaluation* out,
                            bool with_gradient) const {
  const int n_chunks = static_cast<int>(chunks_.size());
  std::vector<Partial> part(n_chunks);
  const float lx = static_cast<float>(light.x()), ly = static_cast<float>(light.y()),
              lz = static_cast<float>(light.z()), t = static_cast<float>(threshold);
  const float *px = px_.data(), *py = py_.data(), *pz = pz_.data();
  const float *nx = nx_.data(), *ny = ny_.data(), *nz = nz_.data();
#pragma omp parallel for schedule(static)
  for (int c = 0; c < n_chunks; ++c) {
    const std::int64_t b = chunks_[c].begin, e = chunks_[c].end;
    int bright = 0;
    if (!with_gradient) {
#pragma omp simd reduction(+ : bright)
      for (std::int64_t i = b; i < e; ++i) {
        const float dx = lx - px[i], dy = ly - py[i], dz = lz - pz[i];
        const float ln = dx * nx[i] + dy * ny[i] + dz * nz[i];
        bright += Bright(ln, dx * dx + dy * dy + dz * dz, t);
      }
      part[c].bright = bright;
      continue;
    }
    // Float sums over blocks of kBlock pixels (so the loop vectorizes), double across blocks
    // (so a million pixels lose no precision); the order is fixed by the chunk alone.
    double gx = 0, gy = 0, gz = 0;
    for (std::int64_t bb = b; bb < e; bb += kBlock) {
      const std::int64_t be = std::min(bb + kBlock, e);
      float fx = 0, fy = 0, fz = 0;
#pragma omp simd reduction(+ : bright, fx, fy, fz)
      for (std::int64_t i = bb; i < be; ++i) {
        const float dx = lx - px[i], dy = ly - py[i], dz = lz - pz[i];
        const float ll = dx * dx + dy * dy + dz * dz;
        const float len = std::sqrt(ll);
        const float ln = dx * nx[i] + dy * ny[i] + dz * nz[i];
        bright += Bright(ln, ll, t);
        // Eq. 4.2: (n − (l·n)/(l·l)·l) / |l|; one sqrt and one division per pixel.
        const float inv = 1.0f / len, k = ln * inv * inv;
        fx += (nx[i] - k * dx) * inv;
        fy += (ny[i] - k * dy) * inv;
        fz += (nz[i] - k * dz) * inv;
      }
      gx += fx, gy += fy, gz += fz;
    }
    part[c] = {bright, gx, gy, gz};
  }
  const int n_seg = segment_count();
  out->bright.assign(n_seg, 0);
  out->ratio.assign(n_seg, 0.0);
  out->gradient.assign(with_gradient ? n_seg : 0, Eigen::Vector3d::Zero());
  for (int c = 0; c < n_chunks; ++c) {
    const int s = chunks_[c].segment;
    out->bright[s] += part[c].bright;
    if (with_gradient) out->gradient[s] += Eigen::Vector3d(part[c].gx, part[c].gy, part[c].gz);
  }
  for (int s = 0; s < n_seg; ++s)
    out->ratio[s] = pixels_[s] > 0 ? static_cast<double>(out->bright[s]) / pixels_[s] : 0.0;
}

void LightProblem::EvaluateSmooth(const Eigen::Vector3d& light, double threshold, double width,
                                  SmoothLightEvaluation* out, bool with_derivative) const {
  assert(width > 0);
  struct SmoothPartial {
    std::int64_t bright = 0;
    double f = 0, gx = 0, gy = 0, gz = 0;
  };
  const int n_chunks = static_cast<int>(chunks_.size());
  std::vector<SmoothPartial> part(n_chunks);
  const float lx = static_cast<float>(light.x()), ly = static_cast<float>(light.y()),
              lz = static_cast<float>(light.z()), t = static_cast<float>(threshold),
              inv_w = static_cast<float>(1.0 / width);
  const float *px = px_.data(), *py = py_.data(), *pz = pz_.data();
  const float *nx = nx_.data(), *ny = ny_.data(), *nz = nz_.data();
#pragma omp parallel for schedule(static)
  for (int c = 0; c < n_chunks; ++c) {
    const std::int64_t b = chunks_[c].begin, e = chunks_[c].end;
    double f = 0, gx = 0, gy = 0, gz = 0;
    int bright = 0;
    for (std::int64_t bb = b; bb < e; bb += kBlock) {
      const std::int64_t be = std::min(bb + kBlock, e);
      float ff = 0, fx = 0, fy = 0, fz = 0;
#pragma omp simd reduction(+ : ff, fx, fy, fz, bright)
      for (std::int64_t i = bb; i < be; ++i) {
        const float dx = lx - px[i], dy = ly - py[i], dz = lz - pz[i];
        const float ll = dx * dx + dy * dy + dz * dz;
        const float len = std::sqrt(ll), inv = 1.0f / len;
        const float ln = dx * nx[i] + dy * ny[i] + dz * nz[i];
        bright += Bright(ln, ll, t);  // the same predicate as Evaluate: identical counts
        // Algebraic sigmoid S(x) = ½ + ½ x/√(1+x²): no exp (vectorizes) and heavy tails, so
        // even a fully bright or dark segment still has a gradient pointing toward the range.
        const float x = (ln * inv - t) * inv_w;
        const float q = 1.0f / std::sqrt(1.0f + x * x);
        ff += 0.5f + 0.5f * x * q;
        // dS/dlight = S'(x)/width · Eq. 4.2, S'(x) = ½ (1+x²)^(−3/2).
        const float ds = 0.5f * q * q * q * inv_w * inv;
        const float k = ln * inv * inv;
        fx += ds * (nx[i] - k * dx);
        fy += ds * (ny[i] - k * dy);
        fz += ds * (nz[i] - k * dz);
      }
      f += ff, gx += fx, gy += fy, gz += fz;
    }
    part[c] = {bright, f, gx, gy, gz};
  }
  const int n_seg = segment_count();
  out->bright.assign(n_seg, 0);
  out->ratio.assign(n_seg, 0.0);
  out->fraction.assign(n_seg, 0.0);
  out->d_fraction.assign(with_derivative ? n_seg : 0, Eigen::Vector3d::Zero());
  for (int c = 0; c < n_chunks; ++c) {
    const int s = chunks_[c].segment;
    out->bright[s] += part[c].bright;
    out->fraction[s] += part[c].f;
    if (with_derivative) out->d_fraction[s] += Eigen::Vector3d(part[c].gx, part[c].gy, part[c].gz);
  }
  for (int s = 0; s < n_seg; ++s) {
    if (pixels_[s] == 0) continue;
    out->ratio[s] = static_cast<double>(out->bright[s]) / pixels_[s];
    out->fraction[s] /= static_cast<double>(pixels_[s]);
    if (with_derivative) out->d_fraction[s] /= static_cast<double>(pixels_[s]);
  }
}

}  // namespace st
