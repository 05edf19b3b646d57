// The view stage's stereo eyes of a keyframe (issue 23). See render_stereo_eyes.h.
#include "pipeline/render_stereo_eyes.h"

#include "toon/albedo_image.h"

namespace st {
namespace {

Result<std::shared_ptr<const ToonEvaluator>> RenderEye(GBufferRenderer& renderer,
                                                       const EyeView& view, int width, int height,
                                                       const Mesh& mesh, const ToonParams& toon,
                                                       const SurfaceAlbedo* albedo) {
  GBuffer g;
  if (Status s = renderer.Render(view, width, height, &g); !s.ok()) return s;
  AlbedoImage image;
  if (albedo != nullptr) image = ComputeAlbedoImage(mesh, g, *albedo);
  return std::make_shared<const ToonEvaluator>(
      EyeToonEvaluator(mesh, g, toon, image.empty() ? nullptr : &image));
}

}  // namespace

Result<StereoEyes> RenderStereoEyes(GBufferRenderer& renderer, const StereoRig& rig, int width,
                                    int height, const Mesh& mesh, const ToonParams& toon,
                                    const SurfaceAlbedo* albedo) {
  if (albedo != nullptr && albedo->triangle_count() != mesh.triangle_count()) albedo = nullptr;
  const double aspect = static_cast<double>(width) / height;
  StereoEyes out;
  out.rig = rig;
  Result<std::shared_ptr<const ToonEvaluator>> left =
      RenderEye(renderer, rig.View(Eye::kLeft, aspect), width, height, mesh, toon, albedo);
  if (!left.ok()) return left.status();
  out.left = std::move(*left);
  Result<std::shared_ptr<const ToonEvaluator>> right =
      RenderEye(renderer, rig.View(Eye::kRight, aspect), width, height, mesh, toon, albedo);
  if (!right.ok()) return right.status();
  out.right = std::move(*right);
  return out;
}

}  // namespace st
