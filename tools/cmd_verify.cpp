// `stereotoon verify BAKED [--report M.json] [--golden DIR [--update-golden]]`: renders every
// keyframe and checks the stereo metrics; exit 5 when a bound fails (interfaces.md).
#include "bake/read_baked.h"
#include "cli.h"
#include "core/check_outputs.h"
#include "gltf/pose_baked_file.h"
#include "core/atomic_file.h"
#include "render/verify_baked.h"
#include "render/verify_poses.h"

namespace st::cli {
namespace {

struct VerifySettings {
  std::string input;
  std::string report;
  VerifyOptions options;
  std::string size = "bake";  // WxH, or each keyframe at its analysis size
  std::string metric = "harmonic";
  std::string golden;
};

int RunVerify(VerifySettings s, const Io& io) {
  if (Status st = CheckOutputsAgainstInputs({{"input", s.input}}, {{"--report", s.report}});
      !st.ok())
    return io.Fail(st);
  int w = 0, h = 0;  // 0 × 0: each keyframe at its analysis size (verify_baked.h)
  if (s.size != "bake")
    if (Status st = ParseSize("--size", s.size, &w, &h); !st.ok()) return io.Fail(st);
  s.options.width = w;
  s.options.height = h;
  if (!ParseVerifyMetric(s.metric, &s.options.metric))
    return io.Fail({Code::kUsage, "--metric '" + s.metric + "': expected harmonic or nearest"});
  if (s.options.update_golden && s.golden.empty())
    return io.Fail({Code::kUsage, "--update-golden needs --golden DIR"});
  s.options.golden_dir = s.golden;
  if (!s.golden.empty()) {
    s.options.golden_name = std::filesystem::path(s.input).stem().string();
    if (s.options.update_golden) std::filesystem::create_directories(s.golden);
  }
  Result<AnimatedBake> bake = ReadAnimatedBake(s.input);  // baked file or enriched glTF
  if (!bake.ok()) return io.Fail(bake.status());
  const BakedAsset* asset = &bake->asset;
  if (asset->keyframes.empty()) return io.Fail(InvalidInput(s.input + ": the file has no keyframes"));
  // Animated keyframes: each verified on its own pose (verify_poses.h).
  const KeyframePoseFn pose = [&](std::size_t k) {
    return PoseBake(*bake, asset->keyframes[k].animation, asset->keyframes[k].time);
  };
  Result<Verification> v =
      bake->animated() ? VerifyBakedPoses(*asset, pose, s.options, &bake->albedo)
                       : VerifyBaked(*asset, s.options, &bake->albedo);
  if (!v.ok()) return io.Fail(v.status());
  for (std::size_t k = 0; k < v->keyframes.size(); ++k) {
    const KeyframeVerification& kv = v->keyframes[k];
    char line[512];
    std::snprintf(line, sizeof line,
                  "keyframe %zu: depth MSE %s baked %.5f vs initial %.5f (center eye); stereo "
                  "matcher %.3f px vs %.3f px (with lines %.3f px vs %.3f px); lines "
                  "matched %.3f/%.3f; segments %d%s",
                  k, VerifyMetricName(s.options.metric),
                  s.options.metric == VerifyMetric::kHarmonic ? kv.center_baked.mse_harmonic
                                                              : kv.center_baked.mse_nearest,
                  s.options.metric == VerifyMetric::kHarmonic ? kv.center_initial.mse_harmonic
                                                              : kv.center_initial.mse_nearest,
                  kv.matcher_baked.rmse_px, kv.matcher_initial.rmse_px, kv.matcher_lines.rmse_px,
                  kv.matcher_lines_initial.rmse_px, kv.line_match_left, kv.line_match_right,
                  kv.segments,
                  kv.ratios_compared ? (", ratios compared (" + kv.ratio_check + "), within " +
                                        std::to_string(kv.max_ratio_difference))
                                           .c_str()
                                     : (", ratios " + kv.ratio_check).c_str());
    io.out << line << "\n";
    for (const auto& f : kv.failures) io.err << "verify: " << f << "\n";
  }
  for (const auto& p : v->written) io.Info("wrote " + p);
  if (!s.report.empty()) {
    if (Status st = WriteFileAtomic(s.report, v->report.dump(2) + "\n"); !st.ok()) return io.Fail(st);
  }
  io.out << (v->passed ? "verify: passed" : "verify: FAILED") << "\n";
  return v->passed ? 0 : static_cast<int>(Code::kVerifyFailed);
}

Registrar reg_verify("verify", "render every keyframe and check the stereo metrics (exit 5 when out of bounds)", 90,
              [](CLI::App& sub, CommonOptions& common) -> Action {
                auto s = std::make_shared<VerifySettings>();
                sub.add_option("BAKED", s->input, "baked .glb or .drc")->required();
                sub.add_option("--report", s->report, "metrics as JSON");
                sub.add_option("--size", s->size,
                               "render size WxH, or bake: each keyframe at the size it was "
                               "analysed at")
                    ->capture_default_str();
                sub.add_option("--metric", s->metric, "gating metric: harmonic | nearest")
                    ->capture_default_str();
                sub.add_option("--mse-tolerance", s->options.mse_tolerance,
                               "baked may be this much worse than the initial light (relative)")
                    ->capture_default_str();
                sub.add_option("--matcher-tolerance", s->options.matcher_tolerance,
                               "baked stereo-matcher RMS may be this much worse than the initial "
                               "light's (relative, plus 0.05 px; < 0: no bound)")
                    ->capture_default_str();
                sub.add_option("--matcher-lines-tolerance", s->options.matcher_lines_tolerance,
                               "the same bound on the pairs with the baked lines (relative, plus "
                               "0.05 px; < 0: no bound)")
                    ->capture_default_str();
                sub.add_option("--line-match", s->options.line_match_min,
                               "minimum share of line pixels matched in the other eye")
                    ->capture_default_str();
                sub.add_option("--ratio-tolerance", s->options.ratio_tolerance,
                               "maximum difference of a segment's re-measured bright ratio")
                    ->capture_default_str();
                sub.add_option("--segment-match", s->options.segment_match_min,
                               "minimum share of the bake's segment pixels whose segments the "
                               "re-segmentation must reproduce (found by anchor pixel)")
                    ->capture_default_str();
                sub.add_option("--golden", s->golden, "folder of golden PNGs to compare with");
                sub.add_flag("--update-golden", s->options.update_golden,
                             "write the golden PNGs instead of comparing");
                sub.add_option("--golden-tolerance", s->options.golden_channel_tolerance,
                               "per-channel difference allowed")
                    ->capture_default_str();
                AddCommonOptions(sub, common);
                return [s](const Io& io) { return RunVerify(*s, io); };
              });

}  // namespace
}  // namespace st::cli
