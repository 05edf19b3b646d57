// The reference renderer: off-axis disparity against the closed form, anaglyph channels,
// baked vs initial light, offsets, lines, determinism, CLI exit codes; FrameRenderer's modes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "bake/make_baked_asset.h"
#include "bake/write_baked.h"
#include "curvature/curvature.h"
#include "image/png_io.h"
#include "render/render_frame.h"
#include "render/toon_renderer.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

constexpr double kPi = 3.14159265358979323846;

BakedAsset SphereAsset(double radius, const Eigen::Vector3d& center, int levels = 3) {
  Mesh m = test::Icosphere(radius, levels);
  for (auto& p : m.positions) p += center;
  CurvatureField c = ComputeCurvature(m);
  BakedAsset a = BakedAssetFromMesh(m, c);
  BakedKeyframe k;
  k.camera.eye = {0, 0, 3};
  k.camera.target = {0, 0, 0};
  k.ipd = 0.2;
  k.convergence = 3.0;
  k.light_initial = {0, 0, 3};
  k.light = {2, 2, 2};
  a.keyframes = {k};
  return a;
}

// Mean x (pixels, left edge 0) of covered pixels.
double CenterX(const RenderedEye& r) {
  double sx = 0, n = 0;
  for (int y = 0; y < r.image.height; ++y)
    for (int x = 0; x < r.image.width; ++x)
      if (r.object[static_cast<std::size_t>(y) * r.image.width + x]) {
        sx += x + 0.5;
        n += 1;
      }
  return n > 0 ? sx / n : NAN;
}

TEST(ToonRenderer, DisparityMatchesTheOffAxisFormula) {
  // A small sphere at depth z in front of (or behind) the convergence plane at 3.
  for (double z : {1.8, 2.4, 3.0, 4.0, 6.0}) {
    BakedAsset a = SphereAsset(0.03, {0, 0, 3.0 - z});
    Result<std::unique_ptr<ToonRenderer>> r = ToonRenderer::Create(a);
    ASSERT_TRUE(r.ok()) << r.status().message();
    FrameState f = FrameAtKeyframe(a, 0);
    // Near/far from bounds that include the eye's distance range.
    Bounds b;
    b.min = {-1, -1, -4};
    b.max = {1, 1, 1.5};
    StereoRig rig = FrameRig(f, b);
    RenderOptions o;
    o.width = o.height = 512;
    o.lines = false;
    auto left = (*r)->Render(f, rig.View(Eye::kLeft, 1.0), f.light, o);
    auto right = (*r)->Render(f, rig.View(Eye::kRight, 1.0), f.light, o);
    ASSERT_TRUE(left.ok() && right.ok());
    const double measured = CenterX(*right) - CenterX(*left);
    const double expected =
        (o.height / 2.0) * rig.ipd * (1.0 / rig.convergence - 1.0 / z) / std::tan(20.0 * kPi / 180);
    EXPECT_NEAR(measured, expected, 0.35) << "depth " << z;
    if (z < 3.0) {
      EXPECT_LT(measured, -1.0);  // crossed in front of the screen
    }
    if (z > 3.0) {
      EXPECT_GT(measured, 1.0);  // uncrossed behind
    }
  }
}

TEST(ToonRenderer, AnaglyphTakesRedFromLeftCyanFromRight) {
  BakedAsset a = SphereAsset(1.0, {0, 0, 0});
  auto r = ToonRenderer::Create(a);
  ASSERT_TRUE(r.ok());
  FrameState f = FrameAtKeyframe(a, 0);
  StereoRig rig = FrameRig(f, AssetBounds(a));
  RenderOptions o;
  o.width = o.height = 256;
  auto left = (*r)->Render(f, rig.View(Eye::kLeft, 1.0), f.light, o);
  auto right = (*r)->Render(f, rig.View(Eye::kRight, 1.0), f.light, o);
  ASSERT_TRUE(left.ok() && right.ok());
  ASSERT_NE(left->image.pixels, right->image.pixels);
  Image8 ana = ComposeAnaglyph(left->image, right->image);
  for (std::size_t i = 0; i < 256u * 256u; ++i) {
    ASSERT_EQ(ana.pixels[3 * i], left->image.pixels[3 * i]);
    ASSERT_EQ(ana.pixels[3 * i + 1], right->image.pixels[3 * i + 1]);
    ASSERT_EQ(ana.pixels[3 * i + 2], right->image.pixels[3 * i + 2]);
  }
  Image8 sbs = ComposeSideBySide(left->image, right->image);
  EXPECT_EQ(sbs.width, 512);
  EXPECT_EQ(sbs.pixels[0], left->image.pixels[0]);
}

// FrameRenderer (render_frame.h): each mode, light choice and the depth output are the
// toon renderer's own eyes at the frame's rig, composed by the compositors.
TEST(FrameRenderer, ModesAndLightsAreTheRenderersEyesAtTheFramesRig) {
  AnimatedBake bake;
  bake.asset = SphereAsset(1.0, {0, 0, 0});
  const FrameState f = FrameAtKeyframe(bake.asset, 0);
  auto direct = ToonRenderer::Create(bake.asset);
  ASSERT_TRUE(direct.ok());
  const StereoRig rig = FrameRig(f, AssetBounds(bake.asset), 0.3, -1);
  RenderOptions o;
  o.width = 160;
  o.height = 128;
  auto eye = [&](Eye e, const Eigen::Vector3d& light) {
    Result<RenderedEye> r = (*direct)->Render(f, rig.View(e, 160.0 / 128.0), light, o);
    EXPECT_TRUE(r.ok());
    return std::move(*r);
  };
  const RenderedEye left = eye(Eye::kLeft, f.light), right = eye(Eye::kRight, f.light);
  auto frame = [&](FrameMode mode, FrameLight light,
                   const Eigen::Vector3d& fixed = Eigen::Vector3d::Zero()) {
    FrameSettings fs;
    fs.render = o;
    fs.mode = mode;
    fs.light = light;
    fs.fixed_light = fixed;
    fs.ipd = 0.3;
    auto fr = FrameRenderer::Create(bake, fs);
    EXPECT_TRUE(fr.ok());
    Result<RenderedFrame> out = (*fr)->Render(f);
    EXPECT_TRUE(out.ok());
    return std::move(*out);
  };
  const RenderedFrame ana = frame(FrameMode::kAnaglyph, FrameLight::kBaked);
  EXPECT_EQ(ana.image.pixels, ComposeAnaglyph(left.image, right.image).pixels);
  EXPECT_EQ(ana.depth, left.depth);
  EXPECT_EQ(frame(FrameMode::kSideBySide, FrameLight::kBaked).image.pixels,
            ComposeSideBySide(left.image, right.image).pixels);
  const RenderedFrame r = frame(FrameMode::kRight, FrameLight::kBaked);
  EXPECT_EQ(r.image.pixels, right.image.pixels);
  EXPECT_EQ(r.depth, right.depth);
  EXPECT_EQ(frame(FrameMode::kLeft, FrameLight::kInitial).image.pixels,
            eye(Eye::kLeft, f.light_initial).image.pixels);
  const Eigen::Vector3d fixed(-3, 1, 2);
  const RenderedFrame fl = frame(FrameMode::kLeft, FrameLight::kFixed, fixed);
  EXPECT_EQ(fl.image.pixels, eye(Eye::kLeft, fixed).image.pixels);
  EXPECT_NE(fl.image.pixels, left.image.pixels);  // the light choice reaches the image
}

TEST(FrameRenderer, SequenceTimesSpanTheKeyframesEvenly) {
  BakedAsset a = SphereAsset(1.0, {0, 0, 0}, 1);
  a.keyframes.push_back(a.keyframes[0]);
  a.keyframes[0].time = 0.2;
  a.keyframes[1].time = 1.0;
  const std::vector<double> t = SequenceTimes(a, 5);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t.front(), 0.2);
  EXPECT_DOUBLE_EQ(t[1], 0.4);
  EXPECT_DOUBLE_EQ(t.back(), 1.0);
  EXPECT_EQ(SequenceTimes(a, 1), std::vector<double>{0.2});
  EXPECT_TRUE(SequenceTimes(a, 0).empty());
}

std::size_t BrightPixels(const RenderedEye& r) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < r.object.size(); ++i)
    if (r.object[i] && r.image.pixels[3 * i] == 255) ++n;
  return n;
}

TEST(ToonRenderer, InitialLightAndOffsetsChangeTheImageWhereTheyShould) {
  BakedAsset a = SphereAsset(1.0, {0, 0, 0});
  // Offsets: −0.6 on the upper half (darker), 0 elsewhere.
  a.keyframes[0].shading_offset.resize(a.positions.size());
  for (std::size_t v = 0; v < a.positions.size(); ++v)
    a.keyframes[0].shading_offset[v] = a.positions[v].y() > 0 ? -0.6f : 0.f;
  a.keyframes[0].aggressiveness = 1.0;
  auto r = ToonRenderer::Create(a);
  ASSERT_TRUE(r.ok());
  FrameState f = FrameAtKeyframe(a, 0);
  StereoRig rig = FrameRig(f, AssetBounds(a));
  EyeView c = rig.View(Eye::kCenter, 1.0);
  RenderOptions o;
  o.width = o.height = 256;
  o.lines = false;
  RenderOptions no = o;
  no.offsets = false;
  auto front = (*r)->Render(f, c, f.light_initial, no);  // front light: nearly all bright
  auto baked = (*r)->Render(f, c, f.light, no);
  auto with_offsets = (*r)->Render(f, c, f.light, o);
  ASSERT_TRUE(front.ok() && baked.ok() && with_offsets.ok());
  const std::size_t cover = std::count(front->object.begin(), front->object.end(), 1);
  // Front light on a sphere: bright where the angle to the eye is under 60°, ~3/4 of the disc.
  EXPECT_GT(BrightPixels(*front), cover * 7 / 10);
  EXPECT_LT(BrightPixels(*baked), BrightPixels(*front));
  EXPECT_LT(BrightPixels(*with_offsets), BrightPixels(*baked));
  // Offsets only darken the upper half: the lower rows are identical.
  for (int y = 200; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * 256 + x;
      ASSERT_EQ(with_offsets->image.pixels[3 * i], baked->image.pixels[3 * i]) << x << "," << y;
    }
}

TEST(ToonRenderer, LinesAreDrawnInFrontOfTheirSurface) {
  BakedAsset a = SphereAsset(1.0, {0, 0, 0});
  // A circle on the sphere's front, at z = 0.8 (radius 0.6).
  std::vector<Eigen::Vector3f> circle;
  for (int i = 0; i <= 64; ++i) {
    const double t = 2 * kPi * i / 64;
    circle.emplace_back(static_cast<float>(0.6 * std::cos(t)), static_cast<float>(0.6 * std::sin(t)), 0.8f);
  }
  a.keyframes[0].strokes.Add(circle);
  auto r = ToonRenderer::Create(a);
  ASSERT_TRUE(r.ok());
  FrameState f = FrameAtKeyframe(a, 0);
  EyeView c = FrameRig(f, AssetBounds(a)).View(Eye::kCenter, 1.0);
  RenderOptions o;
  o.width = o.height = 256;
  auto img = (*r)->Render(f, c, f.light, o);
  ASSERT_TRUE(img.ok());
  const std::size_t line_px = std::count(img->lines.begin(), img->lines.end(), 1);
  // On screen: radius 0.6 · (128 / tan 20°) / 2.2 ≈ 96 px, circumference ≈ 603 px, width 2.
  EXPECT_GT(line_px, 900u);
  EXPECT_LT(line_px, 1500u);
  for (std::size_t i = 0; i < img->lines.size(); ++i) {
    if (img->lines[i]) {
      ASSERT_EQ(img->image.pixels[3 * i], 0);  // black
    }
  }
  o.lines = false;
  auto none = (*r)->Render(f, c, f.light, o);
  EXPECT_EQ(std::count(none->lines.begin(), none->lines.end(), 1), 0);
}

TEST(ToonRenderer, DeterministicAcrossRuns) {
  BakedAsset a = SphereAsset(1.0, {0, 0, 0});
  auto r = ToonRenderer::Create(a);
  ASSERT_TRUE(r.ok());
  FrameState f = FrameAtKeyframe(a, 0);
  EyeView c = FrameRig(f, AssetBounds(a)).View(Eye::kLeft, 1.0);
  RenderOptions o;
  auto x = (*r)->Render(f, c, f.light, o);
  auto y = (*r)->Render(f, c, f.light, o);
  ASSERT_TRUE(x.ok() && y.ok());
  EXPECT_EQ(x->image.pixels, y->image.pixels);
  EXPECT_EQ(x->depth, y->depth);
}

TEST(RenderCli, WritesPngAndDepthAndFailsCleanly) {
  auto dir = test::MakeTempDir("render");
  const std::string glb = (dir / "s.glb").string();
  BakedAsset a = SphereAsset(1.0, {0, 0, 0});
  Result<std::vector<std::uint8_t>> bytes = EncodeGlb(a);
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  std::ofstream(glb, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
  auto r = test::RunCli({"render", glb, "-o", (dir / "a.png").string(), "--size", "128x96",
                         "--depth-out", (dir / "d.pfm").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  Result<Image8> png = ReadPng(dir / "a.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png->width, 128);
  EXPECT_EQ(png->height, 96);
  // "Pf\n128 96\n-1\n"-style header, then 128·96 floats.
  EXPECT_GT(std::filesystem::file_size(dir / "d.pfm"), 128u * 96u * 4u);
  EXPECT_LT(std::filesystem::file_size(dir / "d.pfm"), 128u * 96u * 4u + 32u);
  r = test::RunCli({"render", glb, "-o", (dir / "b.png").string(), "--mode", "sbs", "--size", "64x64"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadPng(dir / "b.png")->width, 128);
  // Bad input, bad options, unwritable output.
  EXPECT_EQ(test::RunCli({"render", (dir / "nope.glb").string(), "-o", (dir / "c.png").string()}).code, 2);
  EXPECT_EQ(test::RunCli({"render", glb, "-o", (dir / "c.png").string(), "--mode", "3d"}).code, 1);
  EXPECT_EQ(test::RunCli({"render", glb, "-o", (dir / "c.png").string(), "--keyframe", "0", "--time", "1"}).code, 1);
  EXPECT_EQ(test::RunCli({"render", glb, "-o", (dir / "c.png").string(), "--keyframe", "3"}).code, 2);
  EXPECT_EQ(test::RunCli({"render", glb, "-o", "/nonexistent-dir/c.png"}).code, 4);
  EXPECT_FALSE(std::filesystem::exists(dir / "c.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace st
