// `stereotoon lines MESH [--views V.json] [--keyframe K] --out-dir DIR` plus every analysis
// option of `bake` (tools/analysis_cli.h: the same names and defaults; `--ridge-threshold T`
// is the apparent-ridge threshold, `--threshold` the toon threshold as everywhere): debug
// images of the lines and the perceived-depth error of one keyframe (interfaces.md;
// docs/lines.md, docs/depth.md). Runs the analysis pipeline exactly as `bake` does, then writes
//   DIR/toon.png         center-eye two-tone render without lines (solved light + offsets),
//   DIR/features.png     its feature pixels (thesis §4.4), black on white,
//   DIR/depth_error.png  perceived − actual depth, blue > 0, orange < 0 (thesis Fig. 4.17),
//                        saturated at 10% of the object's depth range,
//   DIR/strokes.png      ridge strokes, one colour per stroke (Fig. 4.11), contours black,
//                        border lines grey, over a faded toon image (depth-tested);
// and prints the solved light, the counts and the normalized depth MSE (nearest-feature and
// harmonic models, docs/depth.md) on stdout.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "analysis_cli.h"
#include "cli.h"
#include "depth/depth_error.h"
#include "toon/toon_evaluator.h"
#include "image/png_io.h"
#include "lines/apparent_ridges.h"
#include "lines/cluster_strokes.h"
#include "lines/contours.h"
#include "pipeline/analyze_mesh.h"

namespace st::cli {
namespace {

struct LinesSettings {
  std::string input;
  std::string out_dir;
  int keyframe = 0;
  AnalysisSettings analysis;  // the same options and defaults as `bake`
};

// Distinct colours for neighbouring stroke indices: golden-angle hue steps.
std::array<std::uint8_t, 3> StrokeColour(std::size_t i) {
  const double h = std::fmod(i * 137.50776, 360.0) / 60.0;
  const double s = 0.85, v = 0.85, c = v * s;
  const double x = c * (1 - std::abs(std::fmod(h, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  const double m = v - c;
  return {static_cast<std::uint8_t>(std::lround(255 * (r + m))),
          static_cast<std::uint8_t>(std::lround(255 * (g + m))),
          static_cast<std::uint8_t>(std::lround(255 * (b + m)))};
}

// Draws a world-space segment into `img` with a depth test against the G-buffer: a sample is
// drawn where the pixel is background (silhouettes) or the line is no deeper than the surface
// plus `tol` (world units). 2×2 pixel dots every half pixel.
void DrawSegment(Image8& img, const GBuffer& g, const Eigen::Matrix4d& vp,
                 const Eigen::Matrix4d& view, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 std::array<std::uint8_t, 3> c, double tol) {
  Eigen::Vector2d pa, pb;
  if (!ProjectToPixels(vp, g.width, g.height, a, pa) ||
      !ProjectToPixels(vp, g.width, g.height, b, pb))
    return;
  const double da = -(view * a.homogeneous()).z(), db = -(view * b.homogeneous()).z();
  const int steps = std::min(100000, 1 + static_cast<int>(2 * (pb - pa).norm()));
  for (int k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    const Eigen::Vector2d p = (1 - t) * pa + t * pb;
    const double d = (1 - t) * da + t * db;
    const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
    if (x < 0 || y < 0 || x >= g.width || y >= g.height) continue;
    const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
    if (g.triangle[i] >= 0 && d > g.depth[i] + tol) continue;
    for (int yy = y; yy <= std::min(y + 1, g.height - 1); ++yy)
      for (int xx = x; xx <= std::min(x + 1, g.width - 1); ++xx)
        std::copy(c.begin(), c.end(), img.at(xx, yy));
  }
}

int RunLines(const LinesSettings& s, const Io& io) {
  AnalysisOptions ao;
  if (Status st = ToAnalysisOptions(s.analysis, &ao); !st.ok()) return io.Fail(st);
  if (s.keyframe < 0) return io.Fail({Code::kUsage, "--keyframe must be >= 0"});

  // The pipeline computes the depth error, the adaptive threshold, ridges, contours and
  // strokes of the keyframe (lib/pipeline), exactly as `bake` does.
  Result<MeshAnalysis> ar = AnalyzeMesh(s.input, s.analysis.views, ao, s.keyframe);
  if (!ar.ok()) return io.Fail(ar.status());
  MeshAnalysis& a = *ar;
  for (const auto& r : a.loaded.repair.repairs) io.Info(s.input + ": repaired: " + r);
  for (const auto& w : a.views.warnings) io.Warn(w);
  if (a.keyframes.empty())
    return io.Fail(ProcessingError("keyframe " + std::to_string(s.keyframe) + " was not analysed"));
  const KeyframeAnalysis& ka = a.keyframes.front();
  const GBuffer& g = ka.gbuffer;
  const Mesh& mesh = a.mesh;

  // The final toon image (solved light + offsets) and its feature pixels, for the pictures;
  // the same inputs as the pipeline's depth_field.
  const ToonEvaluator& ev = *ka.toon;
  const std::vector<std::uint8_t> shade = ev.Shade(ka.final_light().light, ka.offsets.offset,
                                                   ao.offsets ? ao.toon.aggressiveness : 0.0);
  const Image8 toon = ev.ToonImage(shade);
  const std::span<const std::uint8_t> object = ev.object();
  const std::vector<std::uint8_t> features = ev.FeatureMask(shade);
  const DepthErrorField& field = ka.depth_field;
  const ContourLines& contours = ka.contours;
  const StrokeSet& strokes = ka.strokes;
  StrokeOptions so = ao.strokes;
  so.view_projection = ka.center.projection * ka.center.view;

  // Strokes over a faded toon image.
  Image8 lines = toon;
  for (auto& p : lines.pixels) p = static_cast<std::uint8_t>(255 - (255 - p) / 4);
  const double tol = 0.02 * std::max(field.depth_max - field.depth_min, 1e-12);
  for (const auto& e : contours.borders)
    DrawSegment(lines, g, so.view_projection, ka.center.view, mesh.positions[e.v0],
                mesh.positions[e.v1], {128, 128, 128}, tol);
  for (const auto& e : contours.contours)
    DrawSegment(lines, g, so.view_projection, ka.center.view, mesh.positions[e.v0],
                mesh.positions[e.v1], {0, 0, 0}, tol);
  for (std::size_t k = 0; k < strokes.strokes.size(); ++k) {
    const Stroke& st = strokes.strokes[k];
    const std::size_t n = st.points.size();
    for (std::size_t i = 0; i + 1 < n + (st.closed ? 1 : 0); ++i)
      DrawSegment(lines, g, so.view_projection, ka.center.view, st.points[i],
                  st.points[(i + 1) % n], StrokeColour(k), tol);
  }

  std::error_code ec;
  std::filesystem::create_directories(s.out_dir, ec);
  if (ec) return io.Fail(OutputError("cannot create --out-dir " + s.out_dir + ": " + ec.message()));
  const std::filesystem::path dir(s.out_dir);
  for (Status st :
       {WritePng(dir / "toon.png", toon),
        WritePng(dir / "features.png", FeatureImage(g.width, g.height, object, features)),
        WritePng(dir / "depth_error.png",
                 DepthErrorImage(field, object, 0.1 * (field.depth_max - field.depth_min))),
        WritePng(dir / "strokes.png", lines)})
    if (!st.ok()) return io.Fail(st);

  const long long added = static_cast<long long>(ka.ridges.segments.size()) -
                          static_cast<long long>(ka.ridge_segments_uniform);
  const DepthMetrics& dm = ao.offsets ? ka.depth_offsets : ka.depth_light;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "feature_size %.6g, T = %.6g; %zu of %zu visible vertices got a lower threshold",
                ka.ridges.feature_size, ka.ridges.T, ka.ridge_threshold.vertices_lowered,
                ka.ridge_threshold.vertices_visible);
  io.Verbose(buf);
  const Eigen::Vector3d& light = ka.final_light().light;
  std::snprintf(buf, sizeof buf, "light: %.9g,%.9g,%.9g\n", light.x(), light.y(), light.z());
  io.out << buf;
  io.out << "object_pixels: " << field.object_pixels << "\n"
         << "feature_pixels: " << field.feature_pixels << "\n";
  std::snprintf(buf, sizeof buf, "depth_mse: %.9g\ndepth_mse_harmonic: %.9g\n", dm.mse,
                dm.mse_harmonic);
  io.out << buf;
  io.out << "ridge_segments_uniform: " << ka.ridge_segments_uniform << "\n"
         << "ridge_segments: " << ka.ridges.segments.size() << "\n"
         << "ridge_segments_added_by_adaptive_threshold: " << added << "\n"
         << "contour_segments: " << contours.contours.size() << "\n"
         << "border_segments: " << contours.borders.size() << "\n"
         << "strokes: " << strokes.strokes.size() << " (" << strokes.closed << " closed, "
         << strokes.removed << " removed with < " << so.min_vertices << " vertices)\n";
  return 0;
}

Registrar reg_lines("lines", "debug images of lines and the depth-error field of one keyframe", 45,
              [](CLI::App& sub, CommonOptions& common) -> Action {
                auto s = std::make_shared<LinesSettings>();
                sub.add_option("MESH", s->input, "input mesh (OBJ/PLY/OFF/STL)")->required();
                sub.add_option("--keyframe", s->keyframe, "keyframe (default 0)");
                sub.add_option("--out-dir", s->out_dir, "folder for the PNGs")->required();
                AddAnalysisOptions(sub, s->analysis);
                // Before --stroke-smooth had its name (kept for scripts).
                sub.add_option("--smooth", s->analysis.stroke_smooth,
                               "same as --stroke-smooth")
                    ->group("");
                AddCommonOptions(sub, common);
                return [s](const Io& io) { return RunLines(*s, io); };
              });

}  // namespace
}  // namespace st::cli
