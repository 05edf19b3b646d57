// The glTF reader and the scene mesh (issue 21): generated documents with known answers,
// Khronos sample files from Debian's assimp-testmodels, the shared textured Spot.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "gltf/read_gltf.h"
#include "gltf/gltf_scene_mesh.h"
#include "gltf_test_util.h"
#include "mesh/load_mesh.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;

std::string Str(const std::vector<std::uint8_t>& b) { return std::string(b.begin(), b.end()); }

fs::path Textured(const std::string& name) {
  return fs::path(STEREOTOON_SOURCE_DIR) / "../shared/assets/textured" / name;
}

TEST(ReadGltf, ThreeInstancesOfOneSphereInWorldSpace) {
  const test::UvSphere s = test::MakeUvSphere(12, 16, 0.5f);
  const auto glb = test::SphereSceneGlb(s, {{-2, 0, 0, 1}, {0, 1, 0, 2}, {3, 0, 0, 0.5}});
  Result<GltfAsset> a = ReadGltf(Str(glb), "three.glb", {});
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->meshes.size(), 1u);
  ASSERT_EQ(a->instances.size(), 3u);
  const GltfPrimitive& p = a->meshes[0][0];
  EXPECT_TRUE(p.analysed);
  EXPECT_EQ(p.vertex_count, s.vertex_count());
  EXPECT_EQ(p.triangles.size(), s.indices.size() / 3);
  Result<SceneMesh> m = BuildSceneMesh(*a);
  ASSERT_TRUE(m.ok());
  ASSERT_EQ(m->ranges.size(), 3u);
  EXPECT_EQ(m->mesh.vertex_count(), 3 * s.vertex_count());
  // Node 1: translate (0, 1, 0), scale 2: every vertex at distance 1 from (0, 1, 0).
  const ScenePrimitiveRange& r = m->ranges[1];
  for (std::uint32_t v = 0; v < r.vertex_count; ++v)
    EXPECT_NEAR((m->mesh.positions[r.first_vertex + v] - Eigen::Vector3d(0, 1, 0)).norm(), 1.0, 1e-6);
  EXPECT_EQ(PrimaryRange(m->ranges, 0, 0)->instance, 0);
}

TEST(ReadGltf, SeamsWeldIntoOneClosedComponentPerInstance) {
  const test::UvSphere s = test::MakeUvSphere(10, 12, 1.0f);
  const fs::path dir = test::MakeTempDir("gltf_weld");
  const fs::path file = dir / "three.glb";
  std::ofstream(file, std::ios::binary) << Str(test::SphereSceneGlb(s, {{-3, 0, 0, 1}, {0, 0, 0, 1}, {3, 0, 0, 1}}));
  Result<LoadedInput> in = LoadInput(file);
  ASSERT_TRUE(in.ok()) << in.status().message();
  ASSERT_TRUE(in->gltf);
  EXPECT_GT(in->loaded.input_stats.boundary_edges, 0u);  // the seam column, as written
  EXPECT_EQ(in->loaded.welded_stats.components, 3u);
  EXPECT_EQ(in->loaded.welded_stats.boundary_edges, 0u);
  EXPECT_TRUE(in->loaded.welded_stats.closed);
  // Copies point at one representative with the same position.
  const auto& rep = in->loaded.weld.representative;
  for (std::size_t v = 0; v < rep.size(); ++v)
    EXPECT_EQ(in->loaded.mesh.positions[rep[v]], in->loaded.mesh.positions[v]);
  fs::remove_all(dir);
}

// A strip, a fan and a non-indexed list of the same quad strip give the same triangles.
TEST(ReadGltf, StripsFansAndNonIndexed) {
  test::GlbBuilder g;
  const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  const int p = g.Floats(pos, "VEC3", true);
  const int strip = g.Indices({0, 1, 2, 3});
  const int fan = g.Indices({0, 1, 3, 2});
  const std::vector<float> list = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0};
  const int pl = g.Floats(list, "VEC3", true);
  g.j["meshes"] = {{{"primitives",
                     {{{"attributes", {{"POSITION", p}}}, {"indices", strip}, {"mode", 5}},
                      {{"attributes", {{"POSITION", p}}}, {"indices", fan}, {"mode", 6}},
                      {{"attributes", {{"POSITION", pl}}}},
                      {{"attributes", {{"POSITION", p}}}, {"mode", 1}}}}}};
  g.j["nodes"] = {{{"mesh", 0}}};
  g.j["scenes"] = {{{"nodes", {0}}}};
  Result<GltfAsset> a = ReadGltf(Str(g.Finish()), "modes.glb", {});
  ASSERT_TRUE(a.ok()) << a.status().message();
  const auto& ps = a->meshes[0];
  ASSERT_EQ(ps.size(), 4u);
  EXPECT_EQ(ps[0].triangles, (std::vector<Tri>{{0, 1, 2}, {2, 1, 3}}));  // odd one flipped
  EXPECT_EQ(ps[1].triangles, (std::vector<Tri>{{0, 1, 3}, {0, 3, 2}}));
  EXPECT_EQ(ps[2].triangles, (std::vector<Tri>{{0, 1, 2}, {3, 4, 5}}));
  EXPECT_FALSE(ps[3].analysed);  // lines: carried through
  EXPECT_EQ(ps[3].mode, GltfMode::kLines);
}

TEST(ReadGltf, SparseAccessorAndQuantizedPositions) {
  test::GlbBuilder g;
  // KHR_mesh_quantization: normalized SHORT positions; sparse moves vertex 2 to (0, 1, 0).
  const std::vector<std::int16_t> q = {0, 0, 0, 32767, 0, 0, 0, 0, 0, 0, 0, 0};
  const std::vector<std::uint8_t> sidx = {2, 0, 0, 0};
  const std::vector<std::int16_t> sval = {0, 32767, 0, 0};
  g.j["accessors"] = nlohmann::ordered_json::array();
  const int vq = g.View(q.data(), q.size() * 2);
  const int vi = g.View(sidx.data(), sidx.size());
  const int vv = g.View(sval.data(), 6);
  g.j["accessors"].push_back({{"bufferView", vq},
                              {"componentType", 5122},
                              {"normalized", true},
                              {"count", 3},
                              {"type", "VEC3"},
                              {"min", {0, 0, 0}},
                              {"max", {1, 1, 0}},
                              {"sparse",
                               {{"count", 1},
                                {"indices", {{"bufferView", vi}, {"componentType", 5121}}},
                                {"values", {{"bufferView", vv}}}}}});
  g.j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}};
  g.j["nodes"] = {{{"mesh", 0}, {"scale", {2, 2, 2}}}};
  g.j["scenes"] = {{{"nodes", {0}}}};
  g.j["extensionsUsed"] = {"KHR_mesh_quantization"};
  g.j["extensionsRequired"] = {"KHR_mesh_quantization"};
  Result<GltfAsset> a = ReadGltf(Str(g.Finish()), "quant.glb", {});
  ASSERT_TRUE(a.ok()) << a.status().message();
  const std::vector<float>& p = a->meshes[0][0].attributes.at("POSITION").values;
  EXPECT_EQ(p, (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
  Result<SceneMesh> m = BuildSceneMesh(*a);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->mesh.positions[2], Eigen::Vector3d(0, 2, 0));
}

TEST(ReadGltf, UnknownRequiredExtensionIsNamed) {
  test::GlbBuilder g;
  const int p = g.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", true);
  g.j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", p}}}}}}}};
  g.j["extensionsUsed"] = {"EXT_meshopt_compression"};
  g.j["extensionsRequired"] = {"EXT_meshopt_compression"};
  Result<GltfAsset> a = ReadGltf(Str(g.Finish()), "req.glb", {});
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), Code::kInvalidInput);
  EXPECT_NE(a.status().message().find("EXT_meshopt_compression"), std::string::npos);
}

TEST(ReadGltf, CountsAreCheckedAgainstTheBytes) {
  test::GlbBuilder g;
  const int p = g.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", true);
  g.j["accessors"][p]["count"] = 1000000;  // lies: 36 bytes hold 3 vertices
  g.j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", p}}}}}}}};
  Result<GltfAsset> a = ReadGltf(Str(g.Finish()), "lies.glb", {});
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("lies.glb: accessors[0]"), std::string::npos)
      << a.status().message();
}

TEST(ReadGltf, TexturedSpotWeldsToOneClosedComponent) {
  Result<LoadedInput> in = LoadInput(Textured("spot_textured.glb"));
  ASSERT_TRUE(in.ok()) << in.status().message();
  EXPECT_GT(in->loaded.input_stats.components, 1u);  // split at UV seams as exported
  EXPECT_EQ(in->loaded.welded_stats.components, 1u);
  EXPECT_EQ(in->loaded.welded_stats.boundary_edges, 0u);
  ASSERT_EQ(in->gltf->images.size(), 1u);
  EXPECT_EQ(in->gltf->image_mime[0], "image/png");
}

TEST(ReadGltf, SpotUvObjWeldsToOneClosedComponent) {
  Result<LoadedMesh> m = LoadMesh(Textured("spot_uv.obj"));
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_GT(m->input_stats.boundary_edges, 0u);
  EXPECT_EQ(m->welded_stats.components, 1u);
  EXPECT_EQ(m->welded_stats.boundary_edges, 0u);
}

TEST(ReadGltf, ToleranceWeldJoinsNearlyEqualPositions) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-9, 0, 0}, {1, 1e-9, 0}, {0, -1, 0}};
  m.triangles = {{0, 1, 2}, {3, 5, 4}};
  Mesh exact = m;
  EXPECT_EQ(WeldVertices(exact, {}).copies_joined, 0u);
  WeldOptions o;
  o.tolerance = 1e-6;
  const WeldResult w = WeldVertices(m, o);
  EXPECT_EQ(w.copies_joined, 2u);
  EXPECT_EQ(w.representative[3], 0u);
  EXPECT_EQ(w.representative[4], 1u);
  EXPECT_EQ(m.triangles[1], (Tri{0, 5, 1}));
}

TEST(ReadGltf, KhronosSamplesRead) {
  for (const char* rel : {"BoxTextured-glTF/BoxTextured.gltf", "BoxTextured-glTF-Binary/BoxTextured.glb",
                          "BoxTextured-glTF-Embedded/BoxTextured.gltf",
                          "2CylinderEngine-glTF-Binary/2CylinderEngine.glb",
                          "simple_skin/simple_skin.gltf",
                          "glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf"}) {
    const fs::path p = test::AssimpModel(rel);
    if (p.empty()) GTEST_SKIP() << "assimp-testmodels not installed";
    Result<LoadedInput> in = LoadInput(p);
    EXPECT_TRUE(in.ok()) << rel << ": " << in.status().message();
    if (in.ok()) {
      EXPECT_FALSE(in->ranges.empty()) << rel;
    }
  }
  const fs::path box = test::AssimpModel("BoxTextured-glTF/BoxTextured.gltf");
  Result<GltfAsset> a = ReadGltfFile(box);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->referenced_files.size(), 2u);  // BoxTextured0.bin, CesiumLogoFlat.png
  Result<std::vector<fs::path>> files = GltfReferencedFiles(box);
  ASSERT_TRUE(files.ok());
  EXPECT_EQ(files->size(), 2u);
}

TEST(ReadGltf, DracoSampleDecodesLikeTheUncompressedOne) {
  const fs::path plain = test::AssimpModel("2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
  const fs::path draco = test::AssimpModel("draco/2CylinderEngine.gltf");
  if (plain.empty() || draco.empty()) GTEST_SKIP() << "assimp-testmodels not installed";
  Result<LoadedInput> a = LoadInput(plain), b = LoadInput(draco);
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(a->gltf->instances.size(), b->gltf->instances.size());
  // The Draco encoder that made the sample dropped degenerate triangles (9% of them here).
  EXPECT_LE(b->loaded.input_stats.triangles, a->loaded.input_stats.triangles);
  EXPECT_GE(b->loaded.input_stats.triangles, a->loaded.input_stats.triangles * 85 / 100);
  const Bounds ba = a->loaded.input_stats.bbox, bb = b->loaded.input_stats.bbox;
  EXPECT_LT((ba.max - bb.max).norm(), 1e-2 * (ba.max - ba.min).norm());
}

TEST(ReadGltf, KhronosBadSamplesAreRefused) {
  for (const char* rel : {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
                          "IndexOutOfRange/IndexOutOfRange.gltf", "RecursiveNodes/RecursiveNodes.gltf"}) {
    const fs::path p = test::AssimpModel(rel);
    if (p.empty()) GTEST_SKIP() << "assimp-testmodels not installed";
    Result<LoadedInput> in = LoadInput(p);
    ASSERT_FALSE(in.ok()) << rel;
    EXPECT_EQ(in.status().code(), Code::kInvalidInput);
    EXPECT_NE(in.status().message().find(p.string()), std::string::npos) << in.status().message();
  }
}

}  // namespace
}  // namespace st
