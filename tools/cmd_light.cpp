// `stereotoon light MESH [--views V.json] [--solver S] [--report R.json] ...`: the light stage
// alone (interfaces.md; docs/light.md). Per keyframe: render the center-eye G-buffer once,
// segment it, optimize the light on the cached pixels, print a per-segment table
// (id, pixels, ratio before -> after) on stdout; --report writes the bake report's format.
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli.h"
#include "core/atomic_file.h"
#include "core/parallel.h"
#include "curvature/curvature.h"
#include "gbuffer/render_gbuffer.h"
#include "light/light_report.h"
#include "light/optimize_light.h"
#include "mesh/load_mesh.h"
#include "segment/segment_gbuffer.h"
#include "stereotoon/version.h"
#include "view/views_file.h"

namespace st::cli {
namespace {

struct LightSettings {
  std::string input;
  std::string views;
  std::string report;
  std::string solver = "ceres";
  std::string size = "1024x1024";
  std::string ratio = "0.375,0.625";
  std::string weight = "constant";
  double threshold = 0.5;
  double coherent = 0.0;
  unsigned seed = 1;
  double prior_weight = LightOptions{}.prior_weight;
  int max_iterations = -1;  // < 0: the solver's default cap
  bool last = false;
  bool trace = false;
  double depth_threshold = SegmentOptions{}.depth_threshold;
  std::int64_t min_segment_pixels = SegmentOptions{}.min_segment_pixels;
};

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string Fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

std::string Vec(const Eigen::Vector3d& v) {
  return Fmt("%.4g", v.x()) + "," + Fmt("%.4g", v.y()) + "," + Fmt("%.4g", v.z());
}

// Settings -> LightOptions; a usage error names the option.
Status MakeOptions(const LightSettings& s, LightOptions* o, int* width, int* height) {
  o->solver = s.solver;
  if (std::sscanf(s.size.c_str(), "%dx%d", width, height) != 2 || *width < 16 || *height < 16 ||
      *width > 8192 || *height > 8192)
    return {Code::kUsage, "--size must be WxH with 16 <= W, H <= 8192, got '" + s.size + "'"};
  char tail = 0;
  if (std::sscanf(s.ratio.c_str(), "%lf,%lf%c", &o->ratio_lo, &o->ratio_hi, &tail) != 2)
    return {Code::kUsage, "--ratio must be LO,HI (e.g. 0.375,0.625), got '" + s.ratio + "'"};
  if (s.weight == "constant")
    o->weight = SegmentWeight::kConstant;
  else if (s.weight == "area")
    o->weight = SegmentWeight::kArea;
  else
    return {Code::kUsage, "--weight must be constant or area, got '" + s.weight + "'"};
  o->threshold = s.threshold;
  o->seed = s.seed;
  o->prior_weight = s.prior_weight;
  o->return_best = !s.last;
  if (s.max_iterations >= 0) {
    o->random_iterations = o->anneal_iterations = o->thesis_iterations = s.max_iterations;
    o->ceres_iterations = std::max(1, s.max_iterations);
  }
  if (s.coherent < 0) return {Code::kUsage, "--coherent must be >= 0"};
  if (std::string m = ValidateLightOptions(*o); !m.empty()) return {Code::kUsage, m};
  return Status::Ok();
}

int RunLight(const LightSettings& s, const Io& io) {
  using Clock = std::chrono::steady_clock;
  LightOptions base;
  int width = 0, height = 0;
  if (Status st = MakeOptions(s, &base, &width, &height); !st.ok()) return io.Fail(st);
  if (s.coherent > 0 && s.solver != "ceres")
    io.Warn("--coherent needs --solver ceres; keyframes are solved one by one");

  const auto t0 = Clock::now();
  Result<LoadedMesh> loaded = LoadMesh(s.input);
  if (!loaded.ok()) return io.Fail(loaded.status());
  for (const auto& r : loaded->repair.repairs) io.Info(s.input + ": repaired: " + r);
  const Mesh& mesh = loaded->mesh;
  const Bounds bounds = ComputeBounds(mesh);
  Result<Views> views =
      s.views.empty() ? Result<Views>(DefaultViews(bounds)) : LoadViews(s.views, bounds);
  if (!views.ok()) return io.Fail(views.status());
  for (const auto& w : views->warnings) io.Warn(w);
  const auto t1 = Clock::now();
  const CurvatureField curv = ComputeCurvature(mesh);
  const auto t2 = Clock::now();

  auto renderer = GBufferRenderer::Create(mesh, curv.normal, curv.K_smooth);
  if (!renderer.ok()) return io.Fail(renderer.status());
  const std::size_t K = views->keyframes.size();
  std::vector<GBuffer> gbuffers(K);
  std::vector<Segmentation> segs(K);
  std::vector<std::unique_ptr<LightProblem>> problems;
  std::vector<const LightProblem*> problem_ptrs;
  std::vector<CameraFrame> frames;
  std::vector<LightOptions> options(K, base);
  SegmentOptions so;
  so.depth_threshold = s.depth_threshold;
  so.min_segment_pixels = s.min_segment_pixels;
  for (std::size_t k = 0; k < K; ++k) {
    const Keyframe& kf = views->keyframes[k];
    const StereoRig rig = MakeStereoRig(*views, k, bounds);
    Result<GBuffer> g = (*renderer)->Render(
        rig.View(Eye::kCenter, static_cast<double>(width) / height), width, height);
    if (!g.ok()) return io.Fail(g.status());
    gbuffers[k] = std::move(*g);
    segs[k] = SegmentGBuffer(gbuffers[k], so);
    problems.push_back(std::make_unique<LightProblem>(gbuffers[k], segs[k]));
    problem_ptrs.push_back(problems.back().get());
    frames.push_back(CameraFrame::LookAt(kf.eye, kf.target, kf.up));
    // The mesh's bounding sphere is the scene scale (steps, random box, prior center).
    options[k].scene_center = bounds.center();
    options[k].scene_radius = bounds.radius();
    options[k].start_light = kf.light;
    io.Verbose("keyframe " + std::to_string(k) + ": " + std::to_string(segs[k].count()) +
               " segments, depth threshold " + Fmt("%.4g", segs[k].depth_threshold));
  }
  const auto t3 = Clock::now();
  const std::vector<LightSolution> sol =
      OptimizeLightKeyframes(problem_ptrs, frames, options, s.coherent);
  const auto t4 = Clock::now();

  std::ostringstream out;
  nlohmann::json kfs = nlohmann::json::array();
  for (std::size_t k = 0; k < K; ++k) {
    const LightSolution& r = sol[k];
    out << "keyframe " << k << " (time " << views->keyframes[k].time << "): solver " << r.solver
        << ", " << r.iterations << " iterations, " << r.evaluations << " evaluations, "
        << r.segments.size() << " segments\n";
    out << "light " << Vec(r.light_initial) << " -> " << Vec(r.light) << "\n";
    out << "   id    pixels  ratio before -> after\n";
    for (std::size_t i = 0; i < r.segments.size(); ++i) {
      const auto& g = r.segments[i];
      char line[128];
      const bool in = g.ratio >= base.ratio_lo && g.ratio <= base.ratio_hi;
      std::snprintf(line, sizeof line, "%5zu %9lld  %12.3f -> %.3f%s\n", i,
                    static_cast<long long>(g.pixels), g.ratio_initial, g.ratio, in ? "" : "  *");
      out << line;
    }
    out << "in_range " << Fmt("%.3f", r.in_range_initial) << " -> " << Fmt("%.3f", r.in_range)
        << " (last iterate " << Fmt("%.3f", r.in_range_last) << ")\n";
    kfs.push_back(LightSolutionToJson(r, views->keyframes[k].time, s.trace));
  }
  io.out << out.str();
  io.Info("light: " + Fmt("%.3f", Seconds(t3, t4)) + " s for " + std::to_string(K) +
          " keyframe(s) (* = outside " + s.ratio + ")");

  if (!s.report.empty()) {
    nlohmann::json input;
    input["path"] = s.input;
    input["mesh"] = {{"vertices", mesh.vertex_count()},
                     {"triangles", mesh.triangle_count()},
                     {"repaired", loaded->repair.repairs}};
    input["timings_s"] = {{"load", Seconds(t0, t1)},
                          {"curvature", Seconds(t1, t2)},
                          {"keyframes", Seconds(t2, t4)},
                          {"light", Seconds(t3, t4)},
                          {"total", Seconds(t0, t4)}};
    input["options"] = {{"solver", s.solver},     {"ratio", {base.ratio_lo, base.ratio_hi}},
                        {"weight", s.weight},     {"threshold", base.threshold},
                        {"coherent", s.coherent}, {"size", {width, height}},
                        {"seed", s.seed},         {"depth_threshold", s.depth_threshold}};
    input["keyframes"] = std::move(kfs);
    nlohmann::json report = {{"version", kVersion}, {"inputs", nlohmann::json::array({input})}};
    if (Status w = WriteFileAtomic(s.report, report.dump(2) + "\n"); !w.ok()) return io.Fail(w);
    io.Info("wrote " + s.report);
  }
  return 0;
}

Registrar reg(
    "light", "the light stage alone: per-segment bright ratios before and after", 40,
    [](CLI::App& sub, CommonOptions& common) -> Action {
      auto s = std::make_shared<LightSettings>();
      sub.add_option("MESH", s->input, "input mesh (OBJ/PLY/OFF/STL)")->required();
      sub.add_option("--views", s->views, "views file (default: one front keyframe)");
      sub.add_option("--solver", s->solver, "random|anneal|thesis|ceres (default ceres)");
      sub.add_option("--report", s->report, "write the bake report's keyframe entries (JSON)");
      sub.add_option("--size", s->size, "analysis resolution WxH (default 1024x1024)");
      sub.add_option("--ratio", s->ratio, "acceptable bright fraction LO,HI (default 0.375,0.625)");
      sub.add_option("--weight", s->weight, "segment weight constant|area (default constant)");
      sub.add_option("--threshold", s->threshold, "toon threshold on L·N (default 0.5)");
      sub.add_option("--coherent", s->coherent,
                     "W > 0: solve all keyframes jointly (ceres) with W·|Δlight|² in camera "
                     "frames between consecutive keyframes (default 0)");
      sub.add_option("--seed", s->seed, "seed of random and anneal (default 1)");
      sub.add_option("--prior-weight", s->prior_weight,
                     "ceres: weight keeping the light's direction near its start (default 0.005)");
      sub.add_option("--max-iterations", s->max_iterations,
                     "iteration cap of the solver (default: random/anneal 256, thesis 64, "
                     "ceres 12 per round)");
      sub.add_flag("--last", s->last, "return the last iterate instead of the best one");
      sub.add_flag("--trace", s->trace, "add the per-iteration trace to the report");
      sub.add_option("--depth-threshold", s->depth_threshold,
                     "segmentation depth-jump threshold, fraction of the depth range (default "
                     "0.02)");
      sub.add_option("--min-segment-pixels", s->min_segment_pixels,
                     "segments smaller than this are ignored (default 64)");
      AddCommonOptions(sub, common, true);
      return [s](const Io& io) { return RunLight(*s, io); };
    });

}  // namespace
}  // namespace st::cli
