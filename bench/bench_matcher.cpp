// Stereo-matcher timings (docs/benchmarks.md "Stereo matcher"; issue 23 target: <= 60 ms at
// 512² and <= 250 ms at 1024² on 2 cores):
//   - BM_MatchStereo/N/mode: one MatchStereo (crop, luma, OpenCV StereoSGBM, scoring) on Spot's
//     default front view, both eyes toon-shaded with the front light, N² pixels; mode 0 = the
//     full 8-path MODE_HH (what the report uses), 1 = the 4-path MODE_HH4 proxy;
//   - BM_MatchStereoBatch/N: the three shadings a keyframe reports (initial, light, offsets-
//     like: here three lights), matched side by side over the threads (OpenMP).
//   - BM_DrawEyeLines/N: the keyframe's baked lines drawn into both eyes by the CPU line
//     drawer (pipeline/draw_eye_lines.h), Spot's default view analysed at N² (issue 23);
//   - BM_MatchToonStereo/N/lines: the three shadings the report matches (initial light, solved
//     light, + offsets) on those eyes, lines 0 = `depth_matcher*`, 1 = `depth_matcher_lines*`
//     (drawing included): the with-lines step's cost is the difference plus nothing else.
// Run: build/bench/bench_matcher --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "bench_util.h"
#include "curvature/curvature.h"
#include "depth/stereo_matcher.h"
#include "gbuffer/render_gbuffer.h"
#include "mesh/load_mesh.h"
#include "pipeline/analyze_mesh.h"
#include "pipeline/draw_eye_lines.h"
#include "toon/toon_evaluator.h"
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

// Spot's default view analysed at n² (ratio objective: the lines and shadings are what a
// bake reports; the objective does not change the cost of matching them), its eyes rendered
// again by the pipeline's function and its baked lines.
struct Keyframe {
  st::MeshAnalysis analysis;
  st::StereoEyes eyes;
  st::KeyframeLines lines;
  std::vector<st::MatcherShading> shadings;
};

const Keyframe* GetKeyframe(int n) {
  static std::map<int, std::unique_ptr<Keyframe>> cache;
  if (auto it = cache.find(n); it != cache.end()) return it->second.get();
  st::AnalysisOptions o;
  o.width = o.height = n;
  o.objective.objective = st::LightObjective::kRatio;
  auto a = st::AnalyzeMesh(st::bench::MeshPath("spot.obj"), {}, o);
  if (!a.ok()) return nullptr;
  auto k = std::make_unique<Keyframe>();
  k->analysis = std::move(*a);
  const st::KeyframeAnalysis& ka = k->analysis.keyframes[0];
  const st::MeshAnalysis& m = k->analysis;
  auto r = st::GBufferRenderer::Create(m.mesh, m.curvature.normal, m.curvature.K_smooth);
  if (!r.ok()) return nullptr;
  auto eyes = st::RenderStereoEyes(**r, ka.rig, n, n, m.mesh, o.toon);
  if (!eyes.ok()) return nullptr;
  k->eyes = std::move(*eyes);
  k->lines = st::BakedKeyframeLines(ka, m.mesh);
  const st::LightSolution& l = ka.final_light();
  k->shadings = {{l.light_initial, {}, 0.0},
                 {l.light, {}, 0.0},
                 {l.light, ka.offsets.offset, ka.final_aggressiveness()}};
  return (cache[n] = std::move(k)).get();
}

void BM_DrawEyeLines(benchmark::State& state) {
  const Keyframe* k = GetKeyframe(static_cast<int>(state.range(0)));
  if (!k) return state.SkipWithError("spot.obj could not be analysed");
  st::EyeLineMasks m;
  for (auto _ : state) {
    m = st::DrawEyeLines(k->eyes, k->lines);
    benchmark::DoNotOptimize(m.left.data());
  }
  state.counters["segments"] =
      static_cast<double>(k->lines.strokes.segment_count() + k->lines.contours.segment_count() +
                          k->lines.borders.segment_count());
}
BENCHMARK(BM_DrawEyeLines)->Arg(512)->Arg(1024)->ArgName("size")->Unit(benchmark::kMillisecond);

void BM_MatchToonStereo(benchmark::State& state) {
  const Keyframe* k = GetKeyframe(static_cast<int>(state.range(0)));
  if (!k) return state.SkipWithError("spot.obj could not be analysed");
  const bool lines = state.range(1) != 0;
  std::vector<st::StereoMatchScore> s;
  for (auto _ : state) {
    if (lines) {
      const st::EyeLineMasks m = st::DrawEyeLines(k->eyes, k->lines);
      s = st::MatchToonStereo(k->eyes, k->shadings, {}, &m);
    } else {
      s = st::MatchToonStereo(k->eyes, k->shadings);
    }
    benchmark::DoNotOptimize(s.data());
  }
  state.counters["rms_offsets_px"] = s.empty() ? 0.0 : s.back().rmse_px;
}
BENCHMARK(BM_MatchToonStereo)
    ->ArgsProduct({{512, 1024}, {0, 1}})
    ->ArgNames({"size", "lines"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The acceptance rule's matcher cost (optimize_light_depth.h, issue 20/23): the start and one
// candidate (both with offsets) matched on the full eyes and, with stride 2, their 4
// polyphase grids (5 grids per shading, MatchToonStereoGrids) against the full eyes only
// (stride 1); the rule before session 6 matched 2 grids (full + one half-size), about the
// stride-1 time plus a quarter of the difference.
void BM_AcceptanceMatch(benchmark::State& state) {
  const Keyframe* k = GetKeyframe(static_cast<int>(state.range(0)));
  if (!k) return state.SkipWithError("spot.obj could not be analysed");
  const int stride = static_cast<int>(state.range(1));
  const std::vector<st::MatcherShading> two = {
      {k->shadings[0].light, k->shadings[2].offsets, k->shadings[2].aggressiveness},
      k->shadings[2]};
  std::vector<std::vector<st::StereoMatchScore>> s;
  for (auto _ : state) {
    s = st::MatchToonStereoGrids(k->eyes, two, stride, {});
    benchmark::DoNotOptimize(s.data());
  }
  state.counters["grids"] = s.empty() ? 0.0 : static_cast<double>(s.front().size());
}
BENCHMARK(BM_AcceptanceMatch)
    ->ArgsProduct({{1024}, {1, 2}})
    ->ArgNames({"size", "stride"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
