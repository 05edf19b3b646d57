// Stereo-matcher depth model: OpenCV StereoSGBM (MODE_HH) on a toon stereo pair, scored
// against the rig's true disparity (issue 23). See stereo_matcher.h.
#include "depth/stereo_matcher.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <sstream>

namespace st {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool Covered(float z) {
  return std::isfinite(z) && z > 0;
}

// Luma of one pixel (StereoLuma); grey images pass through.
std::uint8_t Grey(const Image8& img, int x, int y) {
  const std::uint8_t* p = img.at(x, y);
  if (img.channels < 3) return p[0];
  return StereoLuma(p[0], p[1], p[2]);
}

// Peak memory (issue 20): in MODE_HH, cv::StereoSGBM::compute allocates full cost volumes,
// ≈ 4·W·H·D bytes for a W×H crop and D disparities, and frees them on return. Matches run side
// by side (MatchStereoBatch); a side view of a 369k-triangle mesh at 1024² needs ≈ 68 MB per
// match, two at once 137 MB, the process's peak. So matches whose volumes together would pass
// kSgbmBudgetBytes wait for each other (one alone always runs): the same numbers, matched one
// after the other only where two would not fit (two front views of that mesh, ≈ 28 MB each,
// still run at once). The budget is about half of a 1024² keyframe's own records.
constexpr std::size_t kSgbmBudgetBytes = std::size_t{64} << 20;

class SgbmBudget {
 public:
  void Acquire(std::size_t bytes) {
    std::unique_lock<std::mutex> lock(mutex_);
    freed_.wait(lock, [&] { return used_ == 0 || used_ + bytes <= kSgbmBudgetBytes; });
    used_ += bytes;
  }
  void Release(std::size_t bytes) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      used_ -= bytes;
    }
    freed_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable freed_;
  std::size_t used_ = 0;
};

SgbmBudget& ProcessSgbmBudget() {
  static SgbmBudget budget;
  return budget;
}

struct Box {
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max();
  int x1 = -1, y1 = -1;  // inclusive
  void Add(int x, int y) {
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  }
};

// 1 where an object pixel of the left eye is at Chebyshev distance > m from every "edge"
// pixel (background, depth edge, outside the image). Rows, then columns, in parallel.
std::vector<std::uint8_t> AwayFromEdges(int w, int h, const std::vector<std::uint8_t>& edge,
                                        int m) {
  // Row pass: any edge within ±m columns (prefix counts); then the same down the columns.
  std::vector<std::uint8_t> row_hit(edge.size(), 0), out(edge.size(), 0);
#pragma omp parallel
  {
    std::vector<int> prefix(static_cast<std::size_t>(std::max(w, h)) + 1);
#pragma omp for schedule(static)
    for (int y = 0; y < h; ++y) {
      const std::size_t b = static_cast<std::size_t>(y) * w;
      prefix[0] = 0;
      for (int x = 0; x < w; ++x) prefix[x + 1] = prefix[x] + edge[b + x];
      for (int x = 0; x < w; ++x) {
        const int lo = x - m, hi = x + m;
        row_hit[b + x] = lo < 0 || hi >= w || prefix[hi + 1] - prefix[lo] > 0;
      }
    }
#pragma omp for schedule(static)
    for (int x = 0; x < w; ++x) {
      prefix[0] = 0;
      for (int y = 0; y < h; ++y)
        prefix[y + 1] = prefix[y] + row_hit[static_cast<std::size_t>(y) * w + x];
      for (int y = 0; y < h; ++y) {
        const int lo = y - m, hi = y + m;
        out[static_cast<std::size_t>(y) * w + x] =
            !(lo < 0 || hi >= h || prefix[hi + 1] - prefix[lo] > 0);
      }
    }
  }
  return out;
}

int RoundUp16(int n) {
  return (n + 15) / 16 * 16;
}

// A pair's polyphase component of a full-size depth image (StereoPair::stride).
std::vector<float> DepthComponent(std::span<const float> full, int full_width, int width,
                                  int height, const StereoPair& p) {
  std::vector<float> out(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    const float* in = full.data() + static_cast<std::size_t>(y * p.stride + p.phase_y) * full_width;
    float* o = out.data() + static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x) o[x] = in[x * p.stride + p.phase_x];
  }
  return out;
}

}  // namespace

Image8 StereoGreyImage(const Image8& image) {
  Image8 out(image.width, image.height, 1);
  const std::size_t n = out.pixels.size(), c = static_cast<std::size_t>(image.channels);
  const std::uint8_t* p = image.pixels.data();
  if (c < 3)
    for (std::size_t i = 0; i < n; ++i) out.pixels[i] = p[i * c];
  else
    for (std::size_t i = 0; i < n; ++i)
      out.pixels[i] = StereoLuma(p[i * c], p[i * c + 1], p[i * c + 2]);
  return out;
}

double StereoDisparityPx(const StereoRig& rig, int height, double depth) {
  assert(depth > 0);
  const double f = 0.5 * height / std::tan(rig.center.fov_y_deg * std::numbers::pi / 360.0);
  return f * rig.ipd * (1.0 / depth - 1.0 / rig.convergence);
}

std::string ValidateStereoMatcherOptions(const StereoMatcherOptions& o) {
  std::ostringstream m;
  if (o.block_size < 1 || o.block_size > 31 || o.block_size % 2 == 0)
    m << "matcher block size must be odd, 1..31";
  else if (o.p1 < 0 || o.p2 <= o.p1)
    m << "matcher penalties must satisfy 0 <= P1 < P2";
  else if (o.uniqueness_ratio < 0 || o.uniqueness_ratio > 100 || o.search_slack_px < 0)
    m << "matcher uniqueness ratio must be in [0, 100] and the search slack >= 0";
  else if (!(o.edge_px > 0) || !(o.occlusion_tolerance >= 0))
    m << "matcher edge_px must be > 0 and occlusion_tolerance >= 0";
  else if (!std::isfinite(o.missing_error_px))
    m << "matcher missing_error_px must be finite";
  return m.str();
}

namespace {

// The true disparity's scale f·b for images `height` pixels high (StereoDisparityPx: d(z) =
// scale · (1/z − 1/C)).
double DisparityScale(const StereoRig& rig, int height) {
  return 0.5 * height / std::tan(rig.center.fov_y_deg * std::numbers::pi / 360.0) * rig.ipd;
}

// What a pair's match and score read apart from its images (issue 20): the true disparities,
// the search range and crop, and the scored pixels — all from the depths and the grid alone,
// so made once for the pairs of a batch that share them (MatchStereoBatch: the shadings of one
// keyframe's eyes).
struct PairGeometry {
  int w = 0, h = 0;  // the grid's size
  bool any = false;  // an object pixel in the left eye (else the score is 0)
  double dmin = 0, dmax = 0, miss_error = 0;
  int min_d = 0, num_d = 0, cx0 = 0, cx1 = -1, cy0 = 0, cy1 = -1;  // search; crop (inclusive)
  std::vector<std::uint32_t> scored;  // the scored pixels (y·w + x), row-major order
  std::vector<float> scored_truth;    // their true disparities
  std::vector<float> truth;           // every pixel's (NaN: background), kept for a field
};

// The pair's geometry (one pass each over the grid's pixels; the rows in parallel, the
// reductions exact, so the same for any thread count).
PairGeometry MakePairGeometry(const StereoPair& pair, const StereoRig& rig,
                              const StereoMatcherOptions& o, bool keep_truth) {
  const Image8& L = *pair.left;
  const int sg = pair.stride;
  PairGeometry g;
  const int w = g.w = L.width / sg, h = g.h = L.height / sg;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  // The component's depths (the full ones when the grid is every pixel).
  std::vector<float> left_component, right_component;
  std::span<const float> left_depth = pair.left_depth, right_depth = pair.right_depth;
  if (sg > 1) {
    left_component = DepthComponent(pair.left_depth, L.width, w, h, pair);
    right_component = DepthComponent(pair.right_depth, L.width, w, h, pair);
    left_depth = left_component;
    right_depth = right_component;
  }
  // True disparities, their range, the object's box in both eyes (per row, then in row order:
  // min and max are exact).
  const double scale = DisparityScale(rig, h), inv_c = 1.0 / rig.convergence;
  std::vector<float> truth(n, kNaN);
  struct Row {
    double dmin = std::numeric_limits<double>::infinity(), dmax = -dmin, lo = dmin, hi = -dmin;
    Box box;
  };
  std::vector<Row> rows(static_cast<std::size_t>(h));
#pragma omp parallel for schedule(static)
  for (int y = 0; y < h; ++y) {
    Row& row = rows[static_cast<std::size_t>(y)];
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (Covered(left_depth[i])) {
        const double d = scale * (1.0 / left_depth[i] - inv_c);
        truth[i] = static_cast<float>(d);
        row.dmin = std::min(row.dmin, d);
        row.dmax = std::max(row.dmax, d);
        row.box.Add(x, y);
      }
      if (Covered(right_depth[i])) {
        const double d = scale * (1.0 / right_depth[i] - inv_c);
        row.lo = std::min(row.lo, d);
        row.hi = std::max(row.hi, d);
        row.box.Add(x, y);
      }
    }
  }
  double dmin = std::numeric_limits<double>::infinity(), dmax = -dmin;
  double search_lo = dmin, search_hi = -dmin;
  Box box;
  for (const Row& row : rows) {
    dmin = std::min(dmin, row.dmin);
    dmax = std::max(dmax, row.dmax);
    search_lo = std::min(search_lo, row.lo);
    search_hi = std::max(search_hi, row.hi);
    if (row.box.x1 >= 0) {
      box.Add(row.box.x0, row.box.y0);
      box.Add(row.box.x1, row.box.y1);
    }
  }
  if (keep_truth) g.truth = truth;
  if (box.x1 < 0 || !std::isfinite(dmin)) return g;
  g.any = true;
  search_lo = std::min(search_lo, dmin);
  search_hi = std::max(search_hi, dmax);
  g.dmin = dmin;
  g.dmax = dmax;
  const double range = std::max(dmax - dmin, 1.0);
  g.miss_error = o.missing_error_px < 0 ? range : o.missing_error_px;

  // Search range and crop (both images cropped alike keep every disparity).
  g.min_d = static_cast<int>(std::floor(search_lo)) - o.search_slack_px;
  const int max_d = static_cast<int>(std::ceil(search_hi)) + o.search_slack_px;
  g.num_d = RoundUp16(std::max(16, max_d - g.min_d + 1));
  // OpenCV leaves the first max-disparity and the last |min-disparity| columns unmatched, so
  // the window may reach past the image: there it repeats the border column (the images'
  // content beyond the frame is unknown; pixels whose match lies outside are not scored).
  const int r = o.block_size / 2;
  g.cx0 = box.x0 - std::max(g.min_d + g.num_d, 0) - r - 2;
  g.cx1 = box.x1 + std::max(-g.min_d, 0) + r + 2;
  g.cy0 = std::max(0, box.y0 - r - 2), g.cy1 = std::min(h - 1, box.y1 + r + 2);

  // Silhouettes and depth edges, then the scored pixels.
  std::vector<std::uint8_t> edge(n, 0);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (std::isnan(truth[i])) {
        edge[i] = 1;
        continue;
      }
      auto jump = [&](std::size_t j) {
        return !std::isnan(truth[j]) && std::abs(truth[j] - truth[i]) > o.edge_px;
      };
      edge[i] = (x + 1 < w && jump(i + 1)) || (y + 1 < h && jump(i + w)) ||
                (x > 0 && jump(i - 1)) || (y > 0 && jump(i - w));
    }
  const int margin = o.margin_px >= 0 ? o.margin_px : r + 2;
  // (reused as the scored flags)
  std::vector<std::uint8_t> away = AwayFromEdges(w, h, edge, margin);
  std::vector<std::uint8_t>().swap(edge);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!away[i]) continue;
      const double z = left_depth[i], d = truth[i];
      // Visible in the right eye: the right pixel(s) at x − d show this depth.
      const double xr = x - d;
      bool visible = false;
      for (int xi : {static_cast<int>(std::floor(xr)), static_cast<int>(std::ceil(xr))}) {
        if (xi < 0 || xi >= w) continue;
        const float zr = right_depth[static_cast<std::size_t>(y) * w + xi];
        visible = visible || (Covered(zr) && std::abs(zr - z) <= o.occlusion_tolerance * z);
      }
      away[i] = visible;
    }
  for (std::size_t i = 0; i < n; ++i)
    if (away[i]) {
      g.scored.push_back(static_cast<std::uint32_t>(i));
      g.scored_truth.push_back(truth[i]);
    }
  return g;
}

// Matches the pair's images within its geometry and scores the geometry's pixels.
StereoMatchScore MatchWithGeometry(const StereoPair& pair, const PairGeometry& g,
                                   const StereoMatcherOptions& o, StereoMatchField* field) {
  static std::once_flag cv_threads;
  std::call_once(cv_threads, [] { cv::setNumThreads(0); });  // our threads, not OpenCV's
  const Image8& L = *pair.left;
  const Image8& R = *pair.right;
  const int sg = pair.stride, sx = pair.phase_x, sy = pair.phase_y;  // the grid (StereoPair)
  const int w = g.w, h = g.h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  StereoMatchScore s;
  if (field != nullptr) {
    field->width = w;
    field->height = h;
    field->estimated.assign(n, kNaN);
    field->truth.assign(n, kNaN);
    field->scored.assign(n, 0);
  }
  if (!g.any) return s;
  s.disparity_min = g.dmin;
  s.disparity_max = g.dmax;
  const double range = std::max(g.dmax - g.dmin, 1.0);
  const int min_d = g.min_d, num_d = g.num_d;
  s.search_min = min_d;
  s.search_count = num_d;
  const int cx0 = g.cx0, cx1 = g.cx1, cy0 = g.cy0, cy1 = g.cy1;
  const int cw = cx1 - cx0 + 1, ch = cy1 - cy0 + 1;
  cv::Mat left(ch, cw, CV_8UC1), right(ch, cw, CV_8UC1);
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) {
      const int xi = std::clamp(cx0 + x, 0, w - 1) * sg + sx, yi = (cy0 + y) * sg + sy;
      left.at<std::uint8_t>(y, x) = Grey(L, xi, yi);
      right.at<std::uint8_t>(y, x) = Grey(R, xi, yi);
    }
  const int area = o.block_size * o.block_size;
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
      min_d, num_d, o.block_size, o.p1 * area, o.p2 * area, o.lr_max_diff, o.pre_filter_cap,
      o.uniqueness_ratio, 0, 0,
      o.mode == StereoMatcherMode::kFull8Path ? cv::StereoSGBM::MODE_HH : cv::StereoSGBM::MODE_HH4);
  cv::Mat disp;
  const std::size_t volume = o.mode == StereoMatcherMode::kFull8Path
                                 ? 4 * std::size_t(cw) * std::size_t(ch) * std::size_t(num_d)
                                 : 0;  // MODE_HH4 keeps a few rows only
  ProcessSgbmBudget().Acquire(volume);
  sgbm->compute(left, right, disp);
  ProcessSgbmBudget().Release(volume);
  assert(disp.type() == CV_16S);
  const int invalid = (min_d - 1) * cv::StereoMatcher::DISP_SCALE;

  double sum2 = 0, sum2_estimated = 0;
  std::size_t within = 0, missing = 0;
  for (std::size_t k = 0; k < g.scored.size(); ++k) {
    const std::size_t i = g.scored[k];
    const int x = static_cast<int>(i % static_cast<std::size_t>(w)),
              y = static_cast<int>(i / static_cast<std::size_t>(w));
    const double d = g.scored_truth[k];
    double err = g.miss_error;
    float est = kNaN;
    if (x >= cx0 && x <= cx1 && y >= cy0 && y <= cy1) {
      const int v = disp.at<std::int16_t>(y - cy0, x - cx0);
      if (v != invalid && v >= min_d * cv::StereoMatcher::DISP_SCALE) {
        est = static_cast<float>(v) / static_cast<float>(int(cv::StereoMatcher::DISP_SCALE));
        err = std::abs(est - d);
      }
    }
    ++s.scored_pixels;
    if (std::isnan(est)) {
      ++missing;
    } else {
      within += err <= 1.0;
      sum2_estimated += err * err;
    }
    sum2 += err * err;
    if (field != nullptr) {
      field->scored[i] = 1;
      field->estimated[i] = est;
    }
  }
  if (field != nullptr) field->truth = g.truth;
  if (s.scored_pixels == 0) return StereoMatchScore{};
  const double cnt = static_cast<double>(s.scored_pixels);
  s.rmse_px = std::sqrt(sum2 / cnt);
  s.within_1px = static_cast<double>(within) / cnt;
  s.missing = static_cast<double>(missing) / cnt;
  if (missing < s.scored_pixels)
    s.rmse_estimated_px = std::sqrt(sum2_estimated / static_cast<double>(s.scored_pixels - missing));
  s.rmse_normalized = s.rmse_px / range;
  return s;
}

void CheckPair(const StereoPair& pair) {
  const Image8& L = *pair.left;
  const Image8& R = *pair.right;
  const int sg = pair.stride, sx = pair.phase_x, sy = pair.phase_y;
  assert(sg >= 1 && sx >= 0 && sx < sg && sy >= 0 && sy < sg);
  assert(R.width == L.width && R.height == L.height &&
         pair.left_depth.size() == static_cast<std::size_t>(L.width) * L.height &&
         pair.right_depth.size() == pair.left_depth.size());
  (void)L, (void)R, (void)sg, (void)sx, (void)sy;
}

// Whether two pairs have the same geometry: the same depths (the same arrays), grid and size.
bool SameGeometry(const StereoPair& a, const StereoPair& b) {
  return a.left_depth.data() == b.left_depth.data() && a.left_depth.size() == b.left_depth.size() &&
         a.right_depth.data() == b.right_depth.data() &&
         a.right_depth.size() == b.right_depth.size() && a.stride == b.stride &&
         a.phase_x == b.phase_x && a.phase_y == b.phase_y && a.left->width == b.left->width &&
         a.left->height == b.left->height;
}

}  // namespace

StereoMatchScore MatchStereo(const StereoPair& pair, const StereoRig& rig,
                             const StereoMatcherOptions& o, StereoMatchField* field) {
  CheckPair(pair);
  return MatchWithGeometry(pair, MakePairGeometry(pair, rig, o, field != nullptr), o, field);
}

std::vector<StereoMatchScore> MatchStereoBatch(std::span<const StereoPair> pairs,
                                               const StereoRig& rig,
                                               const StereoMatcherOptions& o) {
  // Each distinct geometry made once (its passes parallel over the rows), then the matches in
  // parallel, one serial match per thread.
  std::vector<std::size_t> geometry_of(pairs.size()), first;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    CheckPair(pairs[k]);
    std::size_t g = 0;
    while (g < first.size() && !SameGeometry(pairs[first[g]], pairs[k])) ++g;
    if (g == first.size()) first.push_back(k);
    geometry_of[k] = g;
  }
  std::vector<PairGeometry> geometries;
  geometries.reserve(first.size());
  for (std::size_t k : first) geometries.push_back(MakePairGeometry(pairs[k], rig, o, false));
  std::vector<StereoMatchScore> out(pairs.size());
  const int count = static_cast<int>(pairs.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < count; ++k)
    out[k] = MatchWithGeometry(pairs[k], geometries[geometry_of[k]], o, nullptr);
  return out;
}

StereoMatchScore PoolStereoScores(std::span<const StereoMatchScore> scores) {
  StereoMatchScore p;
  if (scores.empty()) return p;
  p.disparity_min = scores[0].disparity_min;
  p.disparity_max = scores[0].disparity_max;
  p.search_min = scores[0].search_min;
  p.search_count = scores[0].search_count;
  double sum2 = 0, sum2_est = 0, within = 0, missing = 0, range = 0;
  for (const StereoMatchScore& s : scores) {
    const double n = static_cast<double>(s.scored_pixels);
    p.scored_pixels += s.scored_pixels;
    sum2 += n * s.rmse_px * s.rmse_px;
    sum2_est += n * (1 - s.missing) * s.rmse_estimated_px * s.rmse_estimated_px;
    within += n * s.within_1px;
    missing += n * s.missing;
    range += std::max(s.disparity_max - s.disparity_min, 1.0);
  }
  if (p.scored_pixels == 0) return p;
  const double n = static_cast<double>(p.scored_pixels);
  p.rmse_px = std::sqrt(sum2 / n);
  p.within_1px = within / n;
  p.missing = missing / n;
  if (n - missing > 0.5) p.rmse_estimated_px = std::sqrt(sum2_est / (n - missing));
  range /= static_cast<double>(scores.size());
  p.rmse_normalized = range > 0 ? p.rmse_px / range : 0.0;
  return p;
}

Image8 StereoErrorImage(const StereoMatchField& f, double scale) {
  Image8 img(f.width, f.height, 3);
  if (!(scale > 0)) scale = 1.0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * f.width + x;
      std::uint8_t* p = img.at(x, y);
      if (std::isnan(f.truth[i])) {
        p[0] = p[1] = p[2] = 40;
      } else if (!f.scored[i]) {
        p[0] = p[1] = p[2] = 200;
      } else if (std::isnan(f.estimated[i])) {
        p[0] = 40, p[1] = 90, p[2] = 230;
      } else {
        const double a = std::min(1.0, std::abs(f.estimated[i] - f.truth[i]) / scale);
        p[0] = 255;
        p[1] = p[2] = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - a)));
      }
    }
  return img;
}

}  // namespace st
