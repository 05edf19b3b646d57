#include "bake/baked_asset.h"

#include <cassert>
#include <cmath>
#include <string>

namespace st {

void BakedPolylines::Add(const std::vector<Eigen::Vector3f>& polyline) {
  assert(polyline.size() >= 2);
  if (offsets.empty()) offsets.push_back(static_cast<std::uint32_t>(points.size()));
  points.insert(points.end(), polyline.begin(), polyline.end());
  offsets.push_back(static_cast<std::uint32_t>(points.size()));
}

namespace {

template <class V>
bool AllFinite(const std::vector<V>& v, std::size_t* bad) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if constexpr (std::is_floating_point_v<V>) {
      if (!std::isfinite(v[i])) {
        *bad = i;
        return false;
      }
    } else {
      if (!v[i].allFinite()) {
        *bad = i;
        return false;
      }
    }
  }
  return true;
}

template <class V>
Status CheckPerVertex(const std::vector<V>& v, std::size_t n, const std::string& what,
                      bool required) {
  if (v.empty() && !required) return Status::Ok();
  if (v.size() != n)
    return ProcessingError("baked asset: " + what + " has " + std::to_string(v.size()) +
                           " entries, expected one per vertex (" + std::to_string(n) + ")");
  std::size_t bad = 0;
  if (!AllFinite(v, &bad))
    return ProcessingError("baked asset: " + what + " of vertex " + std::to_string(bad) +
                           " is not finite");
  return Status::Ok();
}

Status CheckPolylines(const BakedPolylines& p, const std::string& what) {
  if (p.offsets.empty()) {
    if (!p.points.empty())
      return ProcessingError("baked asset: " + what + " has " + std::to_string(p.points.size()) +
                             " points but no polyline offsets");
    return Status::Ok();
  }
  if (p.offsets.front() != 0 || p.offsets.back() != p.points.size())
    return ProcessingError("baked asset: " + what + " offsets must start at 0 and end at the " +
                           "point count " + std::to_string(p.points.size()));
  for (std::size_t i = 0; i + 1 < p.offsets.size(); ++i) {
    if (p.offsets[i + 1] < p.offsets[i] + 2)
      return ProcessingError("baked asset: " + what + " polyline " + std::to_string(i) +
                             " has fewer than 2 points");
  }
  std::size_t bad = 0;
  if (!AllFinite(p.points, &bad))
    return ProcessingError("baked asset: " + what + " point " + std::to_string(bad) +
                           " is not finite");
  return Status::Ok();
}

}  // namespace

std::string MissingAnalysisFields(const BakedKeyframe& f) {
  std::string missing;
  auto need = [&](bool known, const char* name) {
    if (known) return;
    if (!missing.empty()) missing += ", ";
    missing += name;
  };
  need(f.analysis_width > 0 && f.analysis_height > 0, "analysis_size");
  need(f.segment_depth_threshold > 0 || f.segment_depth_threshold_world > 0,
       "segment_depth_threshold");
  need(f.segment_min_pixels > 0, "segment_min_pixels");
  need(f.segment_flat_k >= 0, "segment_flat_k");
  need(!f.segment_rule.empty(), "segment_rule");
  return missing;
}

Status ValidateBakedAsset(const BakedAsset& a) {
  if (a.format_version != kBakedFormatVersion)
    return ProcessingError("baked asset: format version " + std::to_string(a.format_version) +
                           " is not the supported " + std::to_string(kBakedFormatVersion));
  const std::size_t n = a.positions.size();
  if (n == 0 || a.triangles.empty())
    return ProcessingError("baked asset: no vertices or no triangles");
  if (n > 0xFFFFFFFEu) return ProcessingError("baked asset: more than 2^32-2 vertices");
  if (Status s = CheckPerVertex(a.positions, n, "positions", true); !s.ok()) return s;
  if (Status s = CheckPerVertex(a.normals, n, "normals", true); !s.ok()) return s;
  for (std::size_t v = 0; v < n; ++v) {
    if (std::abs(a.normals[v].norm() - 1.0f) > 1e-3f)
      return ProcessingError("baked asset: normal of vertex " + std::to_string(v) +
                             " is not unit length (|n| = " + std::to_string(a.normals[v].norm()) +
                             ")");
  }
  for (std::size_t t = 0; t < a.triangles.size(); ++t)
    for (std::uint32_t i : a.triangles[t])
      if (i >= n)
        return ProcessingError("baked asset: triangle " + std::to_string(t) + " uses vertex " +
                               std::to_string(i) + " of " + std::to_string(n));
  if (Status s = CheckPerVertex(a.curvature, n, "curvature (k1,k2)", false); !s.ok()) return s;
  if (Status s = CheckPerVertex(a.principal_dir, n, "principal direction", false); !s.ok())
    return s;
  if (Status s = CheckPerVertex(a.curvature_deriv, n, "curvature derivative", false); !s.ok())
    return s;
  if (Status s = CheckPerVertex(a.gauss_smooth, n, "K_smooth", false); !s.ok()) return s;
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    const BakedKeyframe& f = a.keyframes[k];
    const std::string kf = "keyframe " + std::to_string(k) + " ";
    if (!std::isfinite(f.time) || !(f.camera.eye).allFinite() || !(f.camera.target).allFinite() ||
        !(f.camera.up).allFinite() || !std::isfinite(f.camera.fov_y_deg) || !std::isfinite(f.ipd) ||
        !std::isfinite(f.convergence) || !std::isfinite(f.toon_threshold) ||
        !(f.bright_color).allFinite() || !(f.dark_color).allFinite() ||
        !std::isfinite(f.ratio_min) || !std::isfinite(f.ratio_max) ||
        !(f.light_initial).allFinite() || !(f.light).allFinite() ||
        !std::isfinite(f.aggressiveness))
      return ProcessingError("baked asset: " + kf + "has a non-finite number");
    for (float r : f.segment_ratio)
      if (!std::isfinite(r))
        return ProcessingError("baked asset: " + kf + "has a non-finite segment ratio");
    if (f.analysis_width < 0 || f.analysis_height < 0 || !std::isfinite(f.segment_depth_threshold) ||
        !std::isfinite(f.segment_depth_threshold_world) || f.segment_min_pixels < 0 ||
        !std::isfinite(f.segment_flat_k))
      return ProcessingError("baked asset: " + kf + "analysis record has an invalid value");
    const std::int64_t area = std::int64_t(f.analysis_width) * f.analysis_height;
    if (f.segment_pixels.size() != f.segment_anchor.size() ||
        (!f.segment_anchor.empty() && f.segment_anchor.size() != f.segment_ratio.size()))
      return ProcessingError("baked asset: " + kf +
                             "needs one segment_pixels and segment_anchor per segment_ratio");
    for (std::size_t s = 0; s < f.segment_anchor.size(); ++s)
      if (f.segment_pixels[s] <= 0 || f.segment_pixels[s] > area || f.segment_anchor[s] < 0 ||
          f.segment_anchor[s] >= area)
        return ProcessingError("baked asset: " + kf + "segment " + std::to_string(s) +
                               "'s pixels or anchor do not fit the analysis size");
    if (!f.segment_rule.empty() && f.segment_rule != "mesh" && f.segment_rule != "depth_only")
      return ProcessingError("baked asset: " + kf + "unknown segment_rule '" + f.segment_rule + "'");
    if (k > 0 && !(f.time > a.keyframes[k - 1].time))
      return ProcessingError("baked asset: " + kf + "time is not after the previous keyframe's");
    if (Status s = CheckPerVertex(f.shading_offset, n, kf + "shading offset", false); !s.ok())
      return s;
    if (Status s = CheckPerVertex(f.ridge_threshold, n, kf + "ridge threshold", false); !s.ok())
      return s;
    if (Status s = CheckPolylines(f.strokes, kf + "strokes"); !s.ok()) return s;
    if (Status s = CheckPolylines(f.contours, kf + "contours"); !s.ok()) return s;
    if (Status s = CheckPolylines(f.borders, kf + "borders"); !s.ok()) return s;
  }
  return Status::Ok();
}

namespace {
template <class V>
void Compact(std::vector<V>& v, const std::vector<std::uint32_t>& new_index, std::size_t kept) {
  if (v.empty()) return;
  std::vector<V> out(kept);
  for (std::size_t i = 0; i < v.size(); ++i)
    if (new_index[i] != UINT32_MAX) out[new_index[i]] = v[i];
  v.swap(out);
}
}  // namespace

std::size_t RemoveUnreferencedVertices(BakedAsset& a) {
  const std::size_t n = a.positions.size();
  std::vector<char> used(n, 0);
  for (const Tri& t : a.triangles)
    for (std::uint32_t i : t)
      if (i < n) used[i] = 1;
  std::vector<std::uint32_t> new_index(n, UINT32_MAX);
  std::uint32_t kept = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (used[i]) new_index[i] = kept++;
  if (kept == n) return 0;
  for (Tri& t : a.triangles)
    for (std::uint32_t& i : t) i = new_index[i];
  Compact(a.positions, new_index, kept);
  Compact(a.normals, new_index, kept);
  Compact(a.curvature, new_index, kept);
  Compact(a.principal_dir, new_index, kept);
  Compact(a.curvature_deriv, new_index, kept);
  Compact(a.gauss_smooth, new_index, kept);
  for (BakedKeyframe& f : a.keyframes) {
    Compact(f.shading_offset, new_index, kept);
    Compact(f.ridge_threshold, new_index, kept);
  }
  return n - kept;
}

}  // namespace st
