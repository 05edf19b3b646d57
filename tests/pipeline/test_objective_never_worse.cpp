// The depth objective's acceptance rule (issue 23, light/optimize_light_depth.h) end to end:
// `bake` (default objective, depth) on shared meshes, then an INDEPENDENT re-measurement of the
// baked file against the start — the initial light with its own offsets, or without them where
// the rule found the offsets to make the matcher worse (session 8; the bake's report names it):
//  - the start's offsets computed here (ComputeOffsets on a G-buffer of the BAKED mesh, with
//    the file's analysis record), not taken from the bake;
//  - every image rendered by the GL reference renderer (lib/render ToonRenderer, the shaders a
//    runtime uses), not by the toon evaluator the objective measures with;
//  - the harmonic model solved here on those renders (ComputeHarmonicDepth), the stereo matcher
//    run here on the left/right renders (MatchStereo), at the bake's size;
//  - the matcher also with lines (issue 23): both shadings with the FILE's lines drawn by the
//    GL line pass (the start's own lines are not in the file; the rule tests each shading
//    with its own, which differ only where the depth-adaptive threshold differs), so the
//    shading the objective chose must not lose depth where lines are drawn either.
// Raw values only: nothing the code took an argmin of is asserted. The verdict is pooled over
// five render sizes around the bake's (none of them a grid the bake measured).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "bake/read_baked.h"
#include "depth/depth_error.h"
#include "depth/harmonic_depth.h"
#include "depth/stereo_matcher.h"
#include "light/optimize_light_depth.h"
#include "render/frame_state.h"
#include "render/reanalyze_keyframe.h"
#include "render/toon_renderer.h"
#include "render/verify_baked.h"
#include "shading/compute_offsets.h"
#include "support/test_util.h"
#include "toon/toon_evaluator.h"

namespace st {
namespace {

namespace fs = std::filesystem;

struct Models {
  double harmonic = 0, nearest = 0, matcher = 0, matcher_lines = 0;
};

// Both depth models of one shading (a frame with its light and offsets) at size × size, on
// GL renders: harmonic and nearest-feature MSE of the center eye, the matcher on the eyes.
Models Measure(ToonRenderer& renderer, const FrameState& f, const StereoRig& rig, int size,
               bool with_lines = false) {
  RenderOptions ro;
  ro.width = ro.height = size;
  ro.lines = false;
  ro.offsets = true;
  Models m;
  Result<RenderedEye> c = renderer.Render(f, rig.View(Eye::kCenter, 1.0), f.light, ro);
  EXPECT_TRUE(c.ok()) << c.status().message();
  const std::vector<std::uint8_t> feat = FindFeaturePixels(c->image, c->object);
  const DepthErrorField nearest = ComputeDepthError(size, size, c->depth, c->object, feat);
  m.nearest = nearest.normalized_mse;
  m.harmonic = ComputeHarmonicDepth(size, size, c->depth, c->object, feat, nearest).normalized_mse;
  Result<RenderedEye> l = renderer.Render(f, rig.View(Eye::kLeft, 1.0), f.light, ro);
  Result<RenderedEye> r = renderer.Render(f, rig.View(Eye::kRight, 1.0), f.light, ro);
  EXPECT_TRUE(l.ok() && r.ok());
  m.matcher = MatchStereo({&l->image, &r->image, l->depth, r->depth}, rig).rmse_px;
  if (!with_lines) return m;
  ro.lines = true;  // the file's lines, the product's line style
  Result<RenderedEye> ll = renderer.Render(f, rig.View(Eye::kLeft, 1.0), f.light, ro);
  Result<RenderedEye> rl = renderer.Render(f, rig.View(Eye::kRight, 1.0), f.light, ro);
  EXPECT_TRUE(ll.ok() && rl.ok());
  m.matcher_lines = MatchStereo({&ll->image, &rl->image, ll->depth, rl->depth}, rig).rmse_px;
  return m;
}

// A keyframe of the baked file re-analysed here: the baked mesh, its center-eye G-buffer at the
// analysis size, the segmentation from the file's analysis record, a toon evaluator with the
// toon params the bake was run with (defaults: aggressiveness a₀ = 0.5).
struct Reanalysis {
  Mesh mesh;
  EyeView eye;
  GBuffer g;
  Segmentation seg;
  std::unique_ptr<ToonEvaluator> ev;
  Reanalysis(const BakedAsset& asset, std::size_t k, const StereoRig& rig) {
    Result<KeyframeReanalysis> r = ReanalyzeBakedKeyframe(asset, k, rig);
    EXPECT_TRUE(r.ok()) << r.status().message();
    if (!r.ok()) return;
    mesh = std::move(r->mesh);
    eye = r->eye;
    g = std::move(r->g);
    seg = std::move(r->seg);
    ToonParams toon = r->toon;
    toon.aggressiveness = kDefaultAggressiveness;
    ev = std::make_unique<ToonEvaluator>(mesh, g, seg, toon);
  }
  static constexpr double kDefaultAggressiveness = 0.5;  // bake's --aggressiveness default
  // The initial light's own offsets (solved for a₀).
  std::vector<float> StartOffsets(const Eigen::Vector3d& light) const {
    const OffsetResult off = ComputeOffsets(mesh, *ev, eye, light);
    return std::vector<float>(off.offset.begin(), off.offset.end());
  }
  double InRange(const Eigen::Vector3d& light, const std::vector<float>& offsets, double a) const {
    const std::vector<double> o(offsets.begin(), offsets.end());
    return ev->InRange(ev->Ratios(light, o, a).ratio);
  }
};

// exp(mean log(b / s)) − 1 over the sizes, and the standard error of that mean (the spread of
// the per-size log ratios / √n): the pooled verdict of light/optimize_light_depth.h, measured
// here on GL renders at sizes the bake never looked at.
struct Pooled {
  double change = 0, standard_error = 0;
};
Pooled PooledChange(const std::vector<double>& b, const std::vector<double>& s) {
  std::vector<double> lr;
  for (std::size_t i = 0; i < b.size(); ++i)
    if (b[i] > 0 && s[i] > 0) lr.push_back(std::log(b[i] / s[i]));
  Pooled p;
  if (lr.size() < 2) return p;
  double mean = 0, var = 0;
  for (double v : lr) mean += v / lr.size();
  for (double v : lr) var += (v - mean) * (v - mean) / (lr.size() - 1);
  p.change = std::expm1(mean);
  p.standard_error = std::sqrt(var / lr.size());
  return p;
}

// The bound: the rule's tolerance (3 %, optimize_light_depth.h) plus two standard errors of
// this test's own pooled measurement (a one-sided test at ≈ 95 % with 4 degrees of freedom
// needs 2.1; the rule itself pooled other grids).
bool NoWorse(const Pooled& p) {
  return p.change <= 0.03 + 2.0 * p.standard_error;
}

TEST(ObjectiveNeverWorse, BakedShadingNoWorseThanTheStartOnIndependentMeasurements) {
  const fs::path dir = test::MakeTempDir("never_worse");
  // STEREOTOON_NEVER_WORSE_SIZE=N (study use, docs/depth.md "Other sizes"): bake at N² and
  // measure at N × {7/8, 15/16, 1, 17/16, 9/8}; CI runs the default 256².
  const char* env_size = std::getenv("STEREOTOON_NEVER_WORSE_SIZE");
  const int bake_size = env_size != nullptr ? std::max(64, std::atoi(env_size)) : 256;
  // Five sizes around the bake's: one grid's verdict on two close shadings is mostly noise
  // (σ ≈ 6 % per grid, docs/depth.md "Noise of a verdict"), so the test pools them as the rule
  // does; none of them is a grid the bake measured (256² renders by GL, not the evaluator).
  std::vector<int> sizes;
  for (const int sixteenths : {14, 15, 16, 17, 18}) sizes.push_back(bake_size * sixteenths / 16);
  int moved = 0;  // keyframes whose baked light or aggressiveness is not the start's
  for (const char* name : {"spot.obj", "knot1.obj", "fandisk.obj"}) {
    ST_REQUIRE_SHARED_MESH(name);
    const fs::path glb = dir / (std::string(name) + ".glb");
    const fs::path report = dir / (std::string(name) + ".json");
    const test::CliResult r =
        test::RunCli({"bake", test::SharedMeshPath(name).string(), "-o", glb.string(), "--size",
                      std::to_string(bake_size) + "x" + std::to_string(bake_size), "--report",
                      report.string(), "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream report_in(report);
    const nlohmann::json report_keyframes =
        nlohmann::json::parse(report_in)["inputs"][0]["keyframes"];
    Result<BakedAsset> asset = ReadBakedFile(glb);
    ASSERT_TRUE(asset.ok()) << asset.status().message();
    ASSERT_EQ(asset->keyframes[0].objective, "depth");
    Result<std::unique_ptr<ToonRenderer>> renderer = ToonRenderer::Create(*asset);
    ASSERT_TRUE(renderer.ok()) << renderer.status().message();
    for (std::size_t k = 0; k < asset->keyframes.size(); ++k) {
      const BakedKeyframe& bk = asset->keyframes[k];
      const FrameState baked = FrameAtKeyframe(*asset, k);
      const StereoRig rig = FrameRig(baked, AssetBounds(*asset));
      const Reanalysis re(*asset, k, rig);
      auto with_own_offsets = [&](const Eigen::Vector3d& light) {
        FrameState f = baked;
        f.light = light;
        f.shading_offset = re.StartOffsets(light);
        f.aggressiveness = Reanalysis::kDefaultAggressiveness;
        return f;
      };
      const FrameState with_offsets = with_own_offsets(bk.light_initial);
      // The start light WITHOUT offsets: on fandisk it leaves the part almost uniformly bright
      // (docs/depth.md), clearly worse on the harmonic model and the matcher without lines;
      // the same criterion must say so there (the test can fail).
      FrameState plain = with_offsets;
      plain.aggressiveness = 0;
      // The rule's start (its report): the initial light with its offsets, or without them
      // where the offsets made the matcher worse (optimize_light_depth.h); the bake is held to
      // that start, re-measured here.
      const bool plain_start =
          report_keyframes[k]["objective_acceptance"]["start"]["name"] == "initial_a0";
      const double a_start = plain_start ? 0.0 : Reanalysis::kDefaultAggressiveness;
      // The keyframe's aggressiveness (the objective's choice) keeps the in-range share of the
      // offsets at the a₀ they were solved for, re-measured here; from the start without
      // offsets, the bake keeps at least that start's in-range share (the target:
      // unchanged or better than front light).
      if (!plain_start) {
        EXPECT_GE(re.InRange(bk.light, bk.shading_offset, bk.aggressiveness),
                  re.InRange(bk.light, bk.shading_offset, Reanalysis::kDefaultAggressiveness))
            << name << " k" << k << " a " << bk.aggressiveness;
      } else {
        EXPECT_GE(re.InRange(bk.light, bk.shading_offset, bk.aggressiveness),
                  re.InRange(bk.light_initial, bk.shading_offset, 0.0))
            << name << " k" << k << " from the start without offsets, a " << bk.aggressiveness;
      }
      // b = the bake, w = the initial light with its own offsets, q = without offsets; the
      // start is w or q (above).
      std::vector<double> bh, sh, rh, bm, sm, rm, bn, sn, bl, sl, wh, wm, wl, ql;
      for (const int size : sizes) {
        const Models b = Measure(**renderer, baked, rig, size, true);
        const Models w = Measure(**renderer, with_offsets, rig, size, true);
        const Models q = Measure(**renderer, plain, rig, size, true);
        const Models& s = plain_start ? q : w;
        std::printf(
            "%s k%zu %d²: harmonic %.6f / start %.6f / with offsets %.6f / plain %.6f, "
            "matcher %.4f / %.4f / %.4f / %.4f px, nearest %.6f / %.6f\n",
            name, k, size, b.harmonic, s.harmonic, w.harmonic, q.harmonic, b.matcher, s.matcher,
            w.matcher, q.matcher, b.nearest, s.nearest);
        bh.push_back(b.harmonic), sh.push_back(s.harmonic), rh.push_back(q.harmonic);
        bm.push_back(b.matcher), sm.push_back(s.matcher), rm.push_back(q.matcher);
        bn.push_back(b.nearest), sn.push_back(s.nearest);
        bl.push_back(b.matcher_lines), sl.push_back(s.matcher_lines);
        wh.push_back(w.harmonic), wm.push_back(w.matcher), wl.push_back(w.matcher_lines);
        ql.push_back(q.matcher_lines);
        std::printf(
            "%s k%zu %d²: matcher with the file's lines %.4f / start %.4f / with offsets "
            "%.4f / plain %.4f px\n",
            name, k, size, b.matcher_lines, s.matcher_lines, w.matcher_lines, q.matcher_lines);
      }
      const Pooled h = PooledChange(bh, sh), m = PooledChange(bm, sm);
      const Pooled hr = PooledChange(rh, wh), mr = PooledChange(rm, wm);
      const Pooled nn = PooledChange(bn, sn);
      std::printf(
          "%s k%zu start %s; the initial light's offsets against none, matcher with "
          "lines %+.1f%%\n",
          name, k, plain_start ? "without offsets" : "with offsets",
          100 * PooledChange(wl, ql).change);
      // The objective kept the start (light and aggressiveness): the bake IS the start, and
      // the comparison below would measure only how reproducible the start's offsets are from
      // the file (fandisk: the refinement's decisions on 22 tiny segments flip at sub-quantum
      // changes; lib/shading's part of issue 23), not the objective. Printed, not asserted.
      const bool kept = bk.light == bk.light_initial && bk.aggressiveness == a_start;
      moved += kept ? 0 : 1;
      const Pooled ml = PooledChange(bl, sl);
      std::printf("%s k%zu matcher with lines pooled %+.1f%% (se %.1f%%)\n", name, k,
                  100 * ml.change, 100 * ml.standard_error);
      if (!kept) {
        EXPECT_TRUE(NoWorse(ml)) << name << " k" << k << " matcher with lines " << ml.change
                                 << " se " << ml.standard_error;
      }
      std::printf("%s k%zu nearest-feature pooled %+.1f%% (se %.1f%%)\n", name, k, 100 * nn.change,
                  100 * nn.standard_error);
      // The nearest-feature model (the third; the rule tests it too). Not asserted on fandisk:
      // there the start's offsets are not reproducible from the baked file (22 tiny segments
      // whose refinement decisions flip at sub-quantum input changes; the same light's offsets
      // measure 0.000473 in the bake and 0.000244 here at 512², harmonic), and the nearest
      // model, made of the nearest feature's depth, swings most with them (docs/depth.md
      // "Other sizes, and the fandisk case").
      if (std::string(name) != "fandisk.obj" && !kept) {
        EXPECT_TRUE(NoWorse(nn)) << name << " k" << k << " nearest " << nn.change << " se "
                                 << nn.standard_error;
      }
      std::printf(
          "%s k%zu pooled over %zu sizes: harmonic %+.1f%% (se %.1f%%), matcher %+.1f%% "
          "(se %.1f%%); start without offsets harmonic %+.1f%%, matcher %+.1f%%\n",
          name, k, sizes.size(), 100 * h.change, 100 * h.standard_error, 100 * m.change,
          100 * m.standard_error, 100 * hr.change, 100 * mr.change);
      if (kept) {
        std::printf("%s k%zu kept the start light: offsets reproducibility only, not asserted\n",
                    name, k);
      } else {
        EXPECT_TRUE(NoWorse(h)) << name << " k" << k << " harmonic " << h.change << " se "
                                << h.standard_error;
        EXPECT_TRUE(NoWorse(m)) << name << " k" << k << " matcher " << m.change << " se "
                                << m.standard_error;
      }
      if (std::string(name) == "fandisk.obj") {
        EXPECT_FALSE(NoWorse(hr)) << "start without offsets, harmonic " << hr.change;
        EXPECT_FALSE(NoWorse(mr)) << "start without offsets, matcher " << mr.change;
      }
    }
  }
  // The test must test the objective somewhere: at least one keyframe left the start.
  EXPECT_GE(moved, 1);
  fs::remove_all(dir);
}

// verify's bound (issue 23, session 10; optimize_light_depth.h "verify's bound"): the default
// bake of Spot at 192² — its start used to fail verify on the left and right eyes, which no
// stage measured — passes `verify` at the bake's size; verify's own GL renders of the center
// eye keep the bound, and the bake's chosen candidate reports its change against front within
// the acceptance's tolerance, which is inside verify's.
TEST(ObjectiveNeverWorse, VerifysHarmonicBoundHoldsAtTheBakesSize) {
  ST_REQUIRE_SHARED_MESH("spot.obj");
  const fs::path dir = test::MakeTempDir("verify_bound");
  const fs::path glb = dir / "spot.glb", report = dir / "spot.json", vr = dir / "verify.json";
  const test::CliResult b =
      test::RunCli({"bake", test::SharedMeshPath("spot.obj").string(), "-o", glb.string(), "--size",
                    "192x192", "--report", report.string(), "-q"});
  ASSERT_EQ(b.code, 0) << b.err;
  const test::CliResult v =
      test::RunCli({"verify", glb.string(), "--size", "192x192", "--report", vr.string()});
  EXPECT_EQ(v.code, 0) << v.err;
  const nlohmann::json vk = nlohmann::json::parse(test::ReadAll(vr))["keyframes"][0];
  const double tolerance = VerifyOptions{}.mse_tolerance;
  EXPECT_LE(vk["center"]["baked"]["depth_mse_harmonic"].get<double>(),
            vk["center"]["initial"]["depth_mse_harmonic"].get<double>() * (1 + tolerance));
  for (const char* eye : {"left", "right"})  // reported, not gated
    EXPECT_GT(vk[eye]["baked"]["depth_mse_harmonic"].get<double>(), 0) << eye;
  const nlohmann::json k =
      nlohmann::json::parse(test::ReadAll(report))["inputs"][0]["keyframes"][0];
  const double own = DepthObjectiveOptions{}.front_harmonic_tolerance;
  EXPECT_LT(own, tolerance);
  EXPECT_EQ(k["objective_acceptance"]["front_harmonic_tolerance"].get<double>(), own);
  const nlohmann::json& chosen = k["objective_acceptance"]["chosen"];
  ASSERT_TRUE(chosen.contains("front_harmonic_change")) << chosen.dump();
  EXPECT_LE(chosen["front_harmonic_change"].get<double>(), own);
  fs::remove_all(dir);
}

// A torus of major radius 1 whose tube radius 0.35 is bumped by 15 % × sin 3u × cos 2v
// (96 × 48 quads, 9,216 triangles; none of the shared meshes). Its front light's offsets put
// every segment in range and make the full-size images read worse in depth than the same
// light without them (384²: matcher 0.402 → 0.465 px, harmonic +12 %), while the acceptance's
// pooled grids, four of them at half size, let them pass (optimize_light_depth.h "The front
// light bounds the choice"). Written by scripts/study_meshes.py, the one writer the held-out
// study (scripts/heldout-study.py) uses too.
void WriteBumpedTorus(const fs::path& path) {
  const std::string command = "python3 '" + std::string(STEREOTOON_SOURCE_DIR) +
                              "/scripts/study_meshes.py' torus '" + path.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  ASSERT_TRUE(fs::is_regular_file(path)) << path;
}

// The front light bounds the bake (issue 23's targets: never worse than the front light):
// the default bake of the bumped torus against the front light WITHOUT offsets, both
// re-measured here on GL renders at five sizes around the bake's (harmonic, matcher without
// and with the file's lines), pooled as above; and the same bake with the bound off
// (`--objective-front-bound off`, session 9's rule), which must fail the same test: the
// offsets it keeps make the torus read worse than no offsets.
TEST(ObjectiveNeverWorse, FrontLightBoundsTheBakeOnABumpedTorus) {
  const fs::path dir = test::MakeTempDir("front_bound");
  const fs::path mesh = dir / "torus.obj";
  ASSERT_NO_FATAL_FAILURE(WriteBumpedTorus(mesh));
  constexpr int kBakeSize = 384;
  std::vector<int> sizes;
  for (const int sixteenths : {14, 15, 16, 17, 18}) sizes.push_back(kBakeSize * sixteenths / 16);
  for (const char* bound : {"on", "off"}) {
    const fs::path glb = dir / (std::string("torus_") + bound + ".glb");
    const fs::path report = dir / (std::string("torus_") + bound + ".json");
    const test::CliResult r =
        test::RunCli({"bake", mesh.string(), "-o", glb.string(), "--size",
                      std::to_string(kBakeSize) + "x" + std::to_string(kBakeSize), "--report",
                      report.string(), "--objective-front-bound", bound, "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream report_in(report);
    const nlohmann::json k0 = nlohmann::json::parse(report_in)["inputs"][0]["keyframes"][0];
    Result<BakedAsset> asset = ReadBakedFile(glb);
    ASSERT_TRUE(asset.ok()) << asset.status().message();
    Result<std::unique_ptr<ToonRenderer>> renderer = ToonRenderer::Create(*asset);
    ASSERT_TRUE(renderer.ok()) << renderer.status().message();
    const FrameState baked = FrameAtKeyframe(*asset, 0);
    const StereoRig rig = FrameRig(baked, AssetBounds(*asset));
    FrameState front = baked;  // the initial light without offsets
    front.light = asset->keyframes[0].light_initial;
    front.aggressiveness = 0;
    std::vector<double> bh, fh, bm, fm, bl, fl;
    for (const int size : sizes) {
      const Models b = Measure(**renderer, baked, rig, size, true);
      const Models f = Measure(**renderer, front, rig, size, true);
      std::printf(
          "bound %s %d²: harmonic %.6f / front %.6f, matcher %.4f / %.4f px, with lines "
          "%.4f / %.4f px\n",
          bound, size, b.harmonic, f.harmonic, b.matcher, f.matcher, b.matcher_lines,
          f.matcher_lines);
      bh.push_back(b.harmonic), fh.push_back(f.harmonic), bm.push_back(b.matcher);
      fm.push_back(f.matcher), bl.push_back(b.matcher_lines), fl.push_back(f.matcher_lines);
    }
    const Pooled h = PooledChange(bh, fh), m = PooledChange(bm, fm), ml = PooledChange(bl, fl);
    std::printf(
        "bound %s: chosen %s; against the front light harmonic %+.1f%% (se %.1f%%), "
        "matcher %+.1f%% (se %.1f%%), with lines %+.1f%% (se %.1f%%)\n",
        bound, k0["objective_chosen"].get<std::string>().c_str(), 100 * h.change,
        100 * h.standard_error, 100 * m.change, 100 * m.standard_error, 100 * ml.change,
        100 * ml.standard_error);
    if (std::string(bound) == "on") {
      EXPECT_TRUE(NoWorse(h)) << "harmonic " << h.change << " se " << h.standard_error;
      EXPECT_TRUE(NoWorse(m)) << "matcher " << m.change << " se " << m.standard_error;
      EXPECT_TRUE(NoWorse(ml)) << "matcher with lines " << ml.change << " se " << ml.standard_error;
      EXPECT_EQ(k0["objective_acceptance"]["front_bound"]["verdict"].get<std::string>().rfind(
                    "rejected", 0),
                0u)
          << k0["objective_acceptance"]["front_bound"].dump();
    } else {
      EXPECT_FALSE(NoWorse(h) && NoWorse(m))
          << "without the bound the torus keeps offsets that read worse than none: harmonic "
          << h.change << ", matcher " << m.change;
      EXPECT_FALSE(k0["objective_acceptance"].contains("front_bound"));
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
