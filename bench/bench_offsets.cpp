// Offsets stage benchmark (docs/benchmarks.md, "## Offsets scaling", issue 20): ComputeOffsets
// alone on Loop-subdivided shared meshes (spot ×1/×2/×3 Loop steps ≈ 92k / 369k / 1.48M
// triangles, stanford-dragon-res2 ×2 ≈ 3.24M), 1024², after the analysis up to the solved
// light (ratio objective) — what `bake --subdivide N` runs. Counters: triangles, vertices,
// conjugate-gradient iterations, refinement rounds, segments in range at the baked
// aggressiveness. Arguments: case, threads.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "bench_util.h"
#include "core/parallel.h"
#include "pipeline/analyze_mesh.h"

namespace {

struct Case {
  const char* mesh;
  int subdivide;
};
const Case kCases[] = {{"spot.obj", 1}, {"spot.obj", 2}, {"spot.obj", 3}, {"stanford-dragon-res2.obj", 2}};

const st::MeshAnalysis* Analysis(int which) {
  static std::map<int, std::unique_ptr<st::MeshAnalysis>> cache;
  auto& a = cache[which];
  if (!a) {
    st::AnalysisOptions o;
    o.subdivide = kCases[which].subdivide;
    o.objective.objective = st::LightObjective::kRatio;
    o.last_stage = "light";
    auto r = st::AnalyzeMesh(st::bench::MeshPath(kCases[which].mesh), {}, o);
    if (!r.ok()) return nullptr;
    a = std::make_unique<st::MeshAnalysis>(std::move(*r));
  }
  return a.get();
}

void BM_Offsets(benchmark::State& state) {
  const st::MeshAnalysis* a = Analysis(static_cast<int>(state.range(0)));
  if (a == nullptr) {
    state.SkipWithError("shared mesh not found");
    return;
  }
  st::SetThreadCount(static_cast<int>(state.range(1)));
  const st::KeyframeAnalysis& ka = a->keyframes[0];
  st::AnalysisOptions defaults;
  const st::OffsetOptions& oo = defaults.offset;
  st::OffsetResult r;
  for (auto _ : state) {
    r = st::ComputeOffsets(a->mesh, *ka.toon, ka.center, ka.final_light().light, oo);
    benchmark::DoNotOptimize(r.offset.data());
  }
  state.SetLabel(std::string(kCases[state.range(0)].mesh) + " x" +
                 std::to_string(kCases[state.range(0)].subdivide));
  state.counters["triangles"] = static_cast<double>(a->mesh.triangle_count());
  state.counters["vertices"] = static_cast<double>(a->mesh.vertex_count());
  state.counters["cg_iterations"] = r.solver_iterations;
  state.counters["rounds"] = r.refine_rounds;
  state.counters["in_range"] = r.in_range;
  state.counters["in_range_offsets"] = r.in_range_offsets_default;
  state.counters["reachable"] = r.in_range_offsets_reachable;
  st::SetThreadCount(0);
}
BENCHMARK(BM_Offsets)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
