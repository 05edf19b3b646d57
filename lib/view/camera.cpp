#include "view/camera.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace st {
namespace {

// glFrustum: the OpenGL perspective matrix of an (asymmetric) frustum.
Eigen::Matrix4d Frustum(double l, double r, double b, double t, double n, double f) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 2 * n / (r - l);
  m(0, 2) = (r + l) / (r - l);
  m(1, 1) = 2 * n / (t - b);
  m(1, 2) = (t + b) / (t - b);
  m(2, 2) = -(f + n) / (f - n);
  m(2, 3) = -2 * f * n / (f - n);
  m(3, 2) = -1;
  return m;
}

double TanHalfFov(double fov_y_deg) {
  return std::tan(0.5 * fov_y_deg * std::numbers::pi / 180);
}

}  // namespace

Eigen::Matrix4d Camera::ViewMatrix() const {
  Eigen::Matrix4d v = Eigen::Matrix4d::Identity();
  v.block<1, 3>(0, 0) = right.transpose();
  v.block<1, 3>(1, 0) = up.transpose();
  v.block<1, 3>(2, 0) = -forward.transpose();
  v(0, 3) = -right.dot(eye);
  v(1, 3) = -up.dot(eye);
  v(2, 3) = forward.dot(eye);
  return v;
}

Eigen::Matrix4d Camera::ProjectionMatrix(double aspect) const {
  const double t = near * TanHalfFov(fov_y_deg);
  return Frustum(-aspect * t, aspect * t, -t, t, near, far);
}

LookAtFrame MakeLookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up) {
  LookAtFrame f;
  f.forward = (target - eye).normalized();
  f.right = f.forward.cross(up).normalized();
  f.up = f.right.cross(f.forward);
  return f;
}

Eigen::Matrix3d LookAtFrame::Rotation() const {
  Eigen::Matrix3d r;
  r.row(0) = right.transpose();
  r.row(1) = up.transpose();
  r.row(2) = -forward.transpose();
  return r;
}

bool ProjectToPixels(const Eigen::Matrix4d& vp, int width, int height, const Eigen::Vector3d& p,
                     Eigen::Vector2d& px) {
  const Eigen::Vector4d c = vp * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  if (!(c.w() > 0)) return false;
  px = Eigen::Vector2d((c.x() / c.w() + 1.0) * 0.5 * width, (1.0 - c.y() / c.w()) * 0.5 * height);
  return std::isfinite(px.x()) && std::isfinite(px.y());
}

Camera MakeCamera(const Keyframe& k, const Bounds& bounds) {
  Camera c;
  c.eye = k.eye;
  const LookAtFrame f = MakeLookAt(k.eye, k.target, k.up);
  c.forward = f.forward;
  c.right = f.right;
  c.up = f.up;
  c.fov_y_deg = k.fov_y_deg;
  assert(std::isfinite(c.right.x()) && k.fov_y_deg > 0 && k.fov_y_deg < 180);
  const double radius = std::max(bounds.radius(), 1e-12);
  const double center_depth = c.Depth(bounds.center());
  c.far = std::max(center_depth + 1.05 * radius, 1e-9);
  c.near = std::max(center_depth - 1.05 * radius, 1e-4 * c.far);
  return c;
}

EyeView StereoRig::View(Eye which, double aspect) const {
  // §3.1: the eye moves by s along `right`; its frustum is sheared by -s·near/convergence so
  // that the window on the convergence plane is the center eye's window.
  const double s = which == Eye::kLeft ? -0.5 * ipd : which == Eye::kRight ? 0.5 * ipd : 0.0;
  Camera cam = center;
  cam.eye = center.eye + s * center.right;
  EyeView v;
  v.position = cam.eye;
  v.forward = cam.forward;
  v.view = cam.ViewMatrix();
  const double n = cam.near;
  const double t = n * TanHalfFov(cam.fov_y_deg);
  const double shift = -s * n / convergence;
  v.projection = Frustum(-aspect * t + shift, aspect * t + shift, -t, t, n, cam.far);
  return v;
}

}  // namespace st
