// G-buffer and segmentation timings (docs/benchmarks.md "## G-buffer and segmentation"):
//   - BM_FirstRender: context creation + shader compile + upload + first draw (the llvmpipe
//     shader JIT happens at the first draw) + readback, Spot Loop-subdivided twice (369k faces)
//     at 1024²;
//   - BM_Render: a further center-eye render + readback with the renderer reused (what each
//     keyframe costs), same mesh and size;
//   - BM_Segment: Hoshen–Kopelman segmentation of that 1024² G-buffer.
// llvmpipe threads: set LP_NUM_THREADS before running (read once per process).
// Run: build/bench/bench_gbuffer --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "bench_util.h"
#include "curvature/curvature.h"
#include "gbuffer/render_gbuffer.h"
#include "mesh/load_mesh.h"
#include "mesh/subdivide_loop.h"
#include "segment/segment_gbuffer.h"
#include "view/views_file.h"

namespace {

using st::bench::MeshPath;

struct Input {
  st::Mesh mesh;
  st::CurvatureField curv;
  st::EyeView eye;
};

const Input* GetInput() {
  static std::unique_ptr<Input> in;
  if (in) return in.get();
  auto loaded = st::LoadMesh(MeshPath("spot.obj"));
  if (!loaded.ok()) return nullptr;
  in = std::make_unique<Input>();
  in->mesh = st::SubdivideLoop(loaded->mesh, 2);
  in->curv = st::ComputeCurvature(in->mesh);
  const st::Bounds b = st::ComputeBounds(in->mesh);
  in->eye = st::MakeStereoRig(st::DefaultViews(b), 0, b).View(st::Eye::kCenter, 1.0);
  return in.get();
}

void BM_FirstRender(benchmark::State& state) {
  const Input* in = GetInput();
  if (!in) return state.SkipWithError("spot.obj could not be loaded");
  for (auto _ : state) {
    auto g = st::RenderGBuffer(in->mesh, in->curv.normal, in->curv.K_smooth, in->eye, 1024, 1024);
    if (!g.ok()) return state.SkipWithError(g.status().message().c_str());
    benchmark::DoNotOptimize(g->depth.data());
  }
  state.counters["triangles"] = double(in->mesh.triangle_count());
}
BENCHMARK(BM_FirstRender)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Render(benchmark::State& state) {
  const Input* in = GetInput();
  if (!in) return state.SkipWithError("spot.obj could not be loaded");
  auto r = st::GBufferRenderer::Create(in->mesh, in->curv.normal, in->curv.K_smooth);
  if (!r.ok()) return state.SkipWithError(r.status().message().c_str());
  st::GBuffer g;
  (void)(*r)->Render(in->eye, 1024, 1024, &g);  // JIT and allocations outside the timed loop
  for (auto _ : state) {
    (void)(*r)->Render(in->eye, 1024, 1024, &g);
    benchmark::DoNotOptimize(g.depth.data());
  }
}
BENCHMARK(BM_Render)->Unit(benchmark::kMillisecond);

void BM_Segment(benchmark::State& state) {
  const Input* in = GetInput();
  if (!in) return state.SkipWithError("spot.obj could not be loaded");
  auto g = st::RenderGBuffer(in->mesh, in->curv.normal, in->curv.K_smooth, in->eye, 1024, 1024);
  if (!g.ok()) return state.SkipWithError(g.status().message().c_str());
  std::size_t count = 0;
  for (auto _ : state) {
    const st::Segmentation s =
        state.range(0) ? st::SegmentGBuffer(*g, {}, in->mesh.triangles) : st::SegmentGBuffer(*g);
    count = s.count();
    benchmark::DoNotOptimize(s.label.data());
  }
  state.counters["segments"] = double(count);
}
BENCHMARK(BM_Segment)->Arg(1)->Arg(0)->ArgName("mesh_adjacency")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
