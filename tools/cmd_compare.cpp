// `stereotoon compare MESH [--views V.json] -o OUT.png`: a side-by-side picture for people
// (issue 13). One analysis with the depth objective gives three lights per keyframe: the
// initial (front) light, the ratio solver's solution and the depth objective's choice, each
// with the offsets computed for it (lib/light/optimize_light_depth.h). Each is rendered with
// and without offsets by the reference renderer (lib/render, its public API) as an anaglyph
// (top row) and the left eye's toon image (bottom row), with both perceived-depth metrics of
// the center-eye render (nearest feature, thesis §4.4; harmonic fill-in, docs/depth.md) and
// the stereo matcher's RMS disparity error on the column's own left/right pair without lines
// and with the baked lines (lib/depth/stereo_matcher.h) printed under each column. Labels use a
// small embedded 5×7 bitmap font (no dependency).
#include <cstdio>
#include <string>
#include <vector>

#include "analysis_cli.h"
#include "depth/stereo_matcher.h"
#include "cli.h"
#include "image/png_io.h"
#include "pipeline/bake_analysis.h"
#include "render/frame_state.h"
#include "render/toon_renderer.h"

namespace st::cli {
namespace {

inline const std::uint8_t* Glyph5x7(char c) {
  static const std::uint8_t kDigits[10][7] = {
      {14, 17, 19, 21, 25, 17, 14}, {4, 12, 4, 4, 4, 4, 14},  {14, 17, 1, 2, 4, 8, 31},
      {31, 2, 4, 2, 1, 17, 14},     {2, 6, 10, 18, 31, 2, 2}, {31, 16, 30, 1, 1, 17, 14},
      {6, 8, 16, 30, 17, 17, 14},   {31, 1, 2, 4, 8, 8, 8},   {14, 17, 17, 14, 17, 17, 14},
      {14, 17, 17, 15, 1, 2, 12}};
  static const std::uint8_t kLetters[26][7] = {
      {14, 17, 17, 31, 17, 17, 17}, {30, 17, 17, 30, 17, 17, 30}, {14, 17, 16, 16, 16, 17, 14},
      {28, 18, 17, 17, 17, 18, 28}, {31, 16, 16, 30, 16, 16, 31}, {31, 16, 16, 30, 16, 16, 16},
      {14, 17, 16, 23, 17, 17, 15}, {17, 17, 17, 31, 17, 17, 17}, {14, 4, 4, 4, 4, 4, 14},
      {7, 2, 2, 2, 2, 18, 12},      {17, 18, 20, 24, 20, 18, 17}, {16, 16, 16, 16, 16, 16, 31},
      {17, 27, 21, 21, 17, 17, 17}, {17, 17, 25, 21, 19, 17, 17}, {14, 17, 17, 17, 17, 17, 14},
      {30, 17, 17, 30, 16, 16, 16}, {14, 17, 17, 17, 21, 18, 13}, {30, 17, 17, 30, 20, 18, 17},
      {15, 16, 16, 14, 1, 1, 30},   {31, 4, 4, 4, 4, 4, 4},       {17, 17, 17, 17, 17, 17, 14},
      {17, 17, 17, 17, 17, 10, 4},  {17, 17, 17, 21, 21, 21, 10}, {17, 17, 10, 4, 10, 17, 17},
      {17, 17, 10, 4, 4, 4, 4},     {31, 1, 2, 4, 8, 16, 31}};
  static const std::uint8_t kDot[7] = {0, 0, 0, 0, 0, 12, 12};
  static const std::uint8_t kMinus[7] = {0, 0, 0, 31, 0, 0, 0};
  static const std::uint8_t kPlus[7] = {0, 4, 4, 31, 4, 4, 0};
  static const std::uint8_t kColon[7] = {0, 12, 12, 0, 12, 12, 0};
  static const std::uint8_t kEquals[7] = {0, 0, 31, 0, 31, 0, 0};
  static const std::uint8_t kSlash[7] = {1, 1, 2, 4, 8, 16, 16};
  static const std::uint8_t kOpen[7] = {2, 4, 8, 8, 8, 4, 2};
  static const std::uint8_t kClose[7] = {8, 4, 2, 2, 2, 4, 8};
  static const std::uint8_t kBlank[7] = {0, 0, 0, 0, 0, 0, 0};
  if (c >= '0' && c <= '9') return kDigits[c - '0'];
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  if (c >= 'A' && c <= 'Z') return kLetters[c - 'A'];
  switch (c) {
    case '.':
      return kDot;
    case '-':
      return kMinus;
    case '+':
      return kPlus;
    case ':':
      return kColon;
    case '=':
      return kEquals;
    case '/':
      return kSlash;
    case '(':
      return kOpen;
    case ')':
      return kClose;
    default:
      return kBlank;
  }
}

// Draws `text` with its top-left corner at (x, y), each font pixel `scale`² image pixels,
// 1 font pixel of spacing; clipped to the image. RGB(A) images.
inline void DrawText(Image8& img, int x, int y, const std::string& text, int scale,
                     const std::uint8_t rgb[3]) {
  for (std::size_t k = 0; k < text.size(); ++k) {
    const std::uint8_t* g = Glyph5x7(text[k]);
    const int gx = x + static_cast<int>(k) * 6 * scale;
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col) {
        if (!(g[row] & (16 >> col))) continue;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) {
            const int px = gx + col * scale + dx, py = y + row * scale + dy;
            if (px < 0 || py < 0 || px >= img.width || py >= img.height) continue;
            std::uint8_t* p = img.at(px, py);
            for (int ch = 0; ch < 3 && ch < img.channels; ++ch) p[ch] = rgb[ch];
          }
      }
  }
}

struct CompareSettings {
  std::string input;
  std::string output;
  int keyframe = 0;
  int cell = 320;
  bool lines = false;
  AnalysisSettings analysis;
};

struct Variant {
  std::string label;
  const DepthCandidate* candidate;
  bool offsets;
};

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5f", v);
  return buf;
}

int RunCompare(const CompareSettings& s, const Io& io) {
  if (s.output.empty()) return io.Fail({Code::kUsage, "-o OUT.png is required"});
  if (s.cell < 64 || s.cell > 2048)
    return io.Fail({Code::kUsage, "--cell must be between 64 and 2048 pixels"});
  if (s.keyframe < 0) return io.Fail({Code::kUsage, "--keyframe must be >= 0"});
  AnalysisOptions o;
  if (Status st = ToAnalysisOptions(s.analysis, &o); !st.ok()) return io.Fail(st);
  // The picture needs the depth solution: `ratio` is replaced by `depth`.
  if (o.objective.objective == LightObjective::kRatio)
    o.objective.objective = LightObjective::kDepth;
  Result<MeshAnalysis> a = AnalyzeMesh(s.input, s.analysis.views, o, s.keyframe);
  if (!a.ok()) return io.Fail(a.status());
  for (const auto& w : a->views.warnings) io.Warn(w);
  if (a->keyframes.size() != 1 || !a->keyframes[0].refinement)
    return io.Fail({Code::kProcessing, "internal: the analysis has no depth refinement"});
  const KeyframeAnalysis& ka = a->keyframes[0];
  const DepthLightSolution& rf = *ka.refinement;

  const BakedAsset asset = BakedAssetFromAnalysis(*a, o);
  Result<std::unique_ptr<ToonRenderer>> renderer = ToonRenderer::Create(asset);
  if (!renderer.ok()) return io.Fail(renderer.status());
  const FrameState base = FrameAtKeyframe(asset, 0);
  const StereoRig rig = FrameRig(base, AssetBounds(asset));

  const std::string solver = LightSolverName(o.light.solver);
  const std::string depth_label =
      std::string(LightObjectiveName(rf.objective)) + " (" + rf.best().name + ")";
  std::vector<Variant> variants = {{"front", &rf.candidates[0], false},
                                   {"ratio " + solver, &rf.candidates[1], false},
                                   {depth_label, &rf.best(), false}};
  if (o.offsets) {
    variants = {{"front", &rf.candidates[0], false},
                {"front +offsets", &rf.candidates[0], true},
                {"ratio " + solver, &rf.candidates[1], false},
                {"ratio +offsets", &rf.candidates[1], true},
                {depth_label, &rf.best(), false},
                {depth_label.substr(0, depth_label.find(' ')) + " +offsets", &rf.best(), true}};
  }

  const int C = s.cell, scale = C >= 256 ? 2 : 1, line = 9 * scale, pad = 4;
  const int header = line + 2 * pad, caption = 4 * line + 5 * pad;
  const int cols = static_cast<int>(variants.size());
  Image8 grid(cols * C + (cols + 1) * pad, header + 2 * C + pad + caption, 3);
  std::fill(grid.pixels.begin(), grid.pixels.end(), std::uint8_t(255));
  const std::uint8_t black[3] = {0, 0, 0}, grey[3] = {90, 90, 90};
  RenderOptions ro;
  ro.width = ro.height = C;
  auto blit = [&](const Image8& img, int x0, int y0) {
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const std::uint8_t* p = img.at(x, y);
        std::uint8_t* q = grid.at(x0 + x, y0 + y);
        q[0] = p[0];
        q[1] = p[img.channels >= 3 ? 1 : 0];
        q[2] = p[img.channels >= 3 ? 2 : 0];
      }
  };
  for (int c = 0; c < cols; ++c) {
    const Variant& v = variants[c];
    FrameState f = base;
    ro.offsets = v.offsets;
    f.shading_offset.clear();
    if (v.offsets)
      for (double x : v.candidate->offset_result.offset) f.shading_offset.push_back(float(x));
    // Each eye without lines (what the metrics see) and with the baked lines.
    RenderedEye eyes[2][2];  // [lines][left, right]
    for (int lines = 0; lines < 2; ++lines) {
      ro.lines = lines == 1;
      for (int e = 0; e < 2; ++e) {
        Result<RenderedEye> r = (*renderer)->Render(
            f, rig.View(e == 0 ? Eye::kLeft : Eye::kRight, 1.0), v.candidate->light, ro);
        if (!r.ok()) return io.Fail(r.status());
        eyes[lines][e] = std::move(*r);
      }
    }
    const RenderedEye& l = eyes[s.lines ? 1 : 0][0];
    const RenderedEye& r = eyes[s.lines ? 1 : 0][1];
    const int x0 = pad + c * (C + pad);
    DrawText(grid, x0, pad, v.label, scale, black);
    blit(ComposeAnaglyph(l.image, r.image), x0, header);
    blit(l.image, x0, header + C + pad);
    DepthMetrics m = v.offsets ? v.candidate->offsets : v.candidate->plain;
    // The depth solver measures a light without offsets only where the pipeline reads it
    // (initial, chosen); the ratio light's column is measured here, as the solver would.
    if (!v.offsets && !v.candidate->plain_measured && ka.toon)
      m = ka.toon->Depth(v.candidate->light, {}, 0.0);
    const int yc = header + 2 * C + 2 * pad;
    DrawText(grid, x0, yc, "nearest " + Num(m.mse), scale, grey);
    DrawText(grid, x0, yc + line + pad, "harmonic " + Num(m.mse_harmonic), scale, black);
    // Third model: the stereo matcher on this column's pair without lines, and with the baked
    // lines (the surfaces' depths for both, as the bake report's depth_matcher_lines*).
    const RenderedEye(&plain)[2] = eyes[0];
    const RenderedEye(&lined)[2] = eyes[1];
    const StereoPair pairs[] = {{&plain[0].image, &plain[1].image, plain[0].depth, plain[1].depth},
                                {&lined[0].image, &lined[1].image, plain[0].depth, plain[1].depth}};
    const std::vector<StereoMatchScore> sm = MatchStereoBatch(pairs, rig);
    char mtext[64], ltext[64];
    std::snprintf(mtext, sizeof mtext, "matcher %.3f px", sm[0].rmse_px);
    std::snprintf(ltext, sizeof ltext, "with lines %.3f px", sm[1].rmse_px);
    DrawText(grid, x0, yc + 2 * (line + pad), mtext, scale, black);
    DrawText(grid, x0, yc + 3 * (line + pad), ltext, scale, black);
    io.Verbose(v.label + ": nearest " + Num(m.mse) + ", harmonic " + Num(m.mse_harmonic) + ", " +
               mtext + " (" + Num(sm[0].within_1px) + " within 1 px), " + ltext + " (" +
               Num(sm[1].within_1px) + " within 1 px)");
  }
  if (Status st = WritePng(s.output, grid); !st.ok()) return io.Fail(st);
  io.Info("wrote " + s.output);
  return 0;
}

Registrar reg_compare(
    "compare", "side-by-side picture: front, ratio and depth lights, both metrics", 85,
    [](CLI::App& sub, CommonOptions& common) -> Action {
      auto s = std::make_shared<CompareSettings>();
      s->analysis.size = "512x512";
      s->analysis.objective = "depth";
      sub.add_option("MESH", s->input, "input mesh (OBJ/PLY/OFF/STL)")->required();
      sub.add_option("-o,--output", s->output, "output PNG")->required();
      sub.add_option("--keyframe", s->keyframe, "keyframe of the views file")
          ->capture_default_str();
      sub.add_option("--cell", s->cell, "side of each picture in pixels")->capture_default_str();
      sub.add_flag("--lines", s->lines,
                   "show the baked lines in the pictures (default: off, as the "
                   "metrics see the images; the matcher is printed both ways)");
      AddAnalysisOptions(sub, s->analysis);
      AddCommonOptions(sub, common, true);
      return [s](const Io& io) { return RunCompare(*s, io); };
    });

}  // namespace
}  // namespace st::cli
