#pragma once
// `verify`: renders every keyframe of a baked file and checks the stereo result, so CI can
// gate on it (issue 9, issue 13; thesis §4.4). Per keyframe:
// - both eyes (and the center eye) without lines, with the baked light and offsets and with
//   the initial light and no offsets: feature-pixel fraction and perceived-depth MSE, both
//   models (nearest feature, thesis §4.4; harmonic fill-in, docs/depth.md);
// - left/right consistency of the lines: the share of line pixels of each eye that have a
//   line pixel in the same row of the other eye within the disparity range the object's
//   depth range allows (off-axis formula, docs/views.md) ± a slack;
// - per-segment bright ratios re-measured on a fresh segmentation of the baked data with the
//   file's analysis record (size, segmentation parameters and rule, toon parameters; lib/bake
//   MissingAnalysisFields), with the toon evaluator, against the ratios stored in the file;
//   each stored segment is found again by its anchor pixel (segment/match_segments.h), so a
//   segment more or less, or another label order, does not stop the comparison. A file whose
//   record is incomplete, or whose segmentation reproduces less than segment_match_min of the
//   stored segments' pixels, FAILS with the reason (exit 5 at the CLI): never skipped;
// - optionally, golden images: the anaglyph of each keyframe against DIR/<name>_k<K>.png.
// - the stereo-matcher model (lib/depth/stereo_matcher.h) on the left/right pair: baked and
//   initial without lines, and both with the baked lines (reported and bounded separately:
//   lines are what players see);
// Bounds (options): the baked solution must not be worse than the initial light on the
// chosen metric (harmonic by default) beyond a tolerance in the center eye (the eye the depth
// objective measures and its acceptance guarantees; the left and right eyes are reported),
// nor on the matcher's RMS disparity error of the eye pair, without lines and with lines;
// lines must match; ratios agree.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bake/baked_asset.h"
#include "core/status.h"
#include "depth/stereo_matcher.h"
#include "image/image.h"
#include "toon/surface_albedo.h"

namespace st {

// verify's render size for a keyframe whose file records no analysis size.
inline constexpr int kVerifyFallbackSize = 512;

// The gating perceived-depth model (docs/depth.md).
enum class VerifyMetric { kHarmonic, kNearest };
// "harmonic" | "nearest"; false for anything else (an unknown metric is an error).
bool ParseVerifyMetric(const std::string& text, VerifyMetric* out);
const char* VerifyMetricName(VerifyMetric m);

struct VerifyOptions {
  // Render size of every check, pixels. 0 × 0 (the CLI's default, `--size bake`): each
  // keyframe at its own analysis size (BakedKeyframe::analysis_width/height), the size whose
  // bounds the depth objective's acceptance guarantees (light/optimize_light_depth.h
  // "verify's bound"); a keyframe without an analysis size (files written before the record
  // existed) is checked at kVerifyFallbackSize² (and fails on its missing record anyway).
  int width = 0;
  int height = 0;
  VerifyMetric metric = VerifyMetric::kHarmonic;  // the gating metric
  double mse_tolerance = 0.05;                    // baked <= initial · (1 + tolerance)
  double line_match_min = 0.9;  // share of line pixels with a partner in the other eye
  double line_slack_px = 2.0;
  // A stored ratio may lie this far outside the re-measured band (the ratio with the toon
  // threshold moved by ± the file's L·N precision), per reproduced segment.
  double ratio_tolerance = 0.05;
  // Share of the stored segments' pixels whose segments the fresh segmentation must reproduce
  // (segment/match_segments.h: found by anchor, one to one, size within 1.25×). Below it the
  // ratios cannot be compared and verify fails.
  double segment_match_min = 0.95;
  // Stereo-matcher model (lib/depth/stereo_matcher.h) on the left/right renders without
  // lines: baked rmse <= initial rmse · (1 + tolerance) + slack_px; < 0 disables the bound
  // (the values are reported either way, and with lines too).
  double matcher_tolerance = 0.05;
  double matcher_slack_px = 0.05;
  // The same bound on the pairs WITH the baked lines (both lights; what players see):
  // baked-with-lines rmse <= initial-with-lines rmse · (1 + tolerance) + slack_px; < 0 disables.
  double matcher_lines_tolerance = 0.05;
  double matcher_lines_slack_px = 0.05;
  std::filesystem::path golden_dir;  // empty: no golden check
  std::string golden_name = "golden";
  bool update_golden = false;              // write the goldens instead of comparing
  int golden_channel_tolerance = 2;        // per-channel difference allowed
  double golden_max_bad_fraction = 0.002;  // share of pixels allowed beyond it
  // Added to the keyframe numbers of messages and golden names (VerifyBakedPoses verifies
  // keyframe k of an animated bake as a one-keyframe asset: its number is k, not 0).
  std::size_t keyframe_number = 0;
};

struct EyeMetrics {
  double feature_fraction = 0;  // feature pixels / object pixels
  double mse_nearest = 0;       // normalized (interfaces.md)
  double mse_harmonic = 0;
};

struct KeyframeVerification {
  double time = 0;
  EyeMetrics center_baked, center_initial, left_baked, left_initial, right_baked, right_initial;
  // Stereo matcher (left/right pair): baked and initial without lines, baked and initial
  // with the baked lines.
  StereoMatchScore matcher_baked, matcher_initial, matcher_lines, matcher_lines_initial;
  double line_match_left = 1, line_match_right = 1;  // 1 when there are no lines
  std::size_t line_pixels_left = 0, line_pixels_right = 0;
  int segments = 0;                      // of the fresh segmentation
  std::size_t segments_reproduced = 0;   // stored segments found again (match_segments.h)
  double segment_pixels_reproduced = 0;  // their share of the stored segments' pixels
  double max_ratio_difference = 0;       // |re-measured − stored|, over reproduced segments
  // How far a stored ratio lies outside the band of the re-measured ratio with the toon
  // threshold moved by the file's L·N precision (verify_baked.cpp RemeasuredRatios): the bound.
  double max_ratio_beyond_precision = 0;
  // True when the ratios were re-measured and compared; false only with a failure saying why
  // (an incomplete analysis record, a different segment count): never silently skipped.
  bool ratios_compared = false;
  std::string ratio_check;  // what was compared, or why it could not be
  double golden_bad_fraction = 0;
  std::vector<std::string> failures;
};

struct Verification {
  std::vector<KeyframeVerification> keyframes;
  bool passed = true;
  nlohmann::ordered_json report;
  std::vector<std::string> written;  // golden or diff images written
};

// Empty when valid, else what is wrong (naming the option).
std::string ValidateVerifyOptions(const VerifyOptions& options);
// True when the options leave the size to the bake (0 × 0, `--size bake`): each keyframe is
// checked at its own analysis size.
bool SizeFromBake(const VerifyOptions& options);

// Code::kUsage for invalid options, Code::kProcessing when GL fails, kOutput when a golden/diff
// image cannot be written, kInvalidInput when a golden image is missing or unreadable. `albedo`
// (the enriched glTF's base colour, surface_albedo.h; null or empty: the two tones alone) is drawn
// by every GL render of the check, as `render` draws it, so the golden images of a textured asset
// show its texture.
Result<Verification> VerifyBaked(const BakedAsset& asset, const VerifyOptions& options,
                                 const SurfaceAlbedo* albedo = nullptr);

}  // namespace st
