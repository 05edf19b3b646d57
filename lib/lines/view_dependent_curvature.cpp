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

// q1, t1 and n·w at one vertex; with `analytic`, also the analytic Dt1q1.
VertexVdc AtVertex(const Vector3d& p, const Vector3d& n, const Vector3d& e1, const Vector3d& e2,
                   double k1, double k2, const Eigen::Vector4d& C, const Vector3d& eye,
                   bool analytic) {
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
  if (!analytic) return r;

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

// rtsc's finite-difference Dt1q1 at vertex i (view_dependent_curvature.h): along the line
// through p_i in direction t1, the opposite edge (p_a, p_b) of a triangle of i is crossed
// at p = λ p_a + (1 − λ) p_b where (p − p_i)·t2 = 0, t2 = n × t1; λ in [0, 1) counts.
double FiniteDifferenceDt1q1(const Mesh& mesh, const VertexCorners& vc, const Vector3d& n,
                             std::size_t i, const ViewDependentCurvature& out) {
  const Vector3d& p0 = mesh.positions[i];
  const Vector3d& t1 = out.t1[i];
  const Vector3d t2 = n.cross(t1);
  const double scale = std::max(std::abs(out.ndotv[i]), kMinNdotV);
  double sum = 0;
  int count = 0;
  for (std::uint32_t c = vc.begin(i); c < vc.end(i); ++c) {
    const Tri& t = mesh.triangles[vc.corner[c] / 3];
    const std::uint32_t k = vc.corner[c] % 3;
    const std::uint32_t a = t[(k + 1) % 3], b = t[(k + 2) % 3];
    const Vector3d da = mesh.positions[a] - p0, db = mesh.positions[b] - p0;
    const double sa = da.dot(t2), sb = db.dot(t2);
    const double lambda = sb / (sb - sa);  // weight of p_a
    if (!(lambda >= 0 && lambda < 1)) continue;  // also NaN (edge along t1)
    const Vector3d d = lambda * da + (1 - lambda) * db;
    const double dist = d.dot(t1) * scale;
    if (!(dist != 0) || !std::isfinite(dist)) continue;
    const double q = lambda * out.q1[a] + (1 - lambda) * out.q1[b];
    sum += (q - out.q1[i]) / dist;
    if (++count == 2) return 0.5 * sum;
  }
  return sum;  // one estimate, or 0 for none
}

}  // namespace

ViewDependentCurvature ComputeViewDependentCurvature(const Mesh& mesh, const CurvatureField& curv,
                                                     const VertexCorners& corners,
                                                     const Vector3d& eye,
                                                     const ViewCurvatureOptions& options) {
  const std::size_t nv = mesh.vertex_count();
  assert(curv.k1.size() == nv && curv.dcurv.size() == nv);
  const bool analytic = options.derivative == Dt1q1Method::kAnalytic;
  assert(analytic || corners.offset.size() == nv + 1);
  ViewDependentCurvature out;
  out.ndotv.resize(nv);
  out.q1.resize(nv);
  out.t1.resize(nv);
  out.Dt1q1.resize(nv);
  const std::int64_t n = static_cast<std::int64_t>(nv);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const VertexVdc r = AtVertex(mesh.positions[i], curv.normal[i], curv.d1[i], curv.d2[i],
                                 curv.k1[i], curv.k2[i], curv.dcurv[i], eye, analytic);
    out.ndotv[i] = r.ndotv;
    out.q1[i] = r.q1;
    out.t1[i] = r.t1;
    out.Dt1q1[i] = r.dq1;
  }
  if (analytic) return out;
  // Second pass: reads the neighbours' q1 of the first.
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    out.Dt1q1[i] = FiniteDifferenceDt1q1(mesh, corners, curv.normal[i], i, out);
  return out;
}

ViewDependentCurvature ComputeViewDependentCurvature(const Mesh& mesh, const CurvatureField& curv,
                                                     const Vector3d& eye,
                                                     const ViewCurvatureOptions& options) {
  if (options.derivative == Dt1q1Method::kAnalytic)
    return ComputeViewDependentCurvature(mesh, curv, VertexCorners{}, eye, options);
  return ComputeViewDependentCurvature(mesh, curv, BuildVertexCorners(mesh), eye, options);
}

namespace {

struct Ball {
  Vector3d c = Vector3d::Zero();
  double r2 = -1;  // squared radius; < 0: empty
  bool Contains(const Vector3d& p) const {
    return (p - c).squaredNorm() <= r2 * (1 + 1e-12) + 1e-300;
  }
};

Ball Ball2(const Vector3d& a, const Vector3d& b) {
  return {0.5 * (a + b), 0.25 * (a - b).squaredNorm()};
}

// Smallest ball with a, b, c on its boundary: the circumcircle's (collinear points: the
// diametral ball of the farthest pair).
Ball Ball3(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d u = b - a, v = c - a, w = u.cross(v);
  const double w2 = w.squaredNorm();
  if (!(w2 > 1e-24 * u.squaredNorm() * v.squaredNorm())) {
    Ball best = Ball2(a, b);
    for (const Ball& x : {Ball2(a, c), Ball2(b, c)})
      if (x.r2 > best.r2) best = x;
    return best;
  }
  const Vector3d d = (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u)) / (2 * w2);
  return {a + d, d.squaredNorm()};
}

// The ball through a, b, c, d (coplanar points: the largest of the four 3-point balls).
Ball Ball4(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& d) {
  Eigen::Matrix3d A;
  A.row(0) = (b - a).transpose();
  A.row(1) = (c - a).transpose();
  A.row(2) = (d - a).transpose();
  const Vector3d rhs(0.5 * (b - a).squaredNorm(), 0.5 * (c - a).squaredNorm(),
                     0.5 * (d - a).squaredNorm());
  const double det = A.determinant();
  const double scale = (b - a).norm() * (c - a).norm() * (d - a).norm();
  if (!(std::abs(det) > 1e-12 * scale)) {
    Ball best = Ball3(a, b, c);
    for (const Ball& x : {Ball3(a, b, d), Ball3(a, c, d), Ball3(b, c, d)})
      if (x.r2 > best.r2) best = x;
    return best;
  }
  const Vector3d x = A.partialPivLu().solve(rhs);
  return {a + x, x.squaredNorm()};
}

}  // namespace

double BoundingSphereRadius(const Mesh& mesh) {
  // Welzl's algorithm unrolled into its incremental form: the ball of the first i points is
  // kept; a point outside it is on the boundary of the next one, found with the same scheme
  // over the earlier points and one more boundary point. Expected linear time for points in
  // random order: a fixed pseudo-random permutation (same result every run).
  std::vector<Vector3d> p = mesh.positions;
  std::uint32_t r = 12345u;
  for (std::size_t i = p.size(); i > 1; --i) {
    r = 1664525u * r + 1013904223u;
    std::swap(p[i - 1], p[r % i]);
  }
  if (p.empty()) return 0;
  Ball b{p[0], 0};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (b.Contains(p[i])) continue;
    b = {p[i], 0};
    for (std::size_t j = 0; j < i; ++j) {
      if (b.Contains(p[j])) continue;
      b = Ball2(p[i], p[j]);
      for (std::size_t k = 0; k < j; ++k) {
        if (b.Contains(p[k])) continue;
        b = Ball3(p[i], p[j], p[k]);
        for (std::size_t l = 0; l < k; ++l)
          if (!b.Contains(p[l])) b = Ball4(p[i], p[j], p[k], p[l]);
      }
    }
  }
  return std::sqrt(std::max(0.0, b.r2));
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
