#pragma once
// Debug pictures of a G-buffer and its segmentation (`stereotoon segments`), RGB, row 0 top.
// Background is white in all three.

#include "gbuffer/gbuffer.h"
#include "image/image.h"
#include "segment/segmentation.h"

namespace st {

// Sign of K_smooth as in the thesis figures (Fig. 4.5): orange K > 0, blue K < 0, grey K = 0;
// shaded by |n · view| so the shape reads.
Image8 CurvatureSignImage(const GBuffer& g);
// Distinct colours per label from a fixed golden-ratio hue sequence (label 0 always the same
// colour); removed pixels (label −1 on covered pixels) dark grey.
Image8 SegmentLabelImage(const GBuffer& g, const Segmentation& s);
// Linear depth, near = white … far = black over the covered range.
Image8 DepthImage(const GBuffer& g);

}  // namespace st
