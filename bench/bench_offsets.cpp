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
#include "mesh/load_mesh.h"
#include "mesh/subdivide_loop.h"
#include "pipeline/analyze_mesh.h"
#include "shading/compute_offsets.h"
#include "shading/solve_screened_poisson.h"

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

// Times `offsets(analysis, keyframe)` (one light's offsets, returning an OffsetResult) on case
// state.range(0) at state.range(1) threads; `prepare(analysis, keyframe)` runs once before.
template <typename Prepare, typename Offsets>
void TimeOffsets(benchmark::State& state, Prepare prepare, Offsets offsets) {
  const st::MeshAnalysis* a = Analysis(static_cast<int>(state.range(0)));
  if (a == nullptr) {
    state.SkipWithError("shared mesh not found");
    return;
  }
  st::SetThreadCount(static_cast<int>(state.range(1)));
  const st::KeyframeAnalysis& ka = a->keyframes[0];
  const auto prepared = prepare(*a, ka);
  st::OffsetResult r;
  for (auto _ : state) {
    r = offsets(prepared, *a, ka);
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

void BM_Offsets(benchmark::State& state) {
  TimeOffsets(
      state, [](const st::MeshAnalysis&, const st::KeyframeAnalysis&) { return 0; },
      [](int, const st::MeshAnalysis& a, const st::KeyframeAnalysis& ka) {
        return st::ComputeOffsets(a.mesh, *ka.toon, ka.center, ka.final_light().light,
                                  st::AnalysisOptions{}.offset);
      });
}
BENCHMARK(BM_Offsets)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// One keyframe's first light, as the pipeline runs it since session 13: the mesh's record
// (PrepareOffsetMesh: numbering and vertex graph) made once before the loop, then per
// iteration the keyframe's setup from it and one light's offsets. BM_Offsets minus this is
// the per-mesh part. Same bits as BM_Offsets. Arguments: case, threads.
void BM_OffsetsKeyframe(benchmark::State& state) {
  TimeOffsets(
      state,
      [](const st::MeshAnalysis& a, const st::KeyframeAnalysis&) {
        return std::make_shared<const st::OffsetMesh>(
            st::PrepareOffsetMesh(a.mesh, st::AnalysisOptions{}.offset));
      },
      [](const std::shared_ptr<const st::OffsetMesh>& record, const st::MeshAnalysis& a,
         const st::KeyframeAnalysis& ka) {
        return st::ComputeOffsets(
            st::PrepareOffsets(a.mesh, *ka.toon, ka.center, st::AnalysisOptions{}.offset, record),
            ka.final_light().light);
      });
}
BENCHMARK(BM_OffsetsKeyframe)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// One more light's offsets from a prepared setup (PrepareOffsets before the loop): what each
// candidate light of the depth objective costs after the first
// (lib/light/optimize_light_depth.cpp). Same bits as BM_Offsets. Arguments: case, threads.
void BM_OffsetsPrepared(benchmark::State& state) {
  TimeOffsets(
      state,
      [](const st::MeshAnalysis& a, const st::KeyframeAnalysis& ka) {
        return st::PrepareOffsets(a.mesh, *ka.toon, ka.center, st::AnalysisOptions{}.offset);
      },
      [](const st::OffsetSetup& setup, const st::MeshAnalysis&, const st::KeyframeAnalysis& ka) {
        return st::ComputeOffsets(setup, ka.final_light().light);
      });
}
BENCHMARK(BM_OffsetsPrepared)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// The linear solve alone (SolveScreenedPoisson) on a problem shaped like the offsets': the
// mesh's front half (z above the median) has data weight 1 and piecewise-constant targets
// (cells of 1/4 of the bounding box: "segments"), the harmonic fill reaches 6 rings
// beyond it, the rest is held at 0; λ = 3² on every edge, cut around one cell. Meshes: spot
// ×2 / ×3 Loop steps (369k / 1.48M triangles), stanford-dragon-res2 ×2 (3.2M). Case 0–2,
// threads, warm (1: started from the solution of targets 0.02 lower in one cell, as a
// refinement round is). As the offsets stage solves it (session 12): in the stage's vertex
// numbering (breadth-first from 2^18 vertices: spot ×3 and the dragon) and on one workspace
// kept across the solves (each still assembles and builds its levels; the first one also
// allocates and first-touches it).
struct SolveCase {
  st::Mesh mesh;
  st::VertexGraph graph;
  std::vector<double> edge, data, target, shifted;
  std::vector<std::uint8_t> held;
};

const SolveCase* MakeSolveCase(int which) {
  static std::map<int, std::unique_ptr<SolveCase>> cache;
  auto& c = cache[which];
  if (c) return c.get();
  const Case k = kCases[which + 1];
  auto loaded = st::LoadMesh(st::bench::MeshPath(k.mesh));
  if (!loaded.ok()) return nullptr;
  c = std::make_unique<SolveCase>();
  c->mesh = st::SubdivideLoop(loaded->mesh, k.subdivide);
  const std::size_t n = c->mesh.positions.size();
  // In the offsets stage's vertex numbering and graph (compute_offsets.h PrepareOffsetMesh):
  // what its solves see.
  st::OffsetMesh record = st::PrepareOffsetMesh(c->mesh, st::OffsetOptions{});
  c->graph = std::move(record.graph);
  std::vector<Eigen::Vector3d> position = c->mesh.positions;
  for (std::size_t i = 0; i < record.order.size(); ++i)
    position[i] = c->mesh.positions[record.order[i]];
  Eigen::Vector3d lo = position[0], hi = lo;
  for (const auto& p : position) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d cell = (hi - lo) / 4;
  auto cell_of = [&](std::size_t v) {
    const Eigen::Vector3d q = (position[v] - lo).cwiseQuotient(cell);
    return int(q.x()) + 5 * int(q.y()) + 25 * int(q.z());
  };
  const double zmid = 0.5 * (lo.z() + hi.z());
  c->data.resize(n);
  c->target.resize(n);
  c->shifted.resize(n);
  std::vector<int> dist(n, -1);
  std::vector<std::uint32_t> front, next;
  for (std::size_t v = 0; v < n; ++v) {
    const bool seen = position[v].z() > zmid;
    c->data[v] = seen ? 1.0 : 0.0;
    const int id = cell_of(v);
    c->target[v] = seen ? 0.1 * ((id * 7) % 11) - 0.5 : 0.0;
    c->shifted[v] = c->target[v] - (seen && id == 56 ? 0.02 : 0.0);
    if (seen) dist[v] = 0, front.push_back(static_cast<std::uint32_t>(v));
  }
  for (int d = 1; d <= 6 && !front.empty(); ++d) {
    next.clear();
    for (auto v : front)
      for (auto kk = c->graph.begin[v]; kk < c->graph.begin[v + 1]; ++kk)
        if (dist[c->graph.nbr[kk]] < 0)
          dist[c->graph.nbr[kk]] = d, next.push_back(c->graph.nbr[kk]);
    front.swap(next);
  }
  c->held.resize(n);
  for (std::size_t v = 0; v < n; ++v) c->held[v] = dist[v] < 0;
  c->edge.resize(c->graph.nbr.size());
  for (std::size_t v = 0; v < n; ++v)
    for (auto kk = c->graph.begin[v]; kk < c->graph.begin[v + 1]; ++kk) {
      const bool a = cell_of(v) == 56, b = cell_of(c->graph.nbr[kk]) == 56;
      c->edge[kk] = a != b ? 0.0 : 9.0;
    }
  return c.get();
}

void BM_ScreenedPoisson(benchmark::State& state) {
  const SolveCase* c = MakeSolveCase(static_cast<int>(state.range(0)));
  if (c == nullptr) {
    state.SkipWithError("shared mesh not found");
    return;
  }
  st::SetThreadCount(static_cast<int>(state.range(1)));
  const bool warm = state.range(2) != 0;
  st::ScreenedPoissonProblem p{&c->graph, c->edge, c->data, c->target, c->held};
  std::vector<double> start;
  if (warm) {
    st::ScreenedPoissonProblem before = p;
    before.target = c->shifted;
    st::SolveScreenedPoisson(before, {}, &start);
  }
  std::vector<double> x;
  st::ConjugateGradientStats st;
  // One workspace for every solve, as the offsets stage keeps (session 12); structure 0, so
  // each solve still assembles the system and builds its levels.
  st::ScreenedPoissonWorkspace ws;
  for (auto _ : state) {
    x = start;
    st = st::SolveScreenedPoisson(p, {}, &x, &ws);
    benchmark::DoNotOptimize(x.data());
  }
  state.SetLabel(std::string(kCases[state.range(0) + 1].mesh) + " x" +
                 std::to_string(kCases[state.range(0) + 1].subdivide) + (warm ? " warm" : " cold"));
  state.counters["triangles"] = static_cast<double>(c->mesh.triangle_count());
  state.counters["free_rows"] = static_cast<double>(st.free_rows);
  state.counters["cg_iterations"] = st.iterations;
  state.counters["ns_per_row_iter"] = benchmark::Counter(
      static_cast<double>(st.free_rows) * std::max(st.iterations, 1),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  st::SetThreadCount(0);
}
BENCHMARK(BM_ScreenedPoisson)
    ->ArgsProduct({{0, 1, 2}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
