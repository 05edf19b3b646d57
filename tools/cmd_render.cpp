// `stereotoon render BAKED -o OUT.png [--mode anaglyph|sbs|left|right] [--keyframe K | --time T]`
// `stereotoon render BAKED --frames N (-o OUT.gif | --out-pattern f_%04d.png)`
// The reference renderer (issue 9; interfaces.md "render options"; docs/rendering.md).
// Animated bakes (issue 22, docs/animation.md): each frame is posed at its time on the GPU
// (gltf/scene_skinning.h + ToonRenderer::SetPose) or, with --pose cpu, on the CPU
// (gltf/pose_baked_file.h, the reference) and drawn by the same GL path.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "bake/read_baked.h"
#include "cli.h"
#include "core/check_outputs.h"
#include "gltf/pose_baked_file.h"
#include "gltf/scene_skinning.h"
#include "image/gif_io.h"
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
  std::string pose = "gpu";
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
  const bool gif = s.output.size() > 4 && s.output.substr(s.output.size() - 4) == ".gif";
  if (s.frames > 0 && s.out_pattern.empty() && !gif)
    return io.Fail({Code::kUsage,
                    "--frames needs -o OUT.gif (an animated GIF) or --out-pattern (e.g. "
                    "out_%04d.png)"});
  if (gif && s.frames <= 0)
    return io.Fail({Code::kUsage, "-o OUT.gif writes an animation: give --frames N (N >= 2)"});
  if (s.frames > 0 && (s.keyframe >= 0 || !std::isnan(s.time)))
    return io.Fail(
        {Code::kUsage, "--frames renders the whole keyframe range: drop --keyframe/--time"});
  if (s.frames <= 0 && s.output.empty()) return io.Fail({Code::kUsage, "-o OUT.png is required"});
  if (s.aggressiveness > 1) return io.Fail({Code::kUsage, "--aggressiveness must be in [0, 1]"});
  if (s.pose != "gpu" && s.pose != "cpu") return io.Fail({Code::kUsage, "--pose must be gpu or cpu"});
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

  Result<AnimatedBake> bake = ReadAnimatedBake(s.input);  // baked file or enriched glTF
  if (!bake.ok()) return io.Fail(bake.status());
  const BakedAsset* asset = &bake->asset;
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
  Result<std::unique_ptr<ToonRenderer>> renderer = ToonRenderer::Create(*asset, &bake->albedo);
  if (!renderer.ok()) return io.Fail(renderer.status());
  const Bounds rest_bounds = AssetBounds(*asset);

  // GPU posing: the scene's skinning data, uploaded on the first animated frame.
  const bool gpu_pose = s.pose == "gpu" && bake->animated();
  std::optional<GltfSceneSkinning> skinning;
  bool gpu_posed = false;  // the renderer's surface is a GPU pose (SetPose(nullptr) for rest)
  auto pose_on_gpu = [&](const FrameState& f) -> Result<Bounds> {
    if (!skinning) {
      Result<GltfSceneSkinning> sk = BuildSceneSkinning(*bake->gltf);
      if (!sk.ok()) return sk.status();
      if (Status st = (*renderer)->EnableGpuPose(sk->data); !st.ok()) return st;
      skinning = std::move(*sk);
    }
    gpu_posed = true;
    const anim::SkinningPose pose = SceneSkinningPose(*bake->gltf, *skinning, f.animation, f.time);
    return (*renderer)->SetPose(&pose);
  };

  // One frame's image; an animated frame is drawn from its pose (GPU: the one renderer
  // posed; CPU: a renderer per pose).
  auto frame_image = [&](const FrameState& f, std::vector<float>* depth_out) -> Result<Image8> {
    ToonRenderer* draw = renderer->get();
    Bounds bounds = rest_bounds;
    Result<std::unique_ptr<ToonRenderer>> posed_renderer = std::unique_ptr<ToonRenderer>();
    if (f.animation >= 0 && gpu_pose) {
      Result<Bounds> b = pose_on_gpu(f);
      if (!b.ok()) return b.status();
      bounds = *b;
    } else if (gpu_posed) {
      Result<Bounds> b = (*renderer)->SetPose(nullptr);
      if (!b.ok()) return b.status();
      gpu_posed = false;
    }
    if (f.animation >= 0 && !gpu_pose) {
      Result<BakedAsset> posed = PoseBake(*bake, f.animation, f.time);
      if (!posed.ok()) return posed.status();
      posed_renderer = ToonRenderer::Create(*posed, &bake->albedo);
      if (!posed_renderer.ok()) return posed_renderer.status();
      draw = posed_renderer->get();
      bounds = AssetBounds(*posed);
    }
    const StereoRig rig = FrameRig(f, bounds, s.ipd, s.convergence);
    const double aspect = static_cast<double>(ro.width) / ro.height;
    Eigen::Vector3d light = f.light;
    if (s.light == "initial") light = f.light_initial;
    if (light_fixed) light = Eigen::Vector3d(light_xyz[0], light_xyz[1], light_xyz[2]);
    auto eye_image = [&](Eye e) { return draw->Render(f, rig.View(e, aspect), light, ro); };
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
    if (depth_out) *depth_out = std::move(depth);
    return out;
  };
  auto render_frame = [&](const FrameState& f, const std::string& out_path,
                          const std::string& depth_path) -> Status {
    std::vector<float> depth;
    Result<Image8> out = frame_image(f, depth_path.empty() ? nullptr : &depth);
    if (!out.ok()) return out.status();
    if (Status st = WritePng(out_path, *out); !st.ok()) return st;
    if (!depth_path.empty()) {
      if (Status st = WritePfm(depth_path, ro.width, ro.height, 1, depth); !st.ok()) return st;
    }
    return Status::Ok();
  };

  if (s.frames > 0) {
    const double t0 = asset->keyframes.front().time, t1 = asset->keyframes.back().time;
    std::vector<Image8> gif_frames;
    for (int i = 0; i < s.frames; ++i) {
      const double t = s.frames == 1 ? t0 : t0 + (t1 - t0) * i / (s.frames - 1);
      const FrameState f = FrameAtTime(*asset, t);
      if (!s.out_pattern.empty()) {
        const std::string path = FormatPattern(s.out_pattern, i);
        if (Status st = render_frame(f, path, ""); !st.ok()) return io.Fail(st);
        io.Verbose("frame " + std::to_string(i) + " t=" + std::to_string(t) + " -> " + path);
      }
      if (gif) {
        Result<Image8> img = frame_image(f, nullptr);
        if (!img.ok()) return io.Fail(img.status());
        gif_frames.push_back(std::move(*img));
      }
    }
    if (gif) {
      // Real-time playback: the frames' time step as the delay (at least 2/100 s, GIF's floor).
      GifOptions go;
      if (s.frames > 1 && t1 > t0)
        go.delay_cs = std::max(2, static_cast<int>(std::lround(100.0 * (t1 - t0) / (s.frames - 1))));
      if (Status st = WriteAnimatedGif(s.output, gif_frames, go); !st.ok()) return io.Fail(st);
      io.Verbose("wrote " + s.output);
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
