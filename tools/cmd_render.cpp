// `stereotoon render BAKED -o OUT.png [--mode anaglyph|sbs|left|right] [--keyframe K | --time T]`
// The reference renderer (issue 9; interfaces.md "render options"; docs/rendering.md).
#include <cmath>
#include <cstdio>

#include "bake/read_baked.h"
#include "cli.h"
#include "core/check_outputs.h"
#include "gltf/read_enriched_gltf.h"
#include "image/pfm_io.h"
#include "image/png_io.h"
#include "render/frame_state.h"
#include "render/runtime_lines.h"
#include "render/toon_renderer.h"

namespace st::cli {
namespace {

struct RenderSettings {
  std::string input;
  std::string output;
  std::string mode = "anaglyph";
  std::string size = "1024x1024";
  double ipd = -1;
  double convergence = -1;
  std::string lines = "on";
  std::string light = "baked";
  bool no_offsets = false;
  double aggressiveness = -1;
  int keyframe = -1;
  double time = NAN;
  std::string depth_out;
  int frames = 0;
  std::string out_pattern;
  double line_width = 2.0;
  int msaa = 0;
};

std::string FormatPattern(const std::string& pattern, int i) {
  char buf[4096];
  std::snprintf(buf, sizeof buf, pattern.c_str(), i);
  return buf;
}

int RunRender(const RenderSettings& s, const Io& io) {
  if (Status st = CheckOutputsAgainstInputs({{"input", s.input}},
                                            {{"-o", s.output}, {"--depth-out", s.depth_out}});
      !st.ok())
    return io.Fail(st);
  RenderOptions ro;
  if (Status st = ParseSize("--size", s.size, &ro.width, &ro.height); !st.ok()) return io.Fail(st);
  if (s.mode != "anaglyph" && s.mode != "sbs" && s.mode != "left" && s.mode != "right")
    return io.Fail({Code::kUsage, "--mode must be anaglyph, sbs, left or right"});
  if (s.lines != "on" && s.lines != "off" && s.lines != "runtime")
    return io.Fail({Code::kUsage, "--lines must be on, off or runtime"});
  if (s.msaa < 0 || s.msaa == 1 || s.msaa > 16)
    return io.Fail({Code::kUsage, "--msaa must be 0 (none) or 2..16 samples per pixel"});
  if (s.msaa > 1 && !s.depth_out.empty())
    return io.Fail(
        {Code::kUsage, "--depth-out is analysis output and needs exact pixels: drop --msaa"});
  if (s.keyframe >= 0 && !std::isnan(s.time))
    return io.Fail({Code::kUsage, "--keyframe and --time contradict each other: choose one"});
  if (s.frames > 0 && s.out_pattern.empty())
    return io.Fail({Code::kUsage, "--frames needs --out-pattern (e.g. out_%04d.png)"});
  if (s.frames > 0 && (s.keyframe >= 0 || !std::isnan(s.time)))
    return io.Fail(
        {Code::kUsage, "--frames renders the whole keyframe range: drop --keyframe/--time"});
  if (s.frames <= 0 && s.output.empty()) return io.Fail({Code::kUsage, "-o OUT.png is required"});
  if (s.aggressiveness > 1) return io.Fail({Code::kUsage, "--aggressiveness must be in [0, 1]"});
  double light_xyz[3];
  const bool light_fixed = s.light != "baked" && s.light != "initial";
  if (light_fixed && !ParseVec3(s.light, light_xyz))
    return io.Fail({Code::kUsage, "--light must be baked, initial or X,Y,Z"});
  ro.lines = s.lines != "off";
  ro.runtime_lines = s.lines == "runtime";
  ro.msaa = s.msaa;
  ro.offsets = !s.no_offsets;
  ro.aggressiveness = s.aggressiveness;
  ro.line_width_px = s.line_width;

  Result<BakedAsset> asset = ReadAnyBakedFile(s.input);  // baked file or enriched glTF
  if (!asset.ok()) return io.Fail(asset.status());
  if (asset->keyframes.empty())
    return io.Fail(InvalidInput(s.input + ": the file has no keyframes"));
  if (s.keyframe >= static_cast<int>(asset->keyframes.size()))
    return io.Fail(InvalidInput(s.input + ": --keyframe " + std::to_string(s.keyframe) +
                                " but the file has " + std::to_string(asset->keyframes.size()) +
                                " keyframes (numbered from 0)"));
  if (ro.runtime_lines && !HasRuntimeCurvature(*asset))
    return io.Fail(InvalidInput(s.input +
                                ": --lines runtime needs the curvature attributes (_CURVATURE, "
                                "_PRINCIPAL_DIR, _CURVATURE_DERIV) and the file has none"));
  Result<std::unique_ptr<ToonRenderer>> renderer = ToonRenderer::Create(*asset);
  if (!renderer.ok()) return io.Fail(renderer.status());
  const Bounds bounds = AssetBounds(*asset);

  auto render_frame = [&](const FrameState& f, const std::string& out_path,
                          const std::string& depth_path) -> Status {
    const StereoRig rig = FrameRig(f, bounds, s.ipd, s.convergence);
    const double aspect = static_cast<double>(ro.width) / ro.height;
    Eigen::Vector3d light = f.light;
    if (s.light == "initial") light = f.light_initial;
    if (light_fixed) light = Eigen::Vector3d(light_xyz[0], light_xyz[1], light_xyz[2]);
    auto eye_image = [&](Eye e) { return (*renderer)->Render(f, rig.View(e, aspect), light, ro); };
    Image8 out;
    std::vector<float> depth;
    if (s.mode == "left" || s.mode == "right") {
      Result<RenderedEye> r = eye_image(s.mode == "left" ? Eye::kLeft : Eye::kRight);
      if (!r.ok()) return r.status();
      out = std::move(r->image);
      depth = std::move(r->depth);
    } else {
      Result<RenderedEye> l = eye_image(Eye::kLeft);
      if (!l.ok()) return l.status();
      Result<RenderedEye> r = eye_image(Eye::kRight);
      if (!r.ok()) return r.status();
      out = s.mode == "anaglyph" ? ComposeAnaglyph(l->image, r->image)
                                 : ComposeSideBySide(l->image, r->image);
      depth = std::move(l->depth);
    }
    if (Status st = WritePng(out_path, out); !st.ok()) return st;
    if (!depth_path.empty()) {
      if (Status st = WritePfm(depth_path, ro.width, ro.height, 1, depth); !st.ok()) return st;
    }
    return Status::Ok();
  };

  if (s.frames > 0) {
    const double t0 = asset->keyframes.front().time, t1 = asset->keyframes.back().time;
    for (int i = 0; i < s.frames; ++i) {
      const double t = s.frames == 1 ? t0 : t0 + (t1 - t0) * i / (s.frames - 1);
      const std::string path = FormatPattern(s.out_pattern, i);
      if (Status st = render_frame(FrameAtTime(*asset, t), path, ""); !st.ok()) return io.Fail(st);
      io.Verbose("frame " + std::to_string(i) + " t=" + std::to_string(t) + " -> " + path);
    }
    io.Info("rendered " + std::to_string(s.frames) + " frames");
    return 0;
  }
  const FrameState f = !std::isnan(s.time)
                           ? FrameAtTime(*asset, s.time)
                           : FrameAtKeyframe(*asset, s.keyframe < 0 ? 0 : s.keyframe);
  if (Status st = render_frame(f, s.output, s.depth_out); !st.ok()) return io.Fail(st);
  io.Verbose("wrote " + s.output);
  return 0;
}

Registrar reg(
    "render", "reference renderer: stereo toon image of a baked file", 80,
    [](CLI::App& sub, CommonOptions& common) -> Action {
      auto s = std::make_shared<RenderSettings>();
      sub.add_option("BAKED", s->input, "baked .glb or .drc")->required();
      sub.add_option("-o,--output", s->output, "output PNG");
      sub.add_option("--mode", s->mode, "anaglyph | sbs | left | right")->capture_default_str();
      sub.add_option("--size", s->size, "image size WxH")->capture_default_str();
      sub.add_option("--ipd", s->ipd, "interocular distance (default: baked)");
      sub.add_option("--convergence", s->convergence, "convergence distance (default: baked)");
      sub.add_option("--lines", s->lines,
                     "on (baked) | off | runtime (ridges and contours computed "
                     "on the GPU for the rendered view)")
          ->capture_default_str();
      sub.add_option("--msaa", s->msaa,
                     "multisampling for presentation: 2..16 samples (default 0: "
                     "none, exact pixels)")
          ->capture_default_str();
      sub.add_option("--line-width", s->line_width, "line width in pixels")->capture_default_str();
      sub.add_option("--light", s->light, "baked | initial (the unoptimized start) | X,Y,Z")
          ->capture_default_str();
      sub.add_flag("--no-offsets", s->no_offsets, "ignore the shading offsets");
      sub.add_option("--aggressiveness", s->aggressiveness,
                     "offset strength 0..1 (default: baked)");
      sub.add_option("--keyframe", s->keyframe, "keyframe to render (from 0)");
      sub.add_option("--time", s->time, "time to render (interpolated)");
      sub.add_option("--depth-out", s->depth_out,
                     "left eye's linear depth as float32 PFM (background 0)");
      sub.add_option("--frames", s->frames, "render N frames over the keyframe range");
      sub.add_option("--out-pattern", s->out_pattern, "printf pattern, e.g. f_%04d.png");
      AddCommonOptions(sub, common);
      return [s](const Io& io) { return RunRender(*s, io); };
    });

}  // namespace
}  // namespace st::cli
