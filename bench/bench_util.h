// Shared by the Google Benchmark programs in bench/: where the shared test meshes are.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <random>
#include <vector>
#include <filesystem>
#include <string>
#include <sys/resource.h>

namespace st::bench {

// The whole process' CPU time (user + system, every thread; getrusage): the benchmark's own
// CPU column counts the main thread only.
inline double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// ../shared/assets/meshes beside the checkout, or $STEREOTOON_SHARED_MESHES (as the tests).
inline std::filesystem::path MeshPath(const std::string& name) {
  if (const char* env = std::getenv("STEREOTOON_SHARED_MESHES"))
    return std::filesystem::path(env) / name;
  return std::filesystem::path(STEREOTOON_SOURCE_DIR) / ".." / "shared" / "assets" / "meshes" /
         name;
}

// A synthetic toon-like feature image, n²: a disc covering 40% of the image whose rim and
// three wavy shading lines are feature pixels, plus 0.05% isolated noise pixels (what
// FindFeaturePixels gives on a two-tone render). Shared by bench_depth and bench_harmonic.
inline const std::vector<std::uint8_t>& SyntheticFeatures(int n) {
  static std::map<int, std::vector<std::uint8_t>> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  std::vector<std::uint8_t> f(std::size_t(n) * n, 0);
  const double R = n * std::sqrt(0.4 / M_PI), c = 0.5 * n;
  std::mt19937 rng(5);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double dx = x - c, dy = y - c, r = std::hypot(dx, dy);
      if (r > R) continue;
      bool feat = r > R - 1.0;
      for (int k = 1; k <= 3; ++k) {
        const double line = c + (k - 2) * 0.3 * R + 0.08 * R * std::sin(6.0 * dy / R + k);
        feat = feat || std::abs(x - line) < 0.5;
      }
      feat = feat || rng() % 2000 == 0;
      f[std::size_t(y) * n + x] = feat;
    }
  return cache.emplace(n, std::move(f)).first->second;
}

}  // namespace st::bench
