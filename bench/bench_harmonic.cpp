// Harmonic perceived depth timings (docs/depth.md "Harmonic fill-in", issue 20's "≤ 50 ms at
// 1024²"): ComputeHarmonicDepth on the synthetic toon-like image of bench_util.h (object =
// the disc, 40% of the image, depth of a sphere cap; features = its rim, three wavy lines and
// noise). No OpenCV: built everywhere (bench_depth holds the EDT comparison with OpenCV).
// Run: build/bench/bench_harmonic --benchmark_filter='BM_Harmonic/1024/1/1/1'
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "bench_util.h"
#include "core/parallel.h"
#include "depth/distance_transform.h"
#include "depth/harmonic_depth.h"

namespace {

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
  const auto& f = st::bench::SyntheticFeatures(n);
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
  double nmse = 0;
  st::HarmonicWorkspace ws;
  st::HarmonicDepth kept;
  for (auto _ : state) {
    if (reuse) {
      st::ComputeHarmonicDepth(n, n, depth, object, f, nf, o, {}, ws, kept);
      iterations = kept.iterations;
      nmse = kept.normalized_mse;
      benchmark::DoNotOptimize(kept.perceived.data());
    } else {
      auto h = st::ComputeHarmonicDepth(n, n, depth, object, f, nf, o);
      iterations = h.iterations;
      nmse = h.normalized_mse;
      benchmark::DoNotOptimize(h.perceived.data());
    }
  }
  state.counters["cg_iterations"] = iterations;
  state.counters["nmse_e6"] = nmse * 1e6;  // quality: must not move beyond the solver tolerance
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

}  // namespace

BENCHMARK_MAIN();
