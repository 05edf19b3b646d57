#pragma once
// The stereo-matcher depth model (issue 23): what a standard computer-vision matcher recovers
// from the left/right toon renders of a keyframe, scored against the true disparity. A third
// opinion beside the nearest-feature model (thesis §4.4, depth_error.h) and the harmonic
// fill-in (harmonic_depth.h), both of which are ours; this one is OpenCV's semi-global block
// matcher (cv::StereoSGBM; H. Hirschmüller, "Stereo Processing by Semiglobal Matching and
// Mutual Information", PAMI 30(2), 2008) in its full 8-path mode (MODE_HH) with sub-pixel
// (1/16 px) disparities, Birchfield–Tomasi pixel costs on OpenCV's clipped x-Sobel prefilter,
// a uniqueness test and a left-right consistency check. Parameters and why: docs/depth.md
// "Stereo matcher".
//
// Conventions. Disparity is the OpenCV one, d = x_left − x_right in pixels (a left pixel x
// matches the right pixel x − d); camera.h's screen disparity has the opposite sign. The TRUE
// disparity of a left pixel at linear depth z (camera.h: distance along the view axis, the
// same for both eyes of the off-axis rig) is
//     d(z) = f · b · (1/z − 1/C),   f = (height / 2) / tan(fov_y / 2)  [pixels]
// with b the rig's ipd and C its convergence distance (StereoDisparityPx, one function; checked
// against rendered G-buffers of both eyes in tests/depth/test_stereo_matcher.cpp).
//
// Scored pixels: left-eye object pixels farther than `margin_px` (Chebyshev) from every
// silhouette — a background pixel, or a depth edge where the true disparity of two
// 4-neighbours differs by more than `edge_px` — and visible in the right eye (the right
// image at x − d(z) shows the same depth within `occlusion_tolerance`): near silhouettes and
// in occlusions no matcher can be right, and they are not what toon shading changes.
// Score over them: RMS error (px), share within 1 px, RMS / the object's true disparity range
// (max − min over all left object pixels).
//
// Pixels WITHOUT an estimate (rejected by the uniqueness test or the left-right check) count
// as errors of `missing_error_px` = 1 px each: the size of error the share-within-1-px calls
// wrong, so a miss is never better than a poor estimate, but it does not outweigh the
// estimates. Their share is reported separately (`missing`, the coverage), and the RMS over
// the estimated pixels alone (`rmse_estimated_px`). Why not the full disparity range (the
// session-5 rule, missing_error_px < 0): the missing share depends on the resolution far more
// than the estimates do — the 5-px window covers a quarter of the surface at 1024² that it
// covers at 512², and flat toon regions fail the uniqueness test where no tone boundary falls
// inside it: Spot's default view with its offsets misses 3.8 % of the scored pixels at 1024²
// and 0.05 % at 512². Costing each miss the range (12.9 px at 1024²) made the 1024² RMSE
// mostly the missing share (2.5 of 2.66 px) and the verdict between two shadings a verdict on
// their misses at 1024² only (docs/depth.md "Stereo matcher", "Missing estimates").
//
// Speed: the match runs on the bounding box of both eyes' object pixels with a margin, over
// the disparity range of the object's depths (plus a slack) rounded up to OpenCV's multiple of
// 16; the background outside is uniform, so the crop changes nothing but the time. All but the
// match itself — the true disparities, the search range and crop, the scored pixels — reads the
// depths and the grid only: a batch (MatchStereoBatch) makes it once for the pairs that share
// them (the shadings of one keyframe's eyes; issue 20: ≈ 70 M of a 1024² match's ≈ 550 M
// instructions), in passes parallel over the rows.
// Determinism: MODE_HH is one serial pass of OpenCV's code and OpenCV's own thread pool is
// switched off (cv::setNumThreads(0), once): the result is identical for any thread count;
// callers parallelize over independent matches (MatchStereoBatch).
// Memory: MODE_HH's cost volumes (≈ 4·W·H·D bytes per match, freed on return) of the matches
// running at once stay within 64 MiB per process; a match that would pass it waits for the
// others (one alone always runs). Issue 20: a side view at 1024² needs ≈ 68 MB per match.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "image/image.h"
#include "view/camera.h"

namespace st {

// The true disparity d(z) above (OpenCV sign: x_left − x_right), for images `height` pixels
// high. Precondition: depth > 0.
double StereoDisparityPx(const StereoRig& rig, int height, double depth);

enum class StereoMatcherMode {
  kFull8Path,  // cv::StereoSGBM::MODE_HH: Hirschmüller's 8 paths, full-image cost volume
  kFourPath,   // MODE_HH4: 4 paths, a cheaper proxy (not used by the report)
};

struct StereoMatcherOptions {
  StereoMatcherMode mode = StereoMatcherMode::kFull8Path;
  int block_size = 5;         // odd; matching window side (px)
  int p1 = 8;                 // × block_size²: penalty of a ±1 px disparity change
  int p2 = 32;                // × block_size²: penalty of a larger change
  int uniqueness_ratio = 10;  // %: best cost must beat the second best by this much
  int lr_max_diff = 1;        // px: left-right consistency check (OpenCV disp12MaxDiff)
  int pre_filter_cap = 63;    // clip of the x-Sobel prefilter
  int search_slack_px = 2;    // search range = the object's true range ± this
  // Scoring (see above). margin_px < 0: block_size / 2 + 2.
  int margin_px = -1;
  double edge_px = 1.0;
  double occlusion_tolerance = 0.01;  // relative depth difference
  // The error a scored pixel without an estimate counts as (px); < 0: the object's full
  // disparity range (at least 1 px), the session-5 rule (see above).
  double missing_error_px = 1.0;
};

std::string ValidateStereoMatcherOptions(const StereoMatcherOptions& o);

// The grey level the matcher sees of an RGB pixel: Rec. 601 luma in 8-bit fixed point. An
// image of 1 or 2 channels is matched on its first one.
inline std::uint8_t StereoLuma(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return static_cast<std::uint8_t>((77 * r + 150 * g + 29 * b + 128) >> 8);
}
// `image` as the matcher sees it, one channel (StereoLuma of each pixel; a 1- or 2-channel
// image's first channel): matched, the same scores as `image`, in a third of an RGB image's
// memory (issue 20: what holds many shaded images for the matcher holds these).
Image8 StereoGreyImage(const Image8& image);

// One keyframe's stereo pair. Images RGB (or grey), same size; depths linear, one per pixel,
// <= 0 (or not finite) for background, e.g. GBuffer::depth or RenderedEye::depth.
// `stride` > 1: the pair matched is the images' and depths' polyphase component at (phase_x,
// phase_y) — the pixels (x·stride + phase_x, y·stride + phase_y) for x < width / stride,
// y < height / stride, an image of that size — read in place: the same scores as a pair of
// those components copied out, without holding the copies (issue 20, memory: the acceptance
// rule's grids, MatchToonStereoGrids, held 33 MB of them at 1024²). 0 <= phase < stride.
struct StereoPair {
  const Image8* left = nullptr;
  const Image8* right = nullptr;
  std::span<const float> left_depth;
  std::span<const float> right_depth;
  int stride = 1, phase_x = 0, phase_y = 0;
};

struct StereoMatchScore {
  double rmse_px = 0;          // RMS disparity error over scored pixels, missing = missing_error_px
  double within_1px = 0;       // share of scored pixels with |error| <= 1 px (missing: no)
  double rmse_normalized = 0;  // rmse_px / disparity range
  double missing = 0;          // share of scored pixels without an estimate
  double rmse_estimated_px = 0;  // RMS error over the scored pixels with an estimate (0: none)
  std::size_t scored_pixels = 0;
  double disparity_min = 0, disparity_max = 0;  // true, over left object pixels (px)
  int search_min = 0, search_count = 0;         // OpenCV minDisparity, numDisparities
};

// Per-pixel results (debug images, tests). NaN where not applicable.
struct StereoMatchField {
  int width = 0, height = 0;
  std::vector<float> estimated;  // matcher disparity (px); NaN: no estimate / not matched
  std::vector<float> truth;      // true disparity of left object pixels
  std::vector<std::uint8_t> scored;
};

// Matches the pair and scores it. Without any scored pixel every field is 0.
StereoMatchScore MatchStereo(const StereoPair& pair, const StereoRig& rig,
                             const StereoMatcherOptions& options = {},
                             StereoMatchField* field = nullptr);

// Several independent pairs (same rig), in parallel over the pairs (OpenMP, one serial match
// per thread; the geometry of pairs with the same depth arrays and grid made once);
// identical to calling MatchStereo on each.
std::vector<StereoMatchScore> MatchStereoBatch(std::span<const StereoPair> pairs,
                                               const StereoRig& rig,
                                               const StereoMatcherOptions& options = {});

// Scores of disjoint sets of pixels (e.g. the polyphase components of one image) as one score
// over all their scored pixels: RMS errors and shares weighted by scored_pixels; rmse_normalized
// by the mean range; disparity range and search of the first score. Empty: a zero score.
StereoMatchScore PoolStereoScores(std::span<const StereoMatchScore> scores);

// Debug image of a field: error |estimated − truth| from white (0) to red (>= scale px),
// missing estimates blue, unscored object pixels light grey, background dark grey.
Image8 StereoErrorImage(const StereoMatchField& field, double scale = 2.0);

}  // namespace st
