// Animated bakes (issue 22, docs/benchmarks.md "Animated bakes"): `bake` time per keyframe of
// a skinned asset against a static one of the same size — the generated skinned Spot
// (tests/anim/skinned_spot.h: 11,533 vertices, two joints, the head nods) with three "Nod"
// keyframes (0, 0.5, 1 s: each keyframe posed, welded, analysed on its pose) against the same
// mesh without skin or animation (same vertices, normals, triangles, glTF reader) with three
// rest keyframes from the same camera. Whole `RunBakeBatch` (what `stereotoon bake` runs:
// read, per-keyframe analysis, Draco, enriched glTF written), the CLI's default analysis
// options (depth objective, matcher) at 512², 1 and 2 threads. Counters: s_per_keyframe = wall time / 3, process_cpu_s_per_keyframe
// = the whole process' CPU time (every thread) / 3; load_s, curvature_s, gbuffer_s, light_depth_s =
// the bake report's stage times of the whole bake (3 keyframes).
// Run: build/bench/bench_anim  (one command; ~1 min on an idle 2-core machine).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "anim/skinned_spot.h"
#include "bench_util.h"
#include "core/parallel.h"
#include "pipeline/bake_batch.h"

namespace {

namespace fs = std::filesystem;
constexpr int kKeyframes = 3;

struct Assets {
  fs::path dir, skinned, rigid, skinned_views, rigid_views;
};

const Assets& GetAssets() {
  static Assets a = [] {
    Assets x;
    // One folder per process (two benchmark runs never share files), removed at exit.
    x.dir = fs::temp_directory_path() / ("stereotoon-bench-anim-" + std::to_string(::getpid()));
    fs::create_directories(x.dir);
    static const fs::path* const leaked = new fs::path(x.dir);  // outlives static destructors
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(*leaked, ec);
    });
    x.skinned = x.dir / "spot_skinned.glb";
    x.rigid = x.dir / "spot_static.glb";
    st::test::WriteSkinnedSpot(x.skinned, {.normals = true});
    st::test::WriteSkinnedSpot(x.rigid, {.normals = true, .rigid = true});
    const char* camera = R"({"camera": {"eye": [3.0, 0.4, 0.6], "target": [0, 0.2, 0.1]}, "keyframes": )";
    x.skinned_views = x.dir / "nod.json";
    x.rigid_views = x.dir / "rest.json";
    std::ofstream(x.skinned_views) << camera
        << R"([{"time": 0, "animation": "Nod"}, {"time": 0.5, "animation": "Nod"}, {"time": 1, "animation": "Nod"}]})";
    std::ofstream(x.rigid_views) << camera << R"([{"time": 0}, {"time": 0.5}, {"time": 1}]})";
    return x;
  }();
  return a;
}

// range(0): 1 skinned, 0 static; range(1): threads.
void BM_BakeKeyframes(benchmark::State& state) {
  const Assets& a = GetAssets();
  const bool skinned = state.range(0) != 0;
  st::SetThreadCount(static_cast<int>(state.range(1)));
  st::BakeBatchSettings s;
  s.inputs = {skinned ? a.skinned : a.rigid};
  s.views = skinned ? a.skinned_views : a.rigid_views;
  s.output = a.dir / (skinned ? "out_skinned.glb" : "out_static.glb");
  s.analysis.width = s.analysis.height = 512;
  s.analysis.objective.objective = st::LightObjective::kDepth;  // the CLI's default (analysis_cli.h)
  const double cpu0 = st::bench::ProcessCpuSeconds();
  // Stages whose work grows with posing (the input re-read and a curvature per pose), from
  // the bake report, summed over the iterations.
  const char* kStages[] = {"load", "curvature", "gbuffer", "light_depth"};
  double stage_s[4] = {0, 0, 0, 0};
  for (auto _ : state) {
    st::Result<st::BakeBatchResult> r = st::RunBakeBatch(s, {});
    if (!r.ok() || r->exit_code != 0) {
      state.SkipWithError(r.ok() ? "bake failed" : r.status().message().c_str());
      break;
    }
    const nlohmann::json& t = r->report["inputs"][0]["timings_s"];
    for (int i = 0; i < 4; ++i) stage_s[i] += t.value(kStages[i], 0.0);
  }
  for (int i = 0; i < 4; ++i)
    state.counters[std::string(kStages[i]) + "_s"] = stage_s[i] / double(state.iterations());
  state.counters["process_cpu_s_per_keyframe"] =
      (st::bench::ProcessCpuSeconds() - cpu0) / double(state.iterations() * kKeyframes);
  state.counters["s_per_keyframe"] =
      benchmark::Counter(kKeyframes, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(skinned ? "skinned Spot, 3 Nod keyframes" : "static Spot, 3 rest keyframes");
}
BENCHMARK(BM_BakeKeyframes)
    ->ArgNames({"skinned", "threads"})
    ->Args({0, 1})->Args({1, 1})->Args({0, 2})->Args({1, 2})
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
