// `stereotoon segments MESH [--views V.json] [--keyframe K] --out-dir DIR [--depth-threshold X]
// [--min-segment-pixels N] [--size WxH]`: debug images of the curvature-sign segmentation of
// one keyframe's center-eye G-buffer (interfaces.md; docs/segmentation.md). Writes
// DIR/curvature_sign.png (orange K > 0, blue K < 0), DIR/segments.png (one colour per
// segment), DIR/depth.png (near light, far dark) and DIR/depth.pfm; prints `segments: N`.
#include <cstdio>
#include <filesystem>
#include <string>

#include "analysis_cli.h"
#include "cli.h"
#include "image/pfm_io.h"
#include "image/png_io.h"
#include "pipeline/analyze_mesh.h"
#include "segment/debug_images.h"

namespace st::cli {
namespace {

struct SegmentsSettings {
  std::string input;
  std::string out_dir;
  int keyframe = 0;
  AnalysisSettings analysis;  // the same options and defaults as `bake`
};

int RunSegments(const SegmentsSettings& s, const Io& io) {
  AnalysisOptions o;
  if (Status st = ToAnalysisOptions(s.analysis, &o); !st.ok()) return io.Fail(st);
  if (s.analysis.min_segment_pixels < 1)
    return io.Fail({Code::kUsage, "--min-segment-pixels must be >= 1"});
  if (s.keyframe < 0) return io.Fail({Code::kUsage, "--keyframe must be >= 0"});
  // The pipeline up to the segmentation (lib/pipeline/analyze_mesh.h), exactly as `bake`
  // runs it: load, repair, --subdivide, curvature, G-buffer, segments.
  o.last_stage = "segments";
  Result<MeshAnalysis> ar = AnalyzeMesh(s.input, s.analysis.views, o, s.keyframe);
  if (!ar.ok()) return io.Fail(ar.status());
  for (const auto& r : ar->loaded.repair.repairs) io.Info(s.input + ": repaired: " + r);
  for (const auto& w : ar->views.warnings) io.Warn(w);
  if (ar->keyframes.empty())
    return io.Fail(ProcessingError("keyframe " + std::to_string(s.keyframe) + " was not analysed"));
  const GBuffer& g = ar->keyframes.front().gbuffer;
  const Segmentation& seg = ar->keyframes.front().segments;

  std::error_code ec;
  std::filesystem::create_directories(s.out_dir, ec);
  if (ec) return io.Fail(OutputError("cannot create --out-dir " + s.out_dir + ": " + ec.message()));
  const std::filesystem::path dir(s.out_dir);
  for (Status st : {WritePng(dir / "curvature_sign.png", CurvatureSignImage(g)),
                    WritePng(dir / "segments.png", SegmentLabelImage(g, seg)),
                    WritePng(dir / "depth.png", DepthImage(g)),
                    WritePfm(dir / "depth.pfm", g.width, g.height, 1, g.depth)})
    if (!st.ok()) return io.Fail(st);

  std::int64_t covered = 0, kept = 0;
  for (std::size_t i = 0; i < g.pixel_count(); ++i) covered += g.covered(i);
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

Registrar reg_segments("segments", "debug images of the curvature-sign segmentation of one keyframe", 35,
              [](CLI::App& sub, CommonOptions& common) -> Action {
                auto s = std::make_shared<SegmentsSettings>();
                sub.add_option("MESH", s->input, "input mesh (OBJ/PLY/OFF/STL) or glTF (.gltf/.glb)")->required();
                sub.add_option("--keyframe", s->keyframe, "keyframe to segment (default 0)");
                sub.add_option("--out-dir", s->out_dir, "folder for the PNGs")->required();
                AddAnalysisOptions(sub, s->analysis);
                AddCommonOptions(sub, common);
                return [s](const Io& io) { return RunSegments(*s, io); };
              });

}  // namespace
}  // namespace st::cli
