// Stereo-matcher timings (docs/benchmarks.md "Stereo matcher"; issue 23 target: <= 60 ms at
// 512² and <= 250 ms at 1024² on 2 cores):
//   - BM_MatchStereo/N/mode: one MatchStereo (crop, luma, OpenCV StereoSGBM, scoring) on Spot's
//     default front view, both eyes toon-shaded with the front light, N² pixels; mode 0 = the
//     full 8-path MODE_HH (what the report uses), 1 = the 4-path MODE_HH4 proxy;
//   - BM_MatchStereoBatch/N: the three shadings a keyframe reports (initial, light, offsets-
//     like: here three lights), matched side by side over the threads (OpenMP).
// Run: build/bench/bench_matcher --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "bench_util.h"
#include "curvature/curvature.h"
#include "depth/stereo_matcher.h"
#include "toon/toon_evaluator.h"
#include "gbuffer/render_gbuffer.h"
#include "mesh/load_mesh.h"
#include "view/views_file.h"

namespace {

struct Pair {
  st::StereoRig rig;
  st::GBuffer left, right;
  std::vector<st::Image8> images;  // left/right for three lights
};

const Pair* GetPair(int n) {
  static std::map<int, std::unique_ptr<Pair>> cache;
  if (auto it = cache.find(n); it != cache.end()) return it->second.get();
  auto loaded = st::LoadMesh(st::bench::MeshPath("spot.obj"));
  if (!loaded.ok()) return nullptr;
  const st::CurvatureField curv = st::ComputeCurvature(loaded->mesh);
  const st::Bounds b = st::ComputeBounds(loaded->mesh);
  const st::Views views = st::DefaultViews(b);
  auto p = std::make_unique<Pair>();
  p->rig = st::MakeStereoRig(views, 0, b);
  auto r = st::GBufferRenderer::Create(loaded->mesh, curv.normal, curv.K_smooth);
  if (!r.ok()) return nullptr;
  if (!(*r)->Render(p->rig.View(st::Eye::kLeft, 1.0), n, n, &p->left).ok()) return nullptr;
  if (!(*r)->Render(p->rig.View(st::Eye::kRight, 1.0), n, n, &p->right).ok()) return nullptr;
  const Eigen::Vector3d front = views.keyframes[0].light;
  const Eigen::Vector3d side = b.center() + 3 * b.radius() * Eigen::Vector3d(0.6, 0.5, 0.6);
  const Eigen::Vector3d top = b.center() + 3 * b.radius() * Eigen::Vector3d(-0.3, 0.8, 0.5);
  // Each eye's toon images through the one toon model (lib/toon), as the pipeline makes them.
  auto evaluator = [&](const st::GBuffer& g) {
    st::Segmentation none;
    none.width = g.width;
    none.height = g.height;
    none.label.assign(g.pixel_count(), -1);
    return st::ToonEvaluator(loaded->mesh, g, none, st::ToonParams{});
  };
  const st::ToonEvaluator left = evaluator(p->left), right = evaluator(p->right);
  for (const Eigen::Vector3d& light : {front, side, top}) {
    p->images.push_back(left.ToonImage(left.Shade(light, {}, 0.0)));
    p->images.push_back(right.ToonImage(right.Shade(light, {}, 0.0)));
  }
  return (cache[n] = std::move(p)).get();
}

void BM_MatchStereo(benchmark::State& state) {
  const Pair* p = GetPair(static_cast<int>(state.range(0)));
  if (!p) return state.SkipWithError("spot.obj could not be loaded or rendered");
  st::StereoMatcherOptions o;
  o.mode = state.range(1) ? st::StereoMatcherMode::kFourPath : st::StereoMatcherMode::kFull8Path;
  st::StereoMatchScore s;
  for (auto _ : state) {
    s = st::MatchStereo({&p->images[0], &p->images[1], p->left.depth, p->right.depth}, p->rig, o);
    benchmark::DoNotOptimize(&s);
  }
  state.counters["rms_px"] = benchmark::Counter(s.rmse_px, benchmark::Counter::kAvgThreads);
  state.counters["missing"] = benchmark::Counter(s.missing, benchmark::Counter::kAvgThreads);
  state.counters["disparities"] =
      benchmark::Counter(s.search_count, benchmark::Counter::kAvgThreads);
}
BENCHMARK(BM_MatchStereo)
    ->ArgsProduct({{512, 1024}, {0, 1}})
    ->ArgNames({"size", "hh4"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_MatchStereoBatch(benchmark::State& state) {
  const Pair* p = GetPair(static_cast<int>(state.range(0)));
  if (!p) return state.SkipWithError("spot.obj could not be loaded or rendered");
  std::vector<st::StereoPair> pairs;
  for (int k = 0; k < 3; ++k)
    pairs.push_back({&p->images[2 * k], &p->images[2 * k + 1], p->left.depth, p->right.depth});
  for (auto _ : state) benchmark::DoNotOptimize(st::MatchStereoBatch(pairs, p->rig).data());
}
BENCHMARK(BM_MatchStereoBatch)
    ->Arg(512)
    ->Arg(1024)
    ->ArgName("size")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
