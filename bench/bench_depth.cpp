// Depth-error stage timings (docs/benchmarks.md "## Depth error"): the exact EDT with
// nearest-feature labels (lib/depth/distance_transform.h) against OpenCV's distanceTransform
// in the same run, at 1024² and 2048². Input: a synthetic toon-like feature image: a disc
// covering 40% of the image whose rim and three wavy shading lines are feature pixels, plus
// 0.05% isolated noise pixels (what FindFeaturePixels gives on a two-tone render).
// OpenCV variants: DIST_L2 + DIST_LABEL_PIXEL (labels; OpenCV only supports the 5×5 mask
// approximation with labels) and DIST_L2 + DIST_MASK_PRECISE (exact, distances only).
// Arg: image side; threads: ours 1 and 2 (OpenMP), OpenCV with cv::setNumThreads(1) and 2.
// Run: build/bench/bench_depth --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/parallel.h"
#include "depth/distance_transform.h"
#include "bench_util.h"

namespace {

const std::vector<std::uint8_t>& Features(int n) { return st::bench::SyntheticFeatures(n); }

void BM_EdtStereotoon(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  st::SetThreadCount(static_cast<int>(state.range(1)));
  const auto& f = Features(n);
  // range(2) == 1: reuse one result's storage across calls (what an optimizer does);
  // 0: a fresh result every call (page faults of the new arrays included).
  st::DistanceTransform d;
  for (auto _ : state) {
    if (state.range(2)) {
      st::ComputeDistanceTransform(n, n, f, d);
    } else {
      d = st::ComputeDistanceTransform(n, n, f);
    }
    benchmark::DoNotOptimize(d.nearest.data());
  }
  state.counters["Mpix_per_s"] =
      benchmark::Counter(double(n) * n / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}

cv::Mat OpenCvInput(int n) {
  const auto& f = Features(n);
  cv::Mat src(n, n, CV_8UC1);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) src.at<std::uint8_t>(y, x) = f[std::size_t(y) * n + x] ? 0 : 255;
  return src;
}

void BM_EdtOpenCvLabels(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  cv::setNumThreads(static_cast<int>(state.range(1)));
  const cv::Mat src = OpenCvInput(n);
  cv::Mat dst, labels;
  for (auto _ : state) {
    cv::distanceTransform(src, dst, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
    benchmark::DoNotOptimize(labels.data);
  }
  state.counters["Mpix_per_s"] =
      benchmark::Counter(double(n) * n / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_EdtOpenCvPrecise(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  cv::setNumThreads(static_cast<int>(state.range(1)));
  const cv::Mat src = OpenCvInput(n);
  cv::Mat dst;
  for (auto _ : state) {
    cv::distanceTransform(src, dst, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    benchmark::DoNotOptimize(dst.data);
  }
  state.counters["Mpix_per_s"] =
      benchmark::Counter(double(n) * n / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}

// Exactness of OpenCV's labelled (mask) variant against ours, reported once as counters:
// the share of pixels whose distance differs by more than 0.01 px, and the largest error.
void BM_EdtOpenCvLabelsError(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const cv::Mat src = OpenCvInput(n);
  cv::Mat dst, labels;
  cv::distanceTransform(src, dst, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  const auto d = st::ComputeDistanceTransform(n, n, Features(n));
  double worst = 0;
  std::size_t off = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double exact = std::sqrt(double(d.squared[std::size_t(y) * n + x]));
      const double e = std::abs(dst.at<float>(y, x) - exact);
      worst = std::max(worst, e);
      off += e > 0.01;
    }
  for (auto _ : state) benchmark::DoNotOptimize(worst);
  state.counters["share_off"] = double(off) / (double(n) * n);
  state.counters["max_err_px"] = worst;
}

BENCHMARK(BM_EdtStereotoon)
    ->ArgsProduct({{1024, 2048}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_EdtOpenCvLabels)
    ->ArgsProduct({{1024, 2048}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_EdtOpenCvPrecise)
    ->ArgsProduct({{1024, 2048}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_EdtOpenCvLabelsError)->Arg(1024)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
