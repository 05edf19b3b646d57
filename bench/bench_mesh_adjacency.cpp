// The mesh stage's one edge builder and vertex adjacency (issue 18; mesh_topology.h,
// mesh_adjacency.h) and what is built on them: SortedHalfEdges, BuildVertexCorners,
// BuildVertexTriangles, the offsets' BuildVertexGraph and one Loop subdivision step, on Spot
// Loop-subdivided three times (1.48M triangles), for 1 and 2 threads. The mesh is built once,
// outside the timed region.
// Run: build/bench/bench_mesh_adjacency (STEREOTOON_SHARED_MESHES overrides the mesh folder).
#include <benchmark/benchmark.h>

#include "bench_util.h"
#include "core/parallel.h"
#include "mesh/load_mesh.h"
#include "mesh/mesh_adjacency.h"
#include "mesh/mesh_topology.h"
#include "mesh/subdivide_loop.h"
#include "shading/build_vertex_graph.h"

namespace {

const st::Mesh* Spot3() {
  static const st::Mesh* mesh = [] () -> const st::Mesh* {
    auto loaded = st::LoadMesh(st::bench::MeshPath("spot.obj"));
    if (!loaded.ok()) return nullptr;
    return new st::Mesh(st::SubdivideLoop(loaded->mesh, 3));
  }();
  return mesh;
}

template <class F>
void Run(benchmark::State& state, F&& f) {
  const st::Mesh* m = Spot3();
  if (m == nullptr) {
    state.SkipWithError("shared mesh spot.obj not found");
    return;
  }
  st::SetThreadCount(static_cast<int>(state.range(0)));
  for (auto _ : state) f(*m);
  st::SetThreadCount(0);
  state.counters["triangles"] = static_cast<double>(m->triangle_count());
}

void BM_SortedHalfEdges(benchmark::State& s) {
  Run(s, [](const st::Mesh& m) { benchmark::DoNotOptimize(st::detail::SortedHalfEdges(m).data()); });
}
void BM_BuildVertexCorners(benchmark::State& s) {
  Run(s, [](const st::Mesh& m) { benchmark::DoNotOptimize(st::BuildVertexCorners(m).corner.data()); });
}
void BM_BuildVertexTriangles(benchmark::State& s) {
  Run(s, [](const st::Mesh& m) { benchmark::DoNotOptimize(st::detail::BuildVertexTriangles(m).tri.data()); });
}
void BM_BuildVertexGraph(benchmark::State& s) {
  Run(s, [](const st::Mesh& m) { benchmark::DoNotOptimize(st::BuildVertexGraph(m).nbr.data()); });
}
void BM_SubdivideLoopOnce(benchmark::State& s) {
  Run(s, [](const st::Mesh& m) { benchmark::DoNotOptimize(st::SubdivideLoop(m, 1).positions.data()); });
}

}  // namespace

BENCHMARK(BM_SortedHalfEdges)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BuildVertexCorners)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BuildVertexTriangles)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BuildVertexGraph)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SubdivideLoopOnce)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
