// Apparent ridges per triangle (JDA07 §4; rtsc draw_face_app_ridges conventions, thesis §4.2).
#include "lines/apparent_ridges.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace st {
namespace {

using Eigen::Vector3d;

struct Crossing {
  Vector3d p;
  double q1;
  double T;
};

struct Context {
  const Mesh& mesh;
  const ViewDependentCurvature& vdc;
  const std::vector<double>* vertex_T;  // per-vertex T (already / fs²) or null
  double T;
  bool cull;
  bool test;
  double VertexT(std::uint32_t v) const { return vertex_T ? (*vertex_T)[v] : T; }
};

// Crossing on edge (a, b), computed with the lower index first so that both triangles of
// the edge give the same bits.
Crossing EdgeCrossing(const Context& c, std::uint32_t a, std::uint32_t b) {
  if (b < a) std::swap(a, b);
  const double ea = std::abs(c.vdc.Dt1q1[a]), eb = std::abs(c.vdc.Dt1q1[b]);
  const double sum = ea + eb;
  const double lb = sum > 0 ? ea / sum : 0.5;
  const double la = 1.0 - lb;
  return {la * c.mesh.positions[a] + lb * c.mesh.positions[b], la * c.vdc.q1[a] + lb * c.vdc.q1[b],
          la * c.VertexT(a) + lb * c.VertexT(b)};
}

double Strength(double q1, double T) {
  return q1 > T ? 1.0 - T / q1 : 0.0;
}

// One candidate segment x–y in triangle t (rtsc's draw_segment_app_ridge): dropped when
// neither end passes its threshold; with the maximum test, kept only when the gradients at
// the corners point towards the segment from both sides: with perp = n_t × (x − y), the
// corner between the two crossed edges (`mid`) must have g·perp < 0 and the other two
// g·perp > 0 (a zero gradient fails).
void Emit(const Context& c, const Tri& t, const std::array<Vector3d, 3>& g, int mid,
          const Crossing& x, const Crossing& y, std::uint32_t tri, std::vector<RidgeSegment>& out) {
  const double s0 = Strength(x.q1, x.T), s1 = Strength(y.q1, y.T);
  if (!(s0 > 0) && !(s1 > 0)) return;
  if (c.test) {
    const auto& P = c.mesh.positions;
    const Vector3d n = (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]);
    const Vector3d perp = n.cross(x.p - y.p);
    for (int k = 0; k < 3; ++k) {
      const double d = g[k].dot(perp);
      if (k == mid ? !(d < 0) : !(d > 0)) return;
    }
  }
  out.push_back({x.p, y.p, s0, s1, tri});
}

void Triangle(const Context& c, std::uint32_t f, std::vector<RidgeSegment>& out) {
  const Tri& t = c.mesh.triangles[f];
  const auto& vdc = c.vdc;
  if (c.cull && vdc.ndotv[t[0]] <= 0 && vdc.ndotv[t[1]] <= 0 && vdc.ndotv[t[2]] <= 0) return;
  // Trivial reject: no corner passes its threshold, so no interpolated value can.
  if (vdc.q1[t[0]] <= c.VertexT(t[0]) && vdc.q1[t[1]] <= c.VertexT(t[1]) &&
      vdc.q1[t[2]] <= c.VertexT(t[2]))
    return;
  std::array<Vector3d, 3> g;
  for (int k = 0; k < 3; ++k) g[k] = vdc.Dt1q1[t[k]] * vdc.t1[t[k]];
  // Edge k runs from corner k to corner k+1: a zero crossing when the gradients at its ends
  // point in opposite directions (or one is zero).
  std::array<bool, 3> z;
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    z[k] = g[k].dot(g[(k + 1) % 3]) <= 0;
    count += z[k];
  }
  if (count < 2) return;
  std::array<Crossing, 3> x;
  for (int k = 0; k < 3; ++k)
    if (z[k]) x[k] = EdgeCrossing(c, t[k], t[(k + 1) % 3]);
  if (count == 2) {
    // Edge m has no crossing: the segment runs from edge m+1 (corners m+1, m+2) to edge m+2
    // (corners m+2, m); corner m+2 lies between them.
    const int m = !z[0] ? 0 : (!z[1] ? 1 : 2);
    const int a = (m + 1) % 3, b = (m + 2) % 3;
    Emit(c, t, g, b, x[a], x[b], f, out);
    return;
  }
  // Three crossings: each to the centroid (rtsc's to_center case), tested on their own; for
  // edge k (corners k, k+1) the corner k+1 plays the middle. rtsc's order: edges 1, 2, 0.
  Crossing center;
  center.p = (c.mesh.positions[t[0]] + c.mesh.positions[t[1]] + c.mesh.positions[t[2]]) / 3.0;
  center.q1 = (vdc.q1[t[0]] + vdc.q1[t[1]] + vdc.q1[t[2]]) / 3.0;
  center.T = (c.VertexT(t[0]) + c.VertexT(t[1]) + c.VertexT(t[2])) / 3.0;
  for (int k : {1, 2, 0}) Emit(c, t, g, (k + 1) % 3, x[k], center, f, out);
}

}  // namespace

ApparentRidges FindApparentRidges(const Mesh& mesh, const CurvatureField& curv,
                                  const ViewDependentCurvature& vdc, const RidgeOptions& options) {
  assert(vdc.q1.size() == mesh.vertex_count());
  assert(options.vertex_threshold.empty() ||
         options.vertex_threshold.size() == mesh.vertex_count());
  ApparentRidges result;
  result.feature_size =
      options.feature_size > 0 ? options.feature_size : DefaultFeatureSize(mesh, curv);
  const double inv_fs2 = 1.0 / (result.feature_size * result.feature_size);
  result.T = options.threshold * inv_fs2;
  std::vector<double> vertex_T;
  if (!options.vertex_threshold.empty()) {
    vertex_T.resize(mesh.vertex_count());
    for (std::size_t v = 0; v < vertex_T.size(); ++v)
      vertex_T[v] = options.vertex_threshold[v] * inv_fs2;
  }
  const Context ctx{mesh,
                    vdc,
                    vertex_T.empty() ? nullptr : &vertex_T,
                    result.T,
                    options.cull_backfacing,
                    options.test_maximum};

  // Fixed-size blocks of triangles, each filling its own list, concatenated in block order:
  // the same output for any thread count.
  constexpr std::int64_t kBlock = 4096;
  const std::int64_t nt = static_cast<std::int64_t>(mesh.triangle_count());
  const std::int64_t nblocks = (nt + kBlock - 1) / kBlock;
  std::vector<std::vector<RidgeSegment>> blocks(nblocks);
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < nblocks; ++b) {
    const std::int64_t end = std::min(nt, (b + 1) * kBlock);
    for (std::int64_t f = b * kBlock; f < end; ++f)
      Triangle(ctx, static_cast<std::uint32_t>(f), blocks[b]);
  }
  std::size_t total = 0;
  for (const auto& b : blocks) total += b.size();
  result.segments.reserve(total);
  for (const auto& b : blocks) result.segments.insert(result.segments.end(), b.begin(), b.end());
  return result;
}

ApparentRidges FindApparentRidges(const Mesh& mesh, const CurvatureField& curv,
                                  const Eigen::Vector3d& eye, const RidgeOptions& options) {
  ViewCurvatureOptions vo;
  vo.derivative = options.derivative;
  return FindApparentRidges(mesh, curv, ComputeViewDependentCurvature(mesh, curv, eye, vo),
                            options);
}

}  // namespace st
