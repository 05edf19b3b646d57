// `verify` (issue 9, issue 13): see verify_baked.h.
#include "render/verify_baked.h"

#include <algorithm>
#include <cmath>

#include "depth/depth_error.h"
#include "depth/harmonic_depth.h"
#include "image/png_io.h"
#include "render/frame_state.h"
#include "render/reanalyze_keyframe.h"
#include "render/toon_renderer.h"
#include "segment/match_segments.h"
#include "toon/toon_evaluator.h"

namespace st {
namespace {

EyeMetrics Measure(const RenderedEye& r) {
  EyeMetrics m;
  const std::vector<std::uint8_t> feat = FindFeaturePixels(r.image, r.object);
  const DepthErrorField nearest =
      ComputeDepthError(r.image.width, r.image.height, r.depth, r.object, feat);
  m.mse_nearest = nearest.normalized_mse;
  m.feature_fraction = nearest.object_pixels
                           ? static_cast<double>(nearest.feature_pixels) / nearest.object_pixels
                           : 0.0;
  m.mse_harmonic =
      ComputeHarmonicDepth(r.image.width, r.image.height, r.depth, r.object, feat, nearest)
          .normalized_mse;
  return m;
}

nlohmann::ordered_json MetricsJson(const EyeMetrics& m) {
  return {{"feature_fraction", m.feature_fraction},
          {"depth_mse", m.mse_nearest},
          {"depth_mse_harmonic", m.mse_harmonic}};
}

// Share of `a`'s line pixels with a line pixel of `b` in the same row at x + d,
// d ∈ [dmin − slack, dmax + slack] (disparity of b relative to a).
double LineMatch(const RenderedEye& a, const RenderedEye& b, double dmin, double dmax, double slack,
                 std::size_t* count) {
  const int w = a.image.width, h = a.image.height;
  std::size_t total = 0, matched = 0;
  const int lo = static_cast<int>(std::floor(dmin - slack)),
            hi = static_cast<int>(std::ceil(dmax + slack));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!a.lines[static_cast<std::size_t>(y) * w + x]) continue;
      ++total;
      for (int d = lo; d <= hi; ++d) {
        const int xb = x + d;
        if (xb >= 0 && xb < w && b.lines[static_cast<std::size_t>(y) * w + xb]) {
          ++matched;
          break;
        }
      }
    }
  *count = total;
  return total ? static_cast<double>(matched) / static_cast<double>(total) : 1.0;
}

Image8 DiffImage(const Image8& a, const Image8& b, int tol, double* bad_fraction) {
  Image8 d;
  d.width = a.width;
  d.height = a.height;
  d.channels = 3;
  const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
  d.pixels.assign(n * 3, 255);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int m = 0;
    for (int c = 0; c < 3; ++c)
      m = std::max(m, std::abs(int(a.pixels[3 * i + c]) - int(b.pixels[3 * i + c])));
    if (m > tol) {
      ++bad;
      d.pixels[3 * i] = 255;
      d.pixels[3 * i + 1] = 0;
      d.pixels[3 * i + 2] = 0;
    } else {
      const std::uint8_t g = static_cast<std::uint8_t>(128 + a.pixels[3 * i + 1] / 2);
      d.pixels[3 * i] = d.pixels[3 * i + 1] = d.pixels[3 * i + 2] = g;
    }
  }
  *bad_fraction = n ? static_cast<double>(bad) / static_cast<double>(n) : 0.0;
  return d;
}

// What every step of one keyframe's check shares.
struct KeyframeContext {
  const BakedAsset& asset;
  const VerifyOptions& o;
  ToonRenderer& renderer;
  std::size_t k;
  FrameState f;
  StereoRig rig;
  double aspect;
  Result<RenderedEye> Render(Eye e, const Eigen::Vector3d& light, const RenderOptions& ro) const {
    return renderer.Render(f, rig.View(e, aspect), light, ro);
  }
  RenderOptions Options(bool lines, bool offsets) const {
    RenderOptions ro;
    ro.width = o.width;
    ro.height = o.height;
    ro.lines = lines;
    ro.offsets = offsets;
    return ro;
  }
  std::size_t Number() const { return k + o.keyframe_number; }  // as the user counts it
  std::string Where() const { return "keyframe " + std::to_string(Number()); }
};

// Step 1: both perceived-depth models of the center and both eyes without lines, baked light
// and offsets against the initial light without offsets; the gating metric's bound on the
// center eye, the one the depth objective measures and its acceptance guarantees
// (light/optimize_light_depth.h "verify's bound"); the eyes' values are reported.
// The eyes' renders are kept for the matcher: left baked, left initial, right baked, right
// initial.
Status CheckDepth(const KeyframeContext& c, KeyframeVerification& kv,
                  std::vector<RenderedEye>* eyes) {
  struct Pair {
    EyeMetrics* baked;
    EyeMetrics* init;
    Eye eye;
    const char* name;
  } pairs[] = {{&kv.center_baked, &kv.center_initial, Eye::kCenter, "center"},
               {&kv.left_baked, &kv.left_initial, Eye::kLeft, "left"},
               {&kv.right_baked, &kv.right_initial, Eye::kRight, "right"}};
  const bool harmonic = c.o.metric == VerifyMetric::kHarmonic;
  for (const Pair& p : pairs) {
    Result<RenderedEye> b = c.Render(p.eye, c.f.light, c.Options(false, true));
    if (!b.ok()) return b.status();
    Result<RenderedEye> i = c.Render(p.eye, c.f.light_initial, c.Options(false, false));
    if (!i.ok()) return i.status();
    *p.baked = Measure(*b);
    *p.init = Measure(*i);
    if (p.eye != Eye::kCenter) {
      eyes->push_back(std::move(*b));
      eyes->push_back(std::move(*i));
    }
    const double vb = harmonic ? p.baked->mse_harmonic : p.baked->mse_nearest;
    const double vi = harmonic ? p.init->mse_harmonic : p.init->mse_nearest;
    if (p.eye == Eye::kCenter && vb > vi * (1 + c.o.mse_tolerance) + 1e-12)
      kv.failures.push_back(c.Where() + ", " + p.name + " eye: baked " +
                            VerifyMetricName(c.o.metric) + " depth MSE " + std::to_string(vb) +
                            " is worse than the initial light's " + std::to_string(vi));
  }
  return Status::Ok();
}

// Step 2: left/right consistency of the lines within the disparity range of the object.
// The lined renders are handed to the matcher step.
Status CheckLines(const KeyframeContext& c, KeyframeVerification& kv, RenderedEye* left,
                  RenderedEye* right) {
  Result<RenderedEye> ll = c.Render(Eye::kLeft, c.f.light, c.Options(true, true));
  if (!ll.ok()) return ll.status();
  Result<RenderedEye> rl = c.Render(Eye::kRight, c.f.light, c.Options(true, true));
  if (!rl.ok()) return rl.status();
  float dmin = INFINITY, dmax = 0;
  for (float d : ll->depth)
    if (d > 0) {
      dmin = std::min(dmin, d);
      dmax = std::max(dmax, d);
    }
  if (dmax > 0) {
    // Screen disparity, right minus left (camera.h): the matcher's formula, negated.
    auto disp = [&](double z) { return -StereoDisparityPx(c.rig, c.o.height, z); };
    const double d0 = disp(dmin), d1 = disp(dmax);
    kv.line_match_left = LineMatch(*ll, *rl, std::min(d0, d1), std::max(d0, d1), c.o.line_slack_px,
                                   &kv.line_pixels_left);
    kv.line_match_right = LineMatch(*rl, *ll, -std::max(d0, d1), -std::min(d0, d1),
                                    c.o.line_slack_px, &kv.line_pixels_right);
  }
  if (kv.line_match_left < c.o.line_match_min || kv.line_match_right < c.o.line_match_min)
    kv.failures.push_back(c.Where() + ": only " +
                          std::to_string(std::min(kv.line_match_left, kv.line_match_right)) +
                          " of the line pixels have a partner in the other eye");
  *left = std::move(*ll);
  *right = std::move(*rl);
  return Status::Ok();
}

// Step 3: the stereo matcher on the left/right pairs: baked and initial without lines, and
// both again with the baked lines (the initial light's lined pair rendered here; the depths
// are the surfaces', as the bake's `depth_matcher_lines*`). Bounds: baked not worse than
// initial beyond the tolerance, without lines and with lines.
Status CheckMatcher(const KeyframeContext& c, const std::vector<RenderedEye>& eyes,
                    const RenderedEye& ll, const RenderedEye& rl, KeyframeVerification& kv) {
  Result<RenderedEye> li = c.Render(Eye::kLeft, c.f.light_initial, c.Options(true, false));
  if (!li.ok()) return li.status();
  Result<RenderedEye> ri = c.Render(Eye::kRight, c.f.light_initial, c.Options(true, false));
  if (!ri.ok()) return ri.status();
  const StereoPair mp[] = {{&eyes[0].image, &eyes[2].image, eyes[0].depth, eyes[2].depth},
                           {&eyes[1].image, &eyes[3].image, eyes[1].depth, eyes[3].depth},
                           {&ll.image, &rl.image, eyes[0].depth, eyes[2].depth},
                           {&li->image, &ri->image, eyes[1].depth, eyes[3].depth}};
  const std::vector<StereoMatchScore> m = MatchStereoBatch(mp, c.rig);
  kv.matcher_baked = m[0];
  kv.matcher_initial = m[1];
  kv.matcher_lines = m[2];
  kv.matcher_lines_initial = m[3];
  auto bound = [&](const StereoMatchScore& b, const StereoMatchScore& i, double tolerance,
                   double slack, const char* what) {
    if (tolerance >= 0 && b.rmse_px > i.rmse_px * (1 + tolerance) + slack)
      kv.failures.push_back(c.Where() + ": baked stereo-matcher RMS " + what +
                            std::to_string(b.rmse_px) + " px is worse than the initial light's " +
                            std::to_string(i.rmse_px) + " px");
  };
  bound(m[0], m[1], c.o.matcher_tolerance, c.o.matcher_slack_px, "");
  bound(m[2], m[3], c.o.matcher_lines_tolerance, c.o.matcher_lines_slack_px, "with lines ");
  return Status::Ok();
}

// The stored segments in `seg`: by anchor when the file has them (match_segments.h), else by
// index when the counts agree (files written before anchors; none reproduced otherwise).
SegmentMatch StoredSegmentsFoundAgain(const BakedKeyframe& bk, const Segmentation& seg) {
  if (!bk.segment_anchor.empty())
    return MatchSegmentsByAnchor(bk.segment_anchor, bk.segment_pixels, seg);
  SegmentMatch m;
  m.label.assign(bk.segment_ratio.size(), -1);
  if (seg.count() != bk.segment_ratio.size()) return m;
  for (std::size_t s = 0; s < seg.count(); ++s) {
    m.label[s] = static_cast<std::int32_t>(s);
    m.pixels += seg.sizes[s];
  }
  m.reproduced = seg.count();
  m.pixels_reproduced = m.pixels;
  return m;
}

// Each segment's bright fraction in the reanalysis with the stored light and offsets at the
// stored aggressiveness (`at`), and with the toon threshold moved by ±δ (`lo`: t + δ, fewer
// bright pixels; `hi`: t − δ), δ the L·N error the file's quantization allows: the normals'
// (write_baked.h: ≤ 0.001 with 12-bit octahedral normals) plus the offsets' half step (≤ the
// normals' for offset ranges up to 2) times the aggressiveness. Where L·N is nearly flat across
// a segment, that error moves its terminator by many pixels; the stored ratio is compared with
// the band [lo, hi], not with `at` alone.
struct RatioBand {
  std::vector<double> at, lo, hi;
};
constexpr double kStoredLdotNError = 0.001;

RatioBand RemeasuredRatios(const KeyframeReanalysis& re, const BakedKeyframe& bk) {
  std::vector<double> offsets(re.mesh.vertex_count(), 0.0);
  if (bk.shading_offset.size() == offsets.size())
    for (std::size_t v = 0; v < offsets.size(); ++v) offsets[v] = bk.shading_offset[v];
  const double delta = kStoredLdotNError * (1 + std::abs(bk.aggressiveness));
  const ToonEvaluator ev(re.mesh, re.g, re.seg, re.toon);
  std::vector<float> dot, term;
  ev.Dots(bk.light, &dot);
  ev.OffsetTerms(offsets, bk.aggressiveness, &term);  // zeros when a = 0: as Ratios
  auto ratios = [&](double shift) { return ev.RatiosFrom(dot, term, shift).ratio; };
  return {ratios(0), ratios(delta), ratios(-delta)};
}

// Per segment of `seg`: the stored pixels and bright pixels (ratio × pixels) of the group it
// reproduces (match_segments.h; one stored segment but for merges); 0 pixels where it
// reproduces none. Files without segment_pixels (compared by index) count the segment's own.
struct StoredGroup {
  double pixels = 0, bright = 0;
};
std::vector<StoredGroup> StoredGroups(const BakedKeyframe& bk, const SegmentMatch& match,
                                      const Segmentation& seg) {
  std::vector<StoredGroup> g(seg.count());
  for (std::size_t s = 0; s < match.label.size(); ++s) {
    const std::int32_t r = match.label[s];
    if (r < 0) continue;
    const double n =
        bk.segment_pixels.empty() ? double(seg.sizes[r]) : double(bk.segment_pixels[s]);
    g[r].pixels += n;
    g[r].bright += n * bk.segment_ratio[s];
  }
  return g;
}

// How far (as a share of the stored pixels) the stored bright pixels of a group lie outside
// what the re-measurement allows: the re-measured bright pixels of its segment within the
// precision band, give or take the pixels that are in one of the two and not in the other
// (|size − stored size|: each may be bright or dark).
double BeyondPrecision(const RatioBand& band, const StoredGroup& g, std::int64_t size,
                       std::size_t r) {
  const double n = double(size);
  const double outside = std::max(band.lo[r] * n - g.bright, g.bright - band.hi[r] * n);
  return std::max(0.0, outside - std::abs(n - g.pixels)) / g.pixels;
}

// Step 4: the bake's per-segment ratios, reproduced: the center-eye G-buffer at the analysis
// size, the segmentation with the stored parameters and rule, the toon evaluator with the
// stored toon parameters, the stored light and offsets at the stored aggressiveness. Each
// stored segment is found again by its anchor pixel (match_segments.h); at least
// segment_match_min of the stored segments' pixels must be in reproduced segments, and their
// bright pixels are compared with the band the file's precision allows (RemeasuredRatios,
// BeyondPrecision). Files without anchors (written before them) need the same segment count
// and compare by index. When the file's record cannot reproduce the analysis, a failure says
// why (never a silent skip).
Status CheckRatios(const KeyframeContext& c, KeyframeVerification& kv) {
  const BakedAsset& asset = c.asset;
  const BakedKeyframe& bk = asset.keyframes[c.k];
  auto cannot = [&](const std::string& why) {
    kv.ratio_check = "not compared: " + why;
    kv.failures.push_back(c.Where() + ": cannot re-measure the segment ratios: " + why);
    return Status::Ok();
  };
  if (const std::string missing = MissingAnalysisFields(bk); !missing.empty())
    return cannot("the file's analysis record lacks " + missing +
                  " (baked by an older version? re-bake it)");
  if (asset.gauss_smooth.size() != asset.vertex_count())
    return cannot("the file has no _GAUSS_SMOOTH attribute to segment with");
  Result<KeyframeReanalysis> re = ReanalyzeBakedKeyframe(asset, c.k, c.rig);
  if (!re.ok()) return re.status();
  const Segmentation& seg = re->seg;
  kv.segments = static_cast<int>(seg.count());
  const SegmentMatch match = StoredSegmentsFoundAgain(bk, seg);
  kv.segments_reproduced = match.reproduced;
  kv.segment_pixels_reproduced = match.share();
  if (bk.segment_anchor.empty() && seg.count() != bk.segment_ratio.size())
    return cannot("the segmentation of the baked data has " + std::to_string(seg.count()) +
                  " segments, the bake stored " + std::to_string(bk.segment_ratio.size()));
  if (match.share() < c.o.segment_match_min)
    return cannot("the segmentation of the baked data reproduces " +
                  std::to_string(match.reproduced) + " of the bake's " +
                  std::to_string(bk.segment_ratio.size()) + " segments, " +
                  std::to_string(match.share()) + " of their pixels (at least " +
                  std::to_string(c.o.segment_match_min) + " needed)");
  const RatioBand band = RemeasuredRatios(*re, bk);
  const std::vector<StoredGroup> stored = StoredGroups(bk, match, seg);
  kv.ratios_compared = true;
  std::size_t worst = 0;
  for (std::size_t r = 0; r < seg.count(); ++r) {
    if (stored[r].pixels == 0) continue;  // no reproduced group
    const double ratio = stored[r].bright / stored[r].pixels;
    kv.max_ratio_difference = std::max(kv.max_ratio_difference, std::abs(band.at[r] - ratio));
    const double beyond = BeyondPrecision(band, stored[r], seg.sizes[r], r);
    if (beyond > kv.max_ratio_beyond_precision) {
      kv.max_ratio_beyond_precision = beyond;
      worst = r;
    }
  }
  kv.ratio_check =
      std::to_string(match.reproduced) + " of " + std::to_string(bk.segment_ratio.size()) +
      " segments (" + std::to_string(match.share()) + " of their pixels) at " +
      std::to_string(bk.analysis_width) + "x" + std::to_string(bk.analysis_height) + " (" +
      bk.segment_rule + ", min " + std::to_string(bk.segment_min_pixels) + " pixels)";
  if (kv.max_ratio_beyond_precision > c.o.ratio_tolerance)
    kv.failures.push_back(
        c.Where() + ": a segment's bright ratio differs by " +
        std::to_string(kv.max_ratio_beyond_precision) +
        " from the bake's beyond what the file's precision allows (segment " +
        std::to_string(worst) + " of the re-segmentation, " + std::to_string(seg.sizes[worst]) +
        " pixels: stored " + std::to_string(stored[worst].bright / stored[worst].pixels) + " of " +
        std::to_string(std::llround(stored[worst].pixels)) + " pixels, re-measured " +
        std::to_string(band.at[worst]) + ", " + std::to_string(band.lo[worst]) + " to " +
        std::to_string(band.hi[worst]) + " within the precision)");
  return Status::Ok();
}

// Step 5: the anaglyph against DIR/<name>_k<K>.png (or written with update_golden).
Status CheckGolden(const KeyframeContext& c, KeyframeVerification& kv, Verification& out) {
  const VerifyOptions& o = c.o;
  Result<RenderedEye> la = c.Render(Eye::kLeft, c.f.light, c.Options(true, true));
  Result<RenderedEye> ra = c.Render(Eye::kRight, c.f.light, c.Options(true, true));
  if (!la.ok()) return la.status();
  if (!ra.ok()) return ra.status();
  const Image8 ana = ComposeAnaglyph(la->image, ra->image);
  const std::filesystem::path gp =
      o.golden_dir / (o.golden_name + "_k" + std::to_string(c.Number()) + ".png");
  if (o.update_golden) {
    if (Status s = WritePng(gp, ana); !s.ok()) return s;
    out.written.push_back(gp.string());
    return Status::Ok();
  }
  Result<Image8> gold = ReadPng(gp);
  if (!gold.ok())
    return InvalidInput(gp.string() +
                        ": golden image missing or unreadable (create it with "
                        "--update-golden): " +
                        gold.status().message());
  if (gold->width != ana.width || gold->height != ana.height || gold->channels != 3) {
    kv.golden_bad_fraction = 1.0;
  } else {
    double bad = 0;
    Image8 diff = DiffImage(ana, *gold, o.golden_channel_tolerance, &bad);
    kv.golden_bad_fraction = bad;
    if (bad > o.golden_max_bad_fraction) {
      std::filesystem::path dp = gp;
      dp.replace_extension(".diff.png");
      std::filesystem::path ap = gp;
      ap.replace_extension(".actual.png");
      if (Status s = WritePng(dp, diff); !s.ok()) return s;
      if (Status s = WritePng(ap, ana); !s.ok()) return s;
      out.written.push_back(dp.string());
      out.written.push_back(ap.string());
    }
  }
  if (kv.golden_bad_fraction > o.golden_max_bad_fraction)
    kv.failures.push_back(c.Where() + ": " + std::to_string(100 * kv.golden_bad_fraction) +
                          "% of the pixels differ from " + gp.string());
  return Status::Ok();
}

nlohmann::ordered_json KeyframeReport(const KeyframeVerification& kv, bool golden) {
  nlohmann::ordered_json j;
  j["time"] = kv.time;
  j["center"] = {{"baked", MetricsJson(kv.center_baked)},
                 {"initial", MetricsJson(kv.center_initial)}};
  j["left"] = {{"baked", MetricsJson(kv.left_baked)}, {"initial", MetricsJson(kv.left_initial)}};
  j["right"] = {{"baked", MetricsJson(kv.right_baked)}, {"initial", MetricsJson(kv.right_initial)}};
  auto mj = [](const StereoMatchScore& m) {
    return nlohmann::ordered_json{{"rmse_px", m.rmse_px},
                                  {"within_1px", m.within_1px},
                                  {"rmse_normalized", m.rmse_normalized},
                                  {"missing", m.missing}};
  };
  j["matcher"] = {{"baked", mj(kv.matcher_baked)},
                  {"initial", mj(kv.matcher_initial)},
                  {"baked_lines", mj(kv.matcher_lines)},
                  {"initial_lines", mj(kv.matcher_lines_initial)}};
  j["lines"] = {{"pixels_left", kv.line_pixels_left},
                {"pixels_right", kv.line_pixels_right},
                {"match_left", kv.line_match_left},
                {"match_right", kv.line_match_right}};
  j["segments"] = kv.segments;
  j["segments_reproduced"] = kv.segments_reproduced;
  j["segment_pixels_reproduced"] = kv.segment_pixels_reproduced;
  j["ratios_compared"] = kv.ratios_compared;
  j["ratio_check"] = kv.ratio_check;
  j["max_ratio_difference"] = kv.max_ratio_difference;
  j["max_ratio_beyond_precision"] = kv.max_ratio_beyond_precision;
  if (golden) j["golden_bad_fraction"] = kv.golden_bad_fraction;
  j["failures"] = kv.failures;
  return j;
}

}  // namespace

bool ParseVerifyMetric(const std::string& t, VerifyMetric* out) {
  if (t == "harmonic")
    *out = VerifyMetric::kHarmonic;
  else if (t == "nearest")
    *out = VerifyMetric::kNearest;
  else
    return false;
  return true;
}

const char* VerifyMetricName(VerifyMetric m) {
  return m == VerifyMetric::kNearest ? "nearest" : "harmonic";
}

bool SizeFromBake(const VerifyOptions& o) {
  return o.width == 0 && o.height == 0;
}

std::string ValidateVerifyOptions(const VerifyOptions& o) {
  if (o.metric != VerifyMetric::kHarmonic && o.metric != VerifyMetric::kNearest)
    return "unknown --metric (use harmonic or nearest)";
  if (!SizeFromBake(o) && (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192))
    return "--size must be between 16x16 and 8192x8192 (or bake)";
  if (!(o.mse_tolerance >= 0) || !(o.ratio_tolerance >= 0) || !(o.line_slack_px >= 0) ||
      !(o.line_match_min >= 0 && o.line_match_min <= 1))
    return "verify tolerances must be >= 0 (line match share in [0, 1])";
  if (!(o.segment_match_min >= 0 && o.segment_match_min <= 1))
    return "--segment-match must be a share in [0, 1]";
  return {};
}

namespace {
// The options of keyframe k: the given size, or (0 × 0) the keyframe's analysis size.
VerifyOptions KeyframeOptions(const VerifyOptions& o, const BakedKeyframe& kf) {
  VerifyOptions ko = o;
  if (SizeFromBake(o)) {
    const bool recorded = kf.analysis_width >= 16 && kf.analysis_height >= 16 &&
                          kf.analysis_width <= 8192 && kf.analysis_height <= 8192;
    ko.width = recorded ? kf.analysis_width : kVerifyFallbackSize;
    ko.height = recorded ? kf.analysis_height : kVerifyFallbackSize;
  }
  return ko;
}
}  // namespace

Result<Verification> VerifyBaked(const BakedAsset& asset, const VerifyOptions& o,
                                 const SurfaceAlbedo* albedo) {
  if (std::string e = ValidateVerifyOptions(o); !e.empty()) return Status(Code::kUsage, e);
  Verification out;
  Result<std::unique_ptr<ToonRenderer>> renderer = ToonRenderer::Create(asset, albedo);
  if (!renderer.ok()) return renderer.status();
  const Bounds bounds = AssetBounds(asset);
  out.report["metric"] = VerifyMetricName(o.metric);
  std::vector<VerifyOptions> keyframe_options;
  for (const BakedKeyframe& kf : asset.keyframes)
    keyframe_options.push_back(KeyframeOptions(o, kf));
  // The size of every check: the option's, or (size_from "bake") keyframe 0's analysis size;
  // each keyframe's own is in keyframes[k].size.
  const VerifyOptions& first = keyframe_options.empty() ? o : keyframe_options.front();
  out.report["size"] = {first.width, first.height};
  out.report["size_from"] = SizeFromBake(o) ? "bake" : "option";
  out.report["keyframes"] = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < asset.keyframes.size(); ++k) {
    const VerifyOptions& ko = keyframe_options[k];
    const FrameState f = FrameAtKeyframe(asset, k);
    const KeyframeContext c{asset,
                            ko,
                            **renderer,
                            k,
                            f,
                            FrameRig(f, bounds),
                            static_cast<double>(ko.width) / ko.height};
    KeyframeVerification kv;
    kv.time = f.time;
    std::vector<RenderedEye> eyes;
    RenderedEye left_lines, right_lines;
    if (Status s = CheckDepth(c, kv, &eyes); !s.ok()) return s;
    if (Status s = CheckLines(c, kv, &left_lines, &right_lines); !s.ok()) return s;
    if (Status s = CheckMatcher(c, eyes, left_lines, right_lines, kv); !s.ok()) return s;
    if (Status s = CheckRatios(c, kv); !s.ok()) return s;
    if (!o.golden_dir.empty())
      if (Status s = CheckGolden(c, kv, out); !s.ok()) return s;
    out.report["keyframes"].push_back(KeyframeReport(kv, !o.golden_dir.empty()));
    out.report["keyframes"].back()["size"] = {ko.width, ko.height};
    if (!kv.failures.empty()) out.passed = false;
    out.keyframes.push_back(std::move(kv));
  }
  out.report["passed"] = out.passed;
  return out;
}

}  // namespace st
