// Light stage benchmarks (docs/benchmarks.md, "## Light"):
//  - one evaluation over the cached pixels of a 1024² CPU G-buffer (hard rule + Eq. 4.2
//    gradient, hard rule only, smooth surrogate + derivative), at 1 and 2 threads;
//  - every solver on the synthetic scenes at 1024²: time, iterations, evaluations, share of
//    segments in range (counters).
// Scenes are CPU ray casts (tests/support/cpu_gbuffer.h), no GL.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "core/parallel.h"
#include "curvature/curvature.h"
#include "gbuffer/render_gbuffer.h"
#include "light/light_problem.h"
#include "light/optimize_light.h"
#include "mesh/load_mesh.h"
#include "segment/segment_gbuffer.h"
#include "view/views_file.h"
// bench/CMakeLists.txt compiles only tests/support/shapes.cpp into each benchmark; the CPU
// G-buffer is pulled in here so that no shared CMake file has to change.
#include "support/cpu_gbuffer.cpp"  // NOLINT(bugprone-suspicious-include)

namespace {

using st::test::CpuScene;

const CpuScene& Scene(int which) {
  static std::map<int, std::unique_ptr<CpuScene>> cache;
  auto& s = cache[which];
  if (!s) {
    constexpr int kSize = 1024;
    s = std::make_unique<CpuScene>(which == 0   ? st::test::SphereScene(kSize)
                                   : which == 1 ? st::test::DentedSphereScene(kSize)
                                                : st::test::ThreeSpheresScene(kSize));
  }
  return *s;
}

const st::LightProblem& Problem(int which) {
  static std::map<int, std::unique_ptr<st::LightProblem>> cache;
  auto& p = cache[which];
  if (!p) p = std::make_unique<st::LightProblem>(Scene(which).gbuffer, Scene(which).segmentation);
  return *p;
}

const char* kSceneNames[] = {"sphere", "dented_sphere", "three_spheres"};

void BM_Evaluate(benchmark::State& state) {
  st::SetThreadCount(static_cast<int>(state.range(0)));
  const st::LightProblem& p = Problem(1);
  st::LightEvaluation e;
  const Eigen::Vector3d light(0.4, -0.7, 2.5);
  for (auto _ : state) {
    p.Evaluate(light, &e, true);
    benchmark::DoNotOptimize(e.gradient.data());
  }
  state.counters["pixels"] = static_cast<double>(p.total_pixels());
  state.counters["Mpix/s"] = benchmark::Counter(static_cast<double>(p.total_pixels()) * 1e-6,
                                                benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Evaluate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EvaluateHardOnly(benchmark::State& state) {
  st::SetThreadCount(static_cast<int>(state.range(0)));
  const st::LightProblem& p = Problem(1);
  st::LightEvaluation e;
  const Eigen::Vector3d light(0.4, -0.7, 2.5);
  for (auto _ : state) {
    p.Evaluate(light, &e, false);
    benchmark::DoNotOptimize(e.bright.data());
  }
  state.counters["pixels"] = static_cast<double>(p.total_pixels());
}
BENCHMARK(BM_EvaluateHardOnly)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EvaluateSmooth(benchmark::State& state) {
  st::SetThreadCount(static_cast<int>(state.range(0)));
  const st::LightProblem& p = Problem(1);
  st::SmoothLightEvaluation e;
  const Eigen::Vector3d light(0.4, -0.7, 2.5);
  for (auto _ : state) {
    p.EvaluateSmooth(light, 0.1, &e, true);
    benchmark::DoNotOptimize(e.d_fraction.data());
  }
  state.counters["pixels"] = static_cast<double>(p.total_pixels());
}
BENCHMARK(BM_EvaluateSmooth)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Solver × scene × weight; range(0) solver, range(1) scene, range(2) 1 = area weights.
void BM_Solve(benchmark::State& state) {
  static const char* kSolvers[] = {"random", "anneal", "thesis", "ceres"};
  st::SetThreadCount(2);
  const st::LightProblem& p = Problem(static_cast<int>(state.range(1)));
  st::LightOptions o;
  st::ParseLightSolver(kSolvers[state.range(0)], &o.solver);
  o.weight = state.range(2) ? st::SegmentWeight::kArea : st::SegmentWeight::kConstant;
  // The mesh-level scale the CLI passes: bounding sphere of the analytic scene.
  o.scene_center = state.range(1) == 2 ? Eigen::Vector3d(-0.15, 0, 0) : Eigen::Vector3d::Zero();
  o.scene_radius = state.range(1) == 2 ? 1.05 : 1.0;
  st::LightSolution s;
  for (auto _ : state) s = st::OptimizeLight(p, o);
  state.SetLabel(std::string(st::LightSolverName(o.solver)) + "/" + kSceneNames[state.range(1)] + "/" +
                 (state.range(2) ? "area" : "constant"));
  state.counters["segments"] = static_cast<double>(s.segments.size());
  state.counters["iterations"] = s.iterations;
  state.counters["evaluations"] = s.evaluations;
  state.counters["in_range_initial"] = s.in_range_initial;
  state.counters["in_range"] = s.in_range;
  state.counters["in_range_last"] = s.in_range_last;
}
BENCHMARK(BM_Solve)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// The shared meshes (../shared/assets/meshes) at 1024², default front keyframe, G-buffer
// rendered once with OSMesa (not timed), default segmentation; per solver: the solve only.
const char* kMeshes[] = {"spot",  "homer",           "steins-asteroid", "fandisk",
                         "knot1", "kuka-kr16-robot", "stanford-bunny",  "stanford-dragon-res2"};

struct MeshCase {
  st::Bounds bounds;
  st::Keyframe keyframe;
  st::GBuffer gbuffer;
  st::Segmentation seg;
  std::unique_ptr<st::LightProblem> problem;
  bool ok = false;
};

const MeshCase& Mesh(int i) {
  static std::map<int, std::unique_ptr<MeshCase>> cache;
  auto& m = cache[i];
  if (m) return *m;
  m = std::make_unique<MeshCase>();
  const std::string path =
      std::string(STEREOTOON_SOURCE_DIR) + "/../shared/assets/meshes/" + kMeshes[i] + ".obj";
  st::Result<st::LoadedMesh> loaded = st::LoadMesh(path);
  if (!loaded.ok()) return *m;
  const st::CurvatureField curv = st::ComputeCurvature(loaded->mesh);
  m->bounds = st::ComputeBounds(loaded->mesh);
  const st::Views views = st::DefaultViews(m->bounds);
  m->keyframe = views.keyframes[0];
  const st::StereoRig rig = st::MakeStereoRig(views, 0, m->bounds);
  st::Result<st::GBuffer> g = st::RenderGBuffer(loaded->mesh, curv.normal, curv.K_smooth,
                                                rig.View(st::Eye::kCenter, 1.0), 1024, 1024);
  if (!g.ok()) return *m;
  m->gbuffer = std::move(*g);
  m->seg = st::SegmentGBuffer(m->gbuffer);
  m->problem = std::make_unique<st::LightProblem>(m->gbuffer, m->seg);
  m->ok = true;
  return *m;
}

// range(0) mesh, range(1) solver, range(2) 1 = area weights.
void BM_SolveMesh(benchmark::State& state) {
  static const char* kSolvers[] = {"random", "anneal", "thesis", "ceres"};
  st::SetThreadCount(2);
  const MeshCase& m = Mesh(static_cast<int>(state.range(0)));
  if (!m.ok) {
    state.SkipWithError("mesh or G-buffer not available");
    return;
  }
  st::LightOptions o;
  st::ParseLightSolver(kSolvers[state.range(1)], &o.solver);
  o.weight = state.range(2) ? st::SegmentWeight::kArea : st::SegmentWeight::kConstant;
  o.scene_center = m.bounds.center();
  o.scene_radius = m.bounds.radius();
  o.start_light = m.keyframe.light;
  st::LightSolution s;
  for (auto _ : state) s = st::OptimizeLight(*m.problem, o);
  state.SetLabel(std::string(kMeshes[state.range(0)]) + "/" + st::LightSolverName(o.solver) + "/" +
                 (state.range(2) ? "area" : "constant"));
  state.counters["segments"] = static_cast<double>(s.segments.size());
  state.counters["pixels"] = static_cast<double>(m.problem->total_pixels());
  state.counters["iterations"] = s.iterations;
  state.counters["evaluations"] = s.evaluations;
  state.counters["in_range_initial"] = s.in_range_initial;
  state.counters["in_range"] = s.in_range;
  state.counters["in_range_last"] = s.in_range_last;
}
BENCHMARK(BM_SolveMesh)
    ->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7}, {0, 1, 2, 3}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
