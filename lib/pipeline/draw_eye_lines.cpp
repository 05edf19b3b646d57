// A keyframe's baked lines in its stereo eyes. See draw_eye_lines.h.
#include "pipeline/draw_eye_lines.h"

#include "lines/draw_lines.h"

namespace st {
namespace {

std::vector<std::uint8_t> DrawEye(const ToonEvaluator& eye, const EyeView& view,
                                  const KeyframeLines& lines, const LineStyle& style) {
  std::vector<std::uint8_t> mask(eye.depth().size(), 0);
  for (const BakedPolylines* p : {&lines.strokes, &lines.contours, &lines.borders})
    DrawLines({p->points, p->offsets}, view, eye.width(), eye.height(), eye.depth(), style, mask);
  return mask;
}

}  // namespace

EyeLineMasks DrawEyeLines(const StereoEyes& eyes, const KeyframeLines& lines,
                          const LineStyle& style) {
  // The eyes' views, as RenderStereoEyes rendered them.
  const double aspect = static_cast<double>(eyes.width()) / eyes.height();
  EyeLineMasks out;
  out.color = style.color;
  out.left = DrawEye(*eyes.left, eyes.rig.View(Eye::kLeft, aspect), lines, style);
  out.right = DrawEye(*eyes.right, eyes.rig.View(Eye::kRight, aspect), lines, style);
  return out;
}

}  // namespace st
