// The per-keyframe toon evaluator (thesis §3.3, §4.1, §4.3, §4.4). See toon_evaluator.h.
#include "toon/toon_evaluator.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

#include "toon/toon_rule.h"

namespace st {
namespace {

std::uint8_t Channel(double c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

// ComputeDepthError on the object's bounding box, returned on the whole image. Every feature
// is an object pixel, so the distance transform on the box gives each object pixel the same
// nearest feature and distance as on the whole image (its tie rules follow row and column
// order, which the crop keeps); the per-row sums are the same rows in the same order (rows
// outside the box add exact zeros). The whole-image transform spent most of its passes on
// background columns and rows.
DepthErrorField DepthErrorOnBox(int width, int height, std::span<const float> depth,
                                std::span<const std::uint8_t> object,
                                std::span<const std::uint8_t> feature) {
  std::vector<int> row_lo(height), row_hi(height);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* o = object.data() + static_cast<std::size_t>(y) * width;
    int first = width, last = -1;
    for (int x = 0; x < width; ++x)
      if (o[x]) first = std::min(first, x), last = x;
    row_lo[y] = first;
    row_hi[y] = last;
  }
  int x0 = width, x1 = -1, y0 = height, y1 = -1;
  for (int y = 0; y < height; ++y)
    if (row_hi[y] >= 0)
      x0 = std::min(x0, row_lo[y]), x1 = std::max(x1, row_hi[y]), y0 = std::min(y0, y), y1 = y;
  if (x1 < 0 || (x0 == 0 && y0 == 0 && x1 == width - 1 && y1 == height - 1))
    return ComputeDepthError(width, height, depth, object, feature);
  const int cw = x1 - x0 + 1, ch = y1 - y0 + 1;
  const std::size_t cn = static_cast<std::size_t>(cw) * ch;
  std::vector<float> cd(cn);
  std::vector<std::uint8_t> co(cn), cf(cn);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < ch; ++y) {
    const std::size_t i = static_cast<std::size_t>(y + y0) * width + x0,
                      j = static_cast<std::size_t>(y) * cw;
    std::copy_n(depth.data() + i, cw, cd.data() + j);
    std::copy_n(object.data() + i, cw, co.data() + j);
    std::copy_n(feature.data() + i, cw, cf.data() + j);
  }
  // The crop's statistics are the whole image's (every object pixel is in the crop); only the
  // per-pixel fields are placed back into the full image.
  DepthErrorField f = ComputeDepthError(cw, ch, cd, co, cf);
  const std::vector<float> crop_error = std::move(f.error);
  const std::vector<std::int32_t> crop_nearest = std::move(f.nearest);
  f.width = width;
  f.height = height;
  f.error.assign(static_cast<std::size_t>(width) * height, 0.f);
  f.nearest.assign(static_cast<std::size_t>(width) * height, -1);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) {
      const std::size_t i = static_cast<std::size_t>(y + y0) * width + (x + x0),
                        j = static_cast<std::size_t>(y) * cw + x;
      f.error[i] = crop_error[j];
      const std::int32_t q = crop_nearest[j];
      f.nearest[i] = q < 0 ? -1 : static_cast<std::int32_t>((q / cw + y0) * width + (q % cw + x0));
    }
  return f;
}

}  // namespace

ToonEvaluator::ToonEvaluator(const Mesh& mesh, const GBuffer& g, const Segmentation& seg,
                             const ToonParams& toon, const AlbedoImage* albedo)
    : width_(g.width), height_(g.height), toon_(toon), eye_(g.eye) {
  if (albedo != nullptr && !albedo->empty()) {
    assert(albedo->width == g.width && albedo->height == g.height);
    albedo_ = albedo->rgb;
    texture_edge_ = albedo->texture_edge;
    edge_contrast_ = albedo->edge_contrast;
  }
  assert(seg.width == g.width && seg.height == g.height);
  assert(seg.label.size() == g.pixel_count());
  const std::size_t n_px = g.pixel_count();
  const int n_seg = static_cast<int>(seg.count());
  vertex_count_ = mesh.positions.size();
  object_.assign(n_px, 0);
  depth_.assign(g.depth.begin(), g.depth.end());
  pixels_.assign(n_seg, 0);
  std::int64_t unlabeled = 0;
  bool all_valid = true;
  for (std::size_t i = 0; i < n_px; ++i) {
    if (!g.covered(i)) continue;
    object_[i] = 1;
    const std::int32_t t = g.triangle[i];
    if (static_cast<std::size_t>(t) >= mesh.triangles.size()) all_valid = false;
    const int s = seg.label[i];
    assert(s < n_seg);
    if (s >= 0)
      ++pixels_[s];
    else
      ++unlabeled;
  }
  has_triangles_ = all_valid && !mesh.triangles.empty();
  // Counting sort: segment after segment, then the unlabeled object pixels; row-major inside.
  begin_.assign(n_seg + 1, 0);
  for (int s = 0; s < n_seg; ++s) begin_[s + 1] = begin_[s] + pixels_[s];
  const std::int64_t total = begin_[n_seg] + unlabeled;
  for (auto* v : {&px_, &py_, &pz_, &nx_, &ny_, &nz_, &b0_, &b1_, &b2_}) v->resize(total);
  for (auto* v : {&v0_, &v1_, &v2_, &pixel_}) v->resize(total);
  std::vector<std::int64_t> cursor(begin_.begin(), begin_.end() - 1);
  std::int64_t rest = begin_[n_seg];
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (std::size_t i = 0; i < n_px; ++i) {
    if (!object_[i]) continue;
    const int s = seg.label[i];
    const std::int64_t k = s >= 0 ? cursor[s]++ : rest++;
    const Eigen::Vector3f& p = g.position[i];
    const Eigen::Vector3f& nn = g.normal[i];
    px_[k] = p.x(), py_[k] = p.y(), pz_[k] = p.z();
    nx_[k] = nn.x(), ny_[k] = nn.y(), nz_[k] = nn.z();
    pixel_[k] = static_cast<std::uint32_t>(i);
    if (s >= 0) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (begin_[n_seg] > 0) {
    center_ = (0.5f * (lo + hi)).cast<double>();
    radius_ = std::max(0.5 * static_cast<double>((hi - lo).norm()), 1e-12);
  }
  if (has_triangles_) {
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < total; ++k) {
      const Tri& tr = mesh.triangles[g.triangle[pixel_[k]]];
      const Eigen::Vector3d p(px_[k], py_[k], pz_[k]);
      const Eigen::Vector3d w = BarycentricInTriangle(p, mesh.positions[tr[0]],
                                                      mesh.positions[tr[1]], mesh.positions[tr[2]]);
      v0_[k] = tr[0], v1_[k] = tr[1], v2_[k] = tr[2];
      b0_[k] = static_cast<float>(w[0]);
      b1_[k] = static_cast<float>(w[1]);
      b2_[k] = static_cast<float>(w[2]);
    }
  }
  for (int s = 0; s < n_seg; ++s)
    for (std::int64_t b = begin_[s]; b < begin_[s + 1]; b += kToonChunk)
      chunks_.push_back({b, std::min(b + kToonChunk, begin_[s + 1]), s});
}

ToonEvaluator ToonEvaluator::Subsampled(int stride) const {
  return Subsampled(stride, stride / 2, stride / 2);
}

ToonEvaluator ToonEvaluator::Subsampled(int stride, int phase_x, int phase_y) const {
  assert(stride >= 1 && phase_x >= 0 && phase_x < stride && phase_y >= 0 && phase_y < stride);
  if (stride == 1) return *this;
  ToonEvaluator r;
  r.toon_ = toon_;
  r.eye_ = eye_;
  r.has_triangles_ = has_triangles_;
  r.vertex_count_ = vertex_count_;
  r.center_ = center_;
  r.radius_ = radius_;
  const int w = std::max(1, width_ / stride), h = std::max(1, height_ / stride);
  r.width_ = w;
  r.height_ = h;
  // Full pixel → sample index.
  std::vector<std::int64_t> sample_of(object_.size(), -1);
  for (std::int64_t k = 0; k < samples(); ++k) sample_of[pixel_[k]] = k;
  r.object_.assign(static_cast<std::size_t>(w) * h, 0);
  r.depth_.assign(static_cast<std::size_t>(w) * h, 0.f);
  r.begin_.assign(1, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t full =
          static_cast<std::size_t>(y * stride + phase_y) * width_ + (x * stride + phase_x);
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      r.depth_[i] = depth_[full];
      const std::int64_t k = sample_of[full];
      if (k < 0) continue;
      r.object_[i] = 1;
      r.px_.push_back(px_[k]), r.py_.push_back(py_[k]), r.pz_.push_back(pz_[k]);
      r.nx_.push_back(nx_[k]), r.ny_.push_back(ny_[k]), r.nz_.push_back(nz_[k]);
      r.b0_.push_back(b0_[k]), r.b1_.push_back(b1_[k]), r.b2_.push_back(b2_[k]);
      r.v0_.push_back(v0_[k]), r.v1_.push_back(v1_[k]), r.v2_.push_back(v2_[k]);
      r.pixel_.push_back(static_cast<std::uint32_t>(i));
    }
  if (!albedo_.empty()) {  // the albedo at the sampled pixels, edges of the coarse image
    r.albedo_.assign(3 * r.object_.size(), 1.f);
    for (std::int64_t k = 0; k < r.samples(); ++k) {
      const std::size_t i = r.pixel_[k];
      const std::size_t full = static_cast<std::size_t>((i / w) * stride + phase_y) * width_ +
                               (i % w) * stride + phase_x;
      std::copy_n(&albedo_[3 * full], 3, &r.albedo_[3 * i]);
    }
    r.edge_contrast_ = edge_contrast_;
    r.texture_edge_ = FindTextureEdges(w, h, r.albedo_, r.object_, edge_contrast_);
  }
  return r;
}

int ToonEvaluator::segment_of(std::int64_t k) const {
  if (k >= segment_samples()) return -1;
  return static_cast<int>(std::upper_bound(begin_.begin(), begin_.end(), k) - begin_.begin()) - 1;
}

void ToonEvaluator::Dots(const Eigen::Vector3d& light, std::vector<float>* dot) const {
  const std::int64_t n = samples();
  dot->resize(static_cast<std::size_t>(n));
  const float lx = static_cast<float>(light.x()), ly = static_cast<float>(light.y()),
              lz = static_cast<float>(light.z());
  float* d = dot->data();
#pragma omp parallel for simd schedule(static)
  for (std::int64_t k = 0; k < n; ++k)
    d[k] = ToonDot(lx - px_[k], ly - py_[k], lz - pz_[k], nx_[k], ny_[k], nz_[k]);
}

void ToonEvaluator::OffsetTerms(std::span<const double> offsets, double aggressiveness,
                                std::vector<float>* term) const {
  const std::int64_t n = samples();
  term->assign(static_cast<std::size_t>(n), 0.f);
  if (offsets.empty() || !has_triangles_ || aggressiveness == 0) return;
  assert(offsets.size() == vertex_count_);
  const float a = static_cast<float>(aggressiveness);
  float* t = term->data();
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) t[k] = a * Offset(k, offsets);
}

ToonRatios ToonEvaluator::RatiosFrom(std::span<const float> dot,
                                     std::span<const float> offset_term,
                                     double threshold_shift) const {
  assert(static_cast<std::int64_t>(dot.size()) >= segment_samples());
  const bool with_offsets = !offset_term.empty();
  const float t = static_cast<float>(toon_.threshold + threshold_shift);
  const int n_chunks = static_cast<int>(chunks_.size());
  std::vector<std::int64_t> part(n_chunks, 0);
#pragma omp parallel for schedule(static)
  for (int c = 0; c < n_chunks; ++c) {
    std::int64_t bright = 0;
    for (std::int64_t k = chunks_[c].begin; k < chunks_[c].end; ++k)
      bright += ToonBright(dot[k], with_offsets ? offset_term[k] : 0.f, t) ? 1 : 0;
    part[c] = bright;
  }
  ToonRatios r;
  r.bright.assign(pixels_.size(), 0);
  r.ratio.assign(pixels_.size(), 0.0);
  for (int c = 0; c < n_chunks; ++c) r.bright[chunks_[c].segment] += part[c];
  for (std::size_t s = 0; s < pixels_.size(); ++s)
    if (pixels_[s] > 0) r.ratio[s] = static_cast<double>(r.bright[s]) / pixels_[s];
  return r;
}

ToonRatios ToonEvaluator::Ratios(const Eigen::Vector3d& light, std::span<const double> offsets,
                                 double aggressiveness) const {
  std::vector<float> dot, term;
  Dots(light, &dot);
  const bool with_offsets = !offsets.empty() && has_triangles_ && aggressiveness != 0;
  if (with_offsets) OffsetTerms(offsets, aggressiveness, &term);
  return RatiosFrom(dot, term);
}

double ToonEvaluator::InRange(std::span<const double> ratio) const {
  return InRangeShare(ratio, pixels_, toon_);
}

std::vector<std::uint8_t> ToonEvaluator::Shade(const Eigen::Vector3d& light,
                                               std::span<const double> offsets,
                                               double aggressiveness) const {
  std::vector<std::uint8_t> shade(object_.size(),
                                  static_cast<std::uint8_t>(ToonShade::kBackground));
  const bool with_offsets = !offsets.empty() && has_triangles_ && aggressiveness != 0;
  assert(!with_offsets || offsets.size() == vertex_count_);
  const float lx = static_cast<float>(light.x()), ly = static_cast<float>(light.y()),
              lz = static_cast<float>(light.z()), t = static_cast<float>(toon_.threshold),
              a = static_cast<float>(aggressiveness);
  // Per block of samples: the dots in one vectorized loop, the offset terms (a gather per
  // vertex), then the scatter to the image; the same float operations per sample as one
  // fused loop, so the same shade.
  constexpr std::int64_t kBlock = 512;
  const std::int64_t n = samples(), blocks = (n + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < blocks; ++b) {
    const std::int64_t k0 = b * kBlock, m = std::min(kBlock, n - k0);
    float d[kBlock], o[kBlock];
    const float *X = px_.data() + k0, *Y = py_.data() + k0, *Z = pz_.data() + k0,
                *NX = nx_.data() + k0, *NY = ny_.data() + k0, *NZ = nz_.data() + k0;
#pragma omp simd
    for (std::int64_t j = 0; j < m; ++j)
      d[j] = ToonDot(lx - X[j], ly - Y[j], lz - Z[j], NX[j], NY[j], NZ[j]);
    for (std::int64_t j = 0; j < m; ++j) o[j] = with_offsets ? a * Offset(k0 + j, offsets) : 0.f;
    const std::uint32_t* pix = pixel_.data() + k0;
    for (std::int64_t j = 0; j < m; ++j)
      shade[pix[j]] = static_cast<std::uint8_t>(ToonBright(d[j], o[j], t) ? ToonShade::kBright
                                                                          : ToonShade::kDark);
  }
  return shade;
}

Image8 ToonEvaluator::ToonImage(std::span<const std::uint8_t> shade) const {
  assert(shade.size() == object_.size());
  Image8 img(width_, height_, 3);
  const std::uint8_t colours[3][3] = {
      {255, 255, 255},
      {Channel(toon_.dark.x()), Channel(toon_.dark.y()), Channel(toon_.dark.z())},
      {Channel(toon_.bright.x()), Channel(toon_.bright.y()), Channel(toon_.bright.z())}};
  const std::int64_t n = static_cast<std::int64_t>(shade.size());
  std::uint8_t* out = img.pixels.data();
  const Eigen::Vector3f tones[2] = {toon_.dark.cast<float>(), toon_.bright.cast<float>()};
  const bool albedo = !albedo_.empty();
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const std::uint8_t* c = colours[std::min<int>(shade[i], 2)];
    out[3 * i] = c[0], out[3 * i + 1] = c[1], out[3 * i + 2] = c[2];
    // tone × albedo (surface_albedo.h), float as the GPU
    if (!albedo || shade[i] == static_cast<std::uint8_t>(ToonShade::kBackground)) continue;
    const Eigen::Vector3f a(albedo_[3 * i], albedo_[3 * i + 1], albedo_[3 * i + 2]);
    const Eigen::Vector3f shown = ToonShown(tones[shade[i] == 2 ? 1 : 0], a);
    for (int ch = 0; ch < 3; ++ch) out[3 * i + ch] = Channel(shown[ch]);
  }
  return img;
}

std::vector<std::uint8_t> ToonEvaluator::FeatureMask(std::span<const std::uint8_t> shade) const {
  assert(shade.size() == object_.size());
  const int w = width_, h = height_;
  std::vector<std::uint8_t> feature(shade.size(), 0);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < h; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * w;
    // A neighbour differs when it is background (the silhouette) or has the other shade.
    auto differs = [&](int xa, int xb) {
      return shade[base + xb] == static_cast<std::uint8_t>(ToonShade::kBackground) ||
             shade[base + xa] != shade[base + xb];
    };
    for (int x = 0; x < w; ++x) {
      if (!object_[base + x]) continue;
      feature[base + x] = (x > 0 && differs(x, x - 1)) || (x + 1 < w && differs(x, x + 1)) ||
                          (!texture_edge_.empty() && texture_edge_[base + x]);
    }
  }
  return feature;
}

DepthMetrics ToonEvaluator::Depth(const Eigen::Vector3d& light, std::span<const double> offsets,
                                  double aggressiveness, const DepthScratch& scratch) const {
  std::vector<std::uint8_t> shade = Shade(light, offsets, aggressiveness);
  if (!scratch.lines.empty()) {
    assert(scratch.lines.size() == shade.size());
    constexpr std::uint8_t kLineTone = 3;  // not a ToonShade: the line colour (DepthScratch)
    // Over object pixels only: a line over the background (a contour's outer half) is no
    // surface, and painted there in the line tone it hid the silhouette — a silhouette pixel
    // under the line saw "the same tone" beside it and stopped being a feature (fandisk 256²:
    // every lined E_h came out as one constant, whatever the light).
    constexpr auto kBackground = static_cast<std::uint8_t>(ToonShade::kBackground);
    for (std::size_t p = 0; p < shade.size(); ++p)
      if (scratch.lines[p] && shade[p] != kBackground) shade[p] = kLineTone;
  }
  const std::vector<std::uint8_t> feat = FeatureMask(shade);
  DepthErrorField f = DepthErrorOnBox(width_, height_, depth_, object_, feat);
  std::span<const float> warm;
  if (scratch.perceived != nullptr && scratch.perceived->size() == object_.size())
    warm = *scratch.perceived;
  HarmonicWorkspace local;
  HarmonicDepth hd;
  ComputeHarmonicDepth(width_, height_, depth_, object_, feat, f, {}, warm,
                       scratch.workspace != nullptr ? *scratch.workspace : local, hd);
  DepthMetrics m;
  m.mse = f.normalized_mse;
  m.mse_harmonic = hd.normalized_mse;
  m.feature_fraction = f.object_pixels ? double(f.feature_pixels) / double(f.object_pixels) : 0.0;
  m.harmonic_iterations = hd.iterations;
  if (scratch.perceived != nullptr) *scratch.perceived = std::move(hd.perceived);
  if (scratch.field != nullptr) {
    if (scratch.field_without_nearest) std::vector<std::int32_t>().swap(f.nearest);
    *scratch.field = std::move(f);
  }
  return m;
}

}  // namespace st
