// Local shading edits (thesis §4.3) on the case the thesis built them for: a sphere with
// dents on several sides (Fig. 4.7), where no single light puts a shading line on every dent.
#include <gtest/gtest.h>

#include <thread>

#include "core/parallel.h"
#include "curvature/curvature.h"
#include "gbuffer/render_gbuffer.h"
#include "segment/segment_gbuffer.h"
#include "shading/compute_offsets.h"
#include "support/shapes.h"
#include "toon/toon_evaluator.h"

namespace st {
namespace {

struct Scene {
  Mesh mesh;
  CurvatureField curv;
  StereoRig rig;
  EyeView center;
  GBuffer g;
  Segmentation seg;
};

Scene MakeMultiDentScene(int size = 1024) {
  Scene s;
  s.mesh = test::DentedSphere(1.0, 5,
                              {{Eigen::Vector3d(0.5, 0.45, 1), 0.42, 0.12},
                               {Eigen::Vector3d(-0.6, -0.35, 1), 0.42, 0.12},
                               {Eigen::Vector3d(0.75, -0.6, 0.6), 0.4, 0.12},
                               {Eigen::Vector3d(0, 0, -1), 0.5, 0.12}});
  s.curv = ComputeCurvature(s.mesh);
  Keyframe kf;
  kf.eye = {0, 0, 3.2};
  s.rig.center = MakeCamera(kf, ComputeBounds(s.mesh));
  s.rig.ipd = 0.06;
  s.rig.convergence = 3.2;
  s.center = s.rig.View(Eye::kCenter, 1.0);
  auto g = RenderGBuffer(s.mesh, s.curv.normal, s.curv.K_smooth, s.center, size, size);
  EXPECT_TRUE(g.ok()) << g.status().message();
  s.g = std::move(*g);
  s.seg = SegmentGBuffer(s.g, {}, s.mesh.triangles);
  return s;
}

// The offsets at the front light, through the scene's toon evaluator for `toon` (the toon
// threshold, ratio range and aggressiveness come from there only).
OffsetResult Offsets(const Scene& s, const OffsetOptions& o = {}, const ToonParams& toon = {}) {
  const ToonEvaluator ev(s.mesh, s.g, s.seg, toon);
  return ComputeOffsets(s.mesh, ev, s.center, s.center.position, o);
}

const Scene& SharedScene() {
  static const Scene s = MakeMultiDentScene();
  return s;
}

TEST(Offsets, SceneHasSeveralSegments) {
  const Scene& s = SharedScene();
  // Body + per visible dent a bowl and a saddle ring.
  EXPECT_GE(s.seg.count(), 5u);
}

TEST(Offsets, FrontLightFailsOffsetsFix) {
  const Scene& s = SharedScene();
  const ToonParams o;
  OffsetResult r = Offsets(s);
  EXPECT_EQ(r.aggressiveness, o.aggressiveness);
  // Front light: mostly bright, so some segment is out of range without offsets.
  EXPECT_LT(r.in_range, 1.0);
  // At the aggressiveness they were solved for, every segment the mesh's vertices cover is
  // in range (measured on the G-buffer, not assumed). Thin slivers along the silhouette
  // with a handful of vertices cannot be reached by vertex offsets (thesis §4.3: "unless
  // the segment is not covered by vertices"); they are counted, not asserted.
  int checked = 0, out_before = 0;
  for (std::size_t k = 0; k < r.ratio_offsets_default.size(); ++k) {
    if (r.visible_vertices[k] < 30) continue;
    ++checked;
    if (r.ratio[k] < o.ratio_lo || r.ratio[k] > o.ratio_hi) ++out_before;
    EXPECT_GE(r.ratio_offsets_default[k], o.ratio_lo) << "segment " << k;
    EXPECT_LE(r.ratio_offsets_default[k], o.ratio_hi) << "segment " << k;
  }
  EXPECT_GE(checked, 5);     // body, and bowl + ring of the visible dents
  EXPECT_GE(out_before, 4);  // front light fails most of them
  EXPECT_GT(r.in_range_offsets_default, r.in_range);
  EXPECT_GE(r.in_range_offsets_reachable, 0.95);
  EXPECT_GT(r.assigned_vertices, s.mesh.positions.size() / 4);
}

// The runtime's view of the result, measured independently of lib/toon: per G-buffer pixel,
// L·N in double from the pixel's position and normal, O interpolated with the pixel's own
// barycentric weights (area ratios of the sub-triangles, not the evaluator's projection), and
// the rule L·N + a·O > t at the baked aggressiveness gives the ratios the solver reported
// (up to pixels on the very boundary, where float and double round differently).
TEST(Offsets, IndependentToonRuleAtTheBakedAggressivenessShowsWhatWasSolved) {
  const Scene& s = SharedScene();
  const Eigen::Vector3d light = s.center.position;
  for (double a : {0.5, 1.0}) {
    ToonParams o;
    o.aggressiveness = a;
    const OffsetResult r = Offsets(s, {}, o);
    std::vector<double> bright(s.seg.count(), 0), total(s.seg.count(), 0);
    for (std::size_t i = 0; i < s.g.pixel_count(); ++i) {
      const std::int32_t l = s.seg.label[i];
      if (l < 0) continue;
      const Tri& t = s.mesh.triangles[s.g.triangle[i]];
      const Eigen::Vector3d p = s.g.position[i].cast<double>();
      const Eigen::Vector3d& A = s.mesh.positions[t[0]];
      const Eigen::Vector3d& B = s.mesh.positions[t[1]];
      const Eigen::Vector3d& C = s.mesh.positions[t[2]];
      const Eigen::Vector3d n = (B - A).cross(C - A);
      const double area = n.squaredNorm();
      double w[3] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
      if (area > 0) {
        w[0] = (C - B).cross(p - B).dot(n) / area;
        w[1] = (A - C).cross(p - C).dot(n) / area;
        w[2] = 1 - w[0] - w[1];
      }
      const double off = w[0] * r.offset[t[0]] + w[1] * r.offset[t[1]] + w[2] * r.offset[t[2]];
      const double dot = (light - p).normalized().dot(s.g.normal[i].cast<double>());
      ++total[l];
      bright[l] += dot + a * off > o.threshold;
    }
    for (std::size_t k = 0; k < s.seg.count(); ++k) {
      if (r.visible_vertices[k] < 30) continue;
      const double ratio = bright[k] / total[k];
      EXPECT_NEAR(ratio, r.ratio_offsets_default[k], 0.002) << "a " << a << ", segment " << k;
      EXPECT_GE(ratio, o.ratio_lo - 0.002) << "a " << a << ", segment " << k;
      EXPECT_LE(ratio, o.ratio_hi + 0.002) << "a " << a << ", segment " << k;
    }
  }
}

TEST(Offsets, SegmentsInRangeStayInRange) {
  const Scene& s = SharedScene();
  for (OffsetBorders b : {OffsetBorders::kSmooth, OffsetBorders::kAdaptive, OffsetBorders::kCut}) {
    OffsetOptions o;
    o.borders = b;
    o.smoothing = 6;  // wide smoothing: neighbours' targets reach far into each segment
    const OffsetResult r = Offsets(s, o);
    const ToonParams t;
    for (std::size_t k = 0; k < r.ratio.size(); ++k)
      if (r.ratio[k] >= t.ratio_lo && r.ratio[k] <= t.ratio_hi) {
        EXPECT_GE(r.ratio_offsets_default[k], t.ratio_lo) << int(b) << " segment " << k;
        EXPECT_LE(r.ratio_offsets_default[k], t.ratio_hi) << int(b) << " segment " << k;
      }
    EXPECT_GE(r.in_range_offsets_default, r.in_range);
  }
}

TEST(Offsets, ZeroAggressivenessStoresNoOffsets) {
  const Scene& s = SharedScene();
  ToonParams o;
  o.aggressiveness = 0;
  const OffsetResult r = Offsets(s, {}, o);
  for (double x : r.offset) ASSERT_EQ(x, 0.0);
  EXPECT_EQ(r.ratio_offsets_default, r.ratio);
}

TEST(Offsets, FarSideVerticesAreNeverAssigned) {
  const Scene& s = SharedScene();
  OffsetResult r = Offsets(s);
  std::size_t far = 0;
  for (std::size_t v = 0; v < s.mesh.positions.size(); ++v) {
    if (s.mesh.positions[v].z() < -0.05) {  // the hemisphere facing away from the eye
      ++far;
      EXPECT_EQ(r.segment[v], -1) << "vertex " << v;
    }
  }
  EXPECT_GT(far, 1000u);
}

TEST(Offsets, SmoothingBoundsTheJumpsAcrossEdges) {
  const Scene& s = SharedScene();
  OffsetOptions sharp;
  sharp.smoothing = 0;
  sharp.refine_iterations = 0;
  OffsetOptions smooth;
  OffsetResult a = Offsets(s, sharp);
  OffsetResult b = Offsets(s, smooth);
  double max_abs = 0;
  for (double x : b.offset) max_abs = std::max(max_abs, std::abs(x));
  ASSERT_GT(a.max_edge_jump, 0.05);
  EXPECT_LT(b.max_edge_jump, 0.5 * a.max_edge_jump);
  EXPECT_LT(b.max_edge_jump, 0.35 * max_abs);
  for (double x : b.offset) ASSERT_TRUE(std::isfinite(x));
}

// A cut is blended over a band of rings on each side (docs/shading.md "Borders"): with
// every border cut, the band lowers the largest step of what a runtime adds across one edge
// against hard cuts, keeps the segments that were in range in range, and reaches the range
// where hard cuts do.
TEST(Offsets, CutBordersBlendOverABand) {
  const Scene& s = SharedScene();
  OffsetOptions hard;
  hard.borders = OffsetBorders::kCut;
  hard.cut_band = 0;
  OffsetOptions band = hard;
  band.cut_band = 2;
  const OffsetResult a = Offsets(s, hard);
  const OffsetResult b = Offsets(s, band);
  // Over the edges between two visible vertices, where the steps are seen.
  auto visible_jump = [&](const OffsetResult& r) {
    double m = 0;
    for (const Tri& t : s.mesh.triangles)
      for (int e = 0; e < 3; ++e) {
        const auto u = t[e], v = t[(e + 1) % 3];
        if (r.segment[u] >= 0 && r.segment[v] >= 0)
          m = std::max(m, std::abs(r.offset[u] - r.offset[v]));
      }
    return m;
  };
  ASSERT_GT(visible_jump(a), 0.2);  // hard cuts step
  EXPECT_LT(visible_jump(b), 0.75 * visible_jump(a));
  EXPECT_EQ(a.hard_cut_segments, a.cut_segments);
  EXPECT_LT(b.hard_cut_segments, b.cut_segments);
  EXPECT_GE(b.in_range_offsets_reachable, a.in_range_offsets_reachable);
  for (std::size_t k = 0; k < b.ratio.size(); ++k)
    if (RatioInRange(b.ratio[k], ToonParams{})) {
      EXPECT_TRUE(RatioInRange(b.ratio_offsets_default[k], ToonParams{})) << "segment " << k;
    }
}

TEST(Offsets, BleedOptionRunsAndIsWeakerThanSolve) {
  const Scene& s = SharedScene();
  OffsetOptions bleed;
  bleed.method = OffsetMethod::kBleed;
  OffsetResult b = Offsets(s, bleed);
  OffsetResult p = Offsets(s);
  EXPECT_GT(b.in_range_offsets_default, b.in_range);                  // bleeding helps ...
  EXPECT_GE(p.in_range_offsets_default, b.in_range_offsets_default);  // ... the solve more
}

TEST(Offsets, DeterministicAcrossRunsAndThreads) {
  const Scene& s = SharedScene();
  SetThreadCount(1);
  OffsetResult a = Offsets(s);
  SetThreadCount(2);
  OffsetResult b = Offsets(s);
  OffsetResult c = Offsets(s);
  SetThreadCount(0);
  EXPECT_EQ(a.offset, b.offset);
  EXPECT_EQ(b.offset, c.offset);
  EXPECT_EQ(a.ratio_offsets, b.ratio_offsets);
}

// One prepared setup (the depth objective's per-keyframe setup) serves several lights, in any
// order and from two threads at once, with the bits of a fresh ComputeOffsets per light: the
// setup holds nothing a light changes, and the scratch it keeps for later calls (session 12:
// the calls in reverse order reuse the first one's, the two threads one each) gives a fresh
// scratch's bits. Lights chosen so that the rounds cut, narrow and pin.
TEST(Offsets, PreparedSetupServesEveryLightWithFreshBits) {
  const Scene& s = SharedScene();
  const ToonEvaluator ev(s.mesh, s.g, s.seg, ToonParams{});
  const std::vector<Eigen::Vector3d> lights = {s.center.position, Eigen::Vector3d(2.5, 1.5, 2.0),
                                               Eigen::Vector3d(-2.0, -0.5, 2.5)};
  auto same = [](const OffsetResult& a, const OffsetResult& b) {
    EXPECT_EQ(a.offset, b.offset);
    EXPECT_EQ(a.segment, b.segment);
    EXPECT_EQ(a.segment_target, b.segment_target);
    EXPECT_EQ(a.ratio_offsets_default, b.ratio_offsets_default);
    EXPECT_EQ(a.visible_vertices, b.visible_vertices);
    EXPECT_EQ(a.solver_iterations, b.solver_iterations);
    EXPECT_EQ(a.cut_segments, b.cut_segments);
    EXPECT_EQ(a.pinned_segments, b.pinned_segments);
    EXPECT_EQ(a.refine_rounds, b.refine_rounds);
  };
  for (OffsetBorders borders : {OffsetBorders::kAdaptive, OffsetBorders::kCut}) {
    OffsetOptions o;
    o.borders = borders;
    std::vector<OffsetResult> fresh;
    std::size_t cuts = 0;
    for (const auto& l : lights) {
      fresh.push_back(ComputeOffsets(s.mesh, ev, s.center, l, o));
      cuts += fresh.back().cut_segments;
    }
    EXPECT_GT(cuts, 0u);  // the refinement's state (cuts, bands) was exercised
    const OffsetSetup setup = PrepareOffsets(s.mesh, ev, s.center, o);
    for (std::size_t i = lights.size(); i-- > 0;) same(ComputeOffsets(setup, lights[i]), fresh[i]);
    OffsetResult a, b;
    std::thread t([&] { a = ComputeOffsets(setup, lights[1]); });
    b = ComputeOffsets(setup, lights[2]);
    t.join();
    same(a, fresh[1]);
    same(b, fresh[2]);
    // The per-mesh record (PrepareOffsetMesh), made once and shared by two keyframes' setups
    // (here two setups of one keyframe), gives the same bits as a setup that makes its own.
    const auto record = std::make_shared<const OffsetMesh>(PrepareOffsetMesh(s.mesh, o));
    const OffsetSetup first = PrepareOffsets(s.mesh, ev, s.center, o, record);
    const OffsetSetup second = PrepareOffsets(s.mesh, ev, s.center, o, record);
    EXPECT_EQ(first.vertices.get(), record.get());
    same(ComputeOffsets(first, lights[0]), fresh[0]);
    same(ComputeOffsets(second, lights[2]), fresh[2]);
  }
}

// The breadth-first stage order (OffsetOptions::locality_min_vertices, forced on here: the
// default keeps meshes this small in their own order) solves the same problem with its sums
// in another order: results are per mesh vertex, and agree with the mesh order's within the
// solver's accuracy; the bits are the same for any thread count. An order left unmapped (the
// stage's numbering taken for the mesh's) moves offsets by their whole range.
TEST(Offsets, BreadthFirstStageOrderGivesTheMeshOrdersOffsets) {
  const Scene& s = SharedScene();
  const ToonEvaluator ev(s.mesh, s.g, s.seg, ToonParams{});
  const std::vector<Eigen::Vector3d> lights = {s.center.position, Eigen::Vector3d(2.5, 1.5, 2.0)};
  for (const auto& light : lights) {
    OffsetOptions mesh_order, bfs;
    bfs.locality_min_vertices = 0;
    const OffsetResult a = ComputeOffsets(s.mesh, ev, s.center, light, mesh_order);
    SetThreadCount(1);
    const OffsetResult b = ComputeOffsets(s.mesh, ev, s.center, light, bfs);
    SetThreadCount(2);
    const OffsetResult c = ComputeOffsets(s.mesh, ev, s.center, light, bfs);
    SetThreadCount(0);
    EXPECT_EQ(b.offset, c.offset);
    // From the per-mesh record (the order and the graph built in it, once per mesh): the same.
    const auto record = std::make_shared<const OffsetMesh>(PrepareOffsetMesh(s.mesh, bfs));
    ASSERT_EQ(record->order.size(), s.mesh.vertex_count());
    const OffsetResult d = ComputeOffsets(PrepareOffsets(s.mesh, ev, s.center, bfs, record), light);
    EXPECT_EQ(b.offset, d.offset);
    EXPECT_EQ(b.segment_target, d.segment_target);
    EXPECT_EQ(b.solver_iterations, d.solver_iterations);
    EXPECT_EQ(b.segment_target, c.segment_target);
    EXPECT_EQ(a.segment, b.segment);  // the assignment, per mesh vertex
    EXPECT_EQ(a.visible_vertices, b.visible_vertices);
    EXPECT_EQ(a.ratio, b.ratio);
    EXPECT_EQ(a.in_range_offsets_default, b.in_range_offsets_default);
    EXPECT_EQ(a.cut_segments, b.cut_segments);
    ASSERT_EQ(a.offset.size(), b.offset.size());
    double lo = 0, hi = 0, diff = 0;
    for (std::size_t v = 0; v < a.offset.size(); ++v) {
      lo = std::min(lo, a.offset[v]), hi = std::max(hi, a.offset[v]);
      diff = std::max(diff, std::abs(a.offset[v] - b.offset[v]));
    }
    EXPECT_GT(hi - lo, 0.1);
    // Storage quanta (10 bits over the range): the stopping rule leaves ≲ 0.2 of one each way.
    EXPECT_LT(diff / ((hi - lo) / 1023), 2.0) << "light " << light.transpose();
    for (std::size_t seg = 0; seg < a.ratio_offsets_default.size(); ++seg)
      EXPECT_NEAR(a.ratio_offsets_default[seg], b.ratio_offsets_default[seg], 0.01) << seg;
  }
}

TEST(Offsets, OptionValidation) {
  OffsetOptions o;
  EXPECT_TRUE(ValidateOffsetOptions(o).empty());
  o.inset = 0.7;
  EXPECT_FALSE(ValidateOffsetOptions(o).empty());
  o = {};
  o.smoothing = -1;
  EXPECT_FALSE(ValidateOffsetOptions(o).empty());
  o = {};
  o.cut_band = -1;
  EXPECT_FALSE(ValidateOffsetOptions(o).empty());
}

}  // namespace
}  // namespace st
