#pragma once
// A keyframe's baked lines drawn into its two stereo eyes (issue 23, "with lines: lines are
// what players see"): the strokes, contours and borders the bake stores for the keyframe
// (bake_analysis.h BakedKeyframeLines, computed for the CENTER eye), each eye projecting them
// with its own off-axis camera and depth-testing them against its own G-buffer depth, in the
// product's line style (lines/line_style.h) — the CPU twin of the GL renderer's line pass
// (lines/draw_lines.h has the rule, and why a CPU drawer). The masks go to MatchToonStereo
// (light/match_toon_stereo.h EyeLineMasks) for the report's `depth_matcher_lines*`.

#include "light/match_toon_stereo.h"
#include "lines/line_style.h"
#include "pipeline/bake_analysis.h"

namespace st {

// Precondition: !eyes.empty(). Masks of the eyes' size; colour = style.color.
EyeLineMasks DrawEyeLines(const StereoEyes& eyes, const KeyframeLines& lines,
                          const LineStyle& style = {});

}  // namespace st
