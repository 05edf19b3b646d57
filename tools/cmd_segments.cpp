// `stereotoon segments MESH [--views V.json] [--keyframe K] --out-dir DIR [--depth-threshold X]
// [--min-segment-pixels N] [--size WxH]`: debug images of the curvature-sign segmentation of
// one keyframe's center-eye G-buffer (interfaces.md; docs/segmentation.md). Writes
// DIR/curvature_sign.png (orange K > 0, blue K < 0), DIR/segments.png (one colour per
// segment), DIR/depth.png (near light, far dark) and DIR/depth.pfm; prints `segments: N`.
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli.h"
#include "curvature/curvature.h"
#include "gbuffer/render_gbuffer.h"
#include "image/pfm_io.h"
#include "image/png_io.h"
#include "mesh/load_mesh.h"
#include "segment/debug_images.h"
#include "segment/segment_gbuffer.h"
#include "view/views_file.h"

namespace st::cli {
namespace {

struct SegmentsSettings {
  std::string input;
  std::string views;
  std::string out_dir;
  int keyframe = 0;
  std::string size = "1024x1024";
  double depth_threshold = SegmentOptions{}.depth_threshold;
  std::int64_t min_segment_pixels = SegmentOptions{}.min_segment_pixels;
  bool depth_only = false;
};

int RunSegments(const SegmentsSettings& s, const Io& io) {
  int width = 0, height = 0;
  char tail = 0;
  if (std::sscanf(s.size.c_str(), "%dx%d%c", &width, &height, &tail) != 2 || width < 16 ||
      height < 16 || width > 8192 || height > 8192)
    return io.Fail(
        {Code::kUsage, "--size must be WxH with 16 <= W, H <= 8192, got '" + s.size + "'"});
  if (!(s.depth_threshold > 0))
    return io.Fail({Code::kUsage, "--depth-threshold must be > 0 (a fraction of the depth range)"});
  if (s.min_segment_pixels < 1) return io.Fail({Code::kUsage, "--min-segment-pixels must be >= 1"});

  Result<LoadedMesh> loaded = LoadMesh(s.input);
  if (!loaded.ok()) return io.Fail(loaded.status());
  for (const auto& r : loaded->repair.repairs) io.Info(s.input + ": repaired: " + r);
  const Mesh& mesh = loaded->mesh;
  const Bounds bounds = ComputeBounds(mesh);
  Result<Views> views =
      s.views.empty() ? Result<Views>(DefaultViews(bounds)) : LoadViews(s.views, bounds);
  if (!views.ok()) return io.Fail(views.status());
  for (const auto& w : views->warnings) io.Warn(w);
  if (s.keyframe < 0 || std::size_t(s.keyframe) >= views->keyframes.size())
    return io.Fail({Code::kUsage, "--keyframe " + std::to_string(s.keyframe) +
                                      " is out of range: " + "the views have " +
                                      std::to_string(views->keyframes.size()) +
                                      " keyframe(s), numbered from 0"});

  const CurvatureField curv = ComputeCurvature(mesh);
  const StereoRig rig = MakeStereoRig(*views, std::size_t(s.keyframe), bounds);
  Result<GBuffer> g = RenderGBuffer(mesh, curv.normal, curv.K_smooth,
                                    rig.View(Eye::kCenter, double(width) / height), width, height);
  if (!g.ok()) return io.Fail(g.status());
  SegmentOptions so;
  so.depth_threshold = s.depth_threshold;
  so.min_segment_pixels = s.min_segment_pixels;
  const Segmentation seg = SegmentGBuffer(
      *g, so, s.depth_only ? std::span<const Tri>() : std::span<const Tri>(mesh.triangles));

  std::error_code ec;
  std::filesystem::create_directories(s.out_dir, ec);
  if (ec) return io.Fail(OutputError("cannot create --out-dir " + s.out_dir + ": " + ec.message()));
  const std::filesystem::path dir(s.out_dir);
  for (Status st : {WritePng(dir / "curvature_sign.png", CurvatureSignImage(*g)),
                    WritePng(dir / "segments.png", SegmentLabelImage(*g, seg)),
                    WritePng(dir / "depth.png", DepthImage(*g)),
                    WritePfm(dir / "depth.pfm", width, height, 1, g->depth)})
    if (!st.ok()) return io.Fail(st);

  std::int64_t covered = 0, kept = 0;
  for (std::size_t i = 0; i < g->pixel_count(); ++i) covered += g->covered(i);
  for (std::int64_t n : seg.sizes) kept += n;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "keyframe %d: %lld object pixels, %lld in kept segments, depth threshold %.4g "
                "world units",
                s.keyframe, static_cast<long long>(covered), static_cast<long long>(kept),
                seg.depth_threshold);
  io.Info(buf);
  io.out << "segments: " << seg.count() << "\n";
  return 0;
}

Registrar reg("segments", "debug images of the curvature-sign segmentation of one keyframe", 35,
              [](CLI::App& sub, CommonOptions& common) -> Action {
                auto s = std::make_shared<SegmentsSettings>();
                sub.add_option("MESH", s->input, "input mesh (OBJ/PLY/OFF/STL)")->required();
                sub.add_option("--views", s->views, "views file (default: one front keyframe)");
                sub.add_option("--keyframe", s->keyframe, "keyframe to segment (default 0)");
                sub.add_option("--out-dir", s->out_dir, "folder for the PNGs")->required();
                sub.add_option("--depth-threshold", s->depth_threshold,
                               "depth jump that separates segments, as a fraction of the "
                               "object's depth range (default 0.01)");
                sub.add_option("--min-segment-pixels", s->min_segment_pixels,
                               "smaller segments are dropped (default 64)");
                sub.add_option("--size", s->size, "G-buffer resolution WxH (default 1024x1024)");
                sub.add_flag("--depth-only", s->depth_only,
                             "join pixels by the depth test alone, as the thesis (no mesh "
                             "adjacency; rims split into rings)");
                AddCommonOptions(sub, common);
                return [s](const Io& io) { return RunSegments(*s, io); };
              });

}  // namespace
}  // namespace st::cli
