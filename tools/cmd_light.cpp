// `stereotoon light MESH [--views V.json] [--solver S] [--report R.json] ...`: the light stage
// alone (interfaces.md; docs/light.md): the analysis pipeline up to the light (load, curvature,
// per keyframe G-buffer and segments, then the solver on the cached pixels) and a per-segment
// table (id, pixels, ratio before -> after) on stdout; --report writes the bake report's format.
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis_cli.h"
#include "cli.h"
#include "core/atomic_file.h"
#include "light/light_report.h"
#include "pipeline/analysis_report.h"
#include "pipeline/analyze_mesh.h"
#include "stereotoon/version.h"

namespace st::cli {
namespace {

struct LightSettings {
  std::string input;
  std::string report;
  AnalysisSettings analysis;
  int max_iterations = -1;  // < 0: the solver's default cap
  bool trace = false;
};

std::string Fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

std::string Vec(const Eigen::Vector3d& v) {
  return Fmt("%.4g", v.x()) + "," + Fmt("%.4g", v.y()) + "," + Fmt("%.4g", v.z());
}

int RunLight(const LightSettings& s, const Io& io) {
  AnalysisOptions o;
  if (Status st = ToAnalysisOptions(s.analysis, &o); !st.ok()) return io.Fail(st);
  if (s.max_iterations >= 0) {
    o.light.random_iterations = o.light.anneal_iterations = o.light.thesis_iterations =
        s.max_iterations;
    o.light.ceres_iterations = std::max(1, s.max_iterations);
  }
  if (o.coherent_weight > 0 && o.light.solver != LightSolver::kCeres)
    io.Warn("--coherent needs --solver ceres; keyframes are solved one by one");
  o.last_stage = "light";
  const auto t0 = std::chrono::steady_clock::now();
  Result<MeshAnalysis> a = AnalyzeMesh(s.input, s.analysis.views, o);
  if (!a.ok()) return io.Fail(a.status());
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& r : a->loaded.repair.repairs) io.Info(s.input + ": repaired: " + r);
  for (const auto& w : a->views.warnings) io.Warn(w);

  std::ostringstream out;
  for (std::size_t k = 0; k < a->keyframes.size(); ++k) {
    const LightSolution& r = a->keyframes[k].final_light();
    out << "keyframe " << k << " (time " << a->keyframes[k].keyframe.time << "): solver "
        << r.solver << ", " << r.iterations << " iterations, " << r.evaluations << " evaluations, "
        << r.segments.size() << " segments\n";
    out << "light " << Vec(r.light_initial) << " -> " << Vec(r.light) << "\n";
    out << "   id    pixels  ratio before -> after\n";
    for (std::size_t i = 0; i < r.segments.size(); ++i) {
      const auto& g = r.segments[i];
      char line[128];
      const bool in = RatioInRange(g.ratio, o.toon);
      std::snprintf(line, sizeof line, "%5zu %9lld  %12.3f -> %.3f%s\n", i,
                    static_cast<long long>(g.pixels), g.ratio_initial, g.ratio, in ? "" : "  *");
      out << line;
    }
    out << "in_range " << Fmt("%.3f", r.in_range_initial) << " -> " << Fmt("%.3f", r.in_range)
        << " (last iterate " << Fmt("%.3f", r.in_range_last) << ")\n";
    if (const auto& rf = a->keyframes[k].refinement) {
      out << "objective " << LightObjectiveName(rf->objective) << ": chosen " << rf->best().name
          << " (" << rf->evaluations << " evaluations at " << rf->reduced_width << "x"
          << rf->reduced_height << ")\n";
      for (const DepthCandidate& c : rf->candidates)
        out << "  " << c.name << " light " << Vec(c.light) << "  objective "
            << Fmt("%.4f", c.objective) << "  harmonic " << Fmt("%.5f", c.offsets.mse_harmonic)
            << "  nearest " << Fmt("%.5f", c.offsets.mse) << "\n";
    }
  }
  io.out << out.str();
  io.Info("light: " + Fmt("%.3f", a->timings.light) + " s" +
          (o.objective.objective != LightObjective::kRatio
               ? " + " + Fmt("%.3f", a->timings.light_depth) + " s depth objective"
               : std::string()) +
          " for " + std::to_string(a->keyframes.size()) + " keyframe(s) (* = outside " +
          s.analysis.ratio + ")");
  if (!s.report.empty()) {
    nlohmann::json input = InputReportJson(*a, o, s.input, "", 0.0, total, s.trace);
    // The light stage alone has no offsets, depth or lines: keep only what it computed.
    for (std::size_t k = 0; k < a->keyframes.size(); ++k) {
      input["keyframes"][k] =
          LightSolutionToJson(a->keyframes[k].final_light(), a->keyframes[k].keyframe.time, s.trace);
      AddObjectiveJson(a->keyframes[k], o, &input["keyframes"][k]);
    }
    input["options"] = {{"solver", LightSolverName(o.light.solver)},
                        {"ratio", {o.toon.ratio_lo, o.toon.ratio_hi}},
                        {"weight", s.analysis.weight},
                        {"threshold", o.toon.threshold},
                        {"coherent", o.coherent_weight},
                        {"size", {o.width, o.height}},
                        {"seed", o.light.seed},
                        {"objective", s.analysis.objective},
                        {"objective_weight", o.objective.weight},
                        {"depth_threshold", o.segment.depth_threshold}};
    nlohmann::json report = {{"version", kVersion}, {"inputs", nlohmann::json::array({input})}};
    if (Status w = WriteFileAtomic(s.report, report.dump(2) + "\n"); !w.ok()) return io.Fail(w);
    io.Info("wrote " + s.report);
  }
  return 0;
}

Registrar reg_light("light", "the light stage alone: per-segment bright ratios before and after", 40,
              [](CLI::App& sub, CommonOptions& common) -> Action {
                auto s = std::make_shared<LightSettings>();
                sub.add_option("MESH", s->input, "input mesh (OBJ/PLY/OFF/STL)")->required();
                sub.add_option("--report", s->report, "the bake report's format (JSON)");
                AddAnalysisOptions(sub, s->analysis);
                sub.add_option("--max-iterations", s->max_iterations,
                               "iteration cap of the solver (default: random/anneal 256, thesis "
                               "64, ceres 12 per round)");
                sub.add_flag("--trace", s->trace, "add the per-iteration trace to the report");
                AddCommonOptions(sub, common, true);
                return [s](const Io& io) { return RunLight(*s, io); };
              });

}  // namespace
}  // namespace st::cli
