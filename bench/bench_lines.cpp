// Lines stage timings (docs/benchmarks.md "## Lines"): per keyframe, on Spot Loop-subdivided
// twice (369k faces), eye at (2.2, 0.9, 2.6) looking at the mesh center, 1024² viewport:
//   - view-dependent curvature (q1, t1, Dt1q1 per vertex),
//   - apparent ridges (triangle pass),
//   - contours + borders (edge list built once per mesh, outside the timed region),
//   - stroke clustering of the ridge segments,
//   - the whole keyframe (all of the above),
// for 1 and 2 threads. The mesh and its curvature are computed once, outside the timed region.
// Run: build/bench/bench_lines --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "bench_util.h"
#include "core/parallel.h"
#include "curvature/curvature.h"
#include "lines/apparent_ridges.h"
#include "lines/cluster_strokes.h"
#include "lines/contours.h"
#include "mesh/load_mesh.h"
#include "mesh/subdivide_loop.h"
#include "view/camera.h"

namespace {

using st::bench::MeshPath;

struct Scene {
  st::Mesh mesh;
  st::CurvatureField curv;
  st::MeshEdges edges;
  Eigen::Vector3d eye;
  st::StrokeOptions stroke;
  double feature_size = 0;
};

const Scene* GetScene() {
  static std::unique_ptr<Scene> s;
  if (s) return s.get();
  auto loaded = st::LoadMesh(MeshPath("spot.obj"));
  if (!loaded.ok()) return nullptr;
  s = std::make_unique<Scene>();
  s->mesh = st::SubdivideLoop(loaded->mesh, 2);
  s->curv = st::ComputeCurvature(s->mesh);
  s->edges = st::BuildMeshEdges(s->mesh);
  const st::Bounds b = st::ComputeBounds(s->mesh);
  st::Keyframe k;
  k.target = b.center();
  k.eye = b.center() + Eigen::Vector3d(2.2, 0.9, 2.6) * b.radius() / 1.2;
  const st::Camera cam = st::MakeCamera(k, b);
  s->eye = cam.eye;
  s->stroke.view_projection = cam.ProjectionMatrix(1.0) * cam.ViewMatrix();
  s->stroke.width = s->stroke.height = 1024;
  s->feature_size = st::DefaultFeatureSize(s->mesh, s->curv);
  return s.get();
}

void Setup(benchmark::State& state, const Scene*& s) {
  s = GetScene();
  if (!s) state.SkipWithError("spot.obj could not be loaded");
  st::SetThreadCount(static_cast<int>(state.range(0)));
}

st::RidgeOptions Ridge(const Scene& s) {
  st::RidgeOptions o;
  o.feature_size = s.feature_size;  // computed once per mesh, like the edge list
  return o;
}

void BM_ViewDependentCurvature(benchmark::State& state) {
  const Scene* s;
  Setup(state, s);
  if (!s) return;
  for (auto _ : state) {
    auto v = st::ComputeViewDependentCurvature(s->mesh, s->curv, s->eye);
    benchmark::DoNotOptimize(v.q1.data());
  }
  state.counters["vertices"] = static_cast<double>(s->mesh.vertex_count());
}

void BM_ApparentRidges(benchmark::State& state) {
  const Scene* s;
  Setup(state, s);
  if (!s) return;
  const auto vdc = st::ComputeViewDependentCurvature(s->mesh, s->curv, s->eye);
  std::size_t n = 0;
  for (auto _ : state) {
    auto r = st::FindApparentRidges(s->mesh, s->curv, vdc, Ridge(*s));
    n = r.segments.size();
    benchmark::DoNotOptimize(r.segments.data());
  }
  state.counters["segments"] = static_cast<double>(n);
  state.counters["faces"] = static_cast<double>(s->mesh.triangle_count());
}

void BM_Contours(benchmark::State& state) {
  const Scene* s;
  Setup(state, s);
  if (!s) return;
  std::size_t n = 0;
  for (auto _ : state) {
    auto c = st::FindContours(s->mesh, s->edges, s->eye);
    n = c.contours.size();
    benchmark::DoNotOptimize(c.contours.data());
  }
  state.counters["contour_segments"] = static_cast<double>(n);
}

void BM_BuildMeshEdges(benchmark::State& state) {
  const Scene* s;
  Setup(state, s);
  if (!s) return;
  for (auto _ : state) {
    auto e = st::BuildMeshEdges(s->mesh);
    benchmark::DoNotOptimize(e.interior.data());
  }
}

void BM_ClusterStrokes(benchmark::State& state) {
  const Scene* s;
  Setup(state, s);
  if (!s) return;
  const auto r = st::FindApparentRidges(s->mesh, s->curv, s->eye, Ridge(*s));
  std::size_t n = 0;
  for (auto _ : state) {
    auto set = st::ClusterStrokes(r.segments, s->stroke);
    n = set.strokes.size();
    benchmark::DoNotOptimize(set.strokes.data());
  }
  state.counters["segments"] = static_cast<double>(r.segments.size());
  state.counters["strokes"] = static_cast<double>(n);
}

void BM_Keyframe(benchmark::State& state) {
  const Scene* s;
  Setup(state, s);
  if (!s) return;
  for (auto _ : state) {
    auto r = st::FindApparentRidges(s->mesh, s->curv, s->eye, Ridge(*s));
    auto c = st::FindContours(s->mesh, s->edges, s->eye);
    auto set = st::ClusterStrokes(r.segments, s->stroke);
    benchmark::DoNotOptimize(set.strokes.data());
    benchmark::DoNotOptimize(c.contours.data());
  }
}

BENCHMARK(BM_ViewDependentCurvature)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ApparentRidges)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Contours)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BuildMeshEdges)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ClusterStrokes)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Keyframe)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
