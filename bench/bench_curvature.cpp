// Curvature stage timings (docs/benchmarks.md "## Curvature"): normals + Voronoi areas +
// curvature + derivatives (+ one K smoothing pass), i.e. all of ComputeCurvature, on
//   - Spot Loop-subdivided twice (369k faces),
//   - the largest shared mesh, stanford-dragon-res2 (202k faces), after st::LoadMesh,
// for 1 and 2 threads. Meshes are loaded once, outside the timed region.
// Run: build/bench/bench_curvature --benchmark_min_time=2 (STEREOTOON_SHARED_MESHES
// overrides the mesh folder, default ../shared/assets/meshes beside the source tree).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "bench_util.h"
#include "core/parallel.h"
#include "curvature/curvature.h"
#include "mesh/load_mesh.h"
#include "mesh/subdivide_loop.h"

namespace {

using st::bench::MeshPath;

const st::Mesh* GetMesh(const std::string& which) {
  static std::map<std::string, st::Mesh> cache;
  auto it = cache.find(which);
  if (it != cache.end()) return &it->second;
  const bool spot = which == "spot2";
  auto loaded = st::LoadMesh(MeshPath(spot ? "spot.obj" : "stanford-dragon-res2.obj"));
  if (!loaded.ok()) return nullptr;
  st::Mesh m = spot ? st::SubdivideLoop(loaded->mesh, 2) : std::move(loaded->mesh);
  return &cache.emplace(which, std::move(m)).first->second;
}

void Run(benchmark::State& state, const std::string& which) {
  const st::Mesh* m = GetMesh(which);
  if (!m) {
    state.SkipWithError("mesh could not be loaded");
    return;
  }
  st::SetThreadCount(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    st::CurvatureField c = st::ComputeCurvature(*m);
    benchmark::DoNotOptimize(c.K_smooth.data());
  }
  state.counters["faces"] = static_cast<double>(m->triangle_count());
  state.counters["vertices"] = static_cast<double>(m->vertex_count());
  state.counters["faces_per_s"] = benchmark::Counter(static_cast<double>(m->triangle_count()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
}

void BM_CurvatureSpot2(benchmark::State& state) {
  Run(state, "spot2");
}
void BM_CurvatureDragon(benchmark::State& state) {
  Run(state, "dragon");
}
void BM_SubdivideSpot2(benchmark::State& state) {
  auto loaded = st::LoadMesh(MeshPath("spot.obj"));
  if (!loaded.ok()) {
    state.SkipWithError("spot.obj could not be loaded");
    return;
  }
  for (auto _ : state) {
    st::Mesh m = st::SubdivideLoop(loaded->mesh, 2);
    benchmark::DoNotOptimize(m.positions.data());
  }
}

BENCHMARK(BM_CurvatureSpot2)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CurvatureDragon)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SubdivideSpot2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
