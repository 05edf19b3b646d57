// The depth objective's acceptance rule (issue 23, light/optimize_light_depth.h) end to end:
// `bake` (default objective, depth) on shared meshes, then an INDEPENDENT re-measurement of the
// baked file against the start — the initial light with its own offsets:
//  - the start's offsets computed here (ComputeOffsets on a G-buffer of the BAKED mesh, with
//    the file's analysis record), not taken from the bake;
//  - every image rendered by the GL reference renderer (lib/render ToonRenderer, the shaders a
//    runtime uses), not by the toon evaluator the objective measures with;
//  - the harmonic model solved here on those renders (ComputeHarmonicDepth), the stereo matcher
//    run here on the left/right renders (MatchStereo), at the bake's size.
// Raw values only: nothing the code took an argmin of is asserted.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "bake/read_baked.h"
#include "depth/depth_error.h"
#include "depth/harmonic_depth.h"
#include "depth/stereo_matcher.h"
#include "render/reanalyze_keyframe.h"
#include "render/frame_state.h"
#include "render/toon_renderer.h"
#include "shading/compute_offsets.h"
#include "support/test_util.h"
#include "toon/toon_evaluator.h"

namespace st {
namespace {

namespace fs = std::filesystem;

struct Models {
  double harmonic = 0, nearest = 0, matcher = 0;
};

// Both depth models of one shading (a frame with its light and offsets) at size × size, on
// GL renders: harmonic and nearest-feature MSE of the center eye, the matcher on the eyes.
Models Measure(ToonRenderer& renderer, const FrameState& f, const StereoRig& rig, int size) {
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
  m.harmonic =
      ComputeHarmonicDepth(size, size, c->depth, c->object, feat, nearest).normalized_mse;
  Result<RenderedEye> l = renderer.Render(f, rig.View(Eye::kLeft, 1.0), f.light, ro);
  Result<RenderedEye> r = renderer.Render(f, rig.View(Eye::kRight, 1.0), f.light, ro);
  EXPECT_TRUE(l.ok() && r.ok());
  m.matcher = MatchStereo({&l->image, &r->image, l->depth, r->depth}, rig).rmse_px;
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

TEST(ObjectiveNeverWorse, BakedShadingNoWorseThanTheStartOnIndependentMeasurements) {
  const fs::path dir = test::MakeTempDir("never_worse");
  const int bake_size = 256;
  for (const char* name : {"spot.obj", "knot1.obj", "fandisk.obj"}) {
    ST_REQUIRE_SHARED_MESH(name);
    const fs::path glb = dir / (std::string(name) + ".glb");
    const test::CliResult r =
        test::RunCli({"bake", test::SharedMeshPath(name).string(), "-o", glb.string(), "--size",
                      std::to_string(bake_size) + "x" + std::to_string(bake_size), "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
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
      FrameState start = baked;
      start.light = bk.light_initial;
      start.shading_offset = re.StartOffsets(bk.light_initial);
      start.aggressiveness = Reanalysis::kDefaultAggressiveness;
      // The keyframe's aggressiveness (the objective's choice) keeps the in-range share of the
      // offsets at the a₀ they were solved for, re-measured here.
      EXPECT_GE(re.InRange(bk.light, bk.shading_offset, bk.aggressiveness),
                re.InRange(bk.light, bk.shading_offset, Reanalysis::kDefaultAggressiveness))
          << name << " k" << k << " a " << bk.aggressiveness;
      // At the bake's size. Other sizes are NOT claimed at this CI size (docs/depth.md
      // "Acceptance rule": knot1 and fandisk baked at 256² flip at 192² and 384²).
      for (const int size : {bake_size}) {
        const Models b = Measure(**renderer, baked, rig, size);
        const Models s = Measure(**renderer, start, rig, size);
        std::printf("%s k%zu %d²: harmonic %.6f vs start %.6f, matcher %.4f vs %.4f px, "
                    "nearest %.6f vs %.6f\n",
                    name, k, size, b.harmonic, s.harmonic, b.matcher, s.matcher, b.nearest,
                    s.nearest);
        // The rule keeps a move only with 1 % less harmonic error and 2 % less matcher RMSE
        // (at two sizes) than the start: independently, it must at least not be worse, up
        // to the two renderers' pixel differences and the change of size (3 % harmonic;
        // matcher 2 %, the bar, + 0.01 px).
        EXPECT_LE(b.harmonic, 1.03 * s.harmonic) << name << " k" << k << " at " << size;
        EXPECT_LE(b.matcher, 1.02 * s.matcher + 0.01) << name << " k" << k << " at " << size;
      }
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
