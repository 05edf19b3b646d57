// Albedo in the toon rule (issue 21; lib/toon/surface_albedo.h): the sampling rule against
// hand-computed texels, the CPU toon image with albedo (ToonEvaluator + ComputeAlbedoImage,
// what the analysis measures) against the GL render (ToonRenderer with shaders/toon.frag, what
// users see) on the textured Spot, the texture visible in the render (a dark patch darker
// than its surroundings under the same tone), and texture edges as feature pixels of both
// perceived-depth models.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "gbuffer/render_gbuffer.h"
#include "gltf/gltf_albedo.h"
#include "gltf/gltf_scene_mesh.h"
#include "gltf/read_gltf.h"
#include "render/frame_state.h"
#include "render/toon_renderer.h"
#include "toon/albedo_image.h"
#include "toon/toon_evaluator.h"

namespace st {
namespace {

namespace fs = std::filesystem;

fs::path Textured(const std::string& name) {
  return fs::path(STEREOTOON_SOURCE_DIR) / "../shared/assets/textured" / name;
}

AlbedoTexture Checker2x2() {
  AlbedoTexture t;
  t.rgba = Image8(2, 2, 4);
  const std::uint8_t v[4] = {0, 255, 255, 0};  // (0,0) black, (1,0) white, (0,1) white, (1,1) black
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) t.rgba.pixels[4 * i + c] = c == 3 ? 255 : v[i];
  return t;
}

TEST(AlbedoRule, BilinearBetweenTexelCentresWithTheSamplersWrap) {
  AlbedoTexture t = Checker2x2();
  // Texel centres give the texels themselves; the middle of the image their mean.
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 0.25f, 0.25f).x(), 0.f);
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 0.75f, 0.25f).x(), 1.f);
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 0.25f, 0.75f).x(), 1.f);
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 0.5f, 0.25f).x(), 0.5f);
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 0.5f, 0.5f).x(), 0.5f);
  // u = 0 lies half-way between texel 0 and (wrapped) texel 1 with REPEAT...
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 0.f, 0.25f).x(), 0.5f);
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 1.25f, 0.25f).x(), 0.f);   // one period on
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, -0.75f, 0.25f).x(), 0.f);  // one period back
  // ... and on texel 0 alone with CLAMP_TO_EDGE, mirrored back with MIRRORED_REPEAT.
  t.wrap_s = TextureWrap::kClampToEdge;
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 0.f, 0.25f).x(), 0.f);
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, -7.f, 0.25f).x(), 0.f);
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 9.f, 0.25f).x(), 1.f);
  t.wrap_s = TextureWrap::kMirroredRepeat;
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 1.25f, 0.25f).x(), 1.f);  // mirrored: texel 1
  EXPECT_FLOAT_EQ(SampleAlbedoTexture(t, 2.25f, 0.25f).x(), 0.f);  // period 2
  EXPECT_EQ(ToonShown({0.5f, 1.f, 0.25f}, {0.5f, 0.5f, 1.f}), Eigen::Vector3f(0.25f, 0.5f, 0.25f));
}

TEST(AlbedoRule, TextureEdgesAreRowNeighboursOfDifferentLuma) {
  // One row: 0.2 0.2 0.9 0.9 0.85 | background
  const std::vector<float> rgb = {0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.9f, 0.9f, 0.9f,
                                  0.9f, 0.9f, 0.9f, 0.85f, 0.85f, 0.85f, 0.f, 0.f, 0.f};
  const std::vector<std::uint8_t> object = {1, 1, 1, 1, 1, 0};
  const std::vector<std::uint8_t> e = FindTextureEdges(6, 1, rgb, object, 0.1);
  EXPECT_EQ(e, (std::vector<std::uint8_t>{0, 1, 1, 0, 0, 0}));
}

// The textured Spot as both renderers see it: the analysed (welded) mesh with its albedo for
// the CPU, the scene as read (one vertex record per position and uv) for GL, with the
// analysed normals so both shade alike.
struct Spot {
  LoadedInput in;
  BakedAsset gl_asset;
  SurfaceAlbedo gl_albedo;
  Bounds bounds;
};

Spot LoadSpot() {
  Spot s;
  Result<LoadedInput> in = LoadInput(Textured("spot_textured.glb"));
  EXPECT_TRUE(in.ok()) << in.status().message();
  s.in = std::move(*in);
  Result<SceneMesh> scene = BuildSceneMesh(*s.in.gltf);
  EXPECT_TRUE(scene.ok());
  const Mesh& m = s.in.loaded.mesh;
  for (std::size_t v = 0; v < scene->mesh.vertex_count(); ++v) {
    s.gl_asset.positions.push_back(scene->mesh.positions[v].cast<float>());
    s.gl_asset.normals.push_back(
        m.normals[s.in.loaded.weld.representative[v]].normalized().cast<float>());
  }
  s.gl_asset.triangles = scene->mesh.triangles;
  Result<SurfaceAlbedo> a = BuildSceneAlbedo(*s.in.gltf, scene->ranges, scene->mesh.triangles);
  EXPECT_TRUE(a.ok()) << a.status().message();
  s.gl_albedo = std::move(*a);
  s.bounds = AssetBounds(s.gl_asset);
  return s;
}

struct View {
  const char* name;
  Eigen::Vector3d direction;  // eye = center + direction × 3 radii
  Eigen::Vector3d light;      // relative to center, × radius
};

TEST(AlbedoGl, CpuAlbedoToonImageEqualsTheGlRenderAndShowsTheTexture) {
  Spot spot = LoadSpot();
  ASSERT_TRUE(spot.in.albedo != nullptr);
  ASSERT_EQ(spot.in.albedo->textures.size(), 1u);
  ASSERT_EQ(spot.gl_albedo.triangle_count(), spot.gl_asset.triangles.size());
  const Mesh& mesh = spot.in.loaded.mesh;
  const Eigen::Vector3d c = spot.bounds.center();
  const double r = spot.bounds.radius();
  std::vector<Eigen::Vector3d> normals(mesh.normals.begin(), mesh.normals.end());
  for (auto& n : normals) n = n.normalized().cast<float>().cast<double>();
  const std::vector<double> k_smooth(mesh.vertex_count(), 0.0);
  Result<std::unique_ptr<ToonRenderer>> gl = ToonRenderer::Create(spot.gl_asset, &spot.gl_albedo);
  ASSERT_TRUE(gl.ok()) << gl.status().message();
  Result<std::unique_ptr<ToonRenderer>> plain = ToonRenderer::Create(spot.gl_asset);
  ASSERT_TRUE(plain.ok()) << plain.status().message();
  const int size = 384;
  const View views[] = {{"side", {1, 0.2, 0.1}, {2, 2, 1}},
                        {"front", {0.2, 0.3, 1}, {1, 2, 3}},
                        {"back left", {-1, 0.4, -0.6}, {-2, 1, -1}}};
  for (const View& v : views) {
    BakedKeyframe kf;
    kf.camera.eye = c + 3 * r * v.direction.normalized();
    kf.camera.target = c;
    spot.gl_asset.keyframes = {kf};
    const FrameState f = FrameAtKeyframe(spot.gl_asset, 0);
    const EyeView eye = FrameRig(f, spot.bounds).View(Eye::kCenter, 1.0);
    const Eigen::Vector3d light = c + r * v.light;
    RenderOptions ro;
    ro.width = ro.height = size;
    ro.lines = false;
    Result<RenderedEye> img = (*gl)->Render(f, eye, light, ro);
    ASSERT_TRUE(img.ok()) << img.status().message();
    Result<RenderedEye> flat = (*plain)->Render(f, eye, light, ro);
    ASSERT_TRUE(flat.ok());

    Result<GBuffer> g = RenderGBuffer(mesh, normals, k_smooth, eye, size, size);
    ASSERT_TRUE(g.ok()) << g.status().message();
    const AlbedoImage albedo = ComputeAlbedoImage(mesh, *g, *spot.in.albedo);
    Segmentation none;
    none.width = none.height = size;
    none.label.assign(g->pixel_count(), -1);
    ToonParams toon;
    const ToonEvaluator ev(mesh, *g, none, toon, &albedo);
    const ToonEvaluator ev_plain(mesh, *g, none, toon);
    const std::vector<std::uint8_t> shade = ev.Shade(light, {}, 0);
    const Image8 cpu = ev.ToonImage(shade);

    // CPU against GL.
    std::size_t object = 0, exact = 0, within1 = 0, coverage = 0;
    // The texture in the render: dark-patch pixels against light pixels, bright tone only.
    double dark_sum = 0, light_sum = 0, dark_flat = 0, light_flat = 0;
    std::size_t dark_n = 0, light_n = 0;
    for (std::size_t i = 0; i < g->pixel_count(); ++i) {
      const bool co = ev.object()[i] != 0, go = img->object[i] != 0;
      if (co != go) ++coverage;
      if (!co || !go) continue;
      ++object;
      int worst = 0;
      for (int ch = 0; ch < 3; ++ch)
        worst = std::max(worst, std::abs(int(cpu.pixels[3 * i + ch]) - int(img->image.pixels[3 * i + ch])));
      exact += worst == 0;
      within1 += worst <= 1;
      if (shade[i] != static_cast<std::uint8_t>(ToonShade::kBright)) continue;
      const float* a = &albedo.rgb[3 * i];
      const float luma = 0.2126f * a[0] + 0.7152f * a[1] + 0.0722f * a[2];
      const std::uint8_t* p = &img->image.pixels[3 * i];
      const std::uint8_t* q = &flat->image.pixels[3 * i];
      const double gl_luma = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      const double flat_luma = 0.2126 * q[0] + 0.7152 * q[1] + 0.0722 * q[2];
      if (luma < 0.3f) dark_sum += gl_luma, dark_flat += flat_luma, ++dark_n;
      if (luma > 0.85f) light_sum += gl_luma, light_flat += flat_luma, ++light_n;
    }
    std::printf("%-10s object %zu, exact %.5f, within 1/255 %.5f, coverage differences %zu; "
                "bright-tone pixels: dark patch %zu (GL mean %.1f, untextured %.1f), light %zu "
                "(GL mean %.1f, untextured %.1f)\n",
                v.name, object, double(exact) / object, double(within1) / object, coverage, dark_n,
                dark_n ? dark_sum / dark_n : 0.0, dark_n ? dark_flat / dark_n : 0.0, light_n,
                light_n ? light_sum / light_n : 0.0, light_n ? light_flat / light_n : 0.0);
    EXPECT_GT(object, 15000u) << v.name;
    EXPECT_EQ(coverage, 0u) << v.name;
    EXPECT_GE(double(within1) / object, 0.999) << v.name;
    // The patches (texels 0x40 and 0x6c on a 0xffeee5 ground) show in the render: darker
    // than the ground under the same tone, by about their texel ratio; untextured, the same.
    ASSERT_GT(dark_n, 200u) << v.name;
    ASSERT_GT(light_n, 1000u) << v.name;
    EXPECT_LT(dark_sum / dark_n, 0.5 * (light_sum / light_n)) << v.name;
    EXPECT_NEAR(dark_flat / dark_n, light_flat / light_n, 1.0) << v.name;

    // Texture edges: feature pixels of the toon image grow, and both depth metrics see them.
    const std::vector<std::uint8_t> feat = ev.FeatureMask(shade);
    const std::vector<std::uint8_t> feat_plain = ev_plain.FeatureMask(shade);
    std::size_t nf = 0, nf_plain = 0, missing = 0;
    for (std::size_t i = 0; i < feat.size(); ++i) {
      nf += feat[i], nf_plain += feat_plain[i];
      missing += feat_plain[i] && !feat[i];
    }
    const DepthMetrics d = ev.Depth(light, {}, 0), d_plain = ev_plain.Depth(light, {}, 0);
    std::printf("%-10s features %zu -> %zu; mse %.6f -> %.6f, harmonic %.6f -> %.6f\n", v.name,
                nf_plain, nf, d_plain.mse, d.mse, d_plain.mse_harmonic, d.mse_harmonic);
    EXPECT_EQ(missing, 0u) << v.name << ": a shading feature was lost";
    EXPECT_GT(nf, nf_plain + 100) << v.name;
    EXPECT_NEAR(d.feature_fraction, double(nf) / object, 1e-12) << v.name;
    EXPECT_LT(d.mse, d_plain.mse) << v.name << ": more anchors, less nearest-feature error";
    EXPECT_LT(d.mse_harmonic, d_plain.mse_harmonic) << v.name;
    // Ratios stay on shading alone.
    EXPECT_EQ(ev.Shade(light, {}, 0), ev_plain.Shade(light, {}, 0));
  }
}

}  // namespace
}  // namespace st
