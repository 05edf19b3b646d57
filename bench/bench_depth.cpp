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
#include <random>
#include <vector>

#include "core/parallel.h"
#include "depth/distance_transform.h"
#include "depth/harmonic_depth.h"

namespace {

const std::vector<std::uint8_t>& Features(int n) {
  static std::map<int, std::vector<std::uint8_t>> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  std::vector<std::uint8_t> f(std::size_t(n) * n, 0);
  const double R = n * std::sqrt(0.4 / M_PI), c = 0.5 * n;
  std::mt19937 rng(5);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double dx = x - c, dy = y - c, r = std::hypot(dx, dy);
      if (r > R) continue;
      bool feat = r > R - 1.0;
      for (int k = 1; k <= 3; ++k) {
        const double line = c + (k - 2) * 0.3 * R + 0.08 * R * std::sin(6.0 * dy / R + k);
        feat = feat || std::abs(x - line) < 0.5;
      }
      feat = feat || rng() % 2000 == 0;
      f[std::size_t(y) * n + x] = feat;
    }
  return cache.emplace(n, std::move(f)).first->second;
}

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

// Harmonic fill-in (issue 13) on the same image: object = the disc (40% coverage), depth of a
// sphere cap, features as above; PCG + multigrid V-cycle from the nearest-feature start to
// a relative residual of 1e-5 (the default), and the Jacobi-preconditioned CG for reference.
// Args: side, multigrid, threads, workspace reuse.
void BM_Harmonic(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool mg = state.range(1) != 0;
  // range(3) == 1: one workspace and result reused across calls (what an optimizer does).
  const bool reuse = state.range(3) != 0;
  st::SetThreadCount(static_cast<int>(state.range(2)));
  const auto& f = Features(n);
  const double R = n * std::sqrt(0.4 / M_PI), c = 0.5 * n;
  std::vector<std::uint8_t> object(std::size_t(n) * n, 0);
  std::vector<float> depth(object.size(), 0.f);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double r = std::hypot(x - c, y - c);
      if (r > R) continue;
      object[std::size_t(y) * n + x] = 1;
      depth[std::size_t(y) * n + x] = static_cast<float>(3.0 - std::sqrt(R * R - r * r) / R);
    }
  const st::DepthErrorField nf = st::ComputeDepthError(n, n, depth, object, f);
  st::HarmonicOptions o;
  o.multigrid = mg;
  o.max_iterations = 5000;
  int iterations = 0;
  st::HarmonicWorkspace ws;
  st::HarmonicDepth kept;
  for (auto _ : state) {
    if (reuse) {
      st::ComputeHarmonicDepth(n, n, depth, object, f, nf, o, {}, ws, kept);
      iterations = kept.iterations;
      benchmark::DoNotOptimize(kept.perceived.data());
    } else {
      auto h = st::ComputeHarmonicDepth(n, n, depth, object, f, nf, o);
      iterations = h.iterations;
      benchmark::DoNotOptimize(h.perceived.data());
    }
  }
  state.counters["cg_iterations"] = iterations;
}

BENCHMARK(BM_Harmonic)
    ->Args({1024, 1, 1, 0})
    ->Args({1024, 1, 2, 0})
    ->Args({1024, 1, 1, 1})
    ->Args({1024, 1, 2, 1})
    ->Args({256, 1, 1, 1})
    ->Args({1024, 0, 2, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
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
