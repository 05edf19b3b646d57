// View-dependent curvature and its derivative along t1 (JDA07 §3-4; rtsc conventions).
// See view_dependent_curvature.h for the conventions and docs/lines.md for the derivation.
#include "lines/view_dependent_curvature.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

namespace st {
namespace {

using Eigen::Matrix2d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// Below this |n·w| the secant is clamped: at the exact silhouette q1 is infinite (JDA07 §3),
// a finite stand-in keeps everything finite and still passes any threshold.
constexpr double kMinNdotV = 1e-6;

// Largest eigenvalue of a symmetric 2x2 matrix and its unit eigenvector.
void MaxEigen(const Matrix2d& M, double& lambda, Vector2d& e) {
  const double a = M(0, 0), b = M(0, 1), c = M(1, 1);
  const double mean = 0.5 * (a + c);
  const double disc = std::sqrt(std::max(0.0, 0.25 * (a - c) * (a - c) + b * b));
  lambda = mean + disc;
  // Two expressions of the eigenvector; the longer one is the better conditioned.
  const Vector2d x(b, lambda - a), y(lambda - c, b);
  e = x.squaredNorm() >= y.squaredNorm() ? x : y;
  const double len = e.norm();
  if (len > 0) {
    e /= len;
  } else {
    e = a >= c ? Vector2d(1, 0) : Vector2d(0, 1);  // isotropic: any direction
  }
}

struct VertexVdc {
  double ndotv = 0, q1 = 0, dq1 = 0;
  Vector3d t1 = Vector3d::Zero();
};

VertexVdc AtVertex(const Vector3d& p, const Vector3d& n, const Vector3d& e1, const Vector3d& e2,
                   double k1, double k2, const Eigen::Vector4d& C, const Vector3d& eye) {
  VertexVdc r;
  const Vector3d wv = eye - p;
  const double L = wv.norm();
  if (!(L > 0)) return r;
  const Vector3d w = wv / L;
  const double u = w.dot(e1), v = w.dot(e2), c = w.dot(n);
  r.ndotv = c;
  const double rho = std::sqrt(u * u + v * v);
  // ŵ: unit tangent part of the view vector (JDA07 eq. 2). Undefined when looking straight
  // down the normal; there P⁻¹ = I anyway (σ = 0), so any unit vector will do.
  const bool has_dir = rho > 1e-12;
  const Vector2d wh = has_dir ? Vector2d(u / rho, v / rho) : Vector2d(1, 0);
  const bool clamped = std::abs(c) < kMinNdotV;
  const double ac = clamped ? kMinNdotV : std::abs(c);
  const double sigma = 1.0 / ac - 1.0;  // sec θ − 1
  const Matrix2d Pinv = Matrix2d::Identity() + sigma * wh * wh.transpose();
  Matrix2d S;
  S << k1, 0, 0, k2;
  const Matrix2d Q = S * Pinv;
  const Matrix2d M = Q.transpose() * Q;
  Vector2d t;
  MaxEigen(M, r.q1, t);
  r.t1 = t.x() * e1 + t.y() * e2;

  // First-order change of Q when moving by ds along t (docs/lines.md "Derivative of q1"):
  // dS = C(·,·,t) (Rusinkiewicz 2004 eq. 11); dn = S t; the parallel-transported frame tilts
  // by de_i = −(S t)_i n; the view vector turns by dw = −(t − (w·t) w)/L.
  const double t0 = t.x(), t1 = t.y();
  Matrix2d dS;
  dS << C[0] * t0 + C[1] * t1, C[1] * t0 + C[2] * t1, C[1] * t0 + C[2] * t1, C[2] * t0 + C[3] * t1;
  const double wt = u * t0 + v * t1;
  const double du = -(t0 - wt * u) / L - k1 * t0 * c;
  const double dv = -(t1 - wt * v) / L - k2 * t1 * c;
  const double dc = wt * c / L + k1 * t0 * u + k2 * t1 * v;
  const double dsigma = clamped ? 0.0 : -(c >= 0 ? dc : -dc) / (ac * ac);
  Vector2d dwh = Vector2d::Zero();
  if (has_dir) {
    const Vector2d da(du, dv);
    dwh = (da - wh * wh.dot(da)) / rho;
  }
  const Matrix2d dPinv =
      dsigma * wh * wh.transpose() + sigma * (dwh * wh.transpose() + wh * dwh.transpose());
  const Matrix2d dQ = dS * Pinv + S * dPinv;
  const Matrix2d dM = dQ.transpose() * Q + Q.transpose() * dQ;
  // Derivative of a simple eigenvalue: eᵀ dM e.
  const double dq = t.dot(dM * t);
  // rtsc divides by the projected distance |n·w|·ds (compute_Dt1q1).
  r.dq1 = dq / ac;
  return r;
}

}  // namespace

ViewDependentCurvature ComputeViewDependentCurvature(const Mesh& mesh, const CurvatureField& curv,
                                                     const Vector3d& eye) {
  const std::size_t nv = mesh.vertex_count();
  assert(curv.k1.size() == nv && curv.dcurv.size() == nv);
  ViewDependentCurvature out;
  out.ndotv.resize(nv);
  out.q1.resize(nv);
  out.t1.resize(nv);
  out.Dt1q1.resize(nv);
  const std::int64_t n = static_cast<std::int64_t>(nv);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const VertexVdc r = AtVertex(mesh.positions[i], curv.normal[i], curv.d1[i], curv.d2[i],
                                 curv.k1[i], curv.k2[i], curv.dcurv[i], eye);
    out.ndotv[i] = r.ndotv;
    out.q1[i] = r.q1;
    out.t1[i] = r.t1;
    out.Dt1q1[i] = r.dq1;
  }
  return out;
}

double BoundingSphereRadius(const Mesh& mesh) {
  const Bounds b = ComputeBounds(mesh);
  const Vector3d c = b.center();
  std::vector<char> used(mesh.vertex_count(), mesh.triangles.empty() ? 1 : 0);
  for (const Tri& t : mesh.triangles)
    for (std::uint32_t v : t) used[v] = 1;
  double r2 = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    if (used[v]) r2 = std::max(r2, (mesh.positions[v] - c).squaredNorm());
  return std::sqrt(r2);
}

double DefaultFeatureSize(const Mesh& mesh, const CurvatureField& curv) {
  const std::size_t nv = curv.k1.size();
  const double max_feature_size = 0.05 * BoundingSphereRadius(mesh);
  if (nv == 0) return max_feature_size;
  // rtsc's compute_feature_size: its own LCG so the sample is the same everywhere.
  const std::size_t nsamp = std::min<std::size_t>(nv, 500);
  std::vector<double> samples;
  samples.reserve(2 * nsamp);
  std::uint32_t randq = 0;
  for (std::size_t i = 0; i < nsamp; ++i) {
    randq = 1664525u * randq + 1013904223u;
    const std::size_t ind = randq % nv;
    samples.push_back(std::abs(curv.k1[ind]));
    samples.push_back(std::abs(curv.k2[ind]));
  }
  const std::size_t which = static_cast<std::size_t>(0.1 * samples.size());
  std::nth_element(samples.begin(), samples.begin() + which, samples.end());
  const double p10 = samples[which];
  if (!(p10 > 0)) return max_feature_size;
  return std::min(0.01 / p10, max_feature_size);
}

}  // namespace st
