#include "bake_test_util.h"

#include <algorithm>
#include <cmath>

#include "bake/make_baked_asset.h"
#include "curvature/curvature.h"

namespace st::test {

BakedAsset MakeAsset(const Mesh& mesh, int keyframes) {
  const CurvatureField c = ComputeCurvature(mesh);
  BakedAsset a = BakedAssetFromMesh(mesh, c);
  const Bounds b = ComputeBounds(mesh);
  for (int k = 0; k < keyframes; ++k) {
    BakedKeyframe f;
    f.time = 0.5 * k;
    f.camera.eye = b.center() + Eigen::Vector3d(std::sin(k), 0.1 * k, std::cos(k)) * 3 * b.radius();
    f.camera.target = b.center();
    f.camera.fov_y_deg = 40 + k;
    f.ipd = 0.06 * b.radius();
    f.convergence = 3 * b.radius();
    f.toon_threshold = 0.5 + 0.01 * k;
    f.bright_color = Eigen::Vector3d(0.9, 0.8, 0.7);
    f.dark_color = Eigen::Vector3d(0.2, 0.25, 0.3 + 0.1 * k);
    f.ratio_min = 0.3;
    f.ratio_max = 0.7;
    f.light_initial = f.camera.eye;
    f.light = f.camera.eye + Eigen::Vector3d(0.123456789, 1.0 / 3.0, -0.1 * k);
    f.aggressiveness = 0.25 * (k + 1);
    f.analysis_width = 512 + k;
    f.analysis_height = 256;
    f.segment_depth_threshold = 0.01;
    f.segment_ratio = {0.1f, 0.45f + 0.01f * k, 1.0f / 3.0f};
    // Inside every analysis size the tests give (512 × 256 here, 320 × 240 in
    // test_analysis_record.cpp).
    f.segment_pixels = {64, 1000 + k, 7000};
    f.segment_anchor = {0, 320 * 100 + 7 + k, 320 * 240 - 1};
    f.shading_offset.resize(a.vertex_count());
    f.ridge_threshold.resize(a.vertex_count());
    for (std::size_t v = 0; v < a.vertex_count(); ++v) {
      const Eigen::Vector3f& p = a.positions[v];
      f.shading_offset[v] = 0.3f * std::sin(3.0f * p.x() + k) * std::cos(2.0f * p.y());
      f.ridge_threshold[v] = 40.0f + 10.0f * p.z() + static_cast<float>(k);
    }
    // Polylines: a closed loop (strokes), an open one (contours); borders only on k = 0.
    std::vector<Eigen::Vector3f> loop, open;
    for (int i = 0; i <= 16; ++i) {
      const float t = 6.2831853f * (i % 16) / 16.0f;
      loop.emplace_back(std::cos(t), std::sin(t), 0.1f * k);
    }
    for (int i = 0; i < 5; ++i) open.emplace_back(0.1f * i, 0.2f * k, -0.3f);
    f.strokes.Add(loop);
    f.strokes.Add(open);
    f.contours.Add(open);
    if (k == 0) f.borders.Add({open[0], open[1]});
    a.keyframes.push_back(std::move(f));
  }
  return a;
}

std::vector<int> MatchVertices(const BakedAsset& original, const BakedAsset& decoded, double tol) {
  const std::size_t n = original.vertex_count();
  std::vector<int> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return original.positions[a].x() < original.positions[b].x(); });
  std::vector<float> xs(n);
  for (std::size_t i = 0; i < n; ++i) xs[i] = original.positions[order[i]].x();
  std::vector<int> match(decoded.vertex_count(), -1);
  for (std::size_t v = 0; v < decoded.vertex_count(); ++v) {
    const Eigen::Vector3f& p = decoded.positions[v];
    auto lo = std::lower_bound(xs.begin(), xs.end(), static_cast<float>(p.x() - tol));
    // Among the vertices within tol of the position: the closest normal and curvature.
    double best = tol, best_n = 1e30;
    for (auto it = lo; it != xs.end() && *it <= p.x() + tol; ++it) {
      const int cand = order[it - xs.begin()];
      const double d = (original.positions[cand] - p).cast<double>().norm();
      // Duplicate positions (repair splits, CAD seams) differ in normal or curvature.
      double dn = (original.normals[cand] - decoded.normals[v]).norm();
      if (!original.curvature.empty() && !decoded.curvature.empty())
        dn += (original.curvature[cand] - decoded.curvature[v]).norm() /
              (1.0 + original.curvature[cand].norm());
      // Any candidate within tol; quantization can make a near neighbour nearer than the
      // vertex itself, so the attributes decide.
      if (d <= tol && (dn < best_n || (dn == best_n && d < best))) {
        best = d;
        best_n = dn;
        match[v] = cand;
      }
    }
  }
  return match;
}

double ComponentRange(const float* data, std::size_t n, int comps) {
  double r = 0;
  for (int c = 0; c < comps; ++c) {
    float lo = data[c], hi = data[c];
    for (std::size_t i = 0; i < n; ++i) {
      lo = std::min(lo, data[i * comps + c]);
      hi = std::max(hi, data[i * comps + c]);
    }
    r = std::max(r, static_cast<double>(hi) - lo);
  }
  return r;
}

double Tolerance(const BakedAsset& a, const std::string& name, double range,
                 const BakeWriteOptions& o) {
  const int bits = AttributeBits(a, name, o);
  if (bits == 0) return 0.0;
  const double steps = std::ldexp(1.0, bits) - 1.0;
  // Octahedral normals: docs/format.md bounds the component error by 2 steps of the [-1, 1]
  // octahedron grid.
  if (name == kAttrNormal) return 2.0 * 2.0 / steps;
  // One quantization step, plus float32 rounding of the dequantized value.
  return range / steps * 1.0001 + 1e-6 * range;
}

}  // namespace st::test
