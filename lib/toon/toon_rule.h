#pragma once
// THE toon rule (thesis §3.3; Eq. 4.3 with the local shading edits of §4.3), written once on
// the CPU; shaders/toon.frag and web/src/materials.js are its only ports, and
// tests/toon/test_toon_gl.cpp holds the CPU toon image equal to the GL render.
//
//   value = L·N + a·O,   bright ⇔ value > t
//
// L = normalize(light − p) (p the surface point, world space), N the unit surface normal (the
// G-buffer's, already flipped toward the eye on back faces), O the per-vertex offset
// interpolated barycentrically over the pixel's triangle, a the aggressiveness, t the
// threshold. Numerics: float, as the GPU evaluates it (normalize, dot, multiply-add, >), so
// the CPU and GL images differ only where float rounding of the interpolated inputs puts a
// pixel on the other side of t (triangle edges, the very boundary of the bright region).
//
// Also the one barycentric interpolation (BarycentricInTriangle) every CPU stage uses to
// carry per-vertex values to a G-buffer pixel.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace st {

// L·N for the unnormalized vector l = light − p (lx, ly, lz) and the unit normal n: the first
// term of the rule. 0 when the light sits on the point.
// Evaluated as GLSL's dot(normalize(l), n): normalize first, then the dot product.
inline float ToonDot(float lx, float ly, float lz, float nx, float ny, float nz) {
  const float ll = lx * lx + ly * ly + lz * lz;
  const float inv = ll > 0.f ? 1.0f / std::sqrt(ll) : 0.f;
  return (lx * inv) * nx + (ly * inv) * ny + (lz * inv) * nz;
}

// The rule's decision on the value L·N + a·O.
inline bool ToonBright(float dot, float aggressiveness_times_offset, float threshold) {
  return dot + aggressiveness_times_offset > threshold;
}

// Barycentric weights (w0, w1, w2) of p projected onto the plane of triangle (a, b, c),
// clamped so that rounding at an edge cannot extrapolate (w1, w2 ∈ [0, 1], w1 + w2 ≤ 1);
// (1/3, 1/3, 1/3) for a degenerate triangle. p is a G-buffer position on the triangle up to
// float rounding, so the projection only removes that rounding.
inline Eigen::Vector3d BarycentricInTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e0 = b - a, e1 = c - a, e2 = p - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1);
  const double d20 = e2.dot(e0), d21 = e2.dot(e1);
  const double den = d00 * d11 - d01 * d01;
  double w1 = 1.0 / 3, w2 = 1.0 / 3;
  if (den > 0) {
    w1 = (d11 * d20 - d01 * d21) / den;
    w2 = (d00 * d21 - d01 * d20) / den;
  }
  w1 = std::clamp(w1, 0.0, 1.0);
  w2 = std::clamp(w2, 0.0, 1.0 - w1);
  return {1 - w1 - w2, w1, w2};
}

}  // namespace st
