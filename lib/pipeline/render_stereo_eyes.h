#pragma once
// The view stage's stereo eyes of a keyframe (issue 23): the left- and right-eye G-buffers of
// the keyframe's off-axis rig rendered with the keyframe's G-buffer renderer (GL, once per
// keyframe: they do not depend on the light), each turned into an eye ToonEvaluator with the
// pipeline's ToonParams and the input's albedo (texture edges in the eye images, issue 21),
// and handed forward as a plain record (lib/light/match_toon_stereo.h StereoEyes). The eye
// G-buffers themselves are not kept: the evaluators hold what shading and matching need.
// Readers: the depth objective's acceptance rule (light/optimize_light_depth.h) and the depth
// stage's stereo-matcher report (`depth_matcher*`), both through MatchToonStereo.

#include "core/status.h"
#include "gbuffer/render_gbuffer.h"
#include "light/match_toon_stereo.h"
#include "mesh/mesh.h"
#include "toon/surface_albedo.h"
#include "toon/toon_params.h"
#include "view/camera.h"

namespace st {

// Renders both eyes of `rig` at width × height with `renderer` (the mesh it was created
// for) and builds their evaluators. `albedo`: the mesh's model colour per triangle, or null
// (also ignored when its triangle count does not match the mesh's). Errors: the renderer's.
Result<StereoEyes> RenderStereoEyes(GBufferRenderer& renderer, const StereoRig& rig, int width,
                                    int height, const Mesh& mesh, const ToonParams& toon,
                                    const SurfaceAlbedo* albedo = nullptr);

}  // namespace st
