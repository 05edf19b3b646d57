#pragma once
// Local shading edits (thesis §4.3, after Todo et al. 2007): a scalar offset O_v per vertex
// so that the toon rule  bright ⇔ L·N + a·O > t  (Eq. 4.3, a = aggressiveness) gives every
// segment a bright fraction inside the acceptable range, where one light cannot.
// Offsets live on the mesh, so they stay on the surface when the camera or model moves.
//
// Steps (docs/shading.md), all at the aggressiveness a that is baked (the runtime shows
// what was solved for; stored O, runtime adds a·O):
//  1. per segment, from the G-buffer's L·N values at the solved light: the offset that puts
//     the desired fraction above t (a quantile; segments in range get 0, segments covered
//     by fewer than min_vertices visible vertices get none);
//  2. vertex assignment: a vertex takes the segment of the pixel it projects to when it is
//     visible there (the pixel's triangle touches the vertex, or its depth matches within a
//     tolerance); hidden and off-screen vertices get no direct value;
//  3. smoothing on the mesh (thesis Fig. 4.15): a screened Poisson solve
//     min Σ_assigned (O_v − target_v)² + λ Σ_edges (O_i − O_j)², 0 beyond `fade` rings
//     (conjugate gradients, warm-started; solve_screened_poisson.h) — or the thesis' simple
//     "bleeding" for comparison;
//  4. refinement: the per-pixel offsets interpolated from the smoothed vertex values are
//     re-measured on the G-buffer and each failing segment's target corrected by its
//     measured gain; a segment that still fails (or reaches the cap) is cut free of its
//     neighbours (OffsetBorders::kAdaptive: continuity kept only where it does not keep a
//     segment out of range), its vertices held at its target; the cut is then blended over
//     `cut_band` rings on each side (a harmonic ramp instead of a step on one edge, which
//     draws the toon boundary along triangle edges), narrowed for a segment the band
//     keeps out of range;
//  5. guarantee: a segment in range without offsets that is still pushed out is pinned (the
//     vertices under its pixels held at 0), so it is in range after, exactly as before.
//
// Every pixel measurement is the keyframe's toon evaluator (lib/toon/toon_evaluator.h: the one
// toon rule, the one barycentric interpolation, L·N in float as the GPU evaluates it), so the
// ratios this stage solves for are the ratios the report, `verify` and the renderer show.
// The toon threshold t, the ratio range and the aggressiveness a are the evaluator's
// ToonParams (the pipeline's one copy); OffsetOptions holds only how the offsets are solved.
//
// Preconditions: a repaired mesh; `toon` built from this mesh and the keyframe's G-buffer and
// segmentation (ToonEvaluator(mesh, gbuffer, segmentation, params)); `eye` the center-eye
// matrices the G-buffer was rendered with. Units: offsets are in L·N units (dimensionless).
// Deterministic for any thread count (fixed-order sums; parallel loops gather).

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mesh/mesh.h"
#include "shading/build_vertex_graph.h"
#include "shading/solve_screened_poisson.h"
#include "toon/toon_evaluator.h"
#include "view/camera.h"

namespace st {

enum class OffsetTarget { kNearest, kMid };
enum class OffsetMethod { kSolve, kBleed };
// How the smoothing treats the border between two segments (docs/shading.md "Borders"):
// kSmooth: always continuous; kCut: cut around every segment that has a target;
// kAdaptive: continuous, until a segment still misses the range after `cut_after` rounds
// (or a neighbour that was in range is pushed out): then that segment's borders are cut.
enum class OffsetBorders { kSmooth, kAdaptive, kCut };

// How the offsets are solved. The toon threshold, ratio range and the aggressiveness a the
// offsets are solved for come from the evaluator's ToonParams only: every ratio is measured
// with L·N + a·O, which is what a runtime applying the baked aggressiveness shows.
struct OffsetOptions {
  // kNearest: the nearest end of the range, moved inside by `inset` of the range's width so
  // that pixel rounding and smoothing keep the segment in range; kMid: the middle.
  OffsetTarget target = OffsetTarget::kNearest;
  double inset = 0.15;
  OffsetMethod method = OffsetMethod::kSolve;
  // Screened-Poisson smoothing radius in edges: λ = smoothing² (uniform graph Laplacian).
  double smoothing = 3.0;
  // Vertices with no segment (hidden, off-screen) get a harmonic fill; offsets fade to 0
  // over this many edge rings beyond the assigned vertices (farther ones are held at 0).
  double fade = 6.0;
  OffsetBorders borders = OffsetBorders::kAdaptive;
  int cut_after = 3;  // kAdaptive: refinement rounds before a failing segment is cut free
  // A cut is not a step: on each side of a cut border, the vertices within `cut_band` rings
  // (through their own segment) are re-solved as the harmonic interpolation between the
  // two sides' solved values (the cut segment's interior held at its target, the
  // neighbour's interior where the solve put it), so the offset ramps over up to
  // 2·cut_band + 1 edges. A segment out of range with its band — a cut one that still
  // fails, or a neighbour that was in range and is pushed out — narrows its own side by one
  // ring (after `narrow_after` failing rounds; at once when its target is at the cap), down
  // to no band; a segment's deepest ring is never in a band. 0 = hard cuts (one-edge steps).
  int cut_band = 2;
  int narrow_after = 2;
  int bleed_iterations = 8;  // kBleed: passes of one-ring averaging
  // A vertex is visible at its pixel when the pixel's triangle uses it, or when its depth is
  // within this fraction of the object's depth range of the G-buffer depth there.
  double visibility_tolerance = 0.005;
  // Segments covered by fewer visible vertices get no target (vertex offsets cannot shape
  // them; thesis §4.3 "unless the segment is not covered by vertices"), and are left out of
  // in_range_offsets_reachable.
  int min_vertices = 3;
  int refine_iterations = 10;  // kSolve only
  // What a runtime adds to L·N at the solved-for aggressiveness, |a·O|, is at most this
  // (L·N spans [−1, 1]: more only saturates); the stored O is up to max_offset / a.
  double max_offset = 1.0;
  double solver_tolerance = 1e-4;  // conjugate gradients, relative residual
  // The smoothing's preconditioner (solve_screened_poisson.h): the coarse correction on the
  // mesh graph, or Jacobi alone (the solver of sessions 3–8; the same results within the
  // stopping rule, different last bits).
  Preconditioner preconditioner = Preconditioner::kAggregation;
  // Meshes of at least this many vertices are solved in a breadth-first vertex order
  // (locality_order.h; OffsetSetup::order): the stage's per-vertex arrays and its solves'
  // rows follow it, and the results are mapped back to the mesh's vertices. Below, the
  // mesh's own order (session 12: 2^18 keeps every shared mesh and the 369k-triangle budget
  // mesh in it, bit for bit; the solver's arrays of a larger mesh no longer fit the 32 MB L3,
  // where the order decides the cost of every neighbour gather: docs/shading.md "Vertex order").
  // The order changes the solves' sums, so results move within the solver's stopping rule.
  std::size_t locality_min_vertices = std::size_t{1} << 18;
};

struct OffsetResult {
  double aggressiveness = 0;          // what the offsets were solved for
  std::vector<double> offset;         // per vertex O, stored at full strength (a runtime adds a·O)
  std::vector<std::int32_t> segment;  // per vertex: assigned segment, −1 none
  std::size_t assigned_vertices = 0;
  std::vector<std::int32_t> visible_vertices;  // per segment: vertices assigned to it
  std::vector<double> segment_target;  // per segment: the target offset finally used (O units)
  std::vector<double> ratio;           // per segment: bright fraction without offsets
  std::vector<double> ratio_offsets;   // per segment: with the offsets at a = 1
  std::vector<double> ratio_offsets_default;  // ... at a = aggressiveness (what is baked)
  double in_range = 0;                        // fractions of segments in range
  double in_range_offsets = 0;                // a = 1
  double in_range_offsets_default = 0;        // a = aggressiveness
  // At a = aggressiveness, over the segments with ≥ min_vertices visible vertices.
  double in_range_offsets_reachable = 0;
  std::size_t reachable_segments = 0;
  std::size_t cut_segments = 0;       // segments whose borders the smoothing cut
  std::size_t hard_cut_segments = 0;  // ... of which narrowed to no band (a step on one edge)
  std::size_t pinned_segments = 0;    // in-range segments held at exactly no offset
  int refine_rounds = 0;
  int solver_iterations = 0;  // conjugate-gradient iterations over all solves
  double max_edge_jump = 0;   // max |O_i − O_j| over mesh edges (continuity diagnostic)
};

std::string ValidateOffsetOptions(const OffsetOptions& o);

// The offsets at `light` for the toon params of `toon` (threshold, range, aggressiveness).
// Ratios of the result are the evaluator's (ToonEvaluator::Ratios of the same light, offsets
// and aggressiveness), in_range* its InRange shares.
OffsetResult ComputeOffsets(const Mesh& mesh, const ToonEvaluator& toon, const EyeView& eye,
                            const Eigen::Vector3d& light, const OffsetOptions& options = {});

// The stage's per-mesh record (docs/shading.md "Vertex order"): what depends on the mesh's
// triangles and the options only, and so on no keyframe — the stage's vertex numbering and the
// vertex graph built in it. Made once per mesh (the pipeline's mesh stage, before any keyframe;
// MeshAnalysis::offset_mesh) and read by every keyframe's PrepareOffsets; never changed after.
// A posed keyframe's mesh has the rest pose's triangles, so the record serves it too.
struct OffsetMesh {
  // The stage's vertex numbering (OffsetOptions::locality_min_vertices): order[i] = the mesh
  // vertex that is the stage's vertex i, rank its inverse; both empty when the stage uses the
  // mesh's numbering.
  std::vector<std::uint32_t> order, rank;
  // BuildVertexGraph(mesh) in the stage's numbering (built directly in it: build_vertex_graph.h).
  VertexGraph graph;
};

// O(triangles): the graph (parallel) and, for a mesh of at least
// options.locality_min_vertices vertices, the breadth-first order (serial walk).
OffsetMesh PrepareOffsetMesh(const Mesh& mesh, const OffsetOptions& options = {});

// The light-independent part of ComputeOffsets for one keyframe (mesh, toon evaluator, eye,
// options): what steps 2–3 build before the first solve and what no light changes — the
// vertex graph, the vertex assignment and its per-segment counts, the vertices beyond the
// fade (held at 0), each segment's own-weight gain prior, the first edge weights and the
// first assembly of the smoothing system. A caller that solves the offsets of several lights
// on one keyframe (the depth objective's candidates) prepares it once; every
// ComputeOffsets(setup, light) copies from it and never changes it, so one setup serves
// several threads at once. Refers to `mesh` and `toon` (they must outlive it); the options
// are copied. Results are the same bits as ComputeOffsets(mesh, toon, eye, light, options).
// The per-mesh part (OffsetMesh: numbering and graph) is the caller's record when given
// (shared, not copied), else made here.
struct OffsetScratchPool;  // compute_offsets.cpp
struct OffsetSetup {
  const Mesh* mesh = nullptr;
  const ToonEvaluator* toon = nullptr;
  OffsetOptions options;
  // The per-mesh record: the stage's numbering (vertices->order, ->rank) and its graph. Every
  // per-vertex member below is in the stage's numbering; results (OffsetResult) are per mesh
  // vertex.
  std::shared_ptr<const OffsetMesh> vertices;
  std::vector<std::int32_t> segment;  // per vertex: assigned segment, −1 none (step 2)
  std::size_t assigned_vertices = 0;
  std::vector<std::int32_t> visible_vertices;  // per segment: vertices assigned to it
  // Per segment its assigned vertices, ascending (CSR: segment s owns
  // segment_vertex[segment_vertex_begin[s] .. segment_vertex_begin[s + 1])).
  std::vector<std::uint32_t> segment_vertex_begin, segment_vertex;
  std::vector<std::uint8_t> reachable;  // per segment: ≥ min_vertices visible vertices
  std::vector<double> own_weight;       // per segment: the refinement's a-priori gain
  // The first smoothing system: data weight 1 on assigned vertices; the vertices beyond
  // `fade` rings held at 0 (`far`); λ on every edge, 0 across borders of segments cut from
  // the start (OffsetBorders::kCut: every segment); `held` = far or of a cut segment; and
  // the solver's compact system assembled for it (empty when nothing is solved: a = 0 or
  // OffsetMethod::kBleed).
  std::vector<double> data_weight, edge_weight;
  std::vector<std::uint8_t> cut, far, held;
  ScreenedPoissonWorkspace assembled;
  // The blend of the cut borders' weights (harmonic on the uniform Laplacian: 1 on every edge,
  // no data weight), the same for every light.
  std::vector<double> unit_weight, no_weight;
  // What ComputeOffsets(setup, light) allocates and fills (the solves' workspaces, the
  // refinement's arrays), kept for the next call on this setup — one, the last returned — so
  // that later lights reuse it instead of allocating, zero-filling and first-touching it again
  // (session 12). Thread-safe (a call that finds none makes its own); never changes a result
  // (a reused scratch gives a fresh one's bits); freed with the setup (a copy shares it).
  std::shared_ptr<OffsetScratchPool> scratch;
};

// `mesh_record`: PrepareOffsetMesh(mesh, options) of this mesh (or of the mesh whose
// triangles it has), or null.
OffsetSetup PrepareOffsets(const Mesh& mesh, const ToonEvaluator& toon, const EyeView& eye,
                           const OffsetOptions& options = {},
                           std::shared_ptr<const OffsetMesh> mesh_record = nullptr);

// The offsets at `light` from a prepared setup (PrepareOffsets): identical results to the
// overload above, without its light-independent work.
OffsetResult ComputeOffsets(const OffsetSetup& setup, const Eigen::Vector3d& light);

}  // namespace st
