// Issue 22 end to end: glTF animations/skins/morphs read into lib/anim, scenes posed, each
// posed keyframe analysed like the same pose written out as a static mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../gltf/gltf_test_util.h"
#include "gltf/gltf_scene_mesh.h"
#include "gltf/pose_baked_file.h"
#include "gltf/pose_gltf_scene.h"
#include "image/gif_io.h"
#include "image/png_io.h"
#include "anim/pose_nodes.h"
#include "anim/pose_vertices.h"
#include "lines/apparent_ridges.h"
#include "lines/view_dependent_curvature.h"
#include "pipeline/bake_analysis.h"
#include "render/frame_state.h"
#include "render/verify_poses.h"
#include "gltf/read_gltf.h"
#include "mesh/read_mesh.h"
#include "pipeline/analyze_mesh.h"
#include "pipeline/analyze_poses.h"
#include "skinned_spot.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;
using test::WriteSkinnedSpot;

// Spot's views: one camera for every keyframe, looking at the head from the side.
void WriteViews(const fs::path& p, const std::string& keyframes) {
  std::ofstream(p) << R"({"ipd": 0.06, "convergence": 3.0,
    "camera": {"eye": [3.0, 0.4, 0.6], "target": [0, 0.2, 0.1]}, "keyframes": )"
                   << keyframes << "}";
}

TEST(AnimGltf, SkinnedSpotPosesAsTheClosedForm) {
  const fs::path dir = test::MakeTempDir("anim_pose");
  const std::vector<Eigen::Vector3d> rest = WriteSkinnedSpot(dir / "spot.glb");
  ASSERT_FALSE(rest.empty());
  Result<GltfAsset> a = ReadGltfFile(dir / "spot.glb");
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->animations.size(), 1u);
  EXPECT_EQ(a->animations[0].name, "Nod");
  ASSERT_EQ(a->skins.size(), 1u);
  EXPECT_EQ(a->skins[0].joints, (std::vector<int>{1, 2}));
  EXPECT_EQ(a->meshes[0][0].influences.per_vertex, 4);
  EXPECT_TRUE(a->notes.empty());
  for (double t : {0.0, 0.25, 0.5, 0.8, 1.0}) {
    Result<SceneMesh> s = BuildPosedSceneMesh(*a, 0, t);
    ASSERT_TRUE(s.ok()) << s.status().message();
    ASSERT_EQ(s->mesh.vertex_count(), rest.size());
    double worst = 0, moved = 0;
    const Eigen::Affine3d head = test::HeadRotation(t);
    for (std::size_t v = 0; v < rest.size(); ++v) {
      const double h = test::HeadWeight(rest[v]);
      const Eigen::Vector3d want = (1 - h) * rest[v] + h * (head * rest[v]);
      worst = std::max(worst, (s->mesh.positions[v] - want).norm());
      moved = std::max(moved, (s->mesh.positions[v] - rest[v]).norm());
    }
    EXPECT_LT(worst, 2e-6) << "t=" << t;
    if (test::NodAngle(t) > 1) {
      EXPECT_GT(moved, 0.05) << "t=" << t;
    }
  }
}

TEST(AnimGltf, WeightsNotSummingToOneAreNormalisedAndNoted) {
  const fs::path dir = test::MakeTempDir("anim_weights");
  test::SkinnedSpotOptions o;
  o.weight_scale = 0.9;
  const std::vector<Eigen::Vector3d> rest = WriteSkinnedSpot(dir / "spot.glb", o);
  ASSERT_FALSE(rest.empty());
  Result<GltfAsset> a = ReadGltfFile(dir / "spot.glb");
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->notes.size(), 1u);
  EXPECT_NE(a->notes[0].find("normalised"), std::string::npos) << a->notes[0];
  EXPECT_NE(a->notes[0].find(std::to_string(rest.size()) + " vertices"), std::string::npos)
      << a->notes[0];
  // Normalised: the pose is the one of the weights that sum to 1.
  Result<SceneMesh> s = BuildPosedSceneMesh(*a, 0, 0.5);
  ASSERT_TRUE(s.ok());
  const Eigen::Affine3d head = test::HeadRotation(0.5);
  for (std::size_t v = 0; v < rest.size(); v += 97) {
    const double h = test::HeadWeight(rest[v]);
    EXPECT_LT((s->mesh.positions[v] - ((1 - h) * rest[v] + h * (head * rest[v]))).norm(), 2e-6);
  }
}

TEST(AnimGltf, JointCycleIsRefusedNamingTheNode) {
  const fs::path dir = test::MakeTempDir("anim_cycle");
  test::SkinnedSpotOptions o;
  o.cycle = true;
  ASSERT_FALSE(WriteSkinnedSpot(dir / "spot.glb", o).empty());
  Result<GltfAsset> a = ReadGltfFile(dir / "spot.glb");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), Code::kInvalidInput);
  EXPECT_NE(a.status().message().find("cycle"), std::string::npos) << a.status().message();
  EXPECT_NE(a.status().message().find("node 1"), std::string::npos) << a.status().message();
  const test::CliResult r = test::RunCli({"inspect", (dir / "spot.glb").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("cycle"), std::string::npos) << r.err;
}

// Reads accessor `i` of a .gltf's JSON + .bin as floats (tightly packed FLOAT only): an
// independent decoder for the reference values below.
std::vector<float> RawFloats(const nlohmann::json& j, const std::string& bin, int i) {
  const auto& acc = j["accessors"][i];
  const auto& view = j["bufferViews"][acc["bufferView"].get<int>()];
  const std::size_t comps = std::map<std::string, int>{{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}}.at(acc["type"]);
  const std::size_t off = view.value("byteOffset", 0) + acc.value("byteOffset", 0);
  std::vector<float> v(acc["count"].get<std::size_t>() * comps);
  std::memcpy(v.data(), bin.data() + off, v.size() * 4);
  return v;
}

TEST(AnimGltf, AnimatedMorphCubeMatchesItsTargetsAtEveryKey) {
  const fs::path path = test::AssimpModel("glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf");
  if (path.empty()) GTEST_SKIP() << "assimp-testmodels not installed";
  Result<GltfAsset> a = ReadGltfFile(path);
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->animations.size(), 1u);
  const nlohmann::json j = nlohmann::json::parse(test::ReadAll(path));
  const std::string bin = test::ReadAll(path.parent_path() / j["buffers"][0]["uri"].get<std::string>());
  const auto& prim = j["meshes"][0]["primitives"][0];
  const std::vector<float> p0 = RawFloats(j, bin, prim["attributes"]["POSITION"]);
  const std::vector<float> d0 = RawFloats(j, bin, prim["targets"][0]["POSITION"]);
  const std::vector<float> d1 = RawFloats(j, bin, prim["targets"][1]["POSITION"]);
  const auto& smp = j["animations"][0]["samplers"][0];
  const std::vector<float> times = RawFloats(j, bin, smp["input"]);
  const std::vector<float> w = RawFloats(j, bin, smp["output"]);
  const Eigen::Matrix4d world = a->instances[0].world;
  double worst = 0, moved = 0;
  for (std::size_t k = 0; k < times.size(); k += 9) {
    Result<SceneMesh> s = BuildPosedSceneMesh(*a, 0, times[k]);
    ASSERT_TRUE(s.ok());
    for (std::size_t v = 0; v < p0.size() / 3; ++v) {
      Eigen::Vector4d q(0, 0, 0, 1);
      for (int c = 0; c < 3; ++c)
        q[c] = double(p0[3 * v + c]) + w[2 * k] * d0[3 * v + c] + w[2 * k + 1] * d1[3 * v + c];
      worst = std::max(worst, (s->mesh.positions[v] - (world * q).head<3>()).norm());
      moved = std::max(moved, (s->mesh.positions[v] - (world * Eigen::Vector4d(p0[3 * v], p0[3 * v + 1], p0[3 * v + 2], 1)).head<3>()).norm());
    }
  }
  EXPECT_LT(worst, 1e-4);  // positions are 100× scaled: float rounding of ~1e-5 relative
  EXPECT_GT(moved, 1.0);
}

// The rest asset read back from an enriched glTF is the scene mesh the analysis used: positions
// and normals placed by their node (AnimatedMorphCube's node rotates and scales ×100), not
// the primitive's local POSITION/NORMAL (which the reader once copied over them).
TEST(AnimGltf, EnrichedRestAssetIsTheSceneMesh) {
  const fs::path path = test::AssimpModel("glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf");
  if (path.empty()) GTEST_SKIP() << "assimp-testmodels not installed";
  const fs::path dir = test::MakeTempDir("anim_rest_scene");
  std::ofstream(dir / "v.json") << R"({"camera": {"eye": [3, 2, 2.5], "target": [0, 0, 0]},
    "keyframes": [{"time": 0}, {"time": 1, "animation": 0}]})";
  const test::CliResult r = test::RunCli({"bake", path.string(), "--views", (dir / "v.json").string(),
                                          "-o", (dir / "cube.glb").string(), "--size", "96x96",
                                          "--objective", "ratio"});
  ASSERT_EQ(r.code, 0) << r.err;
  Result<AnimatedBake> bake = ReadAnimatedBake(dir / "cube.glb");
  ASSERT_TRUE(bake.ok()) << bake.status().message();
  Result<GltfAsset> g = ReadGltfFile(path);
  ASSERT_TRUE(g.ok());
  Result<SceneMesh> s = BuildSceneMesh(*g);
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(bake->asset.positions.size(), s->mesh.vertex_count());
  double dp = 0, dn = 0, size = 0;
  for (std::size_t v = 0; v < s->mesh.vertex_count(); ++v) {
    dp = std::max(dp, (bake->asset.positions[v].cast<double>() - s->mesh.positions[v]).norm());
    dn = std::max(dn, (bake->asset.normals[v].cast<double>() - s->mesh.normals[v]).norm());
    size = std::max(size, s->mesh.positions[v].norm());
  }
  EXPECT_GT(size, 0.5);  // placed: the local cube is ±0.01
  EXPECT_LT(dp, 1e-5 * size);
  EXPECT_LT(dn, 1e-5);
  fs::remove_all(dir);
}

TEST(AnimGltf, SimpleSkinBendsOnlyWhereWeighted) {
  const fs::path path = test::AssimpModel("simple_skin/simple_skin.gltf");
  if (path.empty()) GTEST_SKIP() << "assimp-testmodels not installed";
  Result<GltfAsset> a = ReadGltfFile(path);
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->skins.size(), 1u);
  ASSERT_EQ(a->animations.size(), 1u);
  const GltfPrimitive& p = a->meshes[0][0];
  ASSERT_EQ(p.influences.per_vertex, 4);
  // The rest scene is the mesh as authored; the skinned pose places it through the joints.
  Result<SceneMesh> start = BuildPosedSceneMesh(*a, 0, 0.0);
  ASSERT_TRUE(start.ok());
  double moved = 0;
  for (double t : {1.0, 2.0, 3.0, 5.5}) {  // the clip's keys run 0 .. 5.5 s
    Result<SceneMesh> s = BuildPosedSceneMesh(*a, 0, t);
    ASSERT_TRUE(s.ok());
    for (std::size_t v = 0; v < p.vertex_count; ++v) {
      // Vertices bound only to joint 0 (never animated) stay where they are at t = 0.
      float w0 = 0;
      for (int i = 0; i < 4; ++i)
        if (p.influences.joints[4 * v + i] == 0) w0 += p.influences.weights[4 * v + i];
      const double d = (s->mesh.positions[v] - start->mesh.positions[v]).norm();
      if (w0 > 0.9999f) {
        EXPECT_LT(d, 1e-6) << "vertex " << v << " t=" << t;
      }
      moved = std::max(moved, d);
    }
  }
  EXPECT_GT(moved, 0.1);  // the animated joint bends the others

  // Rest pose vs bind pose (docs/animation.md "Rest pose and bind pose"): a keyframe without
  // animation is the mesh as authored (POSITION as stored), not the skin applied at the nodes'
  // own transforms; for simple_skin the two differ.
  Result<SceneMesh> rest = BuildSceneMesh(*a);
  ASSERT_TRUE(rest.ok());
  const std::vector<float>& raw = p.attributes.at("POSITION").values;
  double authored = 0, bind = 0;
  const anim::NodePose at_rest = anim::PoseNodes(a->nodes, a->parents, nullptr, 0.0);
  const std::vector<Eigen::Matrix4d> joints = anim::JointMatrices(a->skins[0], at_rest);
  std::vector<Eigen::Vector3f> rp(p.vertex_count);
  for (std::size_t v = 0; v < p.vertex_count; ++v) rp[v] = {raw[3 * v], raw[3 * v + 1], raw[3 * v + 2]};
  const anim::PosedVertices bound = anim::PoseVertices(rp, {}, p.morph, {}, &p.influences, &joints,
                                                       Eigen::Matrix4d::Identity());
  for (std::size_t v = 0; v < p.vertex_count; ++v) {
    authored = std::max(authored, (rest->mesh.positions[v] - rp[v].cast<double>()).norm());
    bind = std::max(bind, (bound.positions[v] - rp[v]).cast<double>().norm());
  }
  std::printf("simple_skin: rest scene vs POSITION %.3g; bind pose (skin at the nodes' own TRS) vs POSITION %.3g\n",
              authored, bind);
  EXPECT_EQ(authored, 0.0);
  EXPECT_GT(bind, 0.1);
}

// The analysis options of these tests: small, ratio objective, no matcher (speed).
AnalysisOptions SmallOptions() {
  AnalysisOptions o;
  o.width = o.height = 128;
  o.objective.objective = LightObjective::kRatio;
  o.matcher = false;
  return o;
}

TEST(AnimGltf, PosedKeyframeEqualsTheSamePoseAsAStaticMesh) {
  const fs::path dir = test::MakeTempDir("anim_static");
  ASSERT_FALSE(WriteSkinnedSpot(dir / "spot.glb", {.normals = true}).empty());
  WriteViews(dir / "anim.json", R"([{"time": 0.0}, {"time": 0.4, "animation": "Nod"}])");
  WriteViews(dir / "static.json", R"([{"time": 0.4}])");
  // The pose at 0.4 s as a plain glTF: same vertices, normals and triangles, no skin.
  Result<GltfAsset> g = ReadGltfFile(dir / "spot.glb");
  ASSERT_TRUE(g.ok());
  Result<SceneMesh> posed = BuildPosedSceneMesh(*g, 0, 0.4);
  ASSERT_TRUE(posed.ok());
  {
    test::GlbBuilder b;
    std::vector<float> pos, nrm;
    std::vector<std::uint32_t> idx;
    for (const auto& p : posed->mesh.positions)
      for (int c = 0; c < 3; ++c) pos.push_back(static_cast<float>(p[c]));
    for (const auto& n : posed->mesh.normals)
      for (int c = 0; c < 3; ++c) nrm.push_back(static_cast<float>(n[c]));
    for (const Tri& t : posed->mesh.triangles) idx.insert(idx.end(), t.begin(), t.end());
    const int pa = b.Floats(pos, "VEC3", true), na = b.Floats(nrm, "VEC3"), ia = b.Indices(idx);
    nlohmann::ordered_json prim = {{"attributes", {{"POSITION", pa}, {"NORMAL", na}}}, {"indices", ia}};
    nlohmann::ordered_json mesh = {{"primitives", nlohmann::ordered_json::array({prim})}};
    b.j["meshes"] = nlohmann::ordered_json::array({mesh});
    b.j["nodes"] = nlohmann::ordered_json::array({nlohmann::ordered_json::object({{"mesh", 0}})});
    b.j["scenes"] = nlohmann::ordered_json::array(
        {nlohmann::ordered_json::object({{"nodes", nlohmann::ordered_json::array({0})}})});
    b.Write(dir / "static.glb");
  }
  const AnalysisOptions o = SmallOptions();
  Result<MeshAnalysis> anim = AnalyzeMesh(dir / "spot.glb", dir / "anim.json", o);
  ASSERT_TRUE(anim.ok()) << anim.status().message();
  Result<MeshAnalysis> stat = AnalyzeMesh(dir / "static.glb", dir / "static.json", o);
  ASSERT_TRUE(stat.ok()) << stat.status().message();
  ASSERT_EQ(anim->keyframes.size(), 2u);
  const KeyframeAnalysis& ka = anim->keyframes[1];
  const KeyframeAnalysis& ks = stat->keyframes[0];
  EXPECT_EQ(anim->keyframes[0].animation, -1);
  EXPECT_EQ(ka.animation, 0);
  ASSERT_TRUE(ka.posed_mesh);
  ASSERT_EQ(ka.posed_mesh->vertex_count(), stat->mesh.vertex_count());
  double dp = 0;
  for (std::size_t v = 0; v < stat->mesh.vertex_count(); ++v)
    dp = std::max(dp, (ka.posed_mesh->positions[v] - stat->mesh.positions[v]).norm());
  EXPECT_EQ(dp, 0.0);
  EXPECT_EQ(ka.segments.count(), ks.segments.count());
  EXPECT_LT((ka.light.light - ks.light.light).norm(), 1e-6 * ks.light.light.norm());
  ASSERT_EQ(ka.offsets.offset.size(), ks.offsets.offset.size());
  double doff = 0, span = 0;
  for (std::size_t v = 0; v < ks.offsets.offset.size(); ++v) {
    doff = std::max(doff, std::abs(ka.offsets.offset[v] - ks.offsets.offset[v]));
    span = std::max(span, std::abs(ks.offsets.offset[v]));
  }
  EXPECT_GT(span, 0.0);
  EXPECT_LT(doff, 1e-5);
  ASSERT_EQ(ka.ridge_threshold.vertex_threshold.size(), ks.ridge_threshold.vertex_threshold.size());
  double dthr = 0;
  for (std::size_t v = 0; v < ks.ridge_threshold.vertex_threshold.size(); ++v)
    dthr = std::max(dthr, std::abs(ka.ridge_threshold.vertex_threshold[v] -
                                   ks.ridge_threshold.vertex_threshold[v]));
  EXPECT_LT(dthr, 1e-5);
  EXPECT_EQ(ka.ridges.segments.size(), ks.ridges.segments.size());
  EXPECT_EQ(ka.contours.contours.size(), ks.contours.contours.size());
  // Stored per rest vertex: the baked keyframe carries the pose's offsets, vertex by vertex.
  const BakedAsset baked = BakedAssetFromAnalysis(*anim, o);
  ASSERT_EQ(baked.keyframes[1].shading_offset.size(), ks.offsets.offset.size());
  EXPECT_EQ(baked.keyframes[1].animation, 0);
  EXPECT_EQ(baked.keyframes[0].animation, -1);
  for (std::size_t v = 0; v < ks.offsets.offset.size(); v += 7)
    EXPECT_NEAR(baked.keyframes[1].shading_offset[v], ks.offsets.offset[v], 1e-5) << v;
  // The rest keyframe is not the pose: its offsets differ.
  double drest = 0;
  for (std::size_t v = 0; v < ks.offsets.offset.size(); ++v)
    drest = std::max(drest, std::abs(anim->keyframes[0].offsets.offset[v] - ks.offsets.offset[v]));
  EXPECT_GT(drest, 1e-3);
}

TEST(AnimGltf, BadKeyframesExitTwoOrWarn) {
  const fs::path dir = test::MakeTempDir("anim_bad");
  ASSERT_FALSE(WriteSkinnedSpot(dir / "spot.glb").empty());
  WriteViews(dir / "missing.json", R"([{"time": 0.0, "animation": "Walk"}])");
  test::CliResult r = test::RunCli({"bake", (dir / "spot.glb").string(), "--views",
                                    (dir / "missing.json").string(), "-o",
                                    (dir / "out.glb").string(), "--size", "64x64"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("keyframes[0].animation"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'Walk'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'Nod'"), std::string::npos) << r.err;  // the list of what there is
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
  WriteViews(dir / "index.json", R"([{"time": 0.0, "animation": 3}])");
  r = test::RunCli({"bake", (dir / "spot.glb").string(), "--views", (dir / "index.json").string(),
                    "-o", (dir / "out.glb").string(), "--size", "64x64"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("animation 3 does not exist"), std::string::npos) << r.err;
  // An OBJ has no animations.
  test::WriteObj(*ReadMesh(test::SharedMeshPath("spot.obj")), dir / "spot.obj");
  WriteViews(dir / "nod.json", R"([{"time": 0.0, "animation": "Nod"}])");
  r = test::RunCli({"bake", (dir / "spot.obj").string(), "--views", (dir / "nod.json").string(),
                    "-o", (dir / "out.glb").string(), "--size", "64x64"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("has no animations"), std::string::npos) << r.err;
  // A time outside the clip: clamped, warned.
  MeshAnalysis a;
  Result<GltfAsset> g = ReadGltfFile(dir / "spot.glb");
  ASSERT_TRUE(g.ok());
  a.gltf = std::make_shared<const GltfAsset>(std::move(*g));
  a.gltf_ranges.push_back({});
  Keyframe k;
  k.time = 2.5;
  k.animation = AnimationRef{"Nod", -1};
  a.views.keyframes = {k};
  Result<std::vector<KeyframePose>> poses = ResolveKeyframePoses(&a, "v.json");
  ASSERT_TRUE(poses.ok()) << poses.status().message();
  EXPECT_EQ((*poses)[0].animation, 0);
  EXPECT_EQ((*poses)[0].time, 1.0);
  ASSERT_EQ(a.views.warnings.size(), 1u);
  EXPECT_NE(a.views.warnings[0].find("keyframes[0].time 2.5 is outside animation 0 'Nod' [0, 1]"),
            std::string::npos)
      << a.views.warnings[0];
}

// Share of pixels whose colour differs.
double DiffShare(const Image8& a, const Image8& b) {
  std::size_t n = 0;
  const std::size_t px = static_cast<std::size_t>(a.width) * a.height;
  for (std::size_t i = 0; i < px; ++i)
    for (int c = 0; c < a.channels; ++c)
      if (a.pixels[i * a.channels + c] != b.pixels[i * b.channels + c]) {
        ++n;
        break;
      }
  return double(n) / double(px);
}

TEST(AnimGltf, BakedAnimationRendersContinuouslyAndVerifiesPerPose) {
  const fs::path dir = test::MakeTempDir("anim_render");
  ASSERT_FALSE(WriteSkinnedSpot(dir / "spot.glb", {.normals = true}).empty());
  WriteViews(dir / "v.json", R"([{"time": 0.0, "animation": "Nod"}, {"time": 0.5, "animation": "Nod"},
                                 {"time": 1.0, "animation": 0}])");
  const fs::path out = dir / "out.glb";
  test::CliResult r = test::RunCli({"bake", (dir / "spot.glb").string(), "--views",
                                    (dir / "v.json").string(), "-o", out.string(), "--size",
                                    "128x128", "--objective", "ratio", "--no-draco"});
  ASSERT_EQ(r.code, 0) << r.err;
  Result<AnimatedBake> bake = ReadAnimatedBake(out);
  ASSERT_TRUE(bake.ok()) << bake.status().message();
  ASSERT_TRUE(bake->animated());
  ASSERT_EQ(bake->asset.keyframes.size(), 3u);
  for (const BakedKeyframe& k : bake->asset.keyframes) EXPECT_EQ(k.animation, 0);
  // The file's pose at 0.5 s is the closed form (uncompressed: exact rest positions).
  Result<BakedAsset> posed = PoseBake(*bake, 0, 0.5);
  ASSERT_TRUE(posed.ok());
  double moved = 0;
  for (std::size_t v = 0; v < posed->positions.size(); ++v)
    moved = std::max(moved, double((posed->positions[v] - bake->asset.positions[v]).norm()));
  EXPECT_GT(moved, 0.05);

  auto render = [&](double t, const std::string& pose = "gpu") {
    std::string name = "t";  // appended piecewise: GCC 12 -Wrestrict misfires on "t" + string
    name += std::to_string(t);
    name += pose;
    name += ".png";
    const fs::path png = dir / name;
    const test::CliResult rr = test::RunCli({"render", out.string(), "-o", png.string(), "--time",
                                             std::to_string(t), "--size", "160x160", "--mode",
                                             "left", "--pose", pose});
    EXPECT_EQ(rr.code, 0) << rr.err;
    Result<Image8> img = ReadPng(png);
    return img.ok() ? *img : Image8{};
  };
  const Image8 a = render(0.25), b = render(0.26), c = render(0.40), rest = render(0.0);
  ASSERT_GT(a.width, 0);
  const double small = DiffShare(a, b), large = DiffShare(a, c);
  EXPECT_LT(small, 0.01);
  EXPECT_GT(large, 3 * small);
  EXPECT_GT(DiffShare(rest, render(0.5)), 0.01);  // the head nodded
  // `render` poses on the GPU by default; the CPU reference pose draws the same image
  // (tests/anim/test_gpu_pose.cpp compares them pixel by pixel on three assets).
  EXPECT_LT(DiffShare(a, render(0.25, "cpu")), 0.001);

  // --frames N -o X.gif: an animated GIF of N frames.
  r = test::RunCli({"render", out.string(), "--frames", "5", "-o", (dir / "a.gif").string(),
                    "--size", "96x96", "--mode", "left"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string gif = test::ReadAll(dir / "a.gif");
  Result<std::vector<Image8>> frames =
      DecodeGifFrames(std::vector<std::uint8_t>(gif.begin(), gif.end()), "a.gif");
  ASSERT_TRUE(frames.ok()) << frames.status().message();
  ASSERT_EQ(frames->size(), 5u);
  EXPECT_GT(DiffShare((*frames)[0], (*frames)[2]), 0.005);
  r = test::RunCli({"render", out.string(), "-o", (dir / "b.gif").string()});
  EXPECT_EQ(r.code, 1) << r.err;  // a GIF needs --frames

  // verify: each keyframe on its pose. The ratios re-measured there match the bake's; on the
  // rest geometry they would not (the head moved).
  VerifyOptions vo;
  vo.width = vo.height = 128;
  Result<Verification> v = VerifyBakedPoses(
      bake->asset, [&](std::size_t k) {
        return PoseBake(*bake, bake->asset.keyframes[k].animation, bake->asset.keyframes[k].time);
      }, vo);
  ASSERT_TRUE(v.ok()) << v.status().message();
  ASSERT_EQ(v->keyframes.size(), 3u);
  for (const KeyframeVerification& kv : v->keyframes) EXPECT_TRUE(kv.ratios_compared);
  EXPECT_LE(v->keyframes[1].max_ratio_difference, vo.ratio_tolerance);
  Result<Verification> unposed = VerifyBaked(bake->asset, vo);
  ASSERT_TRUE(unposed.ok());
  const KeyframeVerification& u = unposed->keyframes[1];
  EXPECT_TRUE(!u.ratios_compared || u.max_ratio_difference > v->keyframes[1].max_ratio_difference ||
              u.segments != v->keyframes[1].segments)
      << u.ratios_compared << " " << u.max_ratio_difference << " " << u.segments << " vs "
      << v->keyframes[1].segments;
  r = test::RunCli({"verify", out.string(), "--size", "128x128"});
  EXPECT_NE(r.out.find("keyframe 2"), std::string::npos) << r.out << r.err;
  // Golden images of the posed keyframes are named as a static bake's: out_k<K>.png.
  r = test::RunCli({"verify", out.string(), "--size", "64x64", "--golden", (dir / "g").string(),
                    "--update-golden"});
  EXPECT_EQ(r.code, 0) << r.err;
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(fs::exists(dir / "g" / ("out_k" + std::to_string(k) + ".png"))) << k;
  EXPECT_FALSE(fs::exists(dir / "g" / "out_k0_posed_k0.png"));
  r = test::RunCli({"verify", out.string(), "--size", "64x64", "--golden", (dir / "g").string()});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
}

// Share of the length of `a`'s segments (sampled at 5 points each) within `tol` of a segment
// of `b` (brute force over b).
double MatchedShare(const std::vector<RidgeSegment>& a, const std::vector<RidgeSegment>& b,
                    double tol) {
  if (a.empty()) return 1.0;
  double hit = 0, all = 0;
  for (const RidgeSegment& s : a) {
    const double len = (s.p1 - s.p0).norm();
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector3d p = s.p0 + (s.p1 - s.p0) * ((i + 0.5) / 5);
      bool near = false;
      for (const RidgeSegment& r : b) {
        const Eigen::Vector3d d = r.p1 - r.p0;
        const double u = d.squaredNorm() > 0 ? std::clamp((p - r.p0).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
        if ((r.p0 + u * d - p).squaredNorm() <= tol * tol) {
          near = true;
          break;
        }
      }
      all += len / 5;
      if (near) hit += len / 5;
    }
  }
  return hit / all;
}

// Issue 22 measurement: runtime ridges between keyframes from rest-pose curvature (what the
// bake stores) against ridges from the posed mesh's own curvature, at a pose of the nodding
// Spot. Two ways of carrying rest curvature to the pose: principal directions skinned with
// the vertex (what a skinning runtime can do), and as stored (rest world frame). Precision /
// recall by segment length within one mean edge; also on the neck (triangles in the skin's
// blend band, where linear-blend skinning bends the surface) and on the rigid head.
struct RidgeAgreement {
  std::size_t posed = 0, skinned = 0, stored = 0;
  double sk_p = 0, sk_r = 0, st_p = 0, st_r = 0;  // whole mesh
  double neck_p = 0, neck_r = 0, head_p = 0, head_r = 0;  // d1 skinned
};

RidgeAgreement MeasureRidgeAgreement(const fs::path& glb, double t) {
  RidgeAgreement out;
  Result<LoadedInput> in = LoadInput(glb);
  EXPECT_TRUE(in.ok()) << in.status().message();
  if (!in.ok()) return out;
  const GltfAsset& g = *in->gltf;
  const Mesh& rest = in->loaded.mesh;
  const CurvatureField rc = ComputeCurvature(rest);
  RidgeOptions ro;
  ro.feature_size = DefaultFeatureSize(rest, rc);
  const Eigen::Vector3d eye(3.0, 0.4, 0.6);
  double edge = 0;
  for (const Tri& tr : rest.triangles) edge += (rest.positions[tr[0]] - rest.positions[tr[1]]).norm();
  edge /= rest.triangle_count();
  const GltfPrimitive& p = g.meshes[0][0];
  auto vec3f = [](const std::vector<Eigen::Vector3d>& v) {
    std::vector<Eigen::Vector3f> o;
    for (const auto& x : v) o.push_back(x.cast<float>());
    return o;
  };
  const anim::NodePose pose = anim::PoseNodes(g.nodes, g.parents, &g.animations[0], t);
  const std::vector<Eigen::Matrix4d> joints = anim::JointMatrices(g.skins[0], pose);
  // Rest mesh vertices are the primitive's (one primitive, identity node, no weld here).
  EXPECT_EQ(rest.vertex_count(), p.vertex_count);
  std::vector<Eigen::Vector3d> tip(rest.vertex_count());
  for (std::size_t v = 0; v < tip.size(); ++v) tip[v] = rest.positions[v] + rc.d1[v];
  const anim::PosedVertices a = anim::PoseVertices(vec3f(rest.positions), vec3f(rc.normal), p.morph,
                                                   {}, &p.influences, &joints, Eigen::Matrix4d::Identity());
  const anim::PosedVertices b = anim::PoseVertices(vec3f(tip), {}, p.morph, {}, &p.influences,
                                                   &joints, Eigen::Matrix4d::Identity());
  Mesh posed = rest;
  for (std::size_t v = 0; v < posed.vertex_count(); ++v) posed.positions[v] = a.positions[v].cast<double>();
  const CurvatureField pc = ComputeCurvature(posed);
  CurvatureField skinned = rc, stored = rc;
  for (std::size_t v = 0; v < posed.vertex_count(); ++v) {
    const Eigen::Vector3d n = pc.normal[v];
    Eigen::Vector3d d = (b.positions[v] - a.positions[v]).cast<double>();
    d = (d - d.dot(n) * n).normalized();
    skinned.normal[v] = stored.normal[v] = n;
    skinned.d1[v] = d;
    skinned.d2[v] = n.cross(d);
    Eigen::Vector3d ds = rc.d1[v] - rc.d1[v].dot(n) * n;
    ds = ds.norm() > 1e-12 ? ds.normalized() : d;
    stored.d1[v] = ds;
    stored.d2[v] = n.cross(ds);
  }
  const auto ridges = [&](const CurvatureField& c) {
    return FindApparentRidges(posed, c, ComputeViewDependentCurvature(posed, c, eye), ro).segments;
  };
  const std::vector<RidgeSegment> ref = ridges(pc), sk = ridges(skinned), st = ridges(stored);
  const double tol = edge;
  // By the segment's triangle on the rest mesh: the neck = a corner in the skin's blend band
  // (head weight strictly between 0.02 and 0.98), the head = every corner rigidly on the head.
  auto only = [&](const std::vector<RidgeSegment>& v, auto keep) {
    std::vector<RidgeSegment> o;
    for (const RidgeSegment& r : v) {
      double lo = 1, hi = 0;
      for (std::uint32_t c : rest.triangles[r.triangle]) {
        const double w = test::HeadWeight(rest.positions[c]);
        lo = std::min(lo, w);
        hi = std::max(hi, w);
      }
      if (keep(lo, hi)) o.push_back(r);
    }
    return o;
  };
  auto neck = [](double lo, double hi) { return hi > 0.02 && lo < 0.98 && !(lo <= 0.02 && hi >= 0.98); };
  auto head = [](double lo, double) { return lo >= 0.98; };
  const std::vector<RidgeSegment> nref = only(ref, neck), nsk = only(sk, neck);
  const std::vector<RidgeSegment> href = only(ref, head), hsk = only(sk, head);
  out.posed = ref.size();
  out.skinned = sk.size();
  out.stored = st.size();
  out.sk_p = MatchedShare(sk, ref, tol);
  out.sk_r = MatchedShare(ref, sk, tol);
  out.st_p = MatchedShare(st, ref, tol);
  out.st_r = MatchedShare(ref, st, tol);
  out.neck_p = MatchedShare(nsk, nref, tol);
  out.neck_r = MatchedShare(nref, nsk, tol);
  out.head_p = MatchedShare(hsk, href, tol);
  out.head_r = MatchedShare(href, hsk, tol);
  std::printf("t=%.2f: posed-curvature ridges %zu segments; rest curvature, d1 skinned: %zu, "
              "precision %.3f recall %.3f (neck %zu/%zu: %.3f %.3f; head %zu/%zu: %.3f %.3f); "
              "d1 as stored: %zu, precision %.3f recall %.3f\n",
              t, ref.size(), sk.size(), out.sk_p, out.sk_r, nsk.size(), nref.size(), out.neck_p,
              out.neck_r, hsk.size(), href.size(), out.head_p, out.head_r, st.size(), out.st_p, out.st_r);
  return out;
}

TEST(AnimGltf, RuntimeRidgesFromRestCurvatureAgreement) {
  const fs::path dir = test::MakeTempDir("anim_ridges");
  ASSERT_FALSE(WriteSkinnedSpot(dir / "spot.glb", {.normals = false}).empty());
  for (double t : {0.0, 0.25, 0.75}) {
    std::printf("nod %.1f deg ", test::NodAngle(t));
    const RidgeAgreement r = MeasureRidgeAgreement(dir / "spot.glb", t);
    EXPECT_GT(r.posed, 100u);
    if (t == 0.0) {  // the rest pose: the two curvatures are one (the method's sanity)
      EXPECT_GT(r.sk_p, 0.99);
      EXPECT_GT(r.sk_r, 0.99);
    } else {  // the premise of not baking per-keyframe curvature (docs/animation.md)
      EXPECT_GE(r.sk_p, 0.9);
      EXPECT_GE(r.sk_r, 0.9);
    }
  }
}

// The strong bend (issue 22: "a rig with strong bends would lose more at its joints"): the
// head nodded 90° at the mid-keyframe time (180° at the 0.5 s key), where linear-blend
// skinning folds the neck. docs/animation.md has the numbers and the decision (per-keyframe
// curvature not baked): it holds while the whole mesh agrees to >= 0.9.
TEST(AnimGltf, RuntimeRidgesAtAStrongBend) {
  const fs::path dir = test::MakeTempDir("anim_ridges90");
  ASSERT_FALSE(WriteSkinnedSpot(dir / "spot.glb", {.normals = false, .nod_deg = 180.0}).empty());
  std::printf("nod 90 deg ");
  const RidgeAgreement r = MeasureRidgeAgreement(dir / "spot.glb", 0.25);
  EXPECT_GT(r.posed, 100u);
  EXPECT_GE(r.sk_p, 0.9);
  EXPECT_GE(r.sk_r, 0.9);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace st
