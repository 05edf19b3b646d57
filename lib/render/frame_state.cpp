#include "render/frame_state.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>

#include "view/camera.h"

namespace st {

Eigen::Matrix3d LookAtRotation(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                               const Eigen::Vector3d& up) {
  return MakeLookAt(eye, target, up).Rotation();
}

FrameState FrameAtKeyframe(const BakedAsset& asset, std::size_t k) {
  assert(k < asset.keyframes.size());
  const BakedKeyframe& kf = asset.keyframes[k];
  FrameState f;
  f.time = kf.time;
  f.camera = kf.camera;
  f.ipd = kf.ipd;
  f.convergence = kf.convergence;
  f.toon_threshold = kf.toon_threshold;
  f.bright_color = kf.bright_color;
  f.dark_color = kf.dark_color;
  f.light = kf.light;
  f.light_initial = kf.light_initial;
  f.aggressiveness = kf.aggressiveness;
  f.shading_offset = kf.shading_offset;
  f.ridge_threshold = kf.ridge_threshold;
  f.strokes = &kf.strokes;
  f.contours = &kf.contours;
  f.borders = &kf.borders;
  f.nearest_keyframe = static_cast<int>(k);
  f.animation = kf.animation;
  return f;
}

namespace {

template <class T>
T Lerp(const T& a, const T& b, double w) {
  return a + (b - a) * w;
}

std::vector<float> LerpArray(const std::vector<float>& a, const std::vector<float>& b, double w) {
  if (a.empty() || b.empty() || a.size() != b.size()) return w < 0.5 ? a : b;
  std::vector<float> r(a.size());
  const float wf = static_cast<float>(w);
  for (std::size_t i = 0; i < a.size(); ++i) r[i] = a[i] + (b[i] - a[i]) * wf;
  return r;
}

Eigen::Vector3d LightAt(const BakedKeyframe& ka, const BakedKeyframe& kb, const Eigen::Vector3d& la,
                        const Eigen::Vector3d& lb, const Eigen::Vector3d& eye,
                        const Eigen::Matrix3d& R, double w) {
  const Eigen::Matrix3d Ra = LookAtRotation(ka.camera.eye, ka.camera.target, ka.camera.up);
  const Eigen::Matrix3d Rb = LookAtRotation(kb.camera.eye, kb.camera.target, kb.camera.up);
  const Eigen::Vector3d ca = Ra * (la - ka.camera.eye);
  const Eigen::Vector3d cb = Rb * (lb - kb.camera.eye);
  return eye + R.transpose() * Lerp(ca, cb, w);
}

}  // namespace

FrameState FrameAtTime(const BakedAsset& asset, double time) {
  const auto& ks = asset.keyframes;
  assert(!ks.empty());
  if (ks.size() == 1 || time <= ks.front().time) return FrameAtKeyframe(asset, 0);
  if (time >= ks.back().time) return FrameAtKeyframe(asset, ks.size() - 1);
  std::size_t k = 0;
  while (k + 1 < ks.size() && ks[k + 1].time <= time) ++k;
  if (ks[k].time == time) return FrameAtKeyframe(asset, k);
  const BakedKeyframe& a = ks[k];
  const BakedKeyframe& b = ks[k + 1];
  const double w = (time - a.time) / (b.time - a.time);

  FrameState f = FrameAtKeyframe(asset, w < 0.5 ? k : k + 1);  // lines of the nearer one
  f.time = time;
  // Camera: an orbit about the target — target lerp, orientation slerp, distance lerp, and the
  // eye placed behind the target along the slerped forward axis. Lerping the eye instead cuts
  // the chord between two orbit positions: the camera comes closer (Spot at t = 0.5 of
  // assets/spot_views.json: 2.3 instead of 3.5 units) and looks past the object, and a light
  // kept in the camera frame then sinks into the model (94% of Spot dark).
  const Eigen::Matrix3d Ra = LookAtRotation(a.camera.eye, a.camera.target, a.camera.up);
  const Eigen::Matrix3d Rb = LookAtRotation(b.camera.eye, b.camera.target, b.camera.up);
  const Eigen::Quaterniond qa(Ra), qb(Rb);
  const Eigen::Matrix3d R = qa.slerp(w, qb).toRotationMatrix();
  const Eigen::Vector3d target = Lerp(a.camera.target, b.camera.target, w);
  const double dist =
      Lerp((a.camera.target - a.camera.eye).norm(), (b.camera.target - b.camera.eye).norm(), w);
  const Eigen::Vector3d forward = -R.row(2).transpose();
  const Eigen::Vector3d eye = target - forward * dist;
  f.camera.eye = eye;
  f.camera.target = target;
  f.camera.up = R.row(1).transpose();
  f.camera.fov_y_deg = Lerp(a.camera.fov_y_deg, b.camera.fov_y_deg, w);
  f.ipd = Lerp(a.ipd, b.ipd, w);
  f.convergence = Lerp(a.convergence, b.convergence, w);
  f.toon_threshold = Lerp(a.toon_threshold, b.toon_threshold, w);
  f.bright_color = Lerp(a.bright_color, b.bright_color, w);
  f.dark_color = Lerp(a.dark_color, b.dark_color, w);
  f.aggressiveness = Lerp(a.aggressiveness, b.aggressiveness, w);
  f.light = LightAt(a, b, a.light, b.light, eye, R, w);
  f.light_initial = LightAt(a, b, a.light_initial, b.light_initial, eye, R, w);
  f.shading_offset = LerpArray(a.shading_offset, b.shading_offset, w);
  f.ridge_threshold = LerpArray(a.ridge_threshold, b.ridge_threshold, w);
  return f;
}

}  // namespace st
