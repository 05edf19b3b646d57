// Packing and evaluation of the light stage's cached G-buffer pixels (thesis §4.1.2, §4.5.2).
#include "light/light_problem.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "toon/toon_rule.h"

namespace st {
namespace {

// Float sums over blocks of kBlock pixels, double across blocks. Within a block the per-pixel
// terms are computed by a loop that vectorizes (this file is compiled with -fno-math-errno
// -fno-trapping-math, lib/light/CMakeLists.txt, so that std::sqrt is one instruction and not a
// call that may set errno, and the toon rule's guarded division may run unguarded and be
// selected) into small arrays, which are then summed in pixel order: the same float additions
// in the same order as one scalar loop, so the results do not depend on the vector width.
constexpr std::int64_t kBlock = 256;

struct Partial {
  std::int64_t bright = 0;
  double gx = 0, gy = 0, gz = 0;
};

Mesh NoMesh() { return Mesh{}; }

}  // namespace

LightProblem::LightProblem(const ToonEvaluator& evaluator) : ev_(&evaluator) {}

LightProblem::LightProblem(const GBuffer& g, const Segmentation& seg, const ToonParams& toon)
    : owned_(std::make_unique<ToonEvaluator>(NoMesh(), g, seg, toon)), ev_(owned_.get()) {}

void LightProblem::Evaluate(const Eigen::Vector3d& light, LightEvaluation* out,
                            bool with_gradient) const {
  const std::span<const ToonEvaluator::Chunk> chunks_ = ev_->chunks();
  const int n_chunks = static_cast<int>(chunks_.size());
  std::vector<Partial> part(n_chunks);
  const float lx = static_cast<float>(light.x()), ly = static_cast<float>(light.y()),
              lz = static_cast<float>(light.z()), t = static_cast<float>(toon().threshold);
  const float *px = ev_->px(), *py = ev_->py(), *pz = ev_->pz();
  const float *nx = ev_->nx(), *ny = ev_->ny(), *nz = ev_->nz();
#pragma omp parallel for schedule(static)
  for (int c = 0; c < n_chunks; ++c) {
    const std::int64_t b = chunks_[c].begin, e = chunks_[c].end;
    int bright = 0;
    if (!with_gradient) {
#pragma omp simd reduction(+ : bright)
      for (std::int64_t i = b; i < e; ++i) {
        const float dx = lx - px[i], dy = ly - py[i], dz = lz - pz[i];
        bright += ToonBright(ToonDot(dx, dy, dz, nx[i], ny[i], nz[i]), 0.f, t) ? 1 : 0;
      }
      part[c].bright = bright;
      continue;
    }
    // Float sums over blocks of kBlock pixels (so the loop vectorizes), double across blocks
    // (so a million pixels lose no precision); the order is fixed by the chunk alone.
    double gx = 0, gy = 0, gz = 0;
    alignas(64) float tx[kBlock], ty[kBlock], tz[kBlock];
    for (std::int64_t bb = b; bb < e; bb += kBlock) {
      const int m = static_cast<int>(std::min(kBlock, e - bb));
#pragma omp simd reduction(+ : bright)
      for (int j = 0; j < m; ++j) {
        const std::int64_t i = bb + j;
        const float dx = lx - px[i], dy = ly - py[i], dz = lz - pz[i];
        const float ll = dx * dx + dy * dy + dz * dz;
        const float len = std::sqrt(ll);
        const float ln = dx * nx[i] + dy * ny[i] + dz * nz[i];
        bright += ToonBright(ToonDot(dx, dy, dz, nx[i], ny[i], nz[i]), 0.f, t) ? 1 : 0;
        // Eq. 4.2: (n − (l·n)/(l·l)·l) / |l|; one sqrt and one division per pixel.
        const float inv = 1.0f / len, k = ln * inv * inv;
        tx[j] = (nx[i] - k * dx) * inv;
        ty[j] = (ny[i] - k * dy) * inv;
        tz[j] = (nz[i] - k * dz) * inv;
      }
      float fx = 0, fy = 0, fz = 0;
      for (int j = 0; j < m; ++j) fx += tx[j], fy += ty[j], fz += tz[j];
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
    out->ratio[s] = pixels(s) > 0 ? static_cast<double>(out->bright[s]) / pixels(s) : 0.0;
}

void LightProblem::EvaluateSmooth(const Eigen::Vector3d& light, double width,
                                  SmoothLightEvaluation* out, bool with_derivative) const {
  assert(width > 0);
  const std::span<const ToonEvaluator::Chunk> chunks_ = ev_->chunks();
  struct SmoothPartial {
    std::int64_t bright = 0;
    double f = 0, gx = 0, gy = 0, gz = 0;
  };
  const int n_chunks = static_cast<int>(chunks_.size());
  std::vector<SmoothPartial> part(n_chunks);
  const float lx = static_cast<float>(light.x()), ly = static_cast<float>(light.y()),
              lz = static_cast<float>(light.z()), t = static_cast<float>(toon().threshold),
              inv_w = static_cast<float>(1.0 / width);
  const float *px = ev_->px(), *py = ev_->py(), *pz = ev_->pz();
  const float *nx = ev_->nx(), *ny = ev_->ny(), *nz = ev_->nz();
#pragma omp parallel for schedule(static)
  for (int c = 0; c < n_chunks; ++c) {
    const std::int64_t b = chunks_[c].begin, e = chunks_[c].end;
    double f = 0, gx = 0, gy = 0, gz = 0;
    int bright = 0;
    alignas(64) float tf[kBlock], tx[kBlock], ty[kBlock], tz[kBlock];
    for (std::int64_t bb = b; bb < e; bb += kBlock) {
      const int m = static_cast<int>(std::min(kBlock, e - bb));
#pragma omp simd reduction(+ : bright)
      for (int j = 0; j < m; ++j) {
        const std::int64_t i = bb + j;
        const float dx = lx - px[i], dy = ly - py[i], dz = lz - pz[i];
        const float ll = dx * dx + dy * dy + dz * dz;
        const float len = std::sqrt(ll), inv = 1.0f / len;
        const float ln = dx * nx[i] + dy * ny[i] + dz * nz[i];
        // The one toon rule, as in Evaluate: identical counts.
        bright += ToonBright(ToonDot(dx, dy, dz, nx[i], ny[i], nz[i]), 0.f, t) ? 1 : 0;
        // Algebraic sigmoid S(x) = ½ + ½ x/√(1+x²): no exp (vectorizes) and heavy tails, so
        // even a fully bright or dark segment still has a gradient pointing toward the range.
        const float x = (ln * inv - t) * inv_w;
        const float q = 1.0f / std::sqrt(1.0f + x * x);
        tf[j] = 0.5f + 0.5f * x * q;
        // dS/dlight = S'(x)/width · Eq. 4.2, S'(x) = ½ (1+x²)^(−3/2).
        const float ds = 0.5f * q * q * q * inv_w * inv;
        const float k = ln * inv * inv;
        tx[j] = ds * (nx[i] - k * dx);
        ty[j] = ds * (ny[i] - k * dy);
        tz[j] = ds * (nz[i] - k * dz);
      }
      float ff = 0, fx = 0, fy = 0, fz = 0;
      for (int j = 0; j < m; ++j) ff += tf[j], fx += tx[j], fy += ty[j], fz += tz[j];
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
    const double np = static_cast<double>(pixels(s));
    if (np == 0) continue;
    out->ratio[s] = static_cast<double>(out->bright[s]) / np;
    out->fraction[s] /= np;
    if (with_derivative) out->d_fraction[s] /= np;
  }
}

}  // namespace st
