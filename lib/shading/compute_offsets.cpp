// Local shading edits: thesis §4.3 (Eq. 4.3, Figs. 4.14–4.16), after Todo et al. 2007.
// See compute_offsets.h for the steps; docs/shading.md for what differs from the thesis.
#include "shading/compute_offsets.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cassert>
#include <cmath>

namespace st {
namespace {

// Per covered pixel: its triangle, barycentric weights and L·N at the light. Computed once;
// every measurement after that is a gather over three vertex offsets.
struct PixelSample {
  std::int32_t tri;
  float b0, b1, b2;
  float dot;
  std::int32_t segment;
};

std::vector<PixelSample> SamplePixels(const Mesh& mesh, const GBuffer& g,
                                      const Segmentation& seg, const Eigen::Vector3d& light) {
  const std::int64_t n = static_cast<std::int64_t>(g.pixel_count());
  std::vector<PixelSample> out(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    PixelSample s{-1, 0, 0, 0, 0, -1};
    const std::int32_t t = g.triangle[i];
    if (t >= 0 && static_cast<std::size_t>(t) < mesh.triangles.size()) {
      const Tri& tr = mesh.triangles[t];
      const Eigen::Vector3d p = g.position[i].cast<double>();
      const Eigen::Vector3d a = mesh.positions[tr[0]], b = mesh.positions[tr[1]],
                            c = mesh.positions[tr[2]];
      // Barycentrics of p projected onto the triangle's plane (p lies on it up to float
      // rounding); clamped so rounding at edges cannot extrapolate.
      const Eigen::Vector3d v0 = b - a, v1 = c - a, v2 = p - a;
      const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1);
      const double d20 = v2.dot(v0), d21 = v2.dot(v1);
      const double den = d00 * d11 - d01 * d01;
      double w1 = 1.0 / 3, w2 = 1.0 / 3;
      if (den > 0) {
        w1 = (d11 * d20 - d01 * d21) / den;
        w2 = (d00 * d21 - d01 * d20) / den;
      }
      w1 = std::clamp(w1, 0.0, 1.0);
      w2 = std::clamp(w2, 0.0, 1.0 - w1);
      const Eigen::Vector3d l = (light - p).normalized();
      s.tri = t;
      s.b0 = static_cast<float>(1 - w1 - w2);
      s.b1 = static_cast<float>(w1);
      s.b2 = static_cast<float>(w2);
      s.dot = static_cast<float>(l.dot(g.normal[i].cast<double>()));
      s.segment = seg.label[i];
    }
    out[static_cast<std::size_t>(i)] = s;
  }
  return out;
}

float PixelOffset(const Mesh& mesh, const PixelSample& s, std::span<const double> off) {
  const Tri& tr = mesh.triangles[s.tri];
  return static_cast<float>(s.b0 * off[tr[0]] + s.b1 * off[tr[1]] + s.b2 * off[tr[2]]);
}

// Bright pixels per segment; chunked per row so the sums are exact integers in any order.
std::vector<double> Ratios(const Mesh& mesh, const Segmentation& seg,
                           const std::vector<PixelSample>& px, double t,
                           std::span<const double> off, double a) {
  const std::size_t ns = seg.count();
  std::vector<std::int64_t> bright(ns, 0), total(ns, 0);
  for (std::size_t i = 0; i < px.size(); ++i) {
    const PixelSample& s = px[i];
    if (s.segment < 0) continue;
    float v = s.dot;
    if (!off.empty() && a != 0) v += static_cast<float>(a) * PixelOffset(mesh, s, off);
    ++total[s.segment];
    if (v > t) ++bright[s.segment];
  }
  std::vector<double> r(ns, 0);
  for (std::size_t k = 0; k < ns; ++k)
    r[k] = total[k] ? static_cast<double>(bright[k]) / static_cast<double>(total[k]) : 0;
  return r;
}

double InRange(const std::vector<double>& r, double lo, double hi) {
  if (r.empty()) return 1.0;
  std::size_t n = 0;
  for (double x : r)
    if (x >= lo && x <= hi) ++n;
  return static_cast<double>(n) / static_cast<double>(r.size());
}

// Desired bright fraction for a segment whose current fraction is r.
double Desired(double r, const OffsetOptions& o) {
  const double w = o.ratio_hi - o.ratio_lo;
  if (o.target == OffsetTarget::kMid) return 0.5 * (o.ratio_lo + o.ratio_hi);
  if (r < o.ratio_lo) return o.ratio_lo + o.inset * w;
  return o.ratio_hi - o.inset * w;
}

// The offset c such that a fraction `want` of `values` (+c) lies above t: c = t − q with q
// the (1 − want) quantile. nth_element on a scratch copy: O(n), deterministic.
double QuantileOffset(std::vector<float>& values, double want, double t) {
  if (values.empty()) return 0;
  const std::size_t n = values.size();
  // Pixels strictly above q are bright; choose q between two order statistics so that
  // round(want·n) pixels exceed it.
  const std::size_t keep = static_cast<std::size_t>(std::llround(want * static_cast<double>(n)));
  if (keep == 0) {
    const float mx = *std::max_element(values.begin(), values.end());
    return t - mx;
  }
  if (keep >= n) {
    const float mn = *std::min_element(values.begin(), values.end());
    return t - mn + 1e-4;
  }
  const std::size_t k = n - keep;  // values[k..n) bright
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  const float hi = values[k];
  const float lo = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k));
  return t - 0.5 * (static_cast<double>(lo) + static_cast<double>(hi));
}

struct Edges {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> e;  // unique, i < j
};

Edges MeshEdges(const Mesh& mesh) {
  Edges out;
  out.e.reserve(mesh.triangles.size() * 3);
  for (const Tri& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      out.e.emplace_back(a, b);
    }
  std::sort(out.e.begin(), out.e.end());
  out.e.erase(std::unique(out.e.begin(), out.e.end()), out.e.end());
  return out;
}

}  // namespace

std::string ValidateOffsetOptions(const OffsetOptions& o) {
  if (!(o.ratio_lo >= 0 && o.ratio_hi <= 1 && o.ratio_lo <= o.ratio_hi))
    return "ratio range must satisfy 0 <= LO <= HI <= 1";
  if (!(o.inset >= 0 && o.inset <= 0.5)) return "offset inset must be in [0, 0.5]";
  if (!(o.smoothing >= 0 && std::isfinite(o.smoothing))) return "--offset-smoothing must be >= 0";
  if (o.bleed_iterations < 0) return "bleed iterations must be >= 0";
  if (!(o.visibility_tolerance > 0)) return "visibility tolerance must be > 0";
  if (o.refine_iterations < 0) return "refine iterations must be >= 0";
  return {};
}

std::vector<double> MeasureRatiosWithOffsets(const Mesh& mesh, const GBuffer& gbuffer,
                                             const Segmentation& segmentation,
                                             const Eigen::Vector3d& light, double threshold,
                                             std::span<const double> offsets,
                                             double aggressiveness) {
  const auto px = SamplePixels(mesh, gbuffer, segmentation, light);
  return Ratios(mesh, segmentation, px, threshold, offsets, aggressiveness);
}

OffsetResult ComputeOffsets(const Mesh& mesh, std::span<const Eigen::Vector3d> normals,
                            const GBuffer& g, const Segmentation& seg, const EyeView& eye,
                            const Eigen::Vector3d& light, const OffsetOptions& o) {
  assert(ValidateOffsetOptions(o).empty());
  assert(normals.size() == mesh.positions.size());
  (void)normals;
  const std::size_t nv = mesh.positions.size();
  const std::size_t ns = seg.count();
  OffsetResult r;
  r.offset.assign(nv, 0.0);
  r.segment.assign(nv, -1);
  r.segment_target.assign(ns, 0.0);

  const std::vector<PixelSample> px = SamplePixels(mesh, g, seg, light);
  r.ratio = Ratios(mesh, seg, px, o.threshold, {}, 0);
  r.in_range = InRange(r.ratio, o.ratio_lo, o.ratio_hi);

  // Pixels of each segment, for the quantiles.
  std::vector<std::vector<std::uint32_t>> seg_pixels(ns);
  for (std::size_t i = 0; i < px.size(); ++i)
    if (px[i].segment >= 0) seg_pixels[px[i].segment].push_back(static_cast<std::uint32_t>(i));

  // Step 1: per-segment offsets (thesis §4.3: "the dot products ... are sorted ... the
  // offset is the difference between the threshold and the dot product of the percentile").
  std::vector<float> scratch;
  for (std::size_t s = 0; s < ns; ++s) {
    const double rr = r.ratio[s];
    if (rr >= o.ratio_lo && rr <= o.ratio_hi) continue;
    scratch.clear();
    for (auto i : seg_pixels[s]) scratch.push_back(px[i].dot);
    r.segment_target[s] =
        std::clamp(QuantileOffset(scratch, Desired(rr, o), o.threshold), -o.max_offset, o.max_offset);
  }

  // Step 2: vertex assignment through the center eye.
  double dmin = INFINITY, dmax = -INFINITY;
  for (std::size_t i = 0; i < g.pixel_count(); ++i)
    if (g.covered(i)) {
      dmin = std::min(dmin, static_cast<double>(g.depth[i]));
      dmax = std::max(dmax, static_cast<double>(g.depth[i]));
    }
  const double tol = o.visibility_tolerance * std::max(dmax - dmin, 1e-12);
  const Eigen::Matrix4d vp = eye.projection * eye.view;
  {
    // Triangles using each vertex are needed for the "pixel's triangle touches the vertex"
    // test; the three corners of the pixel's triangle are compared directly instead.
    const std::int64_t n = static_cast<std::int64_t>(nv);
#pragma omp parallel for schedule(static)
    for (std::int64_t v = 0; v < n; ++v) {
      const Eigen::Vector3d& p = mesh.positions[v];
      const Eigen::Vector4d c = vp * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
      if (!(c.w() > 0)) continue;
      const double nx = c.x() / c.w(), ny = c.y() / c.w();
      const double fx = (nx + 1) * 0.5 * g.width, fy = (1 - ny) * 0.5 * g.height;
      if (!(fx >= 0 && fx < g.width && fy >= 0 && fy < g.height)) continue;
      const std::size_t i = static_cast<std::size_t>(static_cast<int>(fy)) * g.width +
                            static_cast<std::size_t>(static_cast<int>(fx));
      if (!g.covered(i) || seg.label[i] < 0) continue;
      const Tri& tr = mesh.triangles[g.triangle[i]];
      const bool touches = tr[0] == v || tr[1] == v || tr[2] == v;
      const double depth = (p - eye.position).dot(eye.forward);
      if (!touches && std::abs(depth - g.depth[i]) > tol) continue;
      r.segment[v] = seg.label[i];
    }
  }
  for (auto s : r.segment)
    if (s >= 0) ++r.assigned_vertices;

  const Edges edges = MeshEdges(mesh);
  auto fill_targets = [&](std::vector<double>& target) {
    target.assign(nv, 0.0);
    for (std::size_t v = 0; v < nv; ++v)
      if (r.segment[v] >= 0) target[v] = r.segment_target[r.segment[v]];
  };
  std::vector<double> target;

  if (o.method == OffsetMethod::kBleed) {
    // Thesis §4.3: "the offset of each vertex 'bleeds' to its neighbouring vertices".
    fill_targets(target);
    std::vector<double> cur = target, sum(nv), cnt(nv);
    for (int it = 0; it < o.bleed_iterations; ++it) {
      std::fill(sum.begin(), sum.end(), 0.0);
      std::fill(cnt.begin(), cnt.end(), 0.0);
      for (const auto& [a, b] : edges.e) {
        sum[a] += cur[b];
        sum[b] += cur[a];
        cnt[a] += 1;
        cnt[b] += 1;
      }
      for (std::size_t v = 0; v < nv; ++v) cur[v] = (cur[v] + sum[v]) / (1 + cnt[v]);
    }
    r.offset = cur;
  } else {
    // Screened Poisson: (W + λL) O = W·target. W = 1 on assigned vertices; a tiny ridge
    // keeps parts with no assigned vertex at 0 instead of singular.
    const double lambda = o.smoothing * o.smoothing;
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(nv + 4 * edges.e.size());
    std::vector<double> diag(nv, 1e-9 * std::max(lambda, 1.0));
    for (std::size_t v = 0; v < nv; ++v)
      if (r.segment[v] >= 0) diag[v] += 1.0;
    for (const auto& [a, b] : edges.e) {
      diag[a] += lambda;
      diag[b] += lambda;
      trip.emplace_back(a, b, -lambda);
      trip.emplace_back(b, a, -lambda);
    }
    for (std::size_t v = 0; v < nv; ++v) trip.emplace_back(v, v, diag[v]);
    Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(nv), static_cast<Eigen::Index>(nv));
    A.setFromTriplets(trip.begin(), trip.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    Eigen::VectorXd rhs(static_cast<Eigen::Index>(nv));
    auto solve = [&]() {
      fill_targets(target);
      for (std::size_t v = 0; v < nv; ++v) rhs[v] = r.segment[v] >= 0 ? target[v] : 0.0;
      Eigen::VectorXd x = ldlt.solve(rhs);
      for (std::size_t v = 0; v < nv; ++v) r.offset[v] = std::isfinite(x[v]) ? x[v] : 0.0;
    };
    solve();
    // Step 4: re-measure with the interpolated smoothed offsets, correct each segment that
    // is (or was pushed) out of range by the quantile of L·N + O over its own pixels. The
    // smoothing passes only part of a target change through to a small segment's pixels
    // (its neighbours pull back), so each correction is divided by the segment's measured
    // gain: mean pixel offset over target, clamped to [0.1, 1].
    std::vector<double> mean_px(ns, 0.0);
    auto measure_means = [&]() {
      for (std::size_t s = 0; s < ns; ++s) {
        double sum = 0;
        for (auto i : seg_pixels[s]) sum += PixelOffset(mesh, px[i], r.offset);
        mean_px[s] = seg_pixels[s].empty() ? 0 : sum / static_cast<double>(seg_pixels[s].size());
      }
    };
    for (int it = 0; it < o.refine_iterations; ++it) {
      const auto now = Ratios(mesh, seg, px, o.threshold, r.offset, 1.0);
      measure_means();
      bool changed = false;
      for (std::size_t s = 0; s < ns; ++s) {
        if (now[s] >= o.ratio_lo && now[s] <= o.ratio_hi) continue;
        scratch.clear();
        for (auto i : seg_pixels[s]) scratch.push_back(px[i].dot + PixelOffset(mesh, px[i], r.offset));
        const double c = QuantileOffset(scratch, Desired(now[s], o), o.threshold);
        const double tgt = r.segment_target[s];
        double gain = 1.0;
        if (std::abs(tgt) > 1e-6) gain = std::clamp(mean_px[s] / tgt, 0.1, 1.0);
        const double next = std::clamp(tgt + c / gain, -o.max_offset, o.max_offset);
        if (next != tgt) {
          r.segment_target[s] = next;
          changed = true;
        }
      }
      if (!changed) break;
      solve();
    }
  }

  r.ratio_offsets = Ratios(mesh, seg, px, o.threshold, r.offset, 1.0);
  r.ratio_offsets_default = Ratios(mesh, seg, px, o.threshold, r.offset, o.report_aggressiveness);
  r.in_range_offsets = InRange(r.ratio_offsets, o.ratio_lo, o.ratio_hi);
  r.in_range_offsets_default = InRange(r.ratio_offsets_default, o.ratio_lo, o.ratio_hi);
  for (const auto& [a, b] : edges.e)
    r.max_edge_jump = std::max(r.max_edge_jump, std::abs(r.offset[a] - r.offset[b]));
  return r;
}

}  // namespace st
