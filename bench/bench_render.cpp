// Reference renderer timings (docs/benchmarks.md "## Reference renderer"): one stereo pair
// (left + right eye, each rendered and read back) at 1024² of Spot Loop-subdivided twice
// (369k faces), renderer reused (what every frame costs after the first):
//   - BM_StereoPair/0: no lines;
//   - BM_StereoPair/1: the baked strokes, contours and borders of the keyframe;
//   - BM_StereoPair/2: runtime lines (apparent ridges and contours on the GPU, shaders/ridges.*)
//     for the keyframe view;
//   - BM_StereoPair/3: runtime lines at t = 0.5 between the two keyframes (FrameAtTime:
//     interpolated camera, light, blended per-vertex offsets and thresholds);
//   - BM_StereoPair/4: as 1 with --msaa 4.
// The asset is built in memory like the bake builds it (curvature of the subdivided mesh,
// the default asset's two views, per-vertex ridge thresholds, CPU ridges clustered into
// strokes, contours), without the light and offset stages, which do not change render cost.
// llvmpipe rasterizes on its own threads, so the benchmark's CPU column (main thread only)
// undercounts: the counter `process_cpu_ms` is the whole process' CPU time per pair
// (getrusage). LP_NUM_THREADS defaults to 2 here (set it before running to change it).
// Run: build/bench/bench_render --benchmark_min_time=3
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>

#include "bake/make_baked_asset.h"
#include "bench_util.h"
#include "curvature/curvature.h"
#include "lines/apparent_ridges.h"
#include "lines/cluster_strokes.h"
#include "lines/contours.h"
#include "mesh/load_mesh.h"
#include "mesh/subdivide_loop.h"
#include "render/toon_renderer.h"
#include "view/views_file.h"

namespace {

using st::bench::MeshPath;

using st::bench::ProcessCpuSeconds;

void AddLines(st::BakedPolylines& out, const std::vector<st::Stroke>& strokes) {
  for (const st::Stroke& s : strokes) {
    std::vector<Eigen::Vector3f> p;
    for (const auto& q : s.points) p.push_back(q.cast<float>());
    if (s.closed) p.push_back(p.front());
    if (p.size() >= 2) out.Add(p);
  }
}

struct Input {
  st::BakedAsset asset;
  std::unique_ptr<st::ToonRenderer> renderer;
};

Input* GetInput() {
  static std::unique_ptr<Input> in;
  static bool tried = false;
  if (tried) return in.get();
  tried = true;
  setenv("LP_NUM_THREADS", "2", 0);  // before the first context
  auto loaded = st::LoadMesh(MeshPath("spot.obj"));
  if (!loaded.ok()) return nullptr;
  const st::Mesh mesh = st::SubdivideLoop(loaded->mesh, 2);
  const st::CurvatureField curv = st::ComputeCurvature(mesh);
  const st::Bounds b = st::ComputeBounds(mesh);
  auto views =
      st::LoadViews(std::filesystem::path(STEREOTOON_SOURCE_DIR) / "assets" / "spot_views.json", b);
  if (!views.ok()) return nullptr;
  auto r = std::make_unique<Input>();
  r->asset = st::BakedAssetFromMesh(mesh, curv);
  const st::MeshEdges edges = st::BuildMeshEdges(mesh);
  const double fs = st::DefaultFeatureSize(mesh, curv);
  for (std::size_t k = 0; k < views->keyframes.size(); ++k) {
    st::BakedKeyframe kf = st::BakedKeyframeFromViews(*views, k);
    kf.light = kf.light_initial + Eigen::Vector3d(1.5, 2.0, 0.0);
    const st::EyeView cam = st::MakeStereoRig(*views, k, b).View(st::Eye::kCenter, 1.0);
    st::RidgeOptions ro;
    ro.feature_size = fs;
    // A per-vertex threshold that varies (as the depth-adaptive one does), in T units.
    ro.vertex_threshold.resize(mesh.vertex_count());
    kf.ridge_threshold.resize(mesh.vertex_count());
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      ro.vertex_threshold[v] = mesh.positions[v].y() > 0.3 ? 0.05 : 0.1;
      kf.ridge_threshold[v] = static_cast<float>(ro.vertex_threshold[v] / (fs * fs));
    }
    kf.shading_offset.assign(mesh.vertex_count(), 0.f);
    const st::ApparentRidges ridges = st::FindApparentRidges(mesh, curv, cam.position, ro);
    st::StrokeOptions so;
    so.view_projection = cam.projection * cam.view;
    AddLines(kf.strokes, st::ClusterStrokes(ridges.segments, so).strokes);
    const st::ContourLines c = st::FindContours(mesh, edges, cam.position);
    for (const auto& e : c.contours)
      kf.contours.Add({mesh.positions[e.v0].cast<float>(), mesh.positions[e.v1].cast<float>()});
    r->asset.keyframes.push_back(std::move(kf));
  }
  auto renderer = st::ToonRenderer::Create(r->asset);
  if (!renderer.ok()) return nullptr;
  r->renderer = std::move(*renderer);
  in = std::move(r);
  return in.get();
}

void BM_StereoPair(benchmark::State& state) {
  Input* in = GetInput();
  if (!in) return state.SkipWithError("spot.obj or the views could not be loaded, or GL failed");
  const int mode = static_cast<int>(state.range(0));
  const st::FrameState f =
      mode == 3 ? st::FrameAtTime(in->asset, 0.5) : st::FrameAtKeyframe(in->asset, 0);
  const st::StereoRig rig = st::FrameRig(f, st::AssetBounds(in->asset));
  st::RenderOptions o;  // 1024²
  o.lines = mode != 0;
  o.runtime_lines = mode == 2 || mode == 3;
  o.msaa = mode == 4 ? 4 : 0;
  auto pair = [&]() -> bool {
    for (st::Eye e : {st::Eye::kLeft, st::Eye::kRight}) {
      auto img = in->renderer->Render(f, rig.View(e, 1.0), f.light, o);
      if (!img.ok()) return false;
      benchmark::DoNotOptimize(img->image.pixels.data());
    }
    return true;
  };
  if (!pair()) return state.SkipWithError("render failed");  // warm-up: shader JIT
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state)
    if (!pair()) return state.SkipWithError("render failed");
  state.counters["process_cpu_ms"] =
      1e3 * (ProcessCpuSeconds() - cpu0) / double(state.iterations());
  state.counters["triangles"] = double(in->asset.triangles.size());
  state.counters["baked_segments"] =
      double(f.strokes->segment_count() + f.contours->segment_count());
}
BENCHMARK(BM_StereoPair)
    ->DenseRange(0, 4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
