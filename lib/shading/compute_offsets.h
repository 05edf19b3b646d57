#pragma once
// Local shading edits (thesis §4.3, after Todo et al. 2007): a scalar offset O_v per vertex
// so that the toon rule  bright ⇔ L·N + a·O > t  (Eq. 4.3, a = aggressiveness) gives every
// segment a bright fraction inside the acceptable range, where one light cannot.
// Offsets live on the mesh, so they stay on the surface when the camera or model moves.
//
// Steps (docs/shading.md):
//  1. per segment, from the G-buffer's L·N values at the solved light: the offset that puts
//     the desired fraction above t (a quantile; segments already in range get 0);
//  2. vertex assignment: a vertex takes the segment of the pixel it projects to when it is
//     visible there (the pixel's triangle touches the vertex, or its depth matches within a
//     tolerance); hidden and off-screen vertices get no direct value;
//  3. smoothing on the mesh (thesis Fig. 4.15): a screened Poisson solve
//     min Σ_assigned (O_v − target_v)² + λ Σ_edges (O_i − O_j)², so unassigned vertices get a
//     harmonic fill instead of 0 — or the thesis' simple "bleeding" for comparison;
//  4. refinement: the per-pixel offsets interpolated from the smoothed vertex values are
//     re-measured on the G-buffer and each segment's target corrected, a few times (one
//     factorization, new right-hand sides), so the reported ratios are the achieved ones.
//
// Preconditions: a repaired mesh; `normals` one per vertex (the G-buffer's normals came from
// them); gbuffer/segmentation of the same keyframe; `eye` the center-eye matrices the
// G-buffer was rendered with. Units: offsets are in L·N units (dimensionless).
// Deterministic; the sparse solve is single-threaded, the pixel loops parallel.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "gbuffer/gbuffer.h"
#include "mesh/mesh.h"
#include "segment/segmentation.h"
#include "view/camera.h"

namespace st {

enum class OffsetTarget { kNearest, kMid };
enum class OffsetMethod { kSolve, kBleed };

struct OffsetOptions {
  double threshold = 0.5;  // toon threshold t on L·N
  double ratio_lo = 0.375;
  double ratio_hi = 0.625;
  // kNearest: the nearest end of the range, moved inside by `inset` of the range's width so
  // that pixel rounding and smoothing keep the segment in range; kMid: the middle.
  OffsetTarget target = OffsetTarget::kNearest;
  double inset = 0.15;
  OffsetMethod method = OffsetMethod::kSolve;
  // Screened-Poisson smoothing radius in edges: λ = smoothing² (uniform graph Laplacian).
  double smoothing = 3.0;
  int bleed_iterations = 8;  // kBleed: passes of one-ring averaging
  // A vertex is visible at its pixel when the pixel's triangle uses it, or when its depth is
  // within this fraction of the object's depth range of the G-buffer depth there.
  double visibility_tolerance = 0.005;
  int refine_iterations = 6;  // kSolve only
  // Targets are clamped to ±max_offset: L·N spans [−1, 1], a larger offset only saturates.
  double max_offset = 1.0;
  // Aggressiveness used for the second set of reported ratios (the baked default).
  double report_aggressiveness = 0.5;
};

struct OffsetResult {
  std::vector<double> offset;          // per vertex, at full strength (a = 1)
  std::vector<std::int32_t> segment;   // per vertex: assigned segment, −1 none
  std::size_t assigned_vertices = 0;
  std::vector<double> segment_target;  // per segment: the target offset finally used
  std::vector<double> ratio;           // per segment: bright fraction without offsets
  std::vector<double> ratio_offsets;   // per segment: with the smoothed offsets, a = 1
  std::vector<double> ratio_offsets_default;  // ... at a = report_aggressiveness
  double in_range = 0;                  // fractions of segments in range
  double in_range_offsets = 0;
  double in_range_offsets_default = 0;
  double max_edge_jump = 0;  // max |O_i − O_j| over mesh edges (continuity diagnostic)
};

std::string ValidateOffsetOptions(const OffsetOptions& o);

OffsetResult ComputeOffsets(const Mesh& mesh, std::span<const Eigen::Vector3d> normals,
                            const GBuffer& gbuffer, const Segmentation& segmentation,
                            const EyeView& eye, const Eigen::Vector3d& light,
                            const OffsetOptions& options = {});

// Bright fraction per segment for per-vertex offsets scaled by `aggressiveness`, on the
// G-buffer (offsets interpolated barycentrically over each pixel's triangle).
std::vector<double> MeasureRatiosWithOffsets(const Mesh& mesh, const GBuffer& gbuffer,
                                             const Segmentation& segmentation,
                                             const Eigen::Vector3d& light, double threshold,
                                             std::span<const double> offsets,
                                             double aggressiveness);

}  // namespace st
