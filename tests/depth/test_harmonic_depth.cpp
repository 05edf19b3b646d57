// Harmonic perceived depth (lib/depth/harmonic_depth.h) against a direct sparse solve.
#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <random>

#include "core/parallel.h"
#include "depth/harmonic_depth.h"

namespace st {
namespace {

struct Scene {
  int w, h;
  std::vector<float> depth;
  std::vector<std::uint8_t> object, feature;
};

// Two blobs of object (one of them without any feature), a smooth depth, random features.
Scene RandomScene(int w, int h, unsigned seed, double density) {
  Scene s{w, h, {}, {}, {}};
  std::mt19937 rng(seed);
  std::bernoulli_distribution feat(density);
  s.depth.assign(w * h, 0.f);
  s.object.assign(w * h, 0);
  s.feature.assign(w * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      const double u = (x - 0.35 * w) / (0.3 * w), v = (y - 0.5 * h) / (0.4 * h);
      const bool big = u * u + v * v < 1;
      const bool small = std::hypot(x - 0.85 * w, y - 0.5 * h) < 0.08 * w + 1;
      if (!big && !small) continue;
      s.object[i] = 1;
      s.depth[i] = static_cast<float>(3.0 + 0.5 * std::sin(0.3 * x) + 0.02 * y);
      s.feature[i] = big && feat(rng);
    }
  return s;
}

// Direct reference: assemble the same Laplacian on the free pixels, solve with LDLᵀ.
std::vector<double> DirectSolve(const Scene& s, const DepthErrorField& nf) {
  const int n = s.w * s.h;
  // Free = object, not feature, and in a region with a feature: find regions by flood fill.
  std::vector<int> comp(n, -1);
  std::vector<char> has(0);
  for (int i = 0; i < n; ++i) {
    if (!s.object[i] || comp[i] >= 0) continue;
    const int c = static_cast<int>(has.size());
    has.push_back(0);
    std::vector<int> stack{i};
    comp[i] = c;
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      has[c] |= s.feature[j] != 0;
      const int x = j % s.w, y = j / s.w;
      for (int k : {x > 0 ? j - 1 : -1, x + 1 < s.w ? j + 1 : -1, y > 0 ? j - s.w : -1,
                    y + 1 < s.h ? j + s.w : -1})
        if (k >= 0 && s.object[k] && comp[k] < 0) {
          comp[k] = c;
          stack.push_back(k);
        }
    }
  }
  std::vector<int> index(n, -1);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (s.object[i] && !s.feature[i] && has[comp[i]]) index[i] = m++;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < n; ++i) {
    if (index[i] < 0) continue;
    const int x = i % s.w, y = i / s.w;
    double d = 0;
    for (int k : {x > 0 ? i - 1 : -1, x + 1 < s.w ? i + 1 : -1, y > 0 ? i - s.w : -1,
                  y + 1 < s.h ? i + s.w : -1}) {
      if (k < 0 || !s.object[k]) continue;
      d += 1;
      if (index[k] >= 0)
        t.emplace_back(index[i], index[k], -1.0);
      else
        b[index[i]] += s.depth[k];  // a feature pixel
    }
    t.emplace_back(index[i], index[i], d);
  }
  Eigen::SparseMatrix<double> A(m, m);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  const Eigen::VectorXd u = ldlt.solve(b);
  std::vector<double> out(n, 0.0);
  for (int i = 0; i < n; ++i) {
    if (!s.object[i]) continue;
    if (index[i] >= 0)
      out[i] = u[index[i]];
    else if (s.feature[i])
      out[i] = s.depth[i];
    else
      out[i] = s.depth[nf.nearest[i]];
  }
  return out;
}

TEST(HarmonicDepth, EqualsDirectSparseSolve) {
  for (auto [w, h, density] :
       {std::tuple{37, 23, 0.05}, std::tuple{64, 64, 0.01}, std::tuple{90, 41, 0.002}}) {
    const Scene s = RandomScene(w, h, 11u + w, density);
    const DepthErrorField nf = ComputeDepthError(w, h, s.depth, s.object, s.feature);
    ASSERT_GT(nf.feature_pixels, 0u);
    const std::vector<double> ref = DirectSolve(s, nf);
    for (bool mg : {true, false}) {
      HarmonicOptions o;
      o.multigrid = mg;
      o.tolerance = 1e-9;
      o.max_iterations = 3000;
      const HarmonicDepth hd = ComputeHarmonicDepth(w, h, s.depth, s.object, s.feature, nf, o);
      EXPECT_GT(hd.free_pixels, 0u);
      EXPECT_GT(hd.featureless_pixels, 0u);  // the small blob
      EXPECT_LE(hd.relative_residual, 1e-9);
      for (int i = 0; i < w * h; ++i)
        ASSERT_NEAR(hd.perceived[i], ref[i], 2e-5)
            << "pixel " << i << (mg ? " multigrid" : " jacobi");
    }
  }
}

TEST(HarmonicDepth, MultigridNeedsFewIterationsAndIsThreadInvariant) {
  const Scene s = RandomScene(128, 128, 5, 0.002);
  const DepthErrorField nf = ComputeDepthError(128, 128, s.depth, s.object, s.feature);
  HarmonicOptions o;
  SetThreadCount(1);
  const HarmonicDepth a = ComputeHarmonicDepth(128, 128, s.depth, s.object, s.feature, nf, o);
  SetThreadCount(2);
  const HarmonicDepth b = ComputeHarmonicDepth(128, 128, s.depth, s.object, s.feature, nf, o);
  SetThreadCount(0);
  EXPECT_EQ(a.perceived, b.perceived);
  EXPECT_EQ(a.iterations, b.iterations);
  o.multigrid = false;
  o.max_iterations = 3 * a.iterations + 1;
  const HarmonicDepth j = ComputeHarmonicDepth(128, 128, s.depth, s.object, s.feature, nf, o);
  EXPECT_EQ(j.iterations, o.max_iterations)
      << "Jacobi-CG should need > 3x the multigrid iterations";
  EXPECT_GT(j.relative_residual, o.tolerance);
  // Warm start from the solution: (almost) nothing left to do.
  o.multigrid = true;
  const HarmonicDepth w =
      ComputeHarmonicDepth(128, 128, s.depth, s.object, s.feature, nf, o, a.perceived);
  EXPECT_LE(w.iterations, 2);
  // The membrane is smoother than the nearest-feature steps: smaller error here.
  EXPECT_LT(a.normalized_mse, nf.normalized_mse);
}

// Above the parallel threshold (65,536 cells in the object's bounding box) and with one
// workspace solving images of different shapes in turn: the same bits for 1, 2, 3 and 5
// threads, and the same as a fresh workspace (nothing of an earlier image's spans or levels
// leaks).
TEST(HarmonicDepth, ParallelPathAndReusedWorkspaceGiveTheSameBits) {
  const Scene big = RandomScene(640, 400, 7, 0.003), other = RandomScene(300, 520, 9, 0.01);
  const DepthErrorField nb = ComputeDepthError(big.w, big.h, big.depth, big.object, big.feature);
  const DepthErrorField no =
      ComputeDepthError(other.w, other.h, other.depth, other.object, other.feature);
  SetThreadCount(1);
  const HarmonicDepth a = ComputeHarmonicDepth(big.w, big.h, big.depth, big.object, big.feature, nb);
  SetThreadCount(2);
  HarmonicWorkspace ws;
  HarmonicDepth b, c;
  ComputeHarmonicDepth(other.w, other.h, other.depth, other.object, other.feature, no, {}, {}, ws, c);
  ComputeHarmonicDepth(big.w, big.h, big.depth, big.object, big.feature, nb, {}, {}, ws, b);
  // 3 and 5 threads: other block edges for the fused passes (LaggedRows, SmoothAndRestrict:
  // the rows at a block's edge get their second colour and restriction after a barrier).
  std::vector<HarmonicDepth> more;
  for (int t : {3, 5}) {
    SetThreadCount(t);
    more.push_back(ComputeHarmonicDepth(big.w, big.h, big.depth, big.object, big.feature, nb));
  }
  SetThreadCount(0);
  EXPECT_GT(a.free_pixels, 65536u);
  EXPECT_GT(a.iterations, 3);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.perceived, b.perceived);
  EXPECT_EQ(a.normalized_mse, b.normalized_mse);
  for (const HarmonicDepth& m : more) {
    EXPECT_EQ(a.perceived, m.perceived);
    EXPECT_EQ(a.normalized_mse, m.normalized_mse);
  }
  const HarmonicDepth fresh =
      ComputeHarmonicDepth(other.w, other.h, other.depth, other.object, other.feature, no);
  EXPECT_EQ(fresh.perceived, c.perceived);
}

}  // namespace
}  // namespace st
