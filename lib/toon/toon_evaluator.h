#pragma once
// The per-keyframe toon evaluator: the one place that answers "what does the toon shading of
// this keyframe look like for light L, offsets O and aggressiveness a" (thesis §3.3 toon
// rule, §4.1 segment bright fractions, §4.3 Eq. 4.3 offsets, §4.4 perceived depth; issue 18).
//
// Built once from (mesh, G-buffer, segmentation, toon params): every covered pixel becomes a
// packed SAMPLE holding its world position, unit normal, the three vertices of its triangle
// and its barycentric weights there (toon_rule.h BarycentricInTriangle). After that, any query
// is a pass over the samples with the one toon rule (toon_rule.h):
//   - Ratios       per-segment bright pixel counts and fractions;
//   - InRange      the report's share of segments in range (toon_params.h InRangeShare);
//   - Shade        per image pixel background / dark / bright;
//   - ToonImage    the two-tone image of a shade (ToonParams colours, background white);
//   - FeatureMask  the feature pixels of a shade (depth_error.h: colour changes along a row,
//                  the silhouette included);
//   - Depth        both perceived-depth metrics (nearest feature, thesis §4.4; harmonic
//                  fill-in, harmonic_depth.h) of the center-eye toon render, without lines
//                  unless DepthScratch::lines gives them.
// Every ratio solver (lib/light via LightProblem), the depth objective, the offsets refinement,
// the pipeline's depth stage, `compare` and `verify` call these, so their numbers agree by
// construction.
//
// Sample order: the pixels of segment 0 (row-major), then segment 1, ..., then the object
// pixels that belong to no kept segment (label −1). `chunks()` cut the segment part into
// fixed runs of at most kToonChunk samples that never cross a segment, independent of the
// thread count: passes that sum floating-point values per chunk and combine chunks in order
// are bit-identical for any thread count (lib/core/parallel.h); integer counts are exact.
//
// Offsets: one value per mesh vertex at full strength (a = 1), or empty for none. A G-buffer
// whose triangle ids do not index `mesh` (e.g. an analytic CPU scene with an empty mesh) has
// no triangles to interpolate over: offsets then contribute 0 (has_triangles() is false).
// Units: world units of the G-buffer; offsets and the rule's value dimensionless.
//
// Albedo (issue 21, optional): with an AlbedoImage of the G-buffer (albedo_image.h),
// ToonImage shows tone × albedo (surface_albedo.h ToonShown) and FeatureMask adds the
// texture edges, so both perceived-depth metrics see them; Shade, Ratios and InRange stay on
// shading alone.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "depth/depth_error.h"
#include "depth/harmonic_depth.h"
#include "gbuffer/gbuffer.h"
#include "image/image.h"
#include "mesh/mesh.h"
#include "segment/segmentation.h"
#include "toon/albedo_image.h"
#include "toon/toon_params.h"

namespace st {

inline constexpr std::int64_t kToonChunk = 8192;

// Bright pixels per segment for one (light, offsets, aggressiveness).
struct ToonRatios {
  std::vector<std::int64_t> bright;  // samples with L·N + a·O > t
  std::vector<double> ratio;         // bright / pixels (0 for a segment without pixels)
};

// Perceived-depth error of one center-eye toon image (normalized MSE, interfaces.md).
struct DepthMetrics {
  double mse = 0;           // nearest feature, normalized by the squared depth range
  double mse_harmonic = 0;  // harmonic fill-in, normalized
  double feature_fraction = 0;
  int harmonic_iterations = 0;  // PCG iterations of the harmonic solve
};

// Optional in/out state of a Depth query. `perceived`: when of the image's size on entry, the
// harmonic solve starts from it (warm start, e.g. an optimizer's previous candidate); on
// return it holds this image's harmonic perceived depth. `workspace`: the harmonic solver's
// scratch memory, reused between calls. `field`: receives the nearest-feature field (the
// lines stage's depth-adaptive threshold reads it). `lines` (input, issue 23): drawn lines
// of this image, 1 per line pixel (the evaluator's size; lines/draw_lines.h), painted over the
// shade in a tone of their own before the features are found, so a line's edges count as
// features as the colour changes of the shading do; empty: the image without lines.
// `field_without_nearest`: `field` is stored without its `nearest` index map (left empty):
// the lines stage's threshold reads only its `error` and statistics, so callers that hold
// fields for it (the depth objective's candidates, the pipeline's depth stage) keep 4 of their
// 8 bytes a pixel (4 MB each at 1024²; issue 20, memory). No number changes.
struct DepthScratch {
  std::vector<float>* perceived = nullptr;
  HarmonicWorkspace* workspace = nullptr;
  DepthErrorField* field = nullptr;
  std::span<const std::uint8_t> lines;
  bool field_without_nearest = false;
};

// Shade of an image pixel.
enum class ToonShade : std::uint8_t { kBackground = 0, kDark = 1, kBright = 2 };

class ToonEvaluator {
 public:
  struct Chunk {
    std::int64_t begin, end;  // sample range
    int segment;
  };

  // Preconditions: seg of the same size as gbuffer, labels < seg.count(); toon valid.
  // `albedo`, when given: of the G-buffer's size (ComputeAlbedoImage of the same G-buffer).
  ToonEvaluator(const Mesh& mesh, const GBuffer& gbuffer, const Segmentation& seg,
                const ToonParams& toon, const AlbedoImage* albedo = nullptr);

  // The evaluator of every `stride`-th pixel in x and y (pixel (x, y) samples the full pixel
  // (x·s + s/2, y·s + s/2)), width/s × height/s, for coarse searches: the same samples as a
  // render at that size up to half a full pixel, without rendering. It has no segments (every
  // sample is unlabeled): for Shade, ToonImage, FeatureMask and Depth only.
  ToonEvaluator Subsampled(int stride) const;
  // The same at phase (phase_x, phase_y) in [0, stride)²: pixel (x, y) samples the full pixel
  // (x·s + phase_x, y·s + phase_y); Subsampled(s) is phase (s/2, s/2). The stride² phases
  // together take every full pixel once (the acceptance rule's polyphase grids, issue 23).
  ToonEvaluator Subsampled(int stride, int phase_x, int phase_y) const;

  int width() const { return width_; }
  int height() const { return height_; }
  const ToonParams& toon() const { return toon_; }
  const Eigen::Vector3d& eye() const { return eye_; }
  bool has_triangles() const { return has_triangles_; }
  std::size_t vertex_count() const { return vertex_count_; }
  bool has_albedo() const { return !albedo_.empty(); }
  // 1 where the albedo has a texture edge (albedo_image.h); empty without albedo.
  std::span<const std::uint8_t> texture_edges() const { return texture_edge_; }

  int segment_count() const { return static_cast<int>(pixels_.size()); }
  std::int64_t pixels(int s) const { return pixels_[s]; }
  std::span<const std::int64_t> segment_pixels() const { return pixels_; }
  std::int64_t segment_begin(int s) const { return begin_[s]; }
  std::int64_t segment_end(int s) const { return begin_[s + 1]; }
  std::int64_t segment_samples() const { return begin_.back(); }  // samples with a segment
  std::int64_t samples() const { return static_cast<std::int64_t>(pixel_.size()); }
  std::span<const Chunk> chunks() const { return chunks_; }

  // Packed per-sample data (structure of arrays).
  const float* px() const { return px_.data(); }
  const float* py() const { return py_.data(); }
  const float* pz() const { return pz_.data(); }
  const float* nx() const { return nx_.data(); }
  const float* ny() const { return ny_.data(); }
  const float* nz() const { return nz_.data(); }
  std::uint32_t pixel(std::int64_t k) const { return pixel_[k]; }  // image index of sample k
  int segment_of(std::int64_t k) const;  // −1 for the samples after segment_samples()

  // Image-sized arrays (row-major, row 0 top): object mask (1 covered) and linear depth.
  std::span<const std::uint8_t> object() const { return object_; }
  std::span<const float> depth() const { return depth_; }
  // Bounding box center and half diagonal of the segment samples' positions (the scene scale
  // the light solvers use when given none); radius 1 when there is no segment sample.
  const Eigen::Vector3d& center() const { return center_; }
  double radius() const { return radius_; }

  // The mesh vertices of sample k's triangle and its barycentric weights there (what Offset
  // interpolates with); meaningful only when has_triangles().
  std::array<std::uint32_t, 3> vertices(std::int64_t k) const { return {v0_[k], v1_[k], v2_[k]}; }
  std::array<float, 3> weights(std::int64_t k) const { return {b0_[k], b1_[k], b2_[k]}; }

  // O at sample k: the barycentric interpolation of the per-vertex `offsets` (a = 1).
  // 0 when `offsets` is empty or the G-buffer has no triangles of the mesh.
  float Offset(std::int64_t k, std::span<const double> offsets) const {
    if (offsets.empty() || !has_triangles_) return 0.f;
    return static_cast<float>(b0_[k] * offsets[v0_[k]] + b1_[k] * offsets[v1_[k]] +
                              b2_[k] * offsets[v2_[k]]);
  }
  // L·N of every sample for `light` (the rule's first term), resized to samples().
  void Dots(const Eigen::Vector3d& light, std::vector<float>* dot) const;
  // a·O of every sample, resized to samples() (zeros without offsets).
  void OffsetTerms(std::span<const double> offsets, double aggressiveness,
                   std::vector<float>* term) const;

  // Per-segment bright counts for (light, offsets, a).
  ToonRatios Ratios(const Eigen::Vector3d& light, std::span<const double> offsets,
                    double aggressiveness) const;
  // The same from precomputed Dots (and optional OffsetTerms, empty: none); what an
  // iterative caller (the offsets refinement) uses to avoid recomputing L·N.
  // `threshold_shift`: the rule's threshold is toon().threshold + threshold_shift (rounded to
  // float as the rule's t), the same counts as an evaluator built with that threshold: what
  // `verify` uses to bound the ratios by the file's L·N precision with one evaluator.
  ToonRatios RatiosFrom(std::span<const float> dot, std::span<const float> offset_term,
                        double threshold_shift = 0) const;
  // InRangeShare of the ratios with this evaluator's segment pixels and toon params.
  double InRange(std::span<const double> ratio) const;

  // Per image pixel ToonShade values (as uint8).
  std::vector<std::uint8_t> Shade(const Eigen::Vector3d& light, std::span<const double> offsets,
                                  double aggressiveness) const;
  // The two-tone RGB image of a shade: ToonParams colours (value·255 rounded, as the GL
  // renderer stores them), times the albedo when there is one; background white.
  Image8 ToonImage(std::span<const std::uint8_t> shade) const;
  // Feature pixels (0/1) of a shade: object pixels whose left or right neighbour is
  // background or has the other shade (FindFeaturePixels of depth_error.h on the toon image),
  // and the texture edges when there is an albedo.
  std::vector<std::uint8_t> FeatureMask(std::span<const std::uint8_t> shade) const;
  // Both perceived-depth metrics of the toon image of (light, offsets, a).
  DepthMetrics Depth(const Eigen::Vector3d& light, std::span<const double> offsets,
                     double aggressiveness, const DepthScratch& scratch = {}) const;

 private:
  ToonEvaluator() = default;
  int width_ = 0, height_ = 0;
  ToonParams toon_;
  Eigen::Vector3d eye_ = Eigen::Vector3d::Zero();
  bool has_triangles_ = false;
  std::size_t vertex_count_ = 0;
  std::vector<float> px_, py_, pz_, nx_, ny_, nz_;
  std::vector<std::uint32_t> v0_, v1_, v2_;
  std::vector<float> b0_, b1_, b2_;
  std::vector<std::uint32_t> pixel_;
  std::vector<std::int64_t> pixels_;  // per segment
  std::vector<std::int64_t> begin_;   // per segment + 1
  std::vector<Chunk> chunks_;
  std::vector<std::uint8_t> object_;
  std::vector<float> depth_;
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  double radius_ = 1.0;
  std::vector<float> albedo_;              // 3 per image pixel, or empty
  std::vector<std::uint8_t> texture_edge_;  // 1 per image pixel, or empty
  double edge_contrast_ = 0.1;
};

}  // namespace st
