// The CPU toon image (lib/toon ToonEvaluator, what the optimizer, the report and `verify`
// measure) against the GL render (lib/render ToonRenderer with shaders/toon.frag, what users
// see): a dented sphere, several lights and offset fields, object pixels compared. At least
// 99.9% of the object pixels must be equal, and every differing pixel must lie on a triangle
// edge or on the bright/dark boundary (where float rounding of the interpolated inputs can
// put a pixel on the other side of the threshold).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bake/make_baked_asset.h"
#include "curvature/curvature.h"
#include "gbuffer/render_gbuffer.h"
#include "render/frame_state.h"
#include "render/toon_renderer.h"
#include "segment/segment_gbuffer.h"
#include "support/shapes.h"
#include "toon/toon_evaluator.h"

namespace st {
namespace {

struct Case {
  const char* name;
  Eigen::Vector3d light;
  int field;  // 0 none, 1 smooth, 2 rough (per-vertex hash)
  double aggressiveness;
};

std::vector<double> OffsetField(const Mesh& m, int field) {
  std::vector<double> o(m.vertex_count(), 0.0);
  for (std::size_t v = 0; v < o.size(); ++v) {
    const Eigen::Vector3d& p = m.positions[v];
    if (field == 1) o[v] = 0.4 * std::sin(3 * p.x() + 1) * std::cos(2 * p.y());
    if (field == 2) o[v] = 0.3 * (static_cast<double>((v * 2654435761u) % 1000) / 500.0 - 1.0);
    o[v] = static_cast<float>(o[v]);  // the GL renderer gets float offsets
  }
  return o;
}

TEST(ToonGl, CpuToonImageEqualsTheGlRender) {
  const Mesh source = test::DentedSphere(1.0, 5,
                                         {{Eigen::Vector3d(0.5, 0.45, 1), 0.42, 0.12},
                                          {Eigen::Vector3d(-0.6, -0.35, 1), 0.42, 0.12},
                                          {Eigen::Vector3d(0.75, -0.6, 0.6), 0.4, 0.12}});
  const CurvatureField curv = ComputeCurvature(source);
  BakedAsset asset = BakedAssetFromMesh(source, curv);
  // What both renderers draw: the asset's float positions and normals.
  Mesh mesh;
  mesh.triangles = asset.triangles;
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> k_smooth(asset.vertex_count(), 0.0);
  for (std::size_t v = 0; v < asset.vertex_count(); ++v) {
    mesh.positions.push_back(asset.positions[v].cast<double>());
    normals.push_back(asset.normals[v].cast<double>());
  }
  BakedKeyframe kf;
  kf.camera.eye = {0.3, 0.2, 3.2};
  kf.ipd = 0.06;
  kf.convergence = 3.2;
  asset.keyframes = {kf};
  const FrameState base = FrameAtKeyframe(asset, 0);
  const StereoRig rig = FrameRig(base, AssetBounds(asset));
  const int size = 384;
  const EyeView eye = rig.View(Eye::kCenter, 1.0);

  Result<std::unique_ptr<ToonRenderer>> gl = ToonRenderer::Create(asset);
  ASSERT_TRUE(gl.ok()) << gl.status().message();
  Result<GBuffer> g = RenderGBuffer(mesh, normals, k_smooth, eye, size, size);
  ASSERT_TRUE(g.ok()) << g.status().message();
  Segmentation none;
  none.width = none.height = size;
  none.label.assign(g->pixel_count(), -1);
  ToonParams toon;
  toon.threshold = kf.toon_threshold;
  toon.bright = kf.bright_color;
  toon.dark = kf.dark_color;
  const ToonEvaluator ev(mesh, *g, none, toon);

  const Case cases[] = {
      {"front", {0.3, 0.2, 3.2}, 0, 0.0},         {"side", {2.5, 0.5, 1.0}, 0, 0.0},
      {"above smooth", {-0.5, 2.8, 1.5}, 1, 0.5}, {"side smooth", {2.5, 0.5, 1.0}, 1, 1.0},
      {"low rough", {1.0, -2.0, 2.0}, 2, 0.5},    {"near rough", {0.4, 0.3, 1.6}, 2, 1.0}};
  for (const Case& c : cases) {
    const std::vector<double> offsets = OffsetField(mesh, c.field);
    FrameState f = base;
    f.aggressiveness = c.aggressiveness;
    f.shading_offset.assign(offsets.begin(), offsets.end());
    RenderOptions ro;
    ro.width = ro.height = size;
    ro.lines = false;
    ro.offsets = c.field != 0;
    Result<RenderedEye> r = (*gl)->Render(f, eye, c.light, ro);
    ASSERT_TRUE(r.ok()) << r.status().message();
    const std::vector<std::uint8_t> shade = ev.Shade(c.light, offsets, c.aggressiveness);
    const Image8 cpu = ev.ToonImage(shade);

    std::size_t object = 0, equal = 0, coverage = 0, unexplained = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * size + x;
        const bool cpu_obj = ev.object()[i] != 0, gl_obj = r->object[i] != 0;
        if (cpu_obj != gl_obj) ++coverage;
        if (!cpu_obj || !gl_obj) continue;
        ++object;
        if (std::equal(&cpu.pixels[3 * i], &cpu.pixels[3 * i] + 3, &r->image.pixels[3 * i])) {
          ++equal;
          continue;
        }
        // Where is the difference? A neighbour on another triangle (an edge) or of the other
        // CPU shade (the boundary of the bright region).
        bool explained = false;
        for (int dy = -1; dy <= 1 && !explained; ++dy)
          for (int dx = -1; dx <= 1 && !explained; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= size || yy >= size) continue;
            const std::size_t j = static_cast<std::size_t>(yy) * size + xx;
            explained = g->triangle[j] != g->triangle[i] || shade[j] != shade[i];
          }
        if (!explained) ++unexplained;
      }
    const double share = object ? static_cast<double>(equal) / object : 0.0;
    std::printf("%-13s object pixels %zu, equal %.5f, coverage differences %zu, unexplained %zu\n",
                c.name, object, share, coverage, unexplained);
    EXPECT_GT(object, 40000u) << c.name;
    EXPECT_EQ(coverage, 0u) << c.name << ": the two renderers cover different pixels";
    EXPECT_GE(share, 0.999) << c.name;
    EXPECT_EQ(unexplained, 0u) << c.name << ": differences away from edges and the boundary";
  }
}

}  // namespace
}  // namespace st
