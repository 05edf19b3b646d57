#include "support/shapes.h"

#include <cmath>
#include <map>
#include <random>

namespace st::test {
namespace {
constexpr double kPi = 3.14159265358979323846;

Tri T(int a, int b, int c) {
  return {static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b),
          static_cast<std::uint32_t>(c)};
}
}  // namespace

Mesh Icosphere(double radius, int levels) {
  Mesh m;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Tri> f = {T(0, 11, 5), T(0, 5, 1),  T(0, 1, 7),   T(0, 7, 10), T(0, 10, 11),
                        T(1, 5, 9),  T(5, 11, 4), T(11, 10, 2), T(10, 7, 6), T(7, 1, 8),
                        T(3, 9, 4),  T(3, 4, 2),  T(3, 2, 6),   T(3, 6, 8),  T(3, 8, 9),
                        T(4, 9, 5),  T(2, 4, 11), T(6, 2, 10),  T(8, 6, 7),  T(9, 8, 1)};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      auto id = static_cast<std::uint32_t>(v.size() - 1);
      mid[key] = id;
      return id;
    };
    std::vector<Tri> nf;
    nf.reserve(f.size() * 4);
    for (const Tri& tr : f) {
      auto a = midpoint(tr[0], tr[1]), b = midpoint(tr[1], tr[2]), c = midpoint(tr[2], tr[0]);
      nf.push_back({tr[0], a, c});
      nf.push_back({tr[1], b, a});
      nf.push_back({tr[2], c, b});
      nf.push_back({a, b, c});
    }
    f.swap(nf);
  }
  for (auto& p : v) p *= radius;
  m.positions = std::move(v);
  m.triangles = std::move(f);
  m.triangle_source.resize(m.triangles.size());
  for (size_t i = 0; i < m.triangles.size(); ++i) m.triangle_source[i] = static_cast<std::uint32_t>(i);
  return m;
}

Mesh Torus(double R, double r, int nu, int nv) {
  Mesh m;
  for (int i = 0; i < nu; ++i) {
    double u = 2 * kPi * i / nu;
    for (int j = 0; j < nv; ++j) {
      double w = 2 * kPi * j / nv;
      m.positions.emplace_back((R + r * std::cos(w)) * std::cos(u),
                               (R + r * std::cos(w)) * std::sin(u), r * std::sin(w));
    }
  }
  auto id = [&](int i, int j) { return ((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.triangles.push_back(T(a, b, c));
      m.triangles.push_back(T(a, c, d));
    }
  m.triangle_source.resize(m.triangles.size());
  return m;
}

Mesh Ellipsoid(double a, double b, double c, int levels) {
  Mesh m = Icosphere(1.0, levels);
  for (auto& p : m.positions) p = Eigen::Vector3d(a * p.x(), b * p.y(), c * p.z());
  return m;
}

Mesh Cylinder(double r, double h, int nu, int nz) {
  Mesh m;
  for (int k = 0; k <= nz; ++k) {
    double z = -h / 2 + h * k / nz;
    for (int i = 0; i < nu; ++i) {
      double u = 2 * kPi * i / nu;
      m.positions.emplace_back(r * std::cos(u), r * std::sin(u), z);
    }
  }
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nu; ++i) {
      int a = k * nu + i, b = k * nu + (i + 1) % nu, c = (k + 1) * nu + (i + 1) % nu,
          d = (k + 1) * nu + i;
      m.triangles.push_back(T(a, b, c));
      m.triangles.push_back(T(a, c, d));
    }
  m.triangle_source.resize(m.triangles.size());
  return m;
}

Mesh Grid(double s, int n, const std::function<double(double, double)>& height) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      double x = -s / 2 + s * i / n, y = -s / 2 + s * j / n;
      m.positions.emplace_back(x, y, height ? height(x, y) : 0.0);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.triangles.push_back(T(a, b, c));
      m.triangles.push_back(T(a, c, d));
    }
  m.triangle_source.resize(m.triangles.size());
  return m;
}

Mesh DentedSphere(double radius, int levels, const std::vector<Dent>& dents) {
  Mesh m = Icosphere(1.0, levels);
  for (auto& p : m.positions) {
    Eigen::Vector3d u = p.normalized();
    double rr = radius;
    for (const Dent& d : dents) {
      double ang = std::acos(std::clamp(u.dot(d.dir.normalized()), -1.0, 1.0));
      if (ang < d.width) {
        double s = 1 - (ang / d.width) * (ang / d.width);
        rr -= d.depth * s * s;
      }
    }
    p = u * rr;
  }
  return m;
}

Mesh MultiDentSphere(int levels, int count, unsigned seed) {
  std::uint32_t state = seed * 2654435761u + 1u;
  auto uniform = [&state]() {  // [0, 1), platform-independent
    state = 1664525u * state + 1013904223u;
    return (state >> 8) * (1.0 / 16777216.0);
  };
  const Eigen::Vector3d axis =
      Eigen::Vector3d(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5).normalized();
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(2 * kPi * uniform(), axis).toRotationMatrix();
  std::vector<Dent> dents;
  const double golden = kPi * (3 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    const double z = 1 - (2 * k + 1.0) / count, rho = std::sqrt(1 - z * z);
    const Eigen::Vector3d d(rho * std::cos(golden * k), rho * std::sin(golden * k), z);
    dents.push_back({turn * d, 0.30 + 0.15 * uniform(), 0.08 + 0.06 * uniform()});
  }
  return DentedSphere(1.0, levels, dents);
}

void Jitter(Mesh& mesh, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (auto& p : mesh.positions) p += Eigen::Vector3d(u(rng), u(rng), u(rng));
}

}  // namespace st::test
