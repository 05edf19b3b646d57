// The baked file format (issue 8, docs/format.md): round trips through .glb (Draco and
// uncompressed) and .drc, the documented tolerances, determinism, and the reader's refusal
// of damaged files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <random>

#include "bake/make_baked_asset.h"
#include "bake/read_baked.h"
#include "bake/write_baked.h"
#include "bake_test_util.h"
#include "curvature/curvature.h"
#include "mesh/load_mesh.h"
#include "support/shapes.h"
#include "support/test_util.h"

namespace st {
namespace {

std::string_view View(const std::vector<std::uint8_t>& b) {
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

// Every keyframe field but the per-vertex arrays, exactly (doubles survive JSON exactly).
void ExpectSameKeyframes(const BakedAsset& a, const BakedAsset& b) {
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    const BakedKeyframe& x = a.keyframes[k];
    const BakedKeyframe& y = b.keyframes[k];
    EXPECT_EQ(x.time, y.time);
    EXPECT_EQ(x.camera.eye, y.camera.eye);
    EXPECT_EQ(x.camera.target, y.camera.target);
    EXPECT_EQ(x.camera.up, y.camera.up);
    EXPECT_EQ(x.camera.fov_y_deg, y.camera.fov_y_deg);
    EXPECT_EQ(x.ipd, y.ipd);
    EXPECT_EQ(x.convergence, y.convergence);
    EXPECT_EQ(x.toon_threshold, y.toon_threshold);
    EXPECT_EQ(x.bright_color, y.bright_color);
    EXPECT_EQ(x.dark_color, y.dark_color);
    EXPECT_EQ(x.ratio_min, y.ratio_min);
    EXPECT_EQ(x.ratio_max, y.ratio_max);
    EXPECT_EQ(x.light_initial, y.light_initial);
    EXPECT_EQ(x.light, y.light);
    EXPECT_EQ(x.aggressiveness, y.aggressiveness);
    EXPECT_EQ(x.analysis_width, y.analysis_width);
    EXPECT_EQ(x.analysis_height, y.analysis_height);
    EXPECT_EQ(x.segment_depth_threshold, y.segment_depth_threshold);
    EXPECT_EQ(x.segment_ratio, y.segment_ratio);
    EXPECT_EQ(x.segment_pixels, y.segment_pixels);
    EXPECT_EQ(x.segment_anchor, y.segment_anchor);
    EXPECT_EQ(x.shading_offset.size(), y.shading_offset.size());
    EXPECT_EQ(x.ridge_threshold.size(), y.ridge_threshold.size());
    for (const auto& [p, q] :
         {std::pair(&x.strokes, &y.strokes), std::pair(&x.contours, &y.contours),
          std::pair(&x.borders, &y.borders)}) {
      EXPECT_EQ(p->offsets, q->offsets);
      EXPECT_EQ(p->points, q->points);  // float32 in .glb, doubles in .drc: exact
    }
  }
}

// Per-vertex comparison after matching decoded vertices to the original by position.
// Returns the largest error relative to each attribute's component range, by name.
void ExpectWithinTolerance(const BakedAsset& orig, const BakedAsset& dec,
                           const BakeWriteOptions& o) {
  ASSERT_EQ(orig.vertex_count(), dec.vertex_count());
  ASSERT_EQ(orig.triangles.size(), dec.triangles.size());
  const double pos_range = test::ComponentRange(orig.positions[0].data(), orig.vertex_count(), 3);
  const double pos_tol = test::Tolerance(orig, kAttrPosition, pos_range, o);
  const std::vector<int> match = test::MatchVertices(orig, dec, std::sqrt(3.0) * pos_tol + 1e-30);
  for (std::size_t v = 0; v < match.size(); ++v) ASSERT_GE(match[v], 0) << "vertex " << v;
  // A permutation: every original vertex matched once.
  std::vector<int> seen(orig.vertex_count(), 0);
  for (int m : match) ASSERT_EQ(++seen[m], 1);
  // Triangles are the same set of corners (Edgebreaker may rotate and reorder them).
  std::vector<std::array<int, 3>> ta, tb;
  for (const Tri& t : orig.triangles) {
    std::array<int, 3> s{int(t[0]), int(t[1]), int(t[2])};
    std::rotate(s.begin(), std::min_element(s.begin(), s.end()), s.end());
    ta.push_back(s);
  }
  for (const Tri& t : dec.triangles) {
    std::array<int, 3> s{match[t[0]], match[t[1]], match[t[2]]};
    std::rotate(s.begin(), std::min_element(s.begin(), s.end()), s.end());
    tb.push_back(s);
  }
  std::sort(ta.begin(), ta.end());
  std::sort(tb.begin(), tb.end());
  EXPECT_EQ(ta, tb) << "triangles (with orientation) differ";

  BakeWriteOptions names;  // only to list attributes with data pointers
  names.lossless = true;
  auto list = [&](const BakedAsset& a) {
    std::vector<std::pair<std::string, std::pair<const float*, int>>> r;
    auto add = [&](const std::string& n, const float* d, int c) { r.push_back({n, {d, c}}); };
    add(kAttrPosition, a.positions[0].data(), 3);
    add(kAttrNormal, a.normals[0].data(), 3);
    add(kAttrCurvature, a.curvature[0].data(), 2);
    add(kAttrPrincipalDir, a.principal_dir[0].data(), 3);
    add(kAttrCurvatureDeriv, a.curvature_deriv[0].data(), 4);
    add(kAttrGaussSmooth, a.gauss_smooth.data(), 1);
    for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
      add(kAttrShadingOffsetPrefix + std::to_string(k), a.keyframes[k].shading_offset.data(), 1);
      add(kAttrRidgeThresholdPrefix + std::to_string(k), a.keyframes[k].ridge_threshold.data(), 1);
    }
    return r;
  };
  const auto la = list(orig), lb = list(dec);
  ASSERT_EQ(la.size(), lb.size());
  for (std::size_t i = 0; i < la.size(); ++i) {
    const std::string& name = la[i].first;
    const float* x = la[i].second.first;
    const float* y = lb[i].second.first;
    const int comps = la[i].second.second;
    ASSERT_NE(y, nullptr) << name;
    const double range = test::ComponentRange(x, orig.vertex_count(), comps);
    const double tol = test::Tolerance(orig, name, range, o);
    double worst = 0;
    for (std::size_t v = 0; v < dec.vertex_count(); ++v)
      for (int c = 0; c < comps; ++c)
        worst = std::max(worst, std::abs(double(y[v * comps + c]) - x[match[v] * comps + c]));
    EXPECT_LE(worst, tol) << name << " (range " << range << ")";
  }
}

class BakeFormat : public ::testing::Test {
 protected:
  void SetUp() override {
    Mesh m = test::Torus(1.0, 0.35, 48, 24);
    test::Jitter(m, 0.002, 7);
    asset_ = test::MakeAsset(m, 2);
  }
  BakedAsset asset_;
};

TEST_F(BakeFormat, DracoGlbRoundTripWithinTolerance) {
  BakeWriteOptions o;
  auto glb = EncodeGlb(asset_, o);
  ASSERT_TRUE(glb.ok()) << glb.status().message();
  BakedFileInfo info;
  auto back = ReadBaked(View(*glb), "t.glb", &info);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(info.draco);
  EXPECT_EQ(info.container, BakedContainer::kGlb);
  EXPECT_EQ(back->tool_version, kVersion);
  EXPECT_EQ(back->format_version, kBakedFormatVersion);
  ExpectWithinTolerance(asset_, *back, o);
  ExpectSameKeyframes(asset_, *back);
}

// `bake` encodes once for both files (the .drc is the .glb's Draco stream with the .drc's
// metadata spliced in): the bytes must be those of the two separate encoders.
TEST_F(BakeFormat, OneEncodeGivesTheSeparateFilesBytes) {
  for (bool draco : {true, false}) {
    BakeWriteOptions o;
    o.draco = draco;
    auto both = EncodeBakedFiles(asset_, o, true);
    ASSERT_TRUE(both.ok()) << both.status().message();
    auto glb = EncodeGlb(asset_, o);
    auto drc = EncodeDrc(asset_, o);
    ASSERT_TRUE(glb.ok() && drc.ok());
    EXPECT_EQ(both->glb, *glb) << "draco " << draco;
    EXPECT_EQ(both->drc, *drc) << "draco " << draco;
    auto only = EncodeBakedFiles(asset_, o, false);
    ASSERT_TRUE(only.ok());
    EXPECT_EQ(only->glb, *glb);
    EXPECT_TRUE(only->drc.empty());
  }
}

TEST_F(BakeFormat, DrcRoundTripWithinTolerance) {
  BakeWriteOptions o;
  auto drc = EncodeDrc(asset_, o);
  ASSERT_TRUE(drc.ok()) << drc.status().message();
  ASSERT_EQ(std::string(View(*drc).substr(0, 5)), "DRACO");
  BakedFileInfo info;
  auto back = ReadBaked(View(*drc), "t.drc", &info);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(info.container, BakedContainer::kDrc);
  ExpectWithinTolerance(asset_, *back, o);
  ExpectSameKeyframes(asset_, *back);
}

TEST_F(BakeFormat, LosslessIsBitExact) {
  BakeWriteOptions o;
  o.lossless = true;
  for (bool glb : {true, false}) {
    auto bytes = glb ? EncodeGlb(asset_, o) : EncodeDrc(asset_, o);
    ASSERT_TRUE(bytes.ok()) << bytes.status().message();
    auto back = ReadBaked(View(*bytes), "t");
    ASSERT_TRUE(back.ok()) << back.status().message();
    ExpectWithinTolerance(asset_, *back, o);  // tolerance 0 for every attribute
  }
}

TEST_F(BakeFormat, UncompressedTwinKeepsOrderAndValues) {
  BakeWriteOptions o;
  o.draco = false;
  auto glb = EncodeGlb(asset_, o);
  ASSERT_TRUE(glb.ok()) << glb.status().message();
  BakedFileInfo info;
  auto back = ReadBaked(View(*glb), "t.glb", &info);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_FALSE(info.draco);
  EXPECT_EQ(back->positions, asset_.positions);
  EXPECT_EQ(back->normals, asset_.normals);
  EXPECT_EQ(back->triangles, asset_.triangles);
  EXPECT_EQ(back->curvature, asset_.curvature);
  EXPECT_EQ(back->principal_dir, asset_.principal_dir);
  EXPECT_EQ(back->curvature_deriv, asset_.curvature_deriv);
  EXPECT_EQ(back->gauss_smooth, asset_.gauss_smooth);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back->keyframes[k].shading_offset, asset_.keyframes[k].shading_offset);
    EXPECT_EQ(back->keyframes[k].ridge_threshold, asset_.keyframes[k].ridge_threshold);
  }
  ExpectSameKeyframes(asset_, *back);
  // The GLB container: 4-byte aligned chunks, the JSON lists no Draco extension.
  ASSERT_EQ(glb->size() % 4, 0u);
  std::uint32_t json_len;
  std::memcpy(&json_len, glb->data() + 12, 4);
  const auto j = nlohmann::json::parse(View(*glb).substr(20, json_len));
  EXPECT_FALSE(j.contains("extensionsUsed"));
  EXPECT_EQ(j["asset"]["version"], "2.0");
}

TEST_F(BakeFormat, DracoGlbDeclaresTheExtension) {
  auto glb = EncodeGlb(asset_);
  ASSERT_TRUE(glb.ok());
  std::uint32_t json_len;
  std::memcpy(&json_len, glb->data() + 12, 4);
  const auto j = nlohmann::json::parse(View(*glb).substr(20, json_len));
  EXPECT_EQ(j["extensionsRequired"], nlohmann::json::array({"KHR_draco_mesh_compression"}));
  EXPECT_EQ(j["extensionsUsed"], nlohmann::json::array({"KHR_draco_mesh_compression"}));
  const auto& prim = j["meshes"][0]["primitives"][0];
  const auto& map = prim["extensions"]["KHR_draco_mesh_compression"]["attributes"];
  for (const char* name : {"POSITION", "NORMAL", "_CURVATURE", "_PRINCIPAL_DIR", "_CURVATURE_DERIV",
                           "_GAUSS_SMOOTH", "_SHADING_OFFSET_0", "_RIDGE_THRESHOLD_1"}) {
    EXPECT_TRUE(map.contains(name)) << name;
    EXPECT_TRUE(prim["attributes"].contains(name)) << name;
  }
  // Keyframe lines: LINES primitives of their own mesh.
  const auto& kf = j["scenes"][0]["extras"]["stereotoon"]["keyframes"][0];
  const auto& lines = j["meshes"][kf["lines"]["mesh"].get<int>()];
  EXPECT_EQ(lines["primitives"][0]["mode"], 1);
}

TEST_F(BakeFormat, SmallerThanUncompressedAndLossless) {
  BakeWriteOptions plain, lossless;
  plain.draco = false;
  lossless.lossless = true;
  const auto a = EncodeGlb(asset_), b = EncodeGlb(asset_, lossless), c = EncodeGlb(asset_, plain);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_LT(a->size(), b->size());
  EXPECT_LT(b->size(), c->size());
}

TEST_F(BakeFormat, Deterministic) {
  for (bool draco : {true, false}) {
    BakeWriteOptions o;
    o.draco = draco;
    EXPECT_EQ(*EncodeGlb(asset_, o), *EncodeGlb(asset_, o));
  }
  EXPECT_EQ(*EncodeDrc(asset_), *EncodeDrc(asset_));
}

TEST_F(BakeFormat, UnreferencedVerticesAreDropped) {
  BakedAsset a = asset_;
  // Two extra vertices no triangle uses.
  for (int i = 0; i < 2; ++i) {
    a.positions.emplace_back(5.0f + i, 5, 5);
    a.normals.emplace_back(0, 0, 1);
    a.curvature.emplace_back(0, 0);
    a.principal_dir.emplace_back(1, 0, 0);
    a.curvature_deriv.emplace_back(0, 0, 0, 0);
    a.gauss_smooth.push_back(0);
    for (auto& f : a.keyframes) {
      f.shading_offset.push_back(0);
      f.ridge_threshold.push_back(0);
    }
  }
  BakeWriteOptions o;
  o.draco = false;
  auto glb = EncodeGlb(a, o);
  ASSERT_TRUE(glb.ok()) << glb.status().message();
  auto back = ReadBaked(View(*glb), "t.glb");
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->positions, asset_.positions);
  BakedAsset c = a;
  EXPECT_EQ(RemoveUnreferencedVertices(c), 2u);
  EXPECT_EQ(c.positions, asset_.positions);
  EXPECT_EQ(c.triangles, asset_.triangles);
}

TEST_F(BakeFormat, OptionalAttributesMayBeAbsent) {
  BakedAsset a = asset_;
  a.curvature_deriv.clear();
  a.keyframes[1].shading_offset.clear();
  a.keyframes[0].ridge_threshold.clear();
  a.keyframes[1].strokes = {};
  for (bool drc : {false, true}) {
    auto bytes = drc ? EncodeDrc(a) : EncodeGlb(a);
    ASSERT_TRUE(bytes.ok());
    auto back = ReadBaked(View(*bytes), "t");
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_TRUE(back->curvature_deriv.empty());
    EXPECT_TRUE(back->keyframes[1].shading_offset.empty());
    EXPECT_EQ(back->keyframes[0].shading_offset.size(), a.vertex_count());
    EXPECT_TRUE(back->keyframes[0].ridge_threshold.empty());
    EXPECT_TRUE(back->keyframes[1].strokes.empty());
    EXPECT_EQ(back->keyframes[1].contours.polyline_count(), 1u);
  }
}

TEST_F(BakeFormat, WriterRejectsBrokenAssets) {
  auto expect_fail = [](BakedAsset a, const char* what) {
    auto r = EncodeGlb(a);
    ASSERT_FALSE(r.ok()) << what;
    EXPECT_EQ(r.status().code(), Code::kProcessing) << what;
  };
  BakedAsset a = asset_;
  a.curvature.pop_back();
  expect_fail(a, "short curvature");
  a = asset_;
  a.normals[3] *= 2;
  expect_fail(a, "non-unit normal");
  a = asset_;
  a.gauss_smooth[1] = std::nanf("");
  expect_fail(a, "NaN");
  a = asset_;
  a.triangles[0][1] = 1u << 30;
  expect_fail(a, "index out of range");
  a = asset_;
  a.keyframes[0].strokes.offsets = {
      0, 1, static_cast<std::uint32_t>(a.keyframes[0].strokes.points.size())};
  expect_fail(a, "one-point polyline");
  a = asset_;
  a.keyframes[1].time = a.keyframes[0].time;
  expect_fail(a, "times not increasing");
  a = asset_;
  a.keyframes[0].segment_anchor.pop_back();
  expect_fail(a, "an anchor short");
  a = asset_;
  a.keyframes[0].segment_anchor[1] = 512 * 256;
  expect_fail(a, "an anchor outside the analysis size");
}

// Damaged files: every truncation and a sample of byte flips must give a clean
// Code::kInvalidInput (or, for flips inside quantized data, a valid asset) — never a crash.
TEST_F(BakeFormat, ReaderRejectsDamagedFiles) {
  BakeWriteOptions plain;
  plain.draco = false;
  const std::vector<std::vector<std::uint8_t>> files = {
      *EncodeGlb(asset_), *EncodeGlb(asset_, plain), *EncodeDrc(asset_)};
  for (const auto& f : files) {
    for (std::size_t len :
         {std::size_t(0), std::size_t(3), std::size_t(11), std::size_t(12), std::size_t(20),
          f.size() / 3, f.size() / 2, f.size() - 4, f.size() - 1}) {
      auto r = ReadBaked(View(f).substr(0, len), "cut");
      ASSERT_FALSE(r.ok()) << "truncated to " << len;
      EXPECT_EQ(r.status().code(), Code::kInvalidInput);
      EXPECT_NE(r.status().message().find("cut"), std::string::npos);
    }
    std::mt19937 rng(42);
    for (int i = 0; i < 300; ++i) {
      std::vector<std::uint8_t> g = f;
      g[rng() % g.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      auto r = ReadBaked(View(g), "flip");
      if (!r.ok()) {
        EXPECT_EQ(r.status().code(), Code::kInvalidInput);
      }
    }
  }
}

TEST_F(BakeFormat, ReaderRejectsLies) {
  BakeWriteOptions plain;
  plain.draco = false;
  auto glb = *EncodeGlb(asset_, plain);
  std::uint32_t json_len;
  std::memcpy(&json_len, glb.data() + 12, 4);
  const std::string text(View(glb).substr(20, json_len));
  auto rebuild = [&](nlohmann::json j) {
    std::string t = j.dump();
    while (t.size() % 4) t.push_back(' ');
    const std::size_t tail = glb.size() - 20 - json_len;
    std::vector<std::uint8_t> out(20 + t.size() + tail);
    std::memcpy(out.data(), glb.data(), 20);
    std::memcpy(out.data() + 20, t.data(), t.size());
    std::memcpy(out.data() + 20 + t.size(), glb.data() + 20 + json_len, tail);
    const std::uint32_t total = static_cast<std::uint32_t>(out.size());
    const std::uint32_t len = static_cast<std::uint32_t>(t.size());
    std::memcpy(out.data() + 8, &total, 4);
    std::memcpy(out.data() + 12, &len, 4);
    return out;
  };
  const nlohmann::json j0 = nlohmann::json::parse(text);
  auto expect_invalid = [&](nlohmann::json j, const std::string& needle) {
    auto r = ReadBaked(View(rebuild(j)), "lie.glb");
    ASSERT_FALSE(r.ok()) << needle;
    EXPECT_EQ(r.status().code(), Code::kInvalidInput);
    EXPECT_NE(r.status().message().find(needle), std::string::npos) << r.status().message();
  };
  ASSERT_TRUE(ReadBaked(View(rebuild(j0)), "same").ok());
  nlohmann::json j = j0;
  j["accessors"][0]["count"] = 1u << 20;
  expect_invalid(j, "beyond its bufferView");
  j = j0;
  j["bufferViews"][1]["byteLength"] = 1u << 30;
  expect_invalid(j, "outside the BIN chunk");
  j = j0;
  j["scenes"][0]["extras"]["stereotoon"]["format_version"] = 99;
  expect_invalid(j, "format version 99");
  j = j0;
  j["scenes"][0]["extras"]["stereotoon"]["keyframes"][0]["ipd"] = "wide";
  expect_invalid(j, "ipd must be a number");
  j = j0;
  j["meshes"][0]["primitives"][0]["attributes"]["_CURVATURE"] = 77;
  expect_invalid(j, "accessors[77]");
  j = j0;
  j["scenes"][0]["extras"].erase("stereotoon");
  expect_invalid(j, "not a stereotoon bake");
  // Segment anchors must index the analysis image (readers index it with them).
  const nlohmann::json& k0 = j0["scenes"][0]["extras"]["stereotoon"]["keyframes"][0];
  ASSERT_TRUE(k0.contains("segment_anchor"));
  j = j0;
  j["scenes"][0]["extras"]["stereotoon"]["keyframes"][0]["segment_anchor"][2] = 512 * 256;
  expect_invalid(j, "do not fit the analysis_size 512x256");
  j = j0;
  j["scenes"][0]["extras"]["stereotoon"]["keyframes"][0]["segment_pixels"][0] = 0;
  expect_invalid(j, "do not fit the analysis_size");
  j = j0;
  j["scenes"][0]["extras"]["stereotoon"]["keyframes"][0]["segment_anchor"].erase(0);
  expect_invalid(j, "one per segment_ratio");
  j = j0;
  j["scenes"][0]["extras"]["stereotoon"]["keyframes"][0].erase("segment_pixels");
  expect_invalid(j, "without the other");
}

// Per-file curvature bits (write_baked.h): the fewest bits whose half step is at most
// rel × the median magnitude; an outlier raises them, clamped to [min_bits, max_bits].
TEST_F(BakeFormat, CurvatureBitsFollowTheMedian) {
  BakedAsset a = asset_;
  for (auto& k : a.curvature) k = Eigen::Vector2f(1.0f, 0.5f);
  a.curvature[0] = Eigen::Vector2f(1.0f, 0.5f);
  a.curvature[1] = Eigen::Vector2f(1000.0f, 0.5f);
  BakeWriteOptions o;
  // range 999.5 (k1: 1..1000), median |k1| = 1: 2^b - 1 >= 999.5 / (2 · 0.0025) -> b = 18.
  EXPECT_EQ(AttributeBits(a, kAttrCurvature, o), 18);
  o.max_bits = 16;
  EXPECT_EQ(AttributeBits(a, kAttrCurvature, o), 16);
  o.lossless = true;
  EXPECT_EQ(AttributeBits(a, kAttrCurvature, o), 0);
  // The bits are recorded in the root record.
  auto glb = EncodeGlb(a);
  ASSERT_TRUE(glb.ok());
  std::uint32_t json_len;
  std::memcpy(&json_len, glb->data() + 12, 4);
  const auto j = nlohmann::json::parse(View(*glb).substr(20, json_len));
  const auto& q = j["scenes"][0]["extras"]["stereotoon"]["quantization_bits"];
  EXPECT_EQ(q["_CURVATURE"], 18);
  EXPECT_EQ(q["POSITION"], 14);
}

// The Draco primitive's accessor counts and POSITION min/max come from the encoder (no decode
// of our own output): they must equal what a decoder returns, bit for bit, also where Draco
// splits non-manifold vertices into several points (kuka) and at every quantization.
TEST(BakeSharedMeshes, DracoAccessorsDescribeTheDecodedData) {
  for (const char* name : {"spot.obj", "kuka-kr16-robot.obj"}) {
    ST_REQUIRE_SHARED_MESH(name);
    Result<LoadedMesh> loaded = LoadMesh(test::SharedMeshPath(name));
    ASSERT_TRUE(loaded.ok());
    BakedAsset a = BakedAssetFromMesh(loaded->mesh, ComputeCurvature(loaded->mesh));
    for (int bits : {14, 7, 0}) {
      SCOPED_TRACE(std::string(name) + " position bits " + std::to_string(bits));
      BakeWriteOptions o;
      if (bits == 0) o.lossless = true;
      else o.position_bits = bits;
      auto glb = EncodeGlb(a, o);
      ASSERT_TRUE(glb.ok());
      auto back = ReadBaked(View(*glb), name);
      ASSERT_TRUE(back.ok()) << back.status().message();
      std::uint32_t json_len;
      std::memcpy(&json_len, glb->data() + 12, 4);
      const auto j = nlohmann::json::parse(View(*glb).substr(20, json_len));
      const auto& prim = j["meshes"][0]["primitives"][0];
      const auto& pos = j["accessors"][prim["attributes"]["POSITION"].get<int>()];
      EXPECT_EQ(pos["count"].get<std::size_t>(), back->vertex_count());
      EXPECT_EQ(j["accessors"][prim["indices"].get<int>()]["count"].get<std::size_t>(),
                3 * back->triangles.size());
      for (int c = 0; c < 3; ++c) {
        float lo = back->positions[0][c], hi = lo;
        for (const auto& p : back->positions) lo = std::min(lo, p[c]), hi = std::max(hi, p[c]);
        EXPECT_EQ(pos["min"][c].get<double>(), static_cast<double>(lo)) << "component " << c;
        EXPECT_EQ(pos["max"][c].get<double>(), static_cast<double>(hi)) << "component " << c;
      }
    }
  }
}

// The documented precision of the adaptive curvature bits (docs/format.md "Precision"): on
// shared meshes every decoded k1, k2 is within curvature_rel_error × median |k1| of the
// stored value, and every attribute within its one-step bound.
TEST(BakeSharedMeshes, CurvatureWithinDocumentedRelativeError) {
  for (const char* name : {"spot.obj", "fandisk.obj", "kuka-kr16-robot.obj"}) {
    ST_REQUIRE_SHARED_MESH(name);
    const auto path = test::SharedMeshPath(name);
    Result<LoadedMesh> loaded = LoadMesh(path);
    ASSERT_TRUE(loaded.ok());
    BakedAsset a = BakedAssetFromMesh(loaded->mesh, ComputeCurvature(loaded->mesh));
    RemoveUnreferencedVertices(a);
    BakeWriteOptions o;
    auto glb = EncodeGlb(a, o);
    ASSERT_TRUE(glb.ok());
    auto back = ReadBaked(View(*glb), name);
    ASSERT_TRUE(back.ok()) << back.status().message();
    SCOPED_TRACE(name);
    ExpectWithinTolerance(a, *back, o);
    std::vector<float> mag;
    for (const auto& k : a.curvature) mag.push_back(std::max(std::abs(k[0]), std::abs(k[1])));
    std::nth_element(mag.begin(), mag.begin() + mag.size() / 2, mag.end());
    // Where the bits hit max_bits (kuka: |k| spans 5 decades) the bound is half a step.
    const int bits = AttributeBits(a, kAttrCurvature, o);
    const double half_step = test::ComponentRange(a.curvature[0].data(), a.vertex_count(), 2) /
                             (2.0 * (std::ldexp(1.0, bits) - 1.0));
    // Plus float32 rounding in Draco's dequantization (min + q·step): ulps of the largest |k|.
    float kmax = 0;
    for (const auto& k : a.curvature) kmax = std::max({kmax, std::abs(k[0]), std::abs(k[1])});
    const double bound = std::max(o.curvature_rel_error * mag[mag.size() / 2], half_step) +
                         std::ldexp(double(kmax), -22);
    const double tol = test::Tolerance(
        a, kAttrPosition, test::ComponentRange(a.positions[0].data(), a.vertex_count(), 3), o);
    const std::vector<int> match = test::MatchVertices(a, *back, 2 * tol);
    double worst = 0;
    for (std::size_t v = 0; v < match.size(); ++v)
      for (int j = 0; j < 2; ++j)
        worst = std::max(worst, double(std::abs(back->curvature[v][j] - a.curvature[match[v]][j])));
    EXPECT_LE(worst, bound) << "median-relative bound " << bound << ", " << bits << " bits";
  }
}

}  // namespace
}  // namespace st
