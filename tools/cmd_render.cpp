// `stereotoon render BAKED -o OUT.png [--mode anaglyph|sbs|left|right] [--keyframe K | --time T]`
// `stereotoon render BAKED --frames N (-o OUT.gif | --out-pattern f_%04d.png)`
// The reference renderer (issue 9; interfaces.md "render options"; docs/rendering.md).
// Animated bakes (issue 22, docs/animation.md): each frame is posed at its time on the GPU
// (gltf/scene_skinning.h + ToonRenderer::SetPose) or, with --pose cpu, on the CPU
// (gltf/pose_baked_file.h, the reference) and drawn by the same GL path.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bake/read_baked.h"
#include "cli.h"
#include "core/check_outputs.h"
#include "gltf/pose_baked_file.h"
#include "image/gif_io.h"
#include "image/pfm_io.h"
#include "image/png_io.h"
#include "render/frame_state.h"
#include "render/render_frame.h"
#include "render/runtime_lines.h"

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
  double line_width = kLineWidthPx;
  int msaa = 0;
  std::string pose = "gpu";
};

std::string FormatPattern(const std::string& pattern, int i) {
  char buf[4096];
  std::snprintf(buf, sizeof buf, pattern.c_str(), i);
  return buf;
}

// The command line's checks, then the renderer's settings.
Status ParseFrameSettings(const RenderSettings& s, FrameSettings* fs) {
  RenderOptions& ro = fs->render;
  if (Status st = ParseSize("--size", s.size, &ro.width, &ro.height); !st.ok()) return st;
  if (s.mode == "anaglyph")
    fs->mode = FrameMode::kAnaglyph;
  else if (s.mode == "sbs")
    fs->mode = FrameMode::kSideBySide;
  else if (s.mode == "left")
    fs->mode = FrameMode::kLeft;
  else if (s.mode == "right")
    fs->mode = FrameMode::kRight;
  else
    return {Code::kUsage, "--mode must be anaglyph, sbs, left or right"};
  if (s.lines != "on" && s.lines != "off" && s.lines != "runtime")
    return {Code::kUsage, "--lines must be on, off or runtime"};
  if (s.msaa < 0 || s.msaa == 1 || s.msaa > 16)
    return {Code::kUsage, "--msaa must be 0 (none) or 2..16 samples per pixel"};
  if (s.msaa > 1 && !s.depth_out.empty())
    return {Code::kUsage, "--depth-out is analysis output and needs exact pixels: drop --msaa"};
  if (s.keyframe >= 0 && !std::isnan(s.time))
    return {Code::kUsage, "--keyframe and --time contradict each other: choose one"};
  if (s.aggressiveness > 1) return {Code::kUsage, "--aggressiveness must be in [0, 1]"};
  if (s.pose != "gpu" && s.pose != "cpu") return {Code::kUsage, "--pose must be gpu or cpu"};
  fs->pose = s.pose == "gpu" ? FramePose::kGpu : FramePose::kCpu;
  if (s.light == "baked") {
    fs->light = FrameLight::kBaked;
  } else if (s.light == "initial") {
    fs->light = FrameLight::kInitial;
  } else {
    double xyz[3];
    if (!ParseVec3(s.light, xyz)) return {Code::kUsage, "--light must be baked, initial or X,Y,Z"};
    fs->light = FrameLight::kFixed;
    fs->fixed_light = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  }
  ro.lines = s.lines != "off";
  ro.runtime_lines = s.lines == "runtime";
  ro.msaa = s.msaa;
  ro.offsets = !s.no_offsets;
  ro.aggressiveness = s.aggressiveness;
  ro.line_width_px = s.line_width;
  fs->ipd = s.ipd;
  fs->convergence = s.convergence;
  return Status::Ok();
}

bool IsGif(const std::string& path) {
  return path.size() > 4 && path.substr(path.size() - 4) == ".gif";
}

// Which outputs a run writes: one frame (-o, --depth-out) or a sequence (--frames with a
// GIF and/or a pattern).
Status CheckOutputChoice(const RenderSettings& s) {
  const bool gif = IsGif(s.output);
  if (s.frames > 0 && s.out_pattern.empty() && !gif)
    return {Code::kUsage,
            "--frames needs -o OUT.gif (an animated GIF) or --out-pattern (e.g. out_%04d.png)"};
  if (gif && s.frames <= 0)
    return {Code::kUsage, "-o OUT.gif writes an animation: give --frames N (N >= 2)"};
  if (s.frames > 0 && (s.keyframe >= 0 || !std::isnan(s.time)))
    return {Code::kUsage, "--frames renders the whole keyframe range: drop --keyframe/--time"};
  if (s.frames <= 0 && s.output.empty()) return {Code::kUsage, "-o OUT.png is required"};
  return Status::Ok();
}

// The file's own limits on the request: a keyframe it has, runtime lines' attributes.
Status CheckAgainstFile(const RenderSettings& s, const BakedAsset& asset) {
  if (asset.keyframes.empty()) return InvalidInput(s.input + ": the file has no keyframes");
  if (s.keyframe >= static_cast<int>(asset.keyframes.size()))
    return InvalidInput(s.input + ": --keyframe " + std::to_string(s.keyframe) +
                        " but the file has " + std::to_string(asset.keyframes.size()) +
                        " keyframes (numbered from 0)");
  if (s.lines == "runtime" && !HasRuntimeCurvature(asset))
    return InvalidInput(s.input +
                        ": --lines runtime needs the curvature attributes (_CURVATURE, "
                        "_PRINCIPAL_DIR, _CURVATURE_DERIV) and the file has none");
  return Status::Ok();
}

// --frames: each frame to the pattern and/or into the GIF, played in real time (the frames'
// time step as the delay, at least GIF's floor of 2/100 s).
Status RenderSequence(const RenderSettings& s, const BakedAsset& asset, FrameRenderer& fr,
                      const Io& io) {
  const std::vector<double> times = SequenceTimes(asset, s.frames);
  std::vector<Image8> gif_frames;
  for (std::size_t i = 0; i < times.size(); ++i) {
    Result<RenderedFrame> frame = fr.Render(FrameAtTime(asset, times[i]));
    if (!frame.ok()) return frame.status();
    if (!s.out_pattern.empty()) {
      const std::string path = FormatPattern(s.out_pattern, static_cast<int>(i));
      if (Status st = WritePng(path, frame->image); !st.ok()) return st;
      io.Verbose("frame " + std::to_string(i) + " t=" + std::to_string(times[i]) + " -> " + path);
    }
    if (IsGif(s.output)) gif_frames.push_back(std::move(frame->image));
  }
  if (IsGif(s.output)) {
    GifOptions go;
    const double span = asset.keyframes.back().time - asset.keyframes.front().time;
    if (s.frames > 1 && span > 0)
      go.delay_cs = std::max(2, static_cast<int>(std::lround(100.0 * span / (s.frames - 1))));
    if (Status st = WriteAnimatedGif(s.output, gif_frames, go); !st.ok()) return st;
    io.Verbose("wrote " + s.output);
  }
  io.Info("rendered " + std::to_string(s.frames) + " frames");
  return Status::Ok();
}

// One frame: --time (interpolated) or --keyframe (default 0) to -o, its depth to --depth-out.
Status RenderOne(const RenderSettings& s, const FrameSettings& fs, const BakedAsset& asset,
                 FrameRenderer& fr, const Io& io) {
  const FrameState f = !std::isnan(s.time)
                           ? FrameAtTime(asset, s.time)
                           : FrameAtKeyframe(asset, s.keyframe < 0 ? 0 : s.keyframe);
  Result<RenderedFrame> frame = fr.Render(f);
  if (!frame.ok()) return frame.status();
  if (Status st = WritePng(s.output, frame->image); !st.ok()) return st;
  if (!s.depth_out.empty())
    if (Status st = WritePfm(s.depth_out, fs.render.width, fs.render.height, 1, frame->depth);
        !st.ok())
      return st;
  io.Verbose("wrote " + s.output);
  return Status::Ok();
}

int RunRender(const RenderSettings& s, const Io& io) {
  if (Status st = CheckOutputsAgainstInputs({{"input", s.input}},
                                            {{"-o", s.output}, {"--depth-out", s.depth_out}});
      !st.ok())
    return io.Fail(st);
  FrameSettings fs;
  if (Status st = ParseFrameSettings(s, &fs); !st.ok()) return io.Fail(st);
  if (Status st = CheckOutputChoice(s); !st.ok()) return io.Fail(st);
  Result<AnimatedBake> bake = ReadAnimatedBake(s.input);  // baked file or enriched glTF
  if (!bake.ok()) return io.Fail(bake.status());
  if (Status st = CheckAgainstFile(s, bake->asset); !st.ok()) return io.Fail(st);
  Result<std::unique_ptr<FrameRenderer>> fr = FrameRenderer::Create(*bake, fs);
  if (!fr.ok()) return io.Fail(fr.status());
  const Status st = s.frames > 0 ? RenderSequence(s, bake->asset, **fr, io)
                                 : RenderOne(s, fs, bake->asset, **fr, io);
  return st.ok() ? 0 : io.Fail(st);
}

Registrar reg_render(
    "render", "reference renderer: stereo toon image of a baked file", 80,
    [](CLI::App& sub, CommonOptions& common) -> Action {
      auto s = std::make_shared<RenderSettings>();
      sub.add_option("BAKED", s->input, "baked .glb or .drc")->required();
      sub.add_option("-o,--output", s->output,
                     "output PNG; with --frames, OUT.gif writes an animated GIF");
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
      sub.add_option("--frames", s->frames,
                     "render N frames over the keyframe range (animated bakes: posed per frame)");
      sub.add_option("--out-pattern", s->out_pattern, "printf pattern, e.g. f_%04d.png");
      sub.add_option("--pose", s->pose,
                     "animated bakes: gpu (skinning and morphs in a shader) | cpu (the "
                     "reference posing of the analysis)")
          ->capture_default_str();
      AddCommonOptions(sub, common);
      return [s](const Io& io) { return RunRender(*s, io); };
    });

}  // namespace
}  // namespace st::cli
