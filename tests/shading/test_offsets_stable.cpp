// Offsets recomputed from a baked file (issue 23): `verify`, the never-worse test and any user
// who re-derives "the start with its own offsets" reanalyse the file (render/
// reanalyze_keyframe.h: the stored mesh, normals and K_smooth, quantized) and solve the offsets
// again for the file's light. They can only agree with the bake when the reanalysis sees the
// bake's segments. On fandisk (a CAD part: flat faces, K = 0 exactly) the flat class did not
// survive K_smooth's quantization and the reanalysis found 10 segments where the bake had 19
// (256²), so every recomputed offset, ratio and depth measure was of another problem.
//
// Reference: the bake's own record (segment count, the per-segment bright fractions it stored),
// not the code under test. The offsets themselves are compared on the bake's light at the
// aggressiveness they were solved for; what they are allowed to differ by is measured in
// docs/shading.md "Reproducing a bake's offsets".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "bake/read_baked.h"
#include "render/frame_state.h"
#include "render/reanalyze_keyframe.h"
#include "render/toon_renderer.h"
#include "shading/compute_offsets.h"
#include "support/test_util.h"
#include "toon/toon_evaluator.h"

namespace st {
namespace {

namespace fs = std::filesystem;

struct Reproduction {
  std::size_t segments_baked = 0, segments_again = 0;
  std::size_t in_range_baked = 0, in_range_again = 0;  // segments in range (stored / recomputed)
  double max_offset_quanta = 0;  // max |O_again − O_baked| in storage quanta
};

// Bakes `mesh` at size², reads it back, reanalyses keyframe 0 and solves its offsets again.
// The ratio objective: the light does not matter here, only that both solve the same light.
Reproduction Reproduce(const std::string& mesh, int size, const fs::path& dir) {
  Reproduction out;
  const fs::path glb = dir / (mesh + ".glb");
  const std::string sz = std::to_string(size) + "x" + std::to_string(size);
  const test::CliResult r =
      test::RunCli({"bake", test::SharedMeshPath(mesh).string(), "-o", glb.string(), "--size", sz,
                    "--objective", "ratio", "-q"});
  EXPECT_EQ(r.code, 0) << r.err;
  Result<BakedAsset> asset = ReadBakedFile(glb);
  EXPECT_TRUE(asset.ok()) << asset.status().message();
  if (r.code != 0 || !asset.ok()) return out;
  const BakedKeyframe& bk = asset->keyframes[0];
  const StereoRig rig = FrameRig(FrameAtKeyframe(*asset, 0), AssetBounds(*asset));
  Result<KeyframeReanalysis> re = ReanalyzeBakedKeyframe(*asset, 0, rig);
  EXPECT_TRUE(re.ok()) << re.status().message();
  if (!re.ok()) return out;
  out.segments_baked = bk.segment_ratio.size();
  out.segments_again = re->seg.count();
  const ToonEvaluator ev(re->mesh, re->g, re->seg, re->toon);
  const OffsetResult off = ComputeOffsets(re->mesh, ev, re->eye, bk.light);
  for (float x : bk.segment_ratio) out.in_range_baked += RatioInRange(x, re->toon);
  for (double x : off.ratio_offsets_default) out.in_range_again += RatioInRange(x, re->toon);
  const auto [lo, hi] = std::minmax_element(bk.shading_offset.begin(), bk.shading_offset.end());
  const double q = (*hi - *lo) / 1023.0;  // _SHADING_OFFSET: 10 bits (docs/format.md)
  for (std::size_t v = 0; v < off.offset.size(); ++v)
    out.max_offset_quanta =
        std::max(out.max_offset_quanta, std::abs(off.offset[v] - bk.shading_offset[v]) / q);
  std::printf(
      "%s %d²: segments %zu baked / %zu again; in range %zu / %zu; offsets max %.1f "
      "quanta apart\n",
      mesh.c_str(), size, out.segments_baked, out.segments_again, out.in_range_baked,
      out.in_range_again, out.max_offset_quanta);
  return out;
}

TEST(OffsetsReproduced, ReanalysisOfABakeSeesTheBakesSegments) {
  const fs::path dir = test::MakeTempDir("offsets_reproduced");
  for (const char* mesh : {"fandisk.obj", "spot.obj", "knot1.obj"}) {
    ST_REQUIRE_SHARED_MESH(mesh);
    const Reproduction r = Reproduce(mesh, 256, dir);
    // Before the flat class was restored: fandisk 10 segments again for 19 baked.
    EXPECT_EQ(r.segments_again, r.segments_baked) << mesh;
    if (r.segments_again != r.segments_baked) continue;
    // The same segments in range, up to one (a segment at a range end can go either way).
    EXPECT_LE(
        std::max(r.in_range_baked, r.in_range_again) - std::min(r.in_range_baked, r.in_range_again),
        1u)
        << mesh;
  }
}

}  // namespace
}  // namespace st
