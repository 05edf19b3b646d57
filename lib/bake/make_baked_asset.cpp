#include "bake/make_baked_asset.h"

#include <cassert>

namespace st {

BakedAsset BakedAssetFromMesh(const Mesh& mesh, const CurvatureField& c) {
  const std::size_t n = mesh.vertex_count();
  assert(c.k1.size() == n && c.normal.size() == n);
  BakedAsset a;
  a.positions.resize(n);
  a.normals.resize(n);
  a.curvature.resize(n);
  a.principal_dir.resize(n);
  a.curvature_deriv.resize(n);
  a.gauss_smooth.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    a.positions[i] = mesh.positions[i].cast<float>();
    Eigen::Vector3f nf = c.normal[i].cast<float>();
    // Unreferenced vertices have a zero normal; the writer drops them, but keep the asset
    // valid on its own.
    const float len = nf.norm();
    a.normals[i] = len > 0 ? Eigen::Vector3f(nf / len) : Eigen::Vector3f::UnitZ();
    a.curvature[i] = Eigen::Vector2f(static_cast<float>(c.k1[i]), static_cast<float>(c.k2[i]));
    a.principal_dir[i] = c.d1[i].cast<float>();
    a.curvature_deriv[i] = c.dcurv[i].cast<float>();
    a.gauss_smooth[i] = static_cast<float>(c.K_smooth[i]);
  }
  a.triangles = mesh.triangles;
  return a;
}

BakedKeyframe BakedKeyframeFromViews(const Views& views, std::size_t k) {
  assert(k < views.keyframes.size());
  const Keyframe& kf = views.keyframes[k];
  BakedKeyframe f;
  f.time = kf.time;
  f.camera.eye = kf.eye;
  f.camera.target = kf.target;
  f.camera.up = kf.up;
  f.camera.fov_y_deg = kf.fov_y_deg;
  f.ipd = views.ipd;
  f.convergence = views.convergence ? *views.convergence : (kf.eye - kf.target).norm();
  f.light_initial = kf.light;
  f.light = kf.light;
  return f;
}

}  // namespace st
