// Bake (issue 8): the minimal pipeline's time (load + curvature + encode), the encode and
// decode time of the .glb, output size against the input OBJ (goal <= 25%), and the
// decoded precision of the curvature attributes (docs/format.md "Precision",
// docs/benchmarks.md "## Bake"). Meshes: the shared meshes and Spot after 2 Loop steps
// (369k faces). Run: build/bench/bench_bake [--benchmark_filter=...].
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "bake/make_baked_asset.h"
#include "bake/read_baked.h"
#include "bake/write_baked.h"
#include "curvature/curvature.h"
#include "mesh/load_mesh.h"
#include "mesh/subdivide_loop.h"
#include "view/views_file.h"

namespace {

namespace fs = std::filesystem;

fs::path MeshPath(const std::string& name) {
  if (const char* env = std::getenv("STEREOTOON_SHARED_MESHES")) return fs::path(env) / name;
  return fs::path(STEREOTOON_SOURCE_DIR) / ".." / "shared" / "assets" / "meshes" / name;
}

struct Case {
  st::Mesh mesh;
  st::BakedAsset asset;
  std::size_t obj_bytes = 0;
};

// name "spot.obj" or "spot.obj@2" (Loop steps); loaded once per process.
const Case& GetCase(const std::string& key) {
  static std::map<std::string, std::unique_ptr<Case>> cache;
  auto& c = cache[key];
  if (c) return *c;
  c = std::make_unique<Case>();
  const auto at = key.find('@');
  const std::string name = key.substr(0, at);
  const int steps = at == std::string::npos ? 0 : std::stoi(key.substr(at + 1));
  auto loaded = st::LoadMesh(MeshPath(name));
  if (!loaded.ok()) return *c;
  c->mesh = steps ? st::SubdivideLoop(loaded->mesh, steps) : loaded->mesh;
  c->obj_bytes = fs::file_size(MeshPath(name));
  const st::CurvatureField cf = st::ComputeCurvature(c->mesh);
  c->asset = st::BakedAssetFromMesh(c->mesh, cf);
  const st::Views views = st::DefaultViews(st::ComputeBounds(c->mesh));
  st::BakedKeyframe f = st::BakedKeyframeFromViews(views, 0);
  f.shading_offset.assign(c->mesh.vertex_count(), 0.0f);
  c->asset.keyframes.push_back(f);
  return *c;
}

const char* kMeshes[] = {"spot.obj",
                         "homer.obj",
                         "fandisk.obj",
                         "knot1.obj",
                         "stanford-bunny.obj",
                         "steins-asteroid.obj",
                         "stanford-dragon-res2.obj",
                         "spot.obj@2"};

// The whole minimal bake as the command runs it (minus the file write).
void BM_BakeMinimal(benchmark::State& state) {
  const std::string key = kMeshes[state.range(0)];
  const auto at = key.find('@');
  const int steps = at == std::string::npos ? 0 : std::stoi(key.substr(at + 1));
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto loaded = st::LoadMesh(MeshPath(key.substr(0, at)));
    if (!loaded.ok()) {
      state.SkipWithError("mesh missing");
      return;
    }
    const st::Mesh mesh = steps ? st::SubdivideLoop(loaded->mesh, steps) : loaded->mesh;
    const st::CurvatureField cf = st::ComputeCurvature(mesh);
    st::BakedAsset a = st::BakedAssetFromMesh(mesh, cf);
    st::BakedKeyframe f = st::BakedKeyframeFromViews(st::DefaultViews(st::ComputeBounds(mesh)), 0);
    f.shading_offset.assign(mesh.vertex_count(), 0.0f);
    a.keyframes.push_back(f);
    bytes = st::EncodeGlb(a)->size();
  }
  state.SetLabel(key);
  state.counters["glb_bytes"] = static_cast<double>(bytes);
}

void BM_EncodeGlb(benchmark::State& state) {
  const Case& c = GetCase(kMeshes[state.range(0)]);
  if (c.asset.positions.empty()) {
    state.SkipWithError("mesh missing");
    return;
  }
  st::BakeWriteOptions o;
  o.draco = state.range(1) != 0;
  o.lossless = state.range(1) == 2;
  if (state.range(2) >= 0) o.draco_speed = static_cast<int>(state.range(2));
  std::size_t bytes = 0;
  for (auto _ : state) bytes = st::EncodeGlb(c.asset, o)->size();
  state.SetLabel(std::string(kMeshes[state.range(0)]) + (state.range(1) == 0   ? " uncompressed"
                                                         : state.range(1) == 2 ? " lossless"
                                                                               : ""));
  state.counters["glb_bytes"] = static_cast<double>(bytes);
  state.counters["obj_bytes"] = static_cast<double>(c.obj_bytes);
  state.counters["ratio_vs_obj"] = static_cast<double>(bytes) / static_cast<double>(c.obj_bytes);
  state.counters["bytes_per_vertex"] = static_cast<double>(bytes) / c.asset.vertex_count();
}

void BM_DecodeGlb(benchmark::State& state) {
  const Case& c = GetCase(kMeshes[state.range(0)]);
  if (c.asset.positions.empty()) {
    state.SkipWithError("mesh missing");
    return;
  }
  const auto glb = *st::EncodeGlb(c.asset);
  const std::string_view v(reinterpret_cast<const char*>(glb.data()), glb.size());
  for (auto _ : state) benchmark::DoNotOptimize(st::ReadBaked(v, "bench").ok());
  state.SetLabel(kMeshes[state.range(0)]);

  // Precision of the default quantization against the lossless encode: both decode in the
  // same (connectivity-driven) vertex order, so values compare index by index.
  st::BakeWriteOptions lossless;
  lossless.lossless = true;
  const auto exact_bytes = *st::EncodeGlb(c.asset, lossless);
  const auto exact = *st::ReadBaked(
      std::string_view(reinterpret_cast<const char*>(exact_bytes.data()), exact_bytes.size()), "x");
  const auto lossy = *st::ReadBaked(v, "y");
  if (exact.vertex_count() != lossy.vertex_count()) return;
  double kmax = 0, kerr = 0, derr = 0, dmax = 0, nerr = 0, perr = 0, prange = 0;
  std::vector<double> rel;
  for (std::size_t i = 0; i < exact.vertex_count(); ++i) {
    for (int j = 0; j < 2; ++j) kmax = std::max(kmax, double(std::abs(exact.curvature[i][j])));
    for (int j = 0; j < 4; ++j)
      dmax = std::max(dmax, double(std::abs(exact.curvature_deriv[i][j])));
    perr = std::max(perr, double((exact.positions[i] - lossy.positions[i]).norm()));
  }
  for (int j = 0; j < 3; ++j) {
    float lo = exact.positions[0][j], hi = lo;
    for (const auto& p : exact.positions) lo = std::min(lo, p[j]), hi = std::max(hi, p[j]);
    prange = std::max(prange, double(hi - lo));
  }
  std::vector<double> kabs;
  for (std::size_t i = 0; i < exact.vertex_count(); ++i)
    kabs.push_back(std::abs(exact.curvature[i][0]));
  std::sort(kabs.begin(), kabs.end());
  const double kmed = kabs[kabs.size() / 2];
  for (std::size_t i = 0; i < exact.vertex_count(); ++i) {
    for (int j = 0; j < 2; ++j) {
      const double e = std::abs(double(exact.curvature[i][j]) - lossy.curvature[i][j]);
      kerr = std::max(kerr, e);
      // Relative error where |k| is at least the median |k1| (tiny |k| make any relative
      // error meaningless).
      if (std::abs(exact.curvature[i][j]) >= kmed)
        rel.push_back(e / std::abs(exact.curvature[i][j]));
    }
    for (int j = 0; j < 4; ++j)
      derr = std::max(derr,
                      std::abs(double(exact.curvature_deriv[i][j]) - lossy.curvature_deriv[i][j]));
    nerr = std::max(
        nerr, double(std::acos(std::clamp(exact.normals[i].dot(lossy.normals[i]), -1.0f, 1.0f))));
  }
  std::sort(rel.begin(), rel.end());
  state.counters["pos_err_rel_range"] = perr / prange;
  state.counters["k_err_rel_max"] = kerr / kmax;
  state.counters["k_rel_p50"] = rel.empty() ? 0 : rel[rel.size() / 2];
  state.counters["k_rel_p99"] = rel.empty() ? 0 : rel[rel.size() * 99 / 100];
  state.counters["k_rel_max"] = rel.empty() ? 0 : rel.back();
  state.counters["dcurv_err_rel_max"] = derr / dmax;
  state.counters["normal_err_deg"] = nerr * 180.0 / M_PI;
}

void MeshArgs(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < 8; ++i) b->Arg(i);
}
void EncodeArgs(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < 8; ++i) b->Args({i, 1, -1});
  for (int i : {0, 7}) b->Args({i, 0, -1});        // uncompressed twin
  for (int i : {0, 7}) b->Args({i, 2, -1});        // lossless
  for (int s : {0, 3, 7, 10}) b->Args({0, 1, s});  // Draco speed on spot
}

BENCHMARK(BM_BakeMinimal)->Apply(MeshArgs)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_EncodeGlb)->Apply(EncodeArgs)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_DecodeGlb)->Apply(MeshArgs)->Unit(benchmark::kMillisecond)->MinTime(0.2);

}  // namespace

BENCHMARK_MAIN();
