// `--lines runtime` (GPU apparent ridges and contours, shaders/ridges.*) against the CPU path
// (lib/lines) and against the baked strokes; interpolated views; `--msaa`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "bake/make_baked_asset.h"
#include "bake/read_baked.h"
#include "bake/write_baked.h"
#include "curvature/curvature.h"
#include "image/png_io.h"
#include "lines/apparent_ridges.h"
#include "lines/contours.h"
#include "render/runtime_lines.h"
#include "render/toon_renderer.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

double Covered(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int w, int h,
               int radius) {
  return test::MaskCoveredWithin(a, b, w, h, radius);
}

std::size_t Count(const std::vector<std::uint8_t>& m) {
  return static_cast<std::size_t>(std::count(m.begin(), m.end(), 1));
}

// The CPU path on the asset's own (float) data for `frame`: apparent ridges with the frame's
// per-vertex threshold, and contours, as 2-point polylines.
struct CpuLines {
  BakedPolylines ridges, contours;
};
CpuLines CpuLinesFor(const BakedAsset& a, const FrameState& f) {
  const BakedGeometry g = BakedMeshAndCurvature(a);
  RidgeOptions ro;
  if (f.ridge_threshold.size() == a.vertex_count()) {
    // The frame's T is already threshold / fs²: feature size 1 keeps it as is.
    ro.feature_size = 1.0;
    ro.vertex_threshold.assign(f.ridge_threshold.begin(), f.ridge_threshold.end());
  }
  const ApparentRidges r = FindApparentRidges(g.mesh, g.curvature, f.camera.eye, ro);
  CpuLines out;
  for (const RidgeSegment& s : r.segments) out.ridges.Add({s.p0.cast<float>(), s.p1.cast<float>()});
  const ContourLines c = FindContours(g.mesh, BuildMeshEdges(g.mesh), f.camera.eye);
  for (const EdgeSegment& e : c.contours) out.contours.Add({a.positions[e.v0], a.positions[e.v1]});
  return out;
}

struct Overlap {
  double gpu_in_cpu = 0, cpu_in_gpu = 0;
  std::size_t gpu_px = 0, cpu_px = 0;
  std::size_t ridge_segments = 0;  // CPU ridge segments
};

// Renders `f` seen from its center eye twice: runtime lines, and the CPU lines drawn as
// baked strokes; the line-pixel overlap within 1 px.
Overlap CompareWithCpu(const BakedAsset& a, const FrameState& f, int size) {
  auto r = ToonRenderer::Create(a);
  EXPECT_TRUE(r.ok()) << r.status().message();
  if (!r.ok()) return {};
  const EyeView c = FrameRig(f, AssetBounds(a)).View(Eye::kCenter, 1.0);
  RenderOptions o;
  o.width = o.height = size;
  o.runtime_lines = true;
  auto gpu = (*r)->Render(f, c, f.light, o);
  const CpuLines cpu = CpuLinesFor(a, f);
  FrameState fc = f;
  fc.strokes = &cpu.ridges;
  fc.contours = &cpu.contours;
  o.runtime_lines = false;
  auto ref = (*r)->Render(fc, c, f.light, o);
  EXPECT_TRUE(gpu.ok() && ref.ok());
  if (!gpu.ok() || !ref.ok()) return {};
  if (const char* d = std::getenv("ST_DEBUG_DIR")) {
    static int n = 0;
    (void)WritePng(std::string(d) + "/gpu_" + std::to_string(n) + ".png", gpu->image);
    (void)WritePng(std::string(d) + "/cpu_" + std::to_string(n++) + ".png", ref->image);
  }
  Overlap ov;
  ov.ridge_segments = cpu.ridges.segment_count();
  ov.gpu_px = Count(gpu->lines);
  ov.cpu_px = Count(ref->lines);
  ov.gpu_in_cpu = Covered(gpu->lines, ref->lines, size, size, 1);
  ov.cpu_in_gpu = Covered(ref->lines, gpu->lines, size, size, 1);
  return ov;
}

BakedAsset ShapeAsset(const Mesh& m, const Eigen::Vector3d& eye) {
  const CurvatureField c = ComputeCurvature(m);
  BakedAsset a = BakedAssetFromMesh(m, c);
  BakedKeyframe k;
  k.camera.eye = eye;
  k.camera.target = {0, 0, 0};
  k.ipd = 0.1;
  k.convergence = eye.norm();
  k.light_initial = k.light = eye;
  a.keyframes = {k};
  return a;
}

TEST(RuntimeLines, AdjacencyIndicesNameTheOtherTriangleOrNone) {
  const Mesh sphere = test::Icosphere(1.0, 2);
  const std::vector<std::uint32_t> adj = TrianglesAdjacencyIndices(sphere.triangles);
  ASSERT_EQ(adj.size(), sphere.triangles.size() * 6);
  for (std::size_t f = 0; f < sphere.triangles.size(); ++f) {
    const Tri& t = sphere.triangles[f];
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(adj[6 * f + 2 * k], t[k]);
      // Closed mesh: the apex is never this triangle's own corner, and the triangle
      // (b, a, apex) exists with the same orientation.
      const std::uint32_t a = t[k], b = t[(k + 1) % 3], apex = adj[6 * f + 2 * k + 1];
      ASSERT_NE(apex, t[(k + 2) % 3]);
      bool found = false;
      for (const Tri& u : sphere.triangles)
        for (int j = 0; j < 3; ++j)
          found |= u[j] == b && u[(j + 1) % 3] == a && u[(j + 2) % 3] == apex;
      ASSERT_TRUE(found) << "triangle " << f << " edge " << k;
    }
  }
  // An open grid: boundary edges get the own opposite corner, interior ones do not.
  const Mesh grid = test::Grid(1.0, 4);
  const std::vector<std::uint32_t> g = TrianglesAdjacencyIndices(grid.triangles);
  std::size_t none = 0;
  for (std::size_t f = 0; f < grid.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) none += g[6 * f + 2 * k + 1] == grid.triangles[f][(k + 2) % 3];
  EXPECT_EQ(none, 16u);  // 4 × 4 quads: 4 · 4 boundary edges
}

TEST(RuntimeLines, AgreeWithTheCpuPathOnAnalyticShapes) {
  // Ellipsoid and torus, uniform threshold: every GPU line pixel near a CPU one and back.
  struct Case {
    const char* name;
    Mesh mesh;
    Eigen::Vector3d eye;
  };
  std::vector<Case> cases;
  cases.push_back({"ellipsoid", test::Ellipsoid(1.0, 0.6, 0.35, 4), {2.2, 1.4, 2.0}});
  cases.push_back({"torus", test::Torus(1.0, 0.35, 96, 48), {0.7, 2.8, 3.6}});
  for (const Case& c : cases) {
    const BakedAsset a = ShapeAsset(c.mesh, c.eye);
    const Overlap ov = CompareWithCpu(a, FrameAtKeyframe(a, 0), 384);
    std::printf(
        "%s: %zu ridge segments; gpu %zu px, cpu %zu px, gpu-in-cpu %.4f, "
        "cpu-in-gpu %.4f\n",
        c.name, ov.ridge_segments, ov.gpu_px, ov.cpu_px, ov.gpu_in_cpu, ov.cpu_in_gpu);
    EXPECT_GT(ov.cpu_px, 500u) << c.name;
    EXPECT_GT(ov.gpu_in_cpu, 0.99) << c.name;
    EXPECT_GT(ov.cpu_in_gpu, 0.99) << c.name;
  }
}

TEST(RuntimeLines, SphereContoursAreTheSilhouette) {
  // A sphere has no apparent ridges above the threshold away from the silhouette: runtime
  // lines are the contour, a circle of the projected radius.
  const BakedAsset a = ShapeAsset(test::Icosphere(1.0, 4), {0, 0, 3});
  auto r = ToonRenderer::Create(a);
  ASSERT_TRUE(r.ok());
  const FrameState f = FrameAtKeyframe(a, 0);
  const EyeView c = FrameRig(f, AssetBounds(a)).View(Eye::kCenter, 1.0);
  RenderOptions o;
  o.width = o.height = 256;
  o.runtime_lines = true;
  auto img = (*r)->Render(f, c, f.light, o);
  ASSERT_TRUE(img.ok()) << img.status().message();
  // Silhouette radius seen from distance 3: tan α = 1/√8, in pixels 128 · tan α / tan 20°.
  const double R = 128.0 * (1.0 / std::sqrt(8.0)) / std::tan(20.0 * 3.14159265358979 / 180.0);
  std::size_t n = 0, far = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      if (!img->lines[static_cast<std::size_t>(y) * 256 + x]) continue;
      ++n;
      const double d = std::hypot(x + 0.5 - 128, y + 0.5 - 128);
      far += std::abs(d - R) > 2.5;
    }
  EXPECT_GT(n, static_cast<std::size_t>(2 * 3.14159 * R));  // the whole circle, 2 px wide
  EXPECT_EQ(far, 0u);
}

// The default asset (two keyframes) and fandisk (one), baked at 256².
class RuntimeLinesBaked : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = new fs::path(test::MakeTempDir("runtime_lines")); }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  // Baked on first use (each test runs in its own process under ctest): Spot with the
  // default asset's two views, fandisk with the default front view. The light solver does
  // not matter for the lines, nor do the offsets: the fastest settings keep CI short.
  static BakedAsset Load(const std::string& name) {
    const fs::path glb = *dir_ / (name + ".glb");
    if (!fs::exists(glb)) {
      const std::string src = STEREOTOON_SOURCE_DIR;
      const auto r =
          name == "spot"
              ? test::RunBinary({"bake", src + "/assets/spot.obj", "--views",
                                 src + "/assets/spot_views.json", "--size", "256x256", "--solver",
                                 "random", "-o", glb.string(), "-q"})
              : test::RunBinary({"bake", test::SharedMeshPath(name + ".obj").string(), "--size",
                                 "256x256", "--no-offsets", "-o", glb.string(), "-q"});
      EXPECT_EQ(r.code, 0) << r.err;
    }
    Result<BakedAsset> a = ReadBakedFile(glb.string());
    EXPECT_TRUE(a.ok()) << a.status().message();
    return a.ok() ? std::move(*a) : BakedAsset{};
  }
  static fs::path* dir_;
};
fs::path* RuntimeLinesBaked::dir_ = nullptr;

TEST_F(RuntimeLinesBaked, AgreeWithTheCpuPathOnTheBakedData) {
  for (const char* name : {"spot", "fandisk"}) {
    ST_REQUIRE_SHARED_MESH(std::string(name) + ".obj");
    const BakedAsset a = Load(name);
    ASSERT_TRUE(HasRuntimeCurvature(a)) << name;
    for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
      ASSERT_EQ(a.keyframes[k].ridge_threshold.size(), a.vertex_count());
      const Overlap ov = CompareWithCpu(a, FrameAtKeyframe(a, k), 512);
      std::printf("%s k%zu: gpu %zu px, cpu %zu px, gpu-in-cpu %.4f, cpu-in-gpu %.4f\n", name, k,
                  ov.gpu_px, ov.cpu_px, ov.gpu_in_cpu, ov.cpu_in_gpu);
      EXPECT_GT(ov.gpu_in_cpu, 0.98) << name << " k" << k;
      EXPECT_GT(ov.cpu_in_gpu, 0.98) << name << " k" << k;
    }
  }
}

TEST_F(RuntimeLinesBaked, KeyframeViewMatchesTheBakedLines) {
  // The baked strokes are the same ridges clustered, smoothed and with short strokes
  // dropped (lib/lines/cluster_strokes.h): nearly every baked line pixel has a runtime line
  // pixel near it; runtime lines have more pixels (the short strokes the bake dropped).
  for (const char* name : {"spot", "fandisk"}) {
    ST_REQUIRE_SHARED_MESH(std::string(name) + ".obj");
    const BakedAsset a = Load(name);
    auto r = ToonRenderer::Create(a);
    ASSERT_TRUE(r.ok());
    for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
      const FrameState f = FrameAtKeyframe(a, k);
      const EyeView c = FrameRig(f, AssetBounds(a)).View(Eye::kLeft, 1.0);
      RenderOptions o;
      o.width = o.height = 512;
      auto baked = (*r)->Render(f, c, f.light, o);
      o.runtime_lines = true;
      auto runtime = (*r)->Render(f, c, f.light, o);
      ASSERT_TRUE(baked.ok() && runtime.ok());
      const double recall = Covered(baked->lines, runtime->lines, 512, 512, 2);
      const double precision = Covered(runtime->lines, baked->lines, 512, 512, 2);
      std::printf(
          "%s k%zu: baked %zu px, runtime %zu px, baked-in-runtime %.4f, "
          "runtime-in-baked %.4f\n",
          name, k, Count(baked->lines), Count(runtime->lines), recall, precision);
      EXPECT_GT(recall, 0.9) << name << " k" << k;
      EXPECT_GT(precision, 0.6) << name << " k" << k;
    }
  }
}

TEST_F(RuntimeLinesBaked, InterpolatedViewHasItsOwnLines) {
  const BakedAsset a = Load("spot");
  ASSERT_EQ(a.keyframes.size(), 2u);
  auto r = ToonRenderer::Create(a);
  ASSERT_TRUE(r.ok());
  RenderOptions o;
  o.width = o.height = 512;
  o.runtime_lines = true;
  // Each frame seen from its own eye; lines of the frame in between differ from both ends.
  std::vector<std::vector<std::uint8_t>> masks;
  for (double t : {0.0, 0.5, 1.0}) {
    const FrameState f = FrameAtTime(a, t);
    auto img = (*r)->Render(f, FrameRig(f, AssetBounds(a)).View(Eye::kCenter, 1.0), f.light, o);
    ASSERT_TRUE(img.ok());
    masks.push_back(img->lines);
  }
  // The middle frame has about as many line pixels as the ends (not an empty or a broken
  // pass): at least half of either.
  const std::size_t mid = Count(masks[1]);
  EXPECT_GT(mid, Count(masks[0]) / 2);
  EXPECT_GT(mid, Count(masks[2]) / 2);
  for (int e : {0, 2}) {
    std::size_t diff = 0;
    for (std::size_t i = 0; i < masks[1].size(); ++i) diff += masks[1][i] != masks[e][i];
    EXPECT_GT(diff, mid / 2) << "end " << e;
  }
  // The middle frame's runtime lines agree with the CPU path for that view and threshold
  // blend (the per-vertex thresholds are interpolated like the offsets).
  const FrameState f = FrameAtTime(a, 0.5);
  ASSERT_EQ(f.ridge_threshold.size(), a.vertex_count());
  const Overlap ov = CompareWithCpu(a, f, 512);
  EXPECT_GT(ov.gpu_in_cpu, 0.98);
  EXPECT_GT(ov.cpu_in_gpu, 0.98);
}

TEST(Msaa, EdgesGetIntermediateValuesAndNoMsaaKeepsThePalette) {
  BakedAsset a = ShapeAsset(test::Icosphere(1.0, 3), {0, 0, 3});
  a.keyframes[0].light = {2, 2, 2};
  auto r = ToonRenderer::Create(a);
  ASSERT_TRUE(r.ok());
  const FrameState f = FrameAtKeyframe(a, 0);
  const EyeView c = FrameRig(f, AssetBounds(a)).View(Eye::kLeft, 1.0);
  RenderOptions o;
  o.width = o.height = 128;
  o.runtime_lines = true;
  auto exact = (*r)->Render(f, c, f.light, o);
  o.msaa = 4;
  auto aa = (*r)->Render(f, c, f.light, o);
  o.msaa = 0;
  auto again = (*r)->Render(f, c, f.light, o);  // the single-sample path after an MSAA render
  ASSERT_TRUE(exact.ok() && aa.ok() && again.ok()) << aa.status().message();
  EXPECT_EQ(exact->image.pixels, again->image.pixels);
  // Without MSAA every pixel is one of the palette: background 255, bright 255, dark
  // 0.35 · 255 ≈ 89, line 0. With it, edges blend.
  auto is_palette = [](std::uint8_t v) { return v == 255 || v == 0 || v == 89; };
  std::size_t off_exact = 0, off_aa = 0;
  for (std::size_t i = 0; i < exact->image.pixels.size(); ++i) {
    off_exact += !is_palette(exact->image.pixels[i]);
    off_aa += !is_palette(aa->image.pixels[i]);
  }
  EXPECT_EQ(off_exact, 0u);
  EXPECT_GT(off_aa, 300u);
  // The pictures are the same otherwise: pixels differ only near edges (few of them).
  std::size_t differ = 0;
  for (std::size_t i = 0; i < exact->image.pixels.size(); ++i)
    differ += exact->image.pixels[i] != aa->image.pixels[i];
  EXPECT_LT(differ, exact->image.pixels.size() / 5);
}

TEST(RenderCli, RuntimeLinesAndMsaaOptions) {
  auto dir = test::MakeTempDir("render_rt");
  const std::string glb = (dir / "s.glb").string();
  BakedAsset a = ShapeAsset(test::Icosphere(1.0, 3), {0, 0, 3});
  auto write = [](const BakedAsset& x, const std::string& p) {
    Result<std::vector<std::uint8_t>> bytes = EncodeGlb(x);
    ASSERT_TRUE(bytes.ok()) << bytes.status().message();
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes->data()),
               static_cast<std::streamsize>(bytes->size()));
  };
  write(a, glb);
  const std::string out = (dir / "a.png").string();
  auto r = test::RunCli(
      {"render", glb, "-o", out, "--size", "96x96", "--lines", "runtime", "--msaa", "4"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(ReadPng(out).ok());
  EXPECT_EQ(test::RunCli({"render", glb, "-o", out, "--msaa", "1"}).code, 1);
  EXPECT_EQ(test::RunCli({"render", glb, "-o", out, "--lines", "ridges"}).code, 1);
  EXPECT_EQ(test::RunCli(
                {"render", glb, "-o", out, "--msaa", "4", "--depth-out", (dir / "d.pfm").string()})
                .code,
            1);
  // No curvature attributes: runtime lines cannot be computed.
  a.curvature.clear();
  a.principal_dir.clear();
  a.curvature_deriv.clear();
  a.gauss_smooth.clear();
  const std::string bare = (dir / "bare.glb").string();
  write(a, bare);
  r = test::RunCli({"render", bare, "-o", out, "--lines", "runtime"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("curvature"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
