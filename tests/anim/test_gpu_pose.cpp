// Issue 22, GPU posing in the reference renderer (docs/animation.md "GPU posing"): the
// renderer posed on the GPU (gltf/scene_skinning.h → ToonRenderer::SetPose, shaders/skin.vert)
// draws what the CPU reference pose (gltf/pose_gltf_scene.h, anim::PoseVertices, through
// PoseBake) draws: the same toon image on >= 99.9% of the object pixels, the rest on edges;
// the same posed bounds; runtime ridges of the pose likewise. Assets: the generated skinned
// Spot (two joints, head nod), assimp-testmodels' AnimatedMorphCube (morph targets with
// animated weights, a node transform) and simple_skin (a skinned bend).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../bake/bake_test_util.h"
#include "../gltf/gltf_test_util.h"
#include "gltf/gltf_scene_mesh.h"
#include "gltf/pose_baked_file.h"
#include "gltf/read_gltf.h"
#include "gltf/scene_skinning.h"
#include "render/frame_state.h"
#include "render/toon_renderer.h"
#include "skinned_spot.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;
constexpr int kSize = 256;

struct Comparison {
  std::size_t object = 0;     // pixels either render covers
  std::size_t differ = 0;     // of those, with a different colour
  std::size_t off_edge = 0;   // of those, not next to a colour or coverage change in either
  std::size_t line_ref = 0, line_found = 0;  // line pixels of `a`, with one of `b` within 1 px
  double share() const { return object ? 1.0 - double(differ) / double(object) : 0.0; }
};

// Colours within 1/255 per channel: a constant colour × an interpolated (1, 1, 1) albedo
// rounds either way at x.5 (0.9 × 255 = 229.5) with the last bit of the barycentrics.
bool Near(const Image8& a, std::size_t i, const Image8& b, std::size_t j) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(int(a.pixels[i * 3 + c]) - int(b.pixels[j * 3 + c])) > 1) return false;
  return true;
}
bool SameColour(const Image8& img, std::size_t i, std::size_t j) { return Near(img, i, img, j); }

// A pixel is on an edge when a 4-neighbour differs from it in colour or coverage.
bool OnEdge(const RenderedEye& e, int x, int y) {
  const std::size_t i = static_cast<std::size_t>(y) * kSize + x;
  const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& o : d) {
    const int xx = x + o[0], yy = y + o[1];
    if (xx < 0 || yy < 0 || xx >= kSize || yy >= kSize) continue;
    const std::size_t j = static_cast<std::size_t>(yy) * kSize + xx;
    if (e.object[i] != e.object[j] || !SameColour(e.image, i, j)) return true;
  }
  return false;
}

Comparison Compare(const RenderedEye& a, const RenderedEye& b) {
  Comparison c;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * kSize + x;
      if (a.lines[i]) {
        ++c.line_ref;
        bool found = false;
        for (int dy = -1; dy <= 1 && !found; ++dy)
          for (int dx = -1; dx <= 1 && !found; ++dx) {
            const int xx = x + dx, yy = y + dy;
            found = xx >= 0 && yy >= 0 && xx < kSize && yy < kSize && b.lines[static_cast<std::size_t>(yy) * kSize + xx];
          }
        if (found) ++c.line_found;
      }
      if (!a.object[i] && !b.object[i]) continue;
      ++c.object;
      if (a.object[i] == b.object[i] && Near(a.image, i, b.image, i)) continue;
      ++c.differ;
      if (!OnEdge(a, x, y) && !OnEdge(b, x, y)) ++c.off_edge;
    }
  return c;
}

// The rest asset of a document (MakeAsset: curvature, synthetic offsets per vertex) seen from
// `eye_dir` (scaled by the radius, from the bounds center).
struct Fixture {
  std::shared_ptr<const GltfAsset> gltf;
  BakedAsset rest;
};

Fixture Load(const fs::path& path, const Eigen::Vector3d& eye_dir) {
  Fixture f;
  Result<GltfAsset> a = ReadGltfFile(path);
  EXPECT_TRUE(a.ok()) << a.status().message();
  if (!a.ok()) return f;
  Result<SceneMesh> s = BuildSceneMesh(*a);
  EXPECT_TRUE(s.ok()) << s.status().message();
  if (!s.ok()) return f;
  f.rest = test::MakeAsset(s->mesh, 1);
  BakedKeyframe& k = f.rest.keyframes[0];
  const Bounds b = ComputeBounds(s->mesh);
  k.camera.eye = b.center() + eye_dir.normalized() * 3.2 * b.radius();
  k.camera.target = b.center();
  k.camera.up = Eigen::Vector3d::UnitY();
  k.light = k.light_initial = k.camera.eye + Eigen::Vector3d(0.3, 1.0, 0.2) * b.radius();
  f.gltf = std::make_shared<const GltfAsset>(std::move(*a));
  return f;
}

struct Posed {
  RenderedEye eye;
  Bounds bounds;
};

RenderOptions Options(bool runtime_lines) {
  RenderOptions o;
  o.width = o.height = kSize;
  o.lines = runtime_lines;
  o.runtime_lines = runtime_lines;
  return o;
}

Posed Draw(ToonRenderer& r, const FrameState& f, const Bounds& bounds, bool runtime_lines) {
  const StereoRig rig = FrameRig(f, bounds);
  Result<RenderedEye> e = r.Render(f, rig.View(Eye::kLeft, 1.0), f.light, Options(runtime_lines));
  EXPECT_TRUE(e.ok()) << e.status().message();
  return {e.ok() ? std::move(*e) : RenderedEye{}, bounds};
}

// The CPU reference: PoseBake's posed asset in its own renderer.
Posed CpuPose(const Fixture& fx, int animation, double t, bool runtime_lines) {
  AnimatedBake bake;
  bake.asset = fx.rest;
  bake.gltf = fx.gltf;
  Result<BakedAsset> posed = PoseBake(bake, animation, t);
  EXPECT_TRUE(posed.ok()) << posed.status().message();
  Result<std::unique_ptr<ToonRenderer>> r = ToonRenderer::Create(*posed);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return Draw(**r, FrameAtKeyframe(fx.rest, 0), AssetBounds(*posed), runtime_lines);
}

struct GpuPoser {
  std::unique_ptr<ToonRenderer> renderer;
  GltfSceneSkinning skinning;
};

GpuPoser MakeGpu(const Fixture& fx) {
  GpuPoser g;
  Result<std::unique_ptr<ToonRenderer>> r = ToonRenderer::Create(fx.rest);
  EXPECT_TRUE(r.ok()) << r.status().message();
  g.renderer = std::move(*r);
  Result<GltfSceneSkinning> s = BuildSceneSkinning(*fx.gltf);
  EXPECT_TRUE(s.ok()) << s.status().message();
  g.skinning = std::move(*s);
  const Status st = g.renderer->EnableGpuPose(g.skinning.data);
  EXPECT_TRUE(st.ok()) << st.message();
  return g;
}

Posed GpuPose(GpuPoser& g, const Fixture& fx, int animation, double t, bool runtime_lines) {
  const anim::SkinningPose pose = SceneSkinningPose(*fx.gltf, g.skinning, animation, t);
  Result<Bounds> b = g.renderer->SetPose(&pose);
  EXPECT_TRUE(b.ok()) << b.status().message();
  return Draw(*g.renderer, FrameAtKeyframe(fx.rest, 0), b.ok() ? *b : Bounds{}, runtime_lines);
}

void ExpectSameBounds(const Bounds& a, const Bounds& b, const std::string& what) {
  const double tol = 1e-5 * std::max(1.0, (a.max - a.min).norm());
  EXPECT_LT((a.min - b.min).cwiseAbs().maxCoeff(), tol) << what;
  EXPECT_LT((a.max - b.max).cwiseAbs().maxCoeff(), tol) << what;
}

// GPU and CPU poses of `times`, against each other; the pose must move the image (the
// comparison can fail) — against the rest render at least `min_moved` of the pixels differ.
void CheckAsset(const std::string& name, const Fixture& fx, const std::vector<double>& times,
                double min_moved) {
  GpuPoser g = MakeGpu(fx);
  ASSERT_TRUE(g.renderer);
  const Posed rest = Draw(*g.renderer, FrameAtKeyframe(fx.rest, 0), AssetBounds(fx.rest), false);
  for (double t : times) {
    const Posed cpu = CpuPose(fx, 0, t, false);
    const Posed gpu = GpuPose(g, fx, 0, t, false);
    const Comparison c = Compare(cpu.eye, gpu.eye);

    const Comparison moved = Compare(rest.eye, gpu.eye);
    std::cout << name << " t=" << t << ": GPU = CPU on " << 100 * c.share() << "% of " << c.object
              << " object pixels (" << c.differ << " differ, " << c.off_edge
              << " off edges); GPU vs rest " << 100 * moved.share() << "%\n";
    EXPECT_GE(c.share(), 0.999) << name << " t=" << t;
    EXPECT_EQ(c.off_edge, 0u) << name << " t=" << t;
    EXPECT_LT(moved.share(), 1.0 - min_moved) << name << " t=" << t << ": the pose did not move the image";
    ExpectSameBounds(cpu.bounds, gpu.bounds, name);
  }
  // Back to the rest surface: the rest image again, exactly.
  Result<Bounds> b = g.renderer->SetPose(nullptr);
  ASSERT_TRUE(b.ok());
  const Posed again = Draw(*g.renderer, FrameAtKeyframe(fx.rest, 0), *b, false);
  EXPECT_EQ(again.eye.image.pixels, rest.eye.image.pixels) << name;
}

TEST(GpuPose, SkinnedSpotEqualsTheCpuPose) {
  const fs::path dir = test::MakeTempDir("gpu_pose_spot");
  ASSERT_FALSE(test::WriteSkinnedSpot(dir / "spot.glb", {.normals = true}).empty());
  const Fixture fx = Load(dir / "spot.glb", Eigen::Vector3d(1.0, 0.15, 0.2));
  ASSERT_TRUE(fx.gltf);
  CheckAsset("skinned Spot", fx, {0.25, 0.5, 0.8}, 0.005);
  fs::remove_all(dir);
}

TEST(GpuPose, AnimatedMorphCubeEqualsTheCpuPose) {
  const fs::path path = test::AssimpModel("glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf");
  if (path.empty()) GTEST_SKIP() << "assimp-testmodels not installed";
  const Fixture fx = Load(path, Eigen::Vector3d(1.0, 0.6, 0.8));
  ASSERT_TRUE(fx.gltf);
  CheckAsset("AnimatedMorphCube", fx, {0.4, 1.3, 2.9}, 0.005);
}

TEST(GpuPose, SimpleSkinEqualsTheCpuPose) {
  const fs::path path = test::AssimpModel("simple_skin/simple_skin.gltf");
  if (path.empty()) GTEST_SKIP() << "assimp-testmodels not installed";
  const Fixture fx = Load(path, Eigen::Vector3d(0.2, 0.3, 1.0));
  ASSERT_TRUE(fx.gltf);
  CheckAsset("simple_skin", fx, {1.5, 2.5, 4.2}, 0.005);
}

// Runtime ridges on the posed surface (the ridge pass reads the posed buffer too).
TEST(GpuPose, RuntimeRidgesOfThePoseEqualTheCpuPose) {
  const fs::path dir = test::MakeTempDir("gpu_pose_ridges");
  ASSERT_FALSE(test::WriteSkinnedSpot(dir / "spot.glb", {.normals = true}).empty());
  const Fixture fx = Load(dir / "spot.glb", Eigen::Vector3d(1.0, 0.15, 0.2));
  ASSERT_TRUE(fx.gltf);
  GpuPoser g = MakeGpu(fx);
  ASSERT_TRUE(g.renderer);
  const Posed cpu = CpuPose(fx, 0, 0.5, true);
  const Posed gpu = GpuPose(g, fx, 0, 0.5, true);
  const Comparison c = Compare(cpu.eye, gpu.eye), back = Compare(gpu.eye, cpu.eye);
  std::cout << "runtime ridges t=0.5: " << c.line_found << " of " << c.line_ref
            << " CPU line pixels have a GPU one within 1 px, " << back.line_found << " of "
            << back.line_ref << " back\n";
  ASSERT_GT(c.line_ref, 100u);
  EXPECT_GE(double(c.line_found) / c.line_ref, 0.99);
  EXPECT_GE(double(back.line_found) / back.line_ref, 0.99);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
