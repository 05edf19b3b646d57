// The offsets' promises (thesis §4.3; docs/shading.md "What is promised") measured the way a
// user meets them: the whole analysis (load, curvature, G-buffer, segments, solved light,
// offsets) on the eight shared meshes with their default view and with the oracle folder's
// view, and on a generated multi-dent sphere. At the baked aggressiveness:
//  - a segment in range without offsets is still in range with them;
//  - in_range_offsets is never below in_range (follows from the first);
//  - of the segments covered by ≥ 3 visible vertices, the median share in range over the
//    meshes is ≥ 0.9 per set of views, and ≥ 0.95 on the multi-dent sphere.
// 384² analysis (CI cost); the light objective is the ratio solver's (the depth objective
// only moves the light; the offsets' rules hold for any light).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pipeline/analyze_mesh.h"
#include "shading/compute_offsets.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

const char* const kMeshes[] = {"fandisk",         "homer", "knot1",
                               "kuka-kr16-robot", "spot",  "stanford-bunny",
                               "stanford-dragon-res2", "steins-asteroid"};

constexpr int kSize = 384;

fs::path OracleView(const std::string& name) {
  return test::SharedMeshPath(name + ".obj").parent_path().parent_path().parent_path() /
         "oracle" / "views" / (name + ".json");
}

// /work/shared is optional locally (skip, saying why), required under CI=true.
#define REQUIRE_SHARED()                    \
  do {                                      \
    ST_REQUIRE_SHARED_MESH("spot.obj");     \
    ST_REQUIRE_FILE(OracleView("spot"));    \
  } while (0)

// A views file for the oracle's view: its eye, looking at its center.
fs::path WriteOracleViews(const std::string& name, const fs::path& dir) {
  std::ifstream in(OracleView(name));
  const nlohmann::json v = nlohmann::json::parse(in);
  const nlohmann::json views = {{"keyframes", {{{"eye", v["eye"]}, {"target", v["center"]}}}}};
  const fs::path out = dir / (name + ".views.json");
  std::ofstream(out) << views.dump();
  return out;
}

struct Outcome {
  std::string name;
  double in_range = 0, in_range_offsets = 0, reachable = 0, max_edge_jump = 0;
  std::size_t segments = 0, cut = 0, pinned = 0;
  int broken = 0;  // segments in range before offsets and out after
};

Outcome Analyze(const std::string& name, const fs::path& mesh, const fs::path& views) {
  AnalysisOptions o;
  o.width = o.height = kSize;
  o.objective.objective = LightObjective::kRatio;
  o.last_stage = "offsets";
  Result<MeshAnalysis> a = AnalyzeMesh(mesh, views, o);
  EXPECT_TRUE(a.ok()) << name << ": " << a.status().message();
  Outcome out{name};
  if (!a.ok()) return out;
  const OffsetResult& r = a->keyframes[0].offsets;
  EXPECT_EQ(r.aggressiveness, o.toon.aggressiveness) << name;
  out.in_range = r.in_range;
  out.in_range_offsets = r.in_range_offsets_default;
  out.reachable = r.in_range_offsets_reachable;
  out.max_edge_jump = r.max_edge_jump;
  out.segments = r.ratio.size();
  out.cut = r.cut_segments;
  out.pinned = r.pinned_segments;
  auto in = [&](double x) { return RatioInRange(x, o.toon); };
  for (std::size_t s = 0; s < r.ratio.size(); ++s)
    if (in(r.ratio[s]) && !in(r.ratio_offsets_default[s])) {
      ++out.broken;
      ADD_FAILURE() << name << ": segment " << s << " was in range (" << r.ratio[s]
                    << ") and is not with offsets (" << r.ratio_offsets_default[s] << ")";
    }
  EXPECT_GE(out.in_range_offsets, out.in_range) << name;
  return out;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void ExpectMedianReachable(const std::vector<Outcome>& all, const char* what) {
  std::vector<double> shares;
  std::string table;
  for (const Outcome& o : all) {
    shares.push_back(o.reachable);
    char line[256];
    std::snprintf(line, sizeof line,
                  "| %s | %zu | %.3f | %.3f | %.3f | %zu | %zu | %.3f |\n", o.name.c_str(),
                  o.segments, o.in_range, o.in_range_offsets, o.reachable, o.cut, o.pinned,
                  o.max_edge_jump);
    table += line;
  }
  EXPECT_GE(Median(shares), 0.9) << what << "\n" << table;
  std::cout << what << "\n" << table;
}

TEST(OffsetsShared, DefaultViews) {
  REQUIRE_SHARED();
  std::vector<Outcome> all;
  for (const char* m : kMeshes)
    all.push_back(Analyze(m, test::SharedMeshPath(std::string(m) + ".obj"), {}));
  ExpectMedianReachable(all, "default views");
}

TEST(OffsetsShared, OracleViews) {
  REQUIRE_SHARED();
  const fs::path dir = test::MakeTempDir("offsets_oracle_views");
  std::vector<Outcome> all;
  for (const char* m : kMeshes)
    all.push_back(Analyze(m, test::SharedMeshPath(std::string(m) + ".obj"), WriteOracleViews(m, dir)));
  ExpectMedianReachable(all, "oracle views");
}

// The price of cuts (docs/shading.md "Borders", measured trade-off): per border variant, the
// reachable share against how much the offset a runtime adds jumps across one mesh edge,
// over the edges between two visible vertices — the jumps that draw a toon boundary along
// triangle edges (stair steps). Run on demand (about two minutes):
//   test_shading --gtest_also_run_disabled_tests --gtest_filter='*BorderTradeOff*'
struct Variant {
  const char* name;
  OffsetBorders borders;
  int band;
};
const Variant kVariants[] = {{"smooth", OffsetBorders::kSmooth, 0},
                             {"cut", OffsetBorders::kCut, 0},
                             {"adaptive, hard cuts (band 0)", OffsetBorders::kAdaptive, 0},
                             {"adaptive, band 1", OffsetBorders::kAdaptive, 1},
                             {"adaptive, band 2 (default)", OffsetBorders::kAdaptive, 2},
                             {"adaptive, band 3", OffsetBorders::kAdaptive, 3}};
constexpr double kStep = 0.1;  // a·|ΔO| above this on one edge counts as a step (L·N units)

struct Jumps {
  double reachable = 0, max_visible = 0;
  std::size_t steps = 0, broken = 0;
};

Jumps Measure(const MeshAnalysis& m, const OffsetOptions& o) {
  const KeyframeAnalysis& k = m.keyframes[0];
  const OffsetResult r = ComputeOffsets(m.mesh, *k.toon, k.center, k.final_light().light, o);
  const ToonParams& toon = k.toon->toon();
  Jumps j;
  j.reachable = r.in_range_offsets_reachable;
  for (const Tri& t : m.mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t u = t[e], v = t[(e + 1) % 3];
      if (u > v || r.segment[u] < 0 || r.segment[v] < 0) continue;  // each visible edge once
      const double jump = toon.aggressiveness * std::abs(r.offset[u] - r.offset[v]);
      j.max_visible = std::max(j.max_visible, jump);
      j.steps += jump > kStep;
    }
  auto in = [&](double x) { return RatioInRange(x, toon); };
  for (std::size_t s = 0; s < r.ratio.size(); ++s)
    j.broken += in(r.ratio[s]) && !in(r.ratio_offsets_default[s]);
  return j;
}

TEST(OffsetsShared, DISABLED_BorderTradeOff) {
  REQUIRE_SHARED();
  const fs::path dir = test::MakeTempDir("offsets_tradeoff");
  std::vector<std::pair<std::string, std::pair<fs::path, fs::path>>> cases;
  for (const char* m : kMeshes)
    cases.push_back({m, {test::SharedMeshPath(std::string(m) + ".obj"), {}}});
  for (const char* m : kMeshes)
    cases.push_back({std::string(m) + " (oracle view)",
                     {test::SharedMeshPath(std::string(m) + ".obj"), WriteOracleViews(m, dir)}});
  test::WriteObj(test::MultiDentSphere(5, 10, 7), dir / "multident.obj");
  cases.push_back({"multi-dent sphere", {dir / "multident.obj", {}}});
  constexpr std::size_t nv = std::size(kVariants);
  std::vector<std::vector<Jumps>> all(nv);
  std::string rows;
  for (const auto& [name, paths] : cases) {
    AnalysisOptions ao;
    ao.width = ao.height = kSize;
    ao.objective.objective = LightObjective::kRatio;
    ao.last_stage = "light";
    Result<MeshAnalysis> a = AnalyzeMesh(paths.first, paths.second, ao);
    ASSERT_TRUE(a.ok()) << name << ": " << a.status().message();
    rows += "| " + name;
    for (std::size_t v = 0; v < nv; ++v) {
      OffsetOptions o = ao.offset;
      o.borders = kVariants[v].borders;
      o.cut_band = kVariants[v].band;
      const Jumps j = Measure(*a, o);
      EXPECT_EQ(j.broken, 0u) << name << ", " << kVariants[v].name;
      all[v].push_back(j);
      char cell[96];
      std::snprintf(cell, sizeof cell, " | %.3f / %.2f / %zu", j.reachable, j.max_visible, j.steps);
      rows += cell;
    }
    rows += " |\n";
  }
  std::cout << "per mesh: reachable share / max a·|dO| over visible edges / edges with a·|dO| > "
            << kStep << "\n" << rows << "\nsummary over " << cases.size() << " cases:\n";
  for (std::size_t v = 0; v < nv; ++v) {
    std::vector<double> reach, jump;
    std::size_t steps = 0;
    double lowest = 1;
    for (const Jumps& j : all[v]) {
      reach.push_back(j.reachable);
      jump.push_back(j.max_visible);
      steps += j.steps;
      lowest = std::min(lowest, j.reachable);
    }
    std::printf("| %s | %.3f | %.3f | %.2f | %.2f | %zu |\n", kVariants[v].name, Median(reach),
                lowest, Median(jump), *std::max_element(jump.begin(), jump.end()), steps);
  }
}

TEST(OffsetsShared, GeneratedMultiDentSphere) {
  const fs::path dir = test::MakeTempDir("offsets_multident");
  const fs::path mesh = dir / "multident.obj";
  test::WriteObj(test::MultiDentSphere(5, 10, 7), mesh);
  const Outcome o = Analyze("multi-dent sphere", mesh, {});
  std::cout << "multi-dent sphere: in range " << o.in_range << " -> " << o.in_range_offsets
            << ", reachable " << o.reachable << "\n";
  EXPECT_GE(o.reachable, 0.95);
  EXPECT_LT(o.in_range, 0.9);  // the light alone cannot do it: the offsets have work to do
}

}  // namespace
}  // namespace st
