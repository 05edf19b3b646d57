#include "support/cpu_gbuffer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace st::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Radius of the dented surface in direction x̂ from the center, and ∇F for
// F(x) = |x| − r(x̂) (outward normal direction).
struct Profile {
  double r;
  Eigen::Vector3d grad;
  int dent;   // index of the dent the point lies in, −1 if none
  bool bowl;  // inside the concave bowl (angle < width/√3)
};

Profile Evaluate(const CpuSphere& s, const Eigen::Vector3d& x) {
  const double len = x.norm();
  const Eigen::Vector3d xh = x / len;
  Profile p{s.radius, xh, -1, false};
  for (std::size_t i = 0; i < s.dents.size(); ++i) {
    const CpuDent& d = s.dents[i];
    const double c = std::clamp(xh.dot(d.dir), -1.0, 1.0);
    const double theta = std::acos(c);
    if (theta >= d.width) continue;
    const double u = theta / d.width;
    p.r -= d.depth * (1 - u * u) * (1 - u * u);
    // h(θ) = D(1−u²)², h'(θ) = −4Du(1−u²)/w; ∇θ = −(d − c x̂)/(|x| sin θ).
    const double sin_t = std::sin(theta);
    const double q = sin_t > 1e-9 ? u / sin_t : 1.0 / d.width;
    p.grad += 4 * d.depth * q * (1 - u * u) / d.width * (d.dir - c * xh) / len;
    p.dent = static_cast<int>(i);
    p.bowl = u < 1.0 / std::sqrt(3.0);
  }
  return p;
}

// Nearest hit of the ray o + t·dir (dir unit) with sphere s, t > 0; +inf when none.
double Intersect(const CpuSphere& s, const Eigen::Vector3d& o, const Eigen::Vector3d& dir) {
  const Eigen::Vector3d oc = o - s.center;
  const double b = oc.dot(dir);
  const double c = oc.squaredNorm() - s.radius * s.radius;
  const double disc = b * b - c;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double sq = std::sqrt(disc);
  const double t0 = -b - sq, t1 = -b + sq;
  if (t1 <= 0) return std::numeric_limits<double>::infinity();
  const double start = std::max(t0, 0.0);
  auto F = [&](double t) {
    const Eigen::Vector3d x = oc + t * dir;
    return x.norm() - Evaluate(s, x).r;
  };
  if (F(start) <= 0) return start;  // on the undented outer sphere
  // Inside a dent's volume: march until F changes sign, then bisect.
  const double dt = s.radius / 1000;
  double a = start;
  for (double t = start + dt; t <= t1; t += dt) {
    if (F(t) <= 0) {
      double lo = a, hi = t;
      for (int k = 0; k < 50; ++k) {
        const double mid = 0.5 * (lo + hi);
        (F(mid) > 0 ? lo : hi) = mid;
      }
      return hi;
    }
    a = t;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

CpuScene RayCastSpheres(const std::vector<CpuSphere>& spheres, const CpuCamera& cam,
                        int min_segment_pixels) {
  CpuScene scene;
  GBuffer& g = scene.gbuffer;
  g.Resize(cam.width, cam.height);
  g.eye = cam.eye;
  const Eigen::Vector3d f = (cam.target - cam.eye).normalized();
  const Eigen::Vector3d r = f.cross(cam.up).normalized();
  const Eigen::Vector3d u = r.cross(f);
  const double ty = std::tan(cam.fov_y_deg * kPi / 360.0);
  const double tx = ty * cam.width / cam.height;
  // Region key per pixel: (sphere, dent, bowl) → later a segment.
  std::vector<std::int64_t> region(g.pixel_count(), -1);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * cam.width + x;
      const double px = (2 * (x + 0.5) / cam.width - 1) * tx;
      const double py = (1 - 2 * (y + 0.5) / cam.height) * ty;
      const Eigen::Vector3d dir = (f + px * r + py * u).normalized();
      double best = std::numeric_limits<double>::infinity();
      int hit = -1;
      for (std::size_t s = 0; s < spheres.size(); ++s) {
        const double t = Intersect(spheres[s], cam.eye, dir);
        if (t < best) best = t, hit = static_cast<int>(s);
      }
      if (hit < 0) continue;
      const CpuSphere& s = spheres[hit];
      const Eigen::Vector3d p = cam.eye + best * dir;
      const Profile prof = Evaluate(s, p - s.center);
      g.position[i] = p.cast<float>();
      g.normal[i] = prof.grad.normalized().cast<float>();
      g.depth[i] = static_cast<float>(best * dir.dot(f));
      g.triangle[i] = hit;
      const bool saddle = prof.dent >= 0 && !prof.bowl;
      g.k_smooth[i] = static_cast<float>((saddle ? -1.0 : 1.0) / (s.radius * s.radius));
      region[i] =
          (static_cast<std::int64_t>(hit) * 1024 + (prof.dent + 1)) * 2 + (prof.bowl ? 1 : 0);
    }
  }
  // Sizes per region, then labels by first appearance of the kept regions.
  std::map<std::int64_t, std::int64_t> size;
  for (std::int64_t k : region)
    if (k >= 0) ++size[k];
  std::map<std::int64_t, std::int32_t> label;
  Segmentation& seg = scene.segmentation;
  seg.width = cam.width;
  seg.height = cam.height;
  seg.label.assign(g.pixel_count(), -1);
  for (std::size_t i = 0; i < region.size(); ++i) {
    const std::int64_t k = region[i];
    if (k < 0 || size[k] < min_segment_pixels) continue;
    auto it = label.find(k);
    if (it == label.end()) {
      it = label.emplace(k, static_cast<std::int32_t>(seg.sizes.size())).first;
      seg.sizes.push_back(size[k]);
    }
    seg.label[i] = it->second;
  }
  return scene;
}

namespace {
CpuCamera Sized(CpuCamera c, int size) {
  c.width = c.height = size;
  return c;
}
}  // namespace

CpuScene SphereScene(int size, const CpuCamera& camera) {
  return RayCastSpheres({CpuSphere{}}, Sized(camera, size));
}

CpuScene DentedSphereScene(int size, const CpuCamera& camera) {
  CpuSphere s;
  s.dents.push_back({Eigen::Vector3d(0.35, 0.3, 1).normalized(), 0.45, 0.12});
  return RayCastSpheres({s}, Sized(camera, size));
}

CpuScene ThreeSpheresScene(int size, const CpuCamera& camera) {
  std::vector<CpuSphere> s(3);
  s[0].center = {-0.6, 0.1, 0};
  s[0].radius = 0.5;
  s[1].center = {0.45, 0.35, -0.2};
  s[1].radius = 0.35;
  s[2].center = {0.4, -0.45, 0.2};
  s[2].radius = 0.3;
  return RayCastSpheres(s, Sized(camera, size));
}

}  // namespace st::test
