// `verify` (issue 9, issue 13): see verify_baked.h.
#include "render/verify_baked.h"

#include <algorithm>
#include <cmath>

#include "depth/depth_error.h"
#include "depth/harmonic_depth.h"
#include "gbuffer/render_gbuffer.h"
#include "image/png_io.h"
#include "render/frame_state.h"
#include "render/toon_renderer.h"
#include "segment/segment_gbuffer.h"
#include "shading/compute_offsets.h"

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
double LineMatch(const RenderedEye& a, const RenderedEye& b, double dmin, double dmax,
                 double slack, std::size_t* count) {
  const int w = a.image.width, h = a.image.height;
  std::size_t total = 0, matched = 0;
  const int lo = static_cast<int>(std::floor(dmin - slack)), hi = static_cast<int>(std::ceil(dmax + slack));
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

}  // namespace

Result<Verification> VerifyBaked(const BakedAsset& asset, const VerifyOptions& o) {
  Verification out;
  Result<std::unique_ptr<ToonRenderer>> renderer = ToonRenderer::Create(asset);
  if (!renderer.ok()) return renderer.status();
  const Bounds bounds = AssetBounds(asset);
  const double aspect = static_cast<double>(o.width) / o.height;
  RenderOptions shade;
  shade.width = o.width;
  shade.height = o.height;
  shade.lines = false;
  RenderOptions initial = shade;
  initial.offsets = false;
  RenderOptions lined = shade;
  lined.lines = true;

  out.report["metric"] = o.metric;
  out.report["size"] = {o.width, o.height};
  out.report["keyframes"] = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < asset.keyframes.size(); ++k) {
    const FrameState f = FrameAtKeyframe(asset, k);
    const StereoRig rig = FrameRig(f, bounds);
    KeyframeVerification kv;
    kv.time = f.time;
    auto render = [&](Eye e, const Eigen::Vector3d& light, const RenderOptions& ro) {
      return (*renderer)->Render(f, rig.View(e, aspect), light, ro);
    };
    struct Pair {
      EyeMetrics* baked;
      EyeMetrics* init;
      Eye eye;
    } pairs[] = {{&kv.center_baked, &kv.center_initial, Eye::kCenter},
                 {&kv.left_baked, &kv.left_initial, Eye::kLeft},
                 {&kv.right_baked, &kv.right_initial, Eye::kRight}};
    std::vector<RenderedEye> eyes;  // left baked, left initial, right baked, right initial
    for (const Pair& p : pairs) {
      Result<RenderedEye> b = render(p.eye, f.light, shade);
      if (!b.ok()) return b.status();
      Result<RenderedEye> i = render(p.eye, f.light_initial, initial);
      if (!i.ok()) return i.status();
      *p.baked = Measure(*b);
      *p.init = Measure(*i);
      if (p.eye != Eye::kCenter) {
        eyes.push_back(std::move(*b));
        eyes.push_back(std::move(*i));
      }
    }
    const bool harmonic = o.metric == "harmonic";
    for (const Pair& p : pairs) {
      const double b = harmonic ? p.baked->mse_harmonic : p.baked->mse_nearest;
      const double i = harmonic ? p.init->mse_harmonic : p.init->mse_nearest;
      if (b > i * (1 + o.mse_tolerance) + 1e-12) {
        const char* name = p.eye == Eye::kCenter ? "center" : (p.eye == Eye::kLeft ? "left" : "right");
        kv.failures.push_back("keyframe " + std::to_string(k) + ", " + name + " eye: baked " +
                              o.metric + " depth MSE " + std::to_string(b) +
                              " is worse than the initial light's " + std::to_string(i));
      }
    }

    // Lines: left/right consistency within the disparity range of the object.
    Result<RenderedEye> ll = render(Eye::kLeft, f.light, lined);
    if (!ll.ok()) return ll.status();
    Result<RenderedEye> rl = render(Eye::kRight, f.light, lined);
    if (!rl.ok()) return rl.status();
    {
      float dmin = INFINITY, dmax = 0;
      for (float d : ll->depth)
        if (d > 0) {
          dmin = std::min(dmin, d);
          dmax = std::max(dmax, d);
        }
      if (dmax > 0) {
        // Screen disparity, right minus left (camera.h): the matcher's formula, negated.
        auto disp = [&](double z) { return -StereoDisparityPx(rig, o.height, z); };
        const double d0 = disp(dmin), d1 = disp(dmax);
        kv.line_match_left = LineMatch(*ll, *rl, std::min(d0, d1), std::max(d0, d1), o.line_slack_px,
                                       &kv.line_pixels_left);
        kv.line_match_right = LineMatch(*rl, *ll, -std::max(d0, d1), -std::min(d0, d1),
                                        o.line_slack_px, &kv.line_pixels_right);
      }
      if (kv.line_match_left < o.line_match_min || kv.line_match_right < o.line_match_min)
        kv.failures.push_back("keyframe " + std::to_string(k) + ": only " +
                              std::to_string(std::min(kv.line_match_left, kv.line_match_right)) +
                              " of the line pixels have a partner in the other eye");
    }

    // Stereo matcher on the left/right pairs: baked, initial, baked with lines.
    {
      const StereoPair mp[] = {
          {&eyes[0].image, &eyes[2].image, eyes[0].depth, eyes[2].depth},
          {&eyes[1].image, &eyes[3].image, eyes[1].depth, eyes[3].depth},
          {&ll->image, &rl->image, eyes[0].depth, eyes[2].depth}};
      const std::vector<StereoMatchScore> m = MatchStereoBatch(mp, rig);
      kv.matcher_baked = m[0];
      kv.matcher_initial = m[1];
      kv.matcher_lines = m[2];
      if (o.matcher_tolerance >= 0 &&
          m[0].rmse_px > m[1].rmse_px * (1 + o.matcher_tolerance) + o.matcher_slack_px)
        kv.failures.push_back("keyframe " + std::to_string(k) + ": baked stereo-matcher RMS " +
                              std::to_string(m[0].rmse_px) +
                              " px is worse than the initial light's " +
                              std::to_string(m[1].rmse_px) + " px");
    }

    // Ratios re-measured on a fresh segmentation of the baked data.
    if (!asset.keyframes[k].segment_ratio.empty() && !asset.gauss_smooth.empty()) {
      Mesh mesh;
      mesh.positions.reserve(asset.positions.size());
      for (const auto& p : asset.positions) mesh.positions.push_back(p.cast<double>());
      mesh.triangles = asset.triangles;
      std::vector<Eigen::Vector3d> normals;
      std::vector<double> ks;
      for (std::size_t v = 0; v < asset.positions.size(); ++v) {
        normals.push_back(asset.normals[v].cast<double>());
        ks.push_back(asset.gauss_smooth[v]);
      }
      const BakedKeyframe& bk = asset.keyframes[k];
      const int aw = bk.analysis_width > 0 ? bk.analysis_width : o.width;
      const int ah = bk.analysis_height > 0 ? bk.analysis_height : o.height;
      Result<GBuffer> g = RenderGBuffer(mesh, normals, ks, rig.View(Eye::kCenter, double(aw) / ah), aw, ah);
      if (!g.ok()) return g.status();
      SegmentOptions so;
      so.depth_threshold = bk.segment_depth_threshold > 0 ? bk.segment_depth_threshold : so.depth_threshold;
      const Segmentation seg = SegmentGBuffer(*g, so, mesh.triangles);
      kv.segments = static_cast<int>(seg.count());
      if (seg.count() == bk.segment_ratio.size()) {
        kv.ratios_compared = true;
        // Bright fraction per segment with the baked light and offsets at the default
        // aggressiveness: the toon rule on the G-buffer, measured as the bake measured it.
        std::vector<double> offsets(asset.positions.size(), 0.0);
        if (bk.shading_offset.size() == offsets.size())
          for (std::size_t v = 0; v < offsets.size(); ++v) offsets[v] = bk.shading_offset[v];
        const std::vector<double> ratio = MeasureRatiosWithOffsets(
            mesh, *g, seg, bk.light, bk.toon_threshold, offsets, bk.aggressiveness);
        for (std::size_t s = 0; s < seg.count(); ++s)
          kv.max_ratio_difference =
              std::max(kv.max_ratio_difference, std::abs(ratio[s] - bk.segment_ratio[s]));
        if (kv.max_ratio_difference > o.ratio_tolerance)
          kv.failures.push_back("keyframe " + std::to_string(k) + ": a segment's bright ratio differs by " +
                                std::to_string(kv.max_ratio_difference) + " from the bake's");
      }
    }

    // Golden image of the anaglyph.
    if (!o.golden_dir.empty()) {
      Result<RenderedEye> la = render(Eye::kLeft, f.light, lined);
      Result<RenderedEye> ra = render(Eye::kRight, f.light, lined);
      if (!la.ok()) return la.status();
      if (!ra.ok()) return ra.status();
      const Image8 ana = ComposeAnaglyph(la->image, ra->image);
      const std::filesystem::path gp =
          o.golden_dir / (o.golden_name + "_k" + std::to_string(k) + ".png");
      if (o.update_golden) {
        if (Status s = WritePng(gp, ana); !s.ok()) return s;
        out.written.push_back(gp.string());
      } else {
        Result<Image8> gold = ReadPng(gp);
        if (!gold.ok())
          return InvalidInput(gp.string() + ": golden image missing or unreadable (create it with "
                              "--update-golden): " + gold.status().message());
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
          kv.failures.push_back("keyframe " + std::to_string(k) + ": " +
                                std::to_string(100 * kv.golden_bad_fraction) +
                                "% of the pixels differ from " + gp.string());
      }
    }

    nlohmann::ordered_json j;
    j["time"] = kv.time;
    j["center"] = {{"baked", MetricsJson(kv.center_baked)}, {"initial", MetricsJson(kv.center_initial)}};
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
                    {"baked_lines", mj(kv.matcher_lines)}};
    j["lines"] = {{"pixels_left", kv.line_pixels_left}, {"pixels_right", kv.line_pixels_right},
                  {"match_left", kv.line_match_left}, {"match_right", kv.line_match_right}};
    j["segments"] = kv.segments;
    j["ratios_compared"] = kv.ratios_compared;
    j["max_ratio_difference"] = kv.max_ratio_difference;
    if (!o.golden_dir.empty()) j["golden_bad_fraction"] = kv.golden_bad_fraction;
    j["failures"] = kv.failures;
    out.report["keyframes"].push_back(j);
    if (!kv.failures.empty()) out.passed = false;
    out.keyframes.push_back(std::move(kv));
  }
  out.report["passed"] = out.passed;
  return out;
}

}  // namespace st
