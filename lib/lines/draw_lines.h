#pragma once
// The CPU twin of the GL reference renderer's line pass (lib/render toon_renderer.h, shaders
// lines.vert / lines.geom; thesis §4.2): which pixels of one eye's image the baked lines of a
// keyframe cover. Used to put the drawn lines into the stereo matcher's eye images inside the
// analysis (issue 23, `depth_matcher_lines*`, docs/depth.md "With lines"), where the eyes are
// G-buffers and there is no GL after the view stage.
//
// Why a CPU drawer and not a render through lib/render (as `verify` does): the analysis' eyes
// already hold each eye's linear depth; the lines are the lines stage's own output; the GL
// renderer would need the baked asset (the bake's output) inside the analysis — a later stage
// feeding an earlier one — and a second GL context per keyframe. The drawer is plain double
// arithmetic per covered pixel (cost: docs/benchmarks.md "Stereo matcher"), deterministic for
// any thread count; tests/pipeline/test_matcher_lines.cpp holds it equal to the GL line pass
// on the same eyes and lines (line pixels within 1 px both ways, and on the same pixel).
//
// Rule, per segment (p0, p1) of a polyline, exactly the geometry shader's:
// - clip = projection · view · p; a segment with an end at clip w <= 0 is skipped;
// - screen position s = ndc.xy · (width, height) / 2 (pixels from the image centre, y up);
//   the segment is a rectangle from s0 − h·dir to s1 + h·dir, ±h across, h = width_px / 2
//   (dir = (1, 0) for a segment shorter than 1e-6 px);
// - its NDC z is ndc.z − depth_bias at the p0 end (−h) and at the p1 end (+h), linear along
//   the rectangle in screen space (as GL interpolates window z);
// - a pixel is covered when its centre lies in the rectangle (half-open: [−h, len + h) along,
//   [−h, h) across; GL's tie rule differs on exact ties only) and the line's z is less than
//   the surface's NDC z at that pixel (GL_LESS against the eye's depth buffer; background
//   always passes). The surface's NDC z comes from the eye's linear depth d:
//   z = (−P₂₂·d + P₂₃) / d (the projection's z row; off-axis frusta shear x only).
// Lines do not hide lines (they are all one colour), so the covered set is the union.
//
// What each eye shows (view dependence): a keyframe's lines are computed for its CENTER eye
// (ridges with the center eye's view vectors, contours where the center eye sees front and
// back faces meet) and baked once; both eyes draw these same 3D lines, each projected with its
// own off-axis camera and depth-tested against its own surface — which is what a player sees
// with the baked lines. A contour therefore sits up to half the eye separation's parallax
// beside the eye's own silhouette: partly over the background on one side, partly hidden on
// the other (the depth bias keeps it visible where it lies on the surface).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "lines/line_style.h"
#include "view/camera.h"

namespace st {

// Polylines in one array (the baked files' layout, lib/bake BakedPolylines): polyline i is
// points[offsets[i] .. offsets[i+1]).
struct PolylineView {
  std::span<const Eigen::Vector3f> points;
  std::span<const std::uint32_t> offsets;
};

// Sets mask[y·width + x] = 1 (row 0 at the top) for every pixel a segment of `lines` covers
// in the eye `eye` (its view and projection). `depth`: that eye's linear depth per pixel,
// <= 0 (or not finite) for background (GBuffer::depth). Preconditions: depth.size() and
// mask.size() == width·height. Pixels already set stay set.
void DrawLines(const PolylineView& lines, const EyeView& eye, int width, int height,
               std::span<const float> depth, const LineStyle& style, std::span<std::uint8_t> mask);

}  // namespace st
