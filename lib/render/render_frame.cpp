// One stereo frame of a baked file: see render_frame.h.
#include "render/render_frame.h"

namespace st {

FrameRenderer::FrameRenderer(const AnimatedBake& bake, const FrameSettings& settings)
    : bake_(bake), s_(settings) {}

Result<std::unique_ptr<FrameRenderer>> FrameRenderer::Create(const AnimatedBake& bake,
                                                             const FrameSettings& settings) {
  std::unique_ptr<FrameRenderer> fr(new FrameRenderer(bake, settings));
  Result<std::unique_ptr<ToonRenderer>> r = ToonRenderer::Create(bake.asset, &bake.albedo);
  if (!r.ok()) return r.status();
  fr->renderer_ = std::move(*r);
  fr->rest_bounds_ = AssetBounds(bake.asset);
  return fr;
}

// The rest renderer posed on the GPU at the frame's animation and time; the skinning data
// is built and uploaded at the first call.
Result<Bounds> FrameRenderer::PoseOnGpu(const FrameState& f) {
  if (!skinning_) {
    Result<GltfSceneSkinning> sk = BuildSceneSkinning(*bake_.gltf);
    if (!sk.ok()) return sk.status();
    if (Status st = renderer_->EnableGpuPose(sk->data); !st.ok()) return st;
    skinning_ = std::move(*sk);
  }
  gpu_posed_ = true;
  const anim::SkinningPose pose = SceneSkinningPose(*bake_.gltf, *skinning_, f.animation, f.time);
  return renderer_->SetPose(&pose);
}

// The surface the frame is drawn from and its bounds: the rest asset, its GPU pose, or (CPU
// posing) a renderer of the posed asset, returned in `cpu_posed`.
Result<Bounds> FrameRenderer::Pose(const FrameState& f, std::unique_ptr<ToonRenderer>* cpu_posed) {
  const bool animated = f.animation >= 0 && bake_.animated();
  if (animated && s_.pose == FramePose::kGpu) return PoseOnGpu(f);
  if (gpu_posed_) {
    Result<Bounds> b = renderer_->SetPose(nullptr);
    if (!b.ok()) return b.status();
    gpu_posed_ = false;
  }
  if (!animated) return rest_bounds_;
  Result<BakedAsset> posed = PoseBake(bake_, f.animation, f.time);
  if (!posed.ok()) return posed.status();
  Result<std::unique_ptr<ToonRenderer>> r = ToonRenderer::Create(*posed, &bake_.albedo);
  if (!r.ok()) return r.status();
  *cpu_posed = std::move(*r);
  return AssetBounds(*posed);
}

Eigen::Vector3d FrameRenderer::Light(const FrameState& f) const {
  switch (s_.light) {
    case FrameLight::kInitial:
      return f.light_initial;
    case FrameLight::kFixed:
      return s_.fixed_light;
    case FrameLight::kBaked:
      break;
  }
  return f.light;
}

Result<RenderedFrame> FrameRenderer::Render(const FrameState& f) {
  std::unique_ptr<ToonRenderer> cpu_posed;
  Result<Bounds> bounds = Pose(f, &cpu_posed);
  if (!bounds.ok()) return bounds.status();
  ToonRenderer& draw = cpu_posed ? *cpu_posed : *renderer_;
  const StereoRig rig = FrameRig(f, *bounds, s_.ipd, s_.convergence);
  const double aspect = static_cast<double>(s_.render.width) / s_.render.height;
  const Eigen::Vector3d light = Light(f);
  auto eye = [&](Eye e) { return draw.Render(f, rig.View(e, aspect), light, s_.render); };
  RenderedFrame out;
  if (s_.mode == FrameMode::kLeft || s_.mode == FrameMode::kRight) {
    Result<RenderedEye> r = eye(s_.mode == FrameMode::kLeft ? Eye::kLeft : Eye::kRight);
    if (!r.ok()) return r.status();
    out.image = std::move(r->image);
    out.depth = std::move(r->depth);
    return out;
  }
  Result<RenderedEye> l = eye(Eye::kLeft);
  if (!l.ok()) return l.status();
  Result<RenderedEye> r = eye(Eye::kRight);
  if (!r.ok()) return r.status();
  out.image = s_.mode == FrameMode::kAnaglyph ? ComposeAnaglyph(l->image, r->image)
                                              : ComposeSideBySide(l->image, r->image);
  out.depth = std::move(l->depth);
  return out;
}

std::vector<double> SequenceTimes(const BakedAsset& asset, int frames) {
  std::vector<double> times;
  if (asset.keyframes.empty() || frames <= 0) return times;
  const double t0 = asset.keyframes.front().time, t1 = asset.keyframes.back().time;
  for (int i = 0; i < frames; ++i)
    times.push_back(frames == 1 ? t0 : t0 + (t1 - t0) * i / (frames - 1));
  return times;
}

}  // namespace st
