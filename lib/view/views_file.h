#pragma once
// The views file (`--views`, interfaces.md "Views file"; format and rules in docs/views.md):
//
//   { "ipd": 0.065, "convergence": 3.0,
//     "keyframes": [ { "time": 0.0, "eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0],
//                      "fov_y_deg": 40, "light": [0, 0, 3] } ] }
//
// Required per keyframe: `eye`, `target` (or a top-level `"camera": {eye, target, up,
// fov_y_deg}` that every keyframe takes each missing field from); `time` too when there is
// more than one keyframe (times strictly increasing). A keyframe may name an animation
// (`"animation": "Walk"` or its index): its time is then that animation's clock, and the
// keyframe analyses the pose at that time; without it the keyframe is the rest pose. Defaults: up +Y, fov_y_deg 40, light = eye (front light,
// thesis §5.0.3), ipd = 0.06 × the mesh's bounding-sphere radius, convergence = |eye − target|
// of each keyframe. Unknown keys are reported as warnings (a typo would otherwise silently
// fall back to a default).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "mesh/mesh.h"
#include "view/camera.h"

namespace st {

struct Views {
  double ipd = 0.0;                   // resolved: given, or the default from the bounds
  std::optional<double> convergence;  // none: |eye − target| of each keyframe
  std::vector<Keyframe> keyframes;    // at least one
  std::vector<std::string> warnings;  // unknown keys etc., for the CLI to print
};

// ipd 0.06 × bounding-sphere radius; one keyframe looking at the bbox center from +Z at the
// distance where the bounding sphere just fills the 40° vertical fov (R / sin 20°); up +Y;
// light at the eye.
Views DefaultViews(const Bounds& bounds);

// Views files larger than this are refused unread (a real one is a few kilobytes; the
// JSON DOM would take up to ~64× the file size).
inline constexpr std::size_t kMaxViewsFileBytes = 16u << 20;

// Parses and validates JSON text. `source` names the file in messages. Every error is
// Code::kInvalidInput and says the file, the keyframe and field, what is wrong and what to do.
Result<Views> ParseViews(std::string_view json_text, const std::string& source,
                         const Bounds& bounds);
Result<Views> LoadViews(const std::filesystem::path& path, const Bounds& bounds);

// The stereo rig of keyframe `k` (precondition: 0 <= k < keyframes.size()).
StereoRig MakeStereoRig(const Views& views, std::size_t k, const Bounds& bounds);

}  // namespace st
